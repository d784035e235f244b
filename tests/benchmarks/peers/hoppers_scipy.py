#!/usr/bin/python3
"""The coupled hoppers of diagrams/coupled_hoppers.h written for scipy.integrate.solve_ivp.

The same equations as the diagram with the model period (docs/hybrid_events.md): eq. (11) for
each hopper, the bottom reset with the thrust factor tau = (1 - k) e^(beta pi) / (1 - x_b), the
phase phi = (t - t_b) / s_k(x_b) of eq. (3) with the corrected period (14), and the set-point
reset (16) k <- k_b - k_s sin(2 pi phi_other). Integration: solve_ivp's RK45 (Dormand-Prince
5(4)) with terminal events, restarted at each event.

  hoppers_scipy.py simulate [--duration 100] [--repeats 3] [--events FILE]
                            [--method DOP853 --tolerance 3e-14]   (a reference run)
                            [--method DOP853 --tolerance 1e-12 --atol 1e-14]  (SciPy's best
                             method at rtol 1e-12)
  hoppers_scipy.py limit-cycle [--repeats 1]

Each prints one JSON object. Times are of the solve alone (the interpreter's start and the
imports are not counted), the minimum of the repeats.
"""
import argparse
import json
import math
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

OMEGA, BETA, GRAVITY = 6.0, 0.1, 9.81
K_B, K_S = -2.0, 0.1
RTOL = ATOL = 1e-12
METHOD = "RK45"
FLIGHT, COMPRESSION, DECOMPRESSION = 0, 1, 2
THETA_L = math.atan2(1.0, BETA)
A = (math.pi - THETA_L) * math.exp(-BETA * math.pi) / OMEGA
B = 2.0 * OMEGA * math.sqrt(1.0 + BETA * BETA) * math.exp(BETA * THETA_L) / GRAVITY
C = THETA_L / OMEGA
BELOW_ONE = 1.0 - 2.0 ** -53
STEPS = [0]  # integration steps taken, over all solve_ivp calls


def period(k, x_b):
    """s_k(x_b), the corrected eq. (14)."""
    return A * (1.0 - x_b) / (1.0 - k) - B * (1.0 - k) * x_b / (1.0 - x_b) + C


def thrust_factor(k, x_b):
    return (1.0 - k) * math.exp(BETA * math.pi) / (1.0 - x_b)


def reconstruct_flight(x, v, k):
    """The bottom that a flight state (x, v) came from (VerticalHopper::ReconstructCycle)."""
    v_lo = math.sqrt(v * v + 2.0 * GRAVITY * x)
    since_liftoff = (v_lo - v) / GRAVITY
    K = OMEGA * (1.0 - k) * math.sqrt(1.0 + BETA * BETA) * math.exp(BETA * THETA_L)
    x_b = -v_lo / (K - v_lo)
    tau = thrust_factor(k, x_b)
    t_d = (math.pi - THETA_L) / (OMEGA * tau)
    return [x_b, -since_liftoff - t_d, tau, k]


class Hoppers:
    """Modes and cycle records; phase estimator i's last crossing is t_c[i]."""

    def __init__(self, modes, records, t_c):
        self.mode = list(modes)
        self.rec = [list(r) for r in records]  # (x_b, t_b, tau, k)
        self.t_c = list(t_c)

    def rhs(self, t, y):
        out = np.empty(4)
        for i in (0, 1):
            x, v = y[2 * i], y[2 * i + 1]
            out[2 * i] = v
            m = self.mode[i]
            if m == FLIGHT:
                out[2 * i + 1] = -GRAVITY
            else:
                w = OMEGA if m == COMPRESSION else OMEGA * self.rec[i][2]
                out[2 * i + 1] = -w * w * (1.0 + BETA * BETA) * x - 2.0 * w * BETA * v
        return out

    def events(self):
        evs = []
        for i in (0, 1):
            m = self.mode[i]
            if m == COMPRESSION:
                f = (lambda j: lambda t, y: y[2 * j + 1])(i)
                f.direction = 1.0
            elif m == FLIGHT:
                f = (lambda j: lambda t, y: y[2 * j])(i)
                f.direction = -1.0
            else:
                f = (lambda j: lambda t, y: y[2 * j])(i)
                f.direction = 1.0
            f.terminal = True
            evs.append(f)
        return evs

    def reset(self, i, t, y):
        """Returns True for a bottom."""
        m = self.mode[i]
        if m == FLIGHT:
            self.mode[i] = COMPRESSION
            return False
        if m == DECOMPRESSION:
            self.mode[i] = FLIGHT
            return False
        o = 1 - i
        phase = min(max((t - self.t_c[o]) / period(self.rec[o][3], self.rec[o][0]), 0.0), BELOW_ONE)
        k = K_B - K_S * math.sin(2.0 * math.pi * phase)
        x_b = y[2 * i]
        self.rec[i] = [x_b, t, thrust_factor(k, x_b), k]
        self.t_c[i] = t
        self.mode[i] = DECOMPRESSION
        return True


def run(h, t0, y0, t_end, stop_at_bottom_of=None, bottoms=None):
    """Integrates from (t0, y0) to t_end or to the first bottom of hopper stop_at_bottom_of.
    Returns (t, y, stopped)."""
    t, y = t0, np.array(y0, dtype=float)
    while t < t_end:
        sol = solve_ivp(h.rhs, (t, t_end), y, method=METHOD, rtol=RTOL, atol=ATOL,
                        events=h.events())
        STEPS[0] += len(sol.t) - 1
        if sol.status != 1:
            if sol.status < 0:
                raise RuntimeError(sol.message)
            return sol.t[-1], sol.y[:, -1], False
        firsts = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te) > 0]
        t_ev, i = min(firsts)
        y = np.array(sol.y_events[i][0])
        t = t_ev
        if h.reset(i, t, y):
            if bottoms is not None:
                bottoms.append(("hopper%d" % (i + 1), t))
            if stop_at_bottom_of == i:
                return t, y, True
    return t, y, False


def default_hoppers():
    r1 = reconstruct_flight(2.0, 0.0, K_B)
    r2 = reconstruct_flight(0.5, -4.0, K_B)
    return Hoppers([FLIGHT, FLIGHT], [r1, r2], [r1[1], r2[1]]), [2.0, 0.0, 0.5, -4.0]


def simulate(args):
    best, best_cpu = math.inf, math.inf
    bottoms = []
    for _ in range(args.repeats):
        h, y0 = default_hoppers()
        bottoms = []
        STEPS[0] = 0
        start, start_cpu = time.perf_counter(), time.process_time()
        run(h, 0.0, y0, args.duration, bottoms=bottoms)
        best = min(best, time.perf_counter() - start)
        best_cpu = min(best_cpu, time.process_time() - start_cpu)
    if args.events:
        with open(args.events, "w") as f:
            for name, t in bottoms:
                f.write("%s,%.17g\n" % (name, t))
    print(json.dumps({"scipy_sec": best, "scipy_cpu_sec": best_cpu, "bottoms": len(bottoms),
                      "steps": STEPS[0], "method": METHOD, "rtol": RTOL, "atol": ATOL,
                      "scipy": scipy.__version__,
                      "numpy": np.__version__}))


# --- Limit cycle: Levenberg-Marquardt on P(xi) - xi around solve_ivp ---------------------
# The coordinates of the command-line tool's section at hopper 1's bottom (after its reset):
# x_1, x_b1, tau_1, k_1, x_2, x_2', x_b2, t_b2 - t, tau_2, k_2, t_c2 - t.
class Converged(Exception):
    def __init__(self, xi):
        super().__init__()
        self.xi = xi


def section_coordinates(h, t, y):
    r1, r2 = h.rec
    return np.array([y[0], r1[0], r1[2], r1[3], y[2], y[3], r2[0], r2[1] - t, r2[2], r2[3],
                     h.t_c[1] - t])


def return_map(xi, mode_2):
    """P(xi): from the section point xi at t = 0 to hopper 1's next bottom."""
    h = Hoppers([DECOMPRESSION, mode_2],
                [[xi[1], 0.0, xi[2], xi[3]], [xi[6], xi[7], xi[8], xi[9]]], [0.0, xi[10]])
    t, y, ok = run(h, 0.0, [xi[0], 0.0, xi[4], xi[5]], 1000.0, stop_at_bottom_of=0)
    if not ok:
        raise RuntimeError("no return")
    return section_coordinates(h, t, y), t


def find_limit_cycle():
    # The template: the first bottom of hopper 1 from the default start, then 2 warm-up
    # crossings (LimitCycleFinderOptions::warmup_crossings = 2).
    h, y0 = default_hoppers()
    t, y = 0.0, y0
    for _ in range(3):
        t, y, _ = run(h, t, y, 1e4, stop_at_bottom_of=0)
    mode_2 = h.mode[1]
    xi0 = section_coordinates(h, t, y)
    count = {"simulations": 0, "iterations": 0}
    state = {"return_time": None}

    def residual(xi):
        count["simulations"] += 1
        p, t_ret = return_map(xi, mode_2)
        state["return_time"] = t_ret
        r = p - xi
        if np.linalg.norm(r) <= 1e-10:
            raise Converged(xi.copy())
        return r

    def jacobian(xi):
        count["iterations"] += 1
        # Central differences with the finder's steps (analysis/return_map_jacobian.h).
        eps = max(np.finfo(float).eps, RTOL, ATOL, 1e-12 / state["return_time"])
        eta = eps ** (1.0 / 3.0)
        scale = 0.1 * np.max(np.abs(xi))
        steps = eta * np.maximum(np.maximum(np.abs(xi), scale), 1e-8)
        J = np.empty((xi.size, xi.size))
        for j in range(xi.size):
            xp, xm = xi.copy(), xi.copy()
            xp[j] += steps[j]
            xm[j] -= steps[j]
            count["simulations"] += 2
            J[:, j] = ((return_map(xp, mode_2)[0] - xp) - (return_map(xm, mode_2)[0] - xm)) / (
                2 * steps[j])
        return J

    try:
        sol = least_squares(residual, xi0, jac=jacobian, method="lm", xtol=1e-14, ftol=1e-15,
                            gtol=1e-15, max_nfev=50)
        xi = sol.x
        converged = np.linalg.norm(residual(xi)) <= 1e-10
    except Converged as c:
        xi = c.xi
        converged = True
    p, t_ret = return_map(xi, mode_2)
    return {"converged": bool(converged), "period_sec": t_ret,
            "residual": float(np.linalg.norm(p - xi)), "simulations": count["simulations"],
            "jacobians": count["iterations"], "fixed_point": [float(v) for v in xi]}


def limit_cycle(args):
    best, best_cpu, result = math.inf, math.inf, None
    for _ in range(args.repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = find_limit_cycle()
        best = min(best, time.perf_counter() - start)
        best_cpu = min(best_cpu, time.process_time() - start_cpu)
    result["scipy_sec"] = best
    result["scipy_cpu_sec"] = best_cpu
    print(json.dumps(result))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("command", choices=["simulate", "limit-cycle"])
    p.add_argument("--duration", type=float, default=100.0)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--events", default="")
    p.add_argument("--method", default="RK45")
    p.add_argument("--tolerance", type=float, default=1e-12)
    p.add_argument("--atol", type=float, default=0.0, help="absolute tolerance; 0: --tolerance")
    args = p.parse_args()
    global METHOD, RTOL, ATOL
    METHOD, RTOL = args.method, args.tolerance
    ATOL = args.atol if args.atol > 0.0 else args.tolerance
    if args.command == "simulate":
        simulate(args)
    else:
        limit_cycle(args)


if __name__ == "__main__":
    main()
