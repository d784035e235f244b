#pragma once
/// @file
/// A hand-written hybrid simulation loop for the peer comparison: the framework's
/// numerical integrator (poincare::Integrator, Dormand-Prince 5(4) with dense output) on a
/// plain function, and the Simulator's event algorithm written out without systems,
/// contexts or ports: guards sampled at the step end and at `samples_per_step` interior
/// points of the dense output, each crossing isolated with the Illinois method to the
/// event time tolerance, the earliest group fired (resets in guard order), the integrator
/// restarted at t*, a reset that lands within the re-arm band on the pre-crossing side
/// disarming its guard. It is what a user would write by hand for one model, and it takes
/// the same steps as the Simulator, so event times agree to the event tolerance.
///
/// A Model provides
///   int num_guards() const;
///   CrossingDirection direction(int k) const;            // may depend on the model's mode
///   double guard(int k, double t, const Eigen::VectorXd& x) const;
///   void derivatives(double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) const;
///   void reset(int k, double t, Eigen::VectorXd* x);     // edits x and the model's own state
///   bool stop_after(int k) const;                        // stop once guard k has fired
/// Units: SI (seconds).

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/guard.h"
#include "poincare/framework/integrator.h"

namespace poincare::peers {

struct HandEvent {
  double time_sec;
  int guard;
};

struct HandLoopOptions {
  IntegrationScheme scheme = IntegrationScheme::kDormandPrince;
  IntegratorOptions integrator{};
  double event_time_tolerance_sec = 1e-12;
  int samples_per_step = 2;
  double rearm_band = 1e-10;
};

struct HandLoopResult {
  std::vector<HandEvent> events;
  double final_time_sec = 0.0;
  long long steps = 0;
  long long derivative_evaluations = 0;
  bool ok = true;
};

// A falling guard triggers from > 0 to <= 0, a rising one from < 0 to >= 0 (guard.h).
inline bool Triggered(CrossingDirection d, double before, double after) {
  if (d != CrossingDirection::kFalling && before < 0.0 && after >= 0.0) return true;
  return d != CrossingDirection::kRising && before > 0.0 && after <= 0.0;
}

/// Simulates `model` from (t0, x0) to t_final or until a guard with stop_after() fires.
template <typename Model>
HandLoopResult RunHandLoop(Model* model, double t0, Eigen::VectorXd x0, double t_final,
                           const HandLoopOptions& options) {
  HandLoopResult result;
  result.events.reserve(256);
  const Model* m = model;
  std::unique_ptr<Integrator> integrator = Integrator::Make(
      options.scheme,
      [m](double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
        m->derivatives(t, x, xdot);
      },
      options.integrator);
  const int n_g = model->num_guards();
  Eigen::VectorXd g_prev(n_g), g_work(n_g), g_a(n_g), x_dense(x0.size());
  std::vector<char> armed(n_g, 1);
  auto eval_all = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    for (int k = 0; k < n_g; ++k) (*g)[k] = model->guard(k, t, x);
  };
  integrator->Reset(t0, x0);
  eval_all(t0, x0, &g_prev);
  const int samples = options.samples_per_step;
  const double tol = options.event_time_tolerance_sec;
  std::vector<std::pair<double, int>> crossings;
  std::vector<int> firing;
  for (;;) {
    if (integrator->time() >= t_final) break;
    if (integrator->Step(t_final) != StepOutcome::kAccepted) {
      result.ok = false;
      break;
    }
    ++result.steps;
    const double t0s = integrator->previous_time(), t1 = integrator->time();
    int hit = -1;
    double a = t0s, b = t1;
    g_a = g_prev;
    for (int s = 1; s <= samples + 1; ++s) {
      const double ts = s == samples + 1 ? t1 : t0s + (t1 - t0s) * s / (samples + 1);
      if (s == samples + 1) {
        eval_all(t1, integrator->state(), &g_work);
      } else {
        integrator->Interpolate(ts, &x_dense);
        eval_all(ts, x_dense, &g_work);
      }
      bool any = false;
      for (int k = 0; k < n_g; ++k)
        if (armed[k] && Triggered(model->direction(k), g_a[k], g_work[k])) any = true;
      if (any) {
        hit = s;
        a = s == 1 ? t0s : t0s + (t1 - t0s) * (s - 1) / (samples + 1);
        b = ts;
        break;
      }
      for (int k = 0; k < n_g; ++k)
        if (!armed[k] && std::abs(g_work[k]) > options.rearm_band) armed[k] = 1;
      g_a = g_work;
    }
    if (hit < 0) {
      g_prev = g_work;
      continue;
    }
    // Illinois on each crossing in [a, b].
    crossings.clear();
    for (int k = 0; k < n_g; ++k) {
      if (!(armed[k] && Triggered(model->direction(k), g_a[k], g_work[k]))) continue;
      double lo = a, hi = b, fa = g_a[k], fb = g_work[k], width_before = hi - lo;
      const double g_ref = g_a[k];
      int side = 0;
      for (int it = 0; hi - lo > tol && it < 300; ++it) {
        double t = fa != fb ? hi - fb * (hi - lo) / (fb - fa) : 0.5 * (lo + hi);
        if ((it % 4 == 3 && hi - lo > 0.5 * width_before) || !(t > lo && t < hi))
          t = 0.5 * (lo + hi);
        if (it % 4 == 3) width_before = hi - lo;
        const double margin = 0.25 * std::min(tol, hi - lo);
        t = std::clamp(t, lo + margin, hi - margin);
        integrator->Interpolate(t, &x_dense);
        const double g = model->guard(k, t, x_dense);
        // Keep the bracket; halve the value at the end that stays (Illinois).
        const bool crossed = Triggered(model->direction(k), g_ref, g);
        (crossed ? hi : lo) = t;
        (crossed ? fb : fa) = g;
        const int now = crossed ? -1 : +1;
        if (now == side) (crossed ? fa : fb) *= 0.5;
        side = now;
      }
      crossings.emplace_back(hi, k);
    }
    double t_min = std::numeric_limits<double>::infinity();
    for (const auto& c : crossings) t_min = std::min(t_min, c.first);
    double t_event = t_min;
    firing.clear();
    for (const auto& c : crossings)
      if (c.first <= t_min + tol) {
        firing.push_back(c.second);
        t_event = std::max(t_event, c.first);
      }
    std::sort(firing.begin(), firing.end());
    Eigen::VectorXd x(x0.size());
    integrator->Interpolate(t_event, &x);
    bool stop = false;
    for (int k : firing) {
      model->reset(k, t_event, &x);
      result.events.push_back({t_event, k});
      if (model->stop_after(k)) stop = true;
    }
    integrator->Reset(t_event, x);
    eval_all(t_event, x, &g_prev);
    for (int k : firing) {
      const double g = g_prev[k];
      const bool pre_side = (g_a[k] > 0.0 && g > 0.0) || (g_a[k] < 0.0 && g < 0.0);
      if (pre_side && std::abs(g) <= options.rearm_band) armed[k] = 0;
    }
    if (stop) break;
  }
  result.final_time_sec = integrator->time();
  result.derivative_evaluations = integrator->num_derivative_evaluations();
  return result;
}

}  // namespace poincare::peers
