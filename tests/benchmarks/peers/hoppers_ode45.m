% The coupled hoppers of diagrams/coupled_hoppers.h for GNU Octave's ode45 with Events:
% the same equations as hoppers_scipy.py (eq. 11, the bottom reset with the thrust factor,
% the phase of eq. 3 with the corrected period (14), the set-point reset (16)).
%
%   octave --no-gui --quiet hoppers_ode45.m DURATION REPEATS EVENTS_FILE MODE
%
% MODE "plain": the event times are ode45's own (Octave 7 locates an event by linear
% interpolation between the two step ends around the sign change). MODE "polished": each
% such event is then isolated to 1e-12 s with the Illinois method, every trial time
% evaluated by integrating with ode45 from the step before the event (the accuracy the other
% rows have). Prints one JSON object; the times are of the solves alone.
1;

function p = params()
  p.omega = 6.0; p.beta = 0.1; p.gravity = 9.81; p.k_b = -2.0; p.k_s = 0.1;
  p.theta_l = atan2(1.0, p.beta);
  p.a = (pi - p.theta_l) * exp(-p.beta * pi) / p.omega;
  p.b = 2.0 * p.omega * sqrt(1.0 + p.beta^2) * exp(p.beta * p.theta_l) / p.gravity;
  p.c = p.theta_l / p.omega;
end

function s = period(p, k, x_b)
  s = p.a * (1.0 - x_b) / (1.0 - k) - p.b * (1.0 - k) * x_b / (1.0 - x_b) + p.c;
end

function r = reconstruct_flight(p, x, v, k)
  v_lo = sqrt(v * v + 2.0 * p.gravity * x);
  since_liftoff = (v_lo - v) / p.gravity;
  K = p.omega * (1.0 - k) * sqrt(1.0 + p.beta^2) * exp(p.beta * p.theta_l);
  x_b = -v_lo / (K - v_lo);
  tau = (1.0 - k) * exp(p.beta * pi) / (1.0 - x_b);
  t_d = (pi - p.theta_l) / (p.omega * tau);
  r = [x_b, -since_liftoff - t_d, tau, k];
end

% Modes: 0 flight, 1 compression, 2 decompression.
function dy = rhs(t, y, p, mode, tau)
  dy = zeros(4, 1);
  for i = 1:2
    x = y(2 * i - 1); v = y(2 * i);
    dy(2 * i - 1) = v;
    if mode(i) == 0
      dy(2 * i) = -p.gravity;
    else
      if mode(i) == 1
        w = p.omega;
      else
        w = p.omega * tau(i);
      end
      dy(2 * i) = -w * w * (1.0 + p.beta^2) * x - 2.0 * w * p.beta * v;
    end
  end
end

function [value, isterminal, direction] = events(t, y, mode)
  value = zeros(2, 1); direction = zeros(2, 1); isterminal = ones(2, 1);
  for i = 1:2
    if mode(i) == 1
      value(i) = y(2 * i); direction(i) = 1;
    elseif mode(i) == 0
      value(i) = y(2 * i - 1); direction(i) = -1;
    else
      value(i) = y(2 * i - 1); direction(i) = 1;
    end
  end
end

function g = guard_value(y, mode, i)
  if mode(i) == 1
    g = y(2 * i);
  else
    g = y(2 * i - 1);
  end
end

function c = crossed(mode, i, g)
  if mode(i) == 0
    c = g <= 0;
  else
    c = g >= 0;
  end
end

% The state at t by ode45 from (t0, y0).
function y = state_at(f, t0, y0, t, opts)
  if t == t0
    y = y0;
    return;
  end
  [~, yy] = ode45(f, [t0, t], y0, opts);
  y = yy(end, :).';
end

% Illinois on the guard of hopper i between t_a (not crossed) and the first crossed point
% at or after t_lin, with every value from an ode45 run from (t_a, y_a).
function [t_b, y_b] = polish(f, t_a, y_a, t_lin, mode, i, opts, tol)
  g_a = guard_value(y_a, mode, i);
  a = t_a; fa = g_a;
  b = t_lin; y_b = state_at(f, t_a, y_a, b, opts); fb = guard_value(y_b, mode, i);
  grow = max(b - a, 1e-9);
  while ! crossed(mode, i, fb)
    a = b; fa = fb;
    grow = 2 * grow;
    b = b + grow;
    y_b = state_at(f, t_a, y_a, b, opts); fb = guard_value(y_b, mode, i);
  end
  side = 0; width_before = b - a;
  for it = 0:299
    if b - a <= tol
      break;
    end
    if fa != fb
      t = b - fb * (b - a) / (fb - fa);
    else
      t = 0.5 * (a + b);
    end
    if (mod(it, 4) == 3 && b - a > 0.5 * width_before) || !(t > a && t < b)
      t = 0.5 * (a + b);
    end
    if mod(it, 4) == 3
      width_before = b - a;
    end
    margin = 0.25 * min(tol, b - a);
    t = min(max(t, a + margin), b - margin);
    y = state_at(f, t_a, y_a, t, opts); g = guard_value(y, mode, i);
    if crossed(mode, i, g)
      b = t; fb = g; y_b = y;
      if side == -1
        fa = fa * 0.5;
      end
      side = -1;
    else
      a = t; fa = g;
      if side == 1
        fb = fb * 0.5;
      end
      side = 1;
    end
  end
  t_b = b;
end

function [bottoms, names, steps] = simulate(p, duration, polished)
  mode = [0, 0];
  rec = [reconstruct_flight(p, 2.0, 0.0, p.k_b); reconstruct_flight(p, 0.5, -4.0, p.k_b)];
  t_c = rec(:, 2).';
  y = [2.0; 0.0; 0.5; -4.0];
  t = 0.0;
  bottoms = []; names = []; steps = 0;
  base = odeset('RelTol', 1e-12, 'AbsTol', 1e-12);
  while t < duration
    f = @(tt, yy) rhs(tt, yy, p, mode, rec(:, 3).');
    opts = odeset(base, 'Events', @(tt, yy) events(tt, yy, mode));
    [tt, yy, te, ye, ie] = ode45(f, [t, duration], y, opts);
    steps = steps + numel(tt) - 1;
    if isempty(ie)
      break;
    end
    i = ie(end);
    t_ev = te(end); y_ev = ye(end, :).';
    if polished
      [t_ev, y_ev] = polish(f, tt(end - 1), yy(end - 1, :).', t_ev, mode, i, base, 1e-12);
    end
    t = t_ev; y = y_ev;
    if mode(i) == 0
      mode(i) = 1;
    elseif mode(i) == 2
      mode(i) = 0;
    else
      o = 3 - i;
      phase = min(max((t - t_c(o)) / period(p, rec(o, 4), rec(o, 1)), 0.0), 1.0 - 2^-53);
      k = p.k_b - p.k_s * sin(2.0 * pi * phase);
      x_b = y(2 * i - 1);
      rec(i, :) = [x_b, t, (1.0 - k) * exp(p.beta * pi) / (1.0 - x_b), k];
      t_c(i) = t;
      mode(i) = 2;
      bottoms(end + 1) = t; names(end + 1) = i;
    end
  end
end

args = argv();
duration = str2double(args{1});
repeats = str2double(args{2});
events_file = args{3};
polished = strcmp(args{4}, 'polished');
p = params();
best = Inf; best_cpu = Inf;
for r = 1:repeats
  t0 = tic(); c0 = cputime();
  [bottoms, names, steps] = simulate(p, duration, polished);
  best = min(best, toc(t0)); best_cpu = min(best_cpu, cputime() - c0);
end
fid = fopen(events_file, 'w');
for k = 1:numel(bottoms)
  fprintf(fid, 'hopper%d,%.17g\n', names(k), bottoms(k));
end
fclose(fid);
printf('{"octave_sec": %.17g, "octave_cpu_sec": %.17g, "bottoms": %d, "steps": %d, "octave": "%s"}\n', ...
       best, best_cpu, numel(bottoms), steps, version());
