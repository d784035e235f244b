#pragma once
// Two passive walkers written as a user would, with the public LeafSystem API: Garcia's
// simplest walker and the compass gait (with Drake's default parameters). Each has one guard,
// "heelstrike", with the impact and the exchange of the legs as its reset, and comes with the
// reduced section just after heelstrike and its embedding. Units: SI; the simplest walker is
// dimensionless (g = l = 1).

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "poincare/analysis/poincare_section.h"
#include "poincare/framework/context.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare::test {

// Garcia, Chatterjee, Ruina and Coleman, "The simplest walking model" (1998): a point-mass hip
// on massless legs with point-mass feet of vanishing mass, on a slope gamma. State (th, ph, thd,
// phd): th the stance leg's angle to the slope normal, ph the angle from the stance leg to the
// swing leg. Between impacts (eqs. 3-4 of the paper)
//   th'' = sin(th - gamma),
//   ph'' = sin(th - gamma) + sin(ph) (th'^2 - cos(th - gamma)).
// Heelstrike is ph - 2 th = 0 with the stance leg past the normal (th < -kMinStanceAngle); the
// same surface is crossed in the other direction when the legs pass each other at mid-stance
// (foot scuffing), and at the start of every step, which the condition keeps from firing. The
// reset (eq. 5) exchanges the legs:
//   th+ = -th-, ph+ = -2 th-, thd+ = cos(2 th-) thd-, phd+ = cos(2 th-) (1 - cos(2 th-)) thd-,
// so that just after heelstrike ph = 2 th and phd = (1 - cos 2 th) thd: (th, thd) is a section.
// With stance_condition = false the guard is ph - 2 th alone.
class SimplestWalker final : public LeafSystem {
 public:
  static constexpr double kMinStanceAngle = 0.05;  // [rad]

  explicit SimplestWalker(double slope = 0.009, bool stance_condition = true) {
    // Near the long-period gait of slope 0.009 (Garcia et al., Table 1).
    const double th = 0.2, thd = -0.2;
    DeclareContinuousState(Eigen::Vector4d(th, 2 * th, thd, (1 - std::cos(2 * th)) * thd),
                           {"th", "ph", "thd", "phd"});
    DeclareNumericParameter("slope", Eigen::VectorXd::Constant(1, slope));
    DeclareGuard(
        "heelstrike", CrossingDirection::kFalling,
        [stance_condition](const LeafContext& c) {
          const auto& x = c.get_continuous_state();
          const double surface = 2 * x[0] - x[1];  // > 0 while the swing foot is above
          return stance_condition ? std::max(surface, x[0] + kMinStanceAngle) : surface;
        },
        [](LeafContext* c) {
          auto& x = c->GetMutableContinuousState();
          const double th = x[0], thd = x[2], c2 = std::cos(2 * th);
          x << -th, -2 * th, c2 * thd, c2 * (1 - c2) * thd;
        });
  }

  // The state just after heelstrike from (th, thd).
  static void Embed(const Eigen::Ref<const Eigen::VectorXd>& point, Context* context) {
    Eigen::VectorXd x = context->CopyContinuousStateVector();
    x[1] = 2 * point[0];
    x[3] = (1 - std::cos(2 * point[0])) * point[1];
    context->SetContinuousStateVector(x);
  }
  static PoincareSection MakeSection(bool with_embedding) {
    PoincareSection s = PoincareSection::AtGuard("heelstrike");
    s.AddContinuousCoordinate("th").AddContinuousCoordinate("thd");
    if (with_embedding) s.SetEmbedding(&SimplestWalker::Embed);
    return s;
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const auto& x = c.get_continuous_state();
    const double gamma = c.get_numeric_parameter(0)[0];
    const double s = std::sin(x[0] - gamma);
    *xdot << x[2], x[3], s, s + std::sin(x[1]) * (x[2] * x[2] - std::cos(x[0] - gamma));
  }
};

// The compass gait (Goswami, Thuilot and Espiau 1996; Drake's examples/compass_gait defaults):
// a hip mass m_h = 10 kg and two legs of mass m = 5 kg at a = 0.5 m from the foot and b = 0.5 m
// from the hip (l = a + b = 1 m), g = 9.81 m/s^2, on a slope of 0.0525 rad. State (st, sw, std,
// swd): the stance and swing legs' angles to the vertical. Between impacts, with the stance
// foot a pivot, M(q) q'' + bias(q, q') = 0 with
//   M = [[m_h l^2 + m (l^2 + a^2), -m l b c], [-m l b c, m b^2]],  c = cos(sw - st),
//   bias = (-m l b s swd^2 - (m_h l + m (a + l)) g sin(st), m l b s std^2 + m b g sin(sw)),
//   s = sin(st - sw)
// (Lagrange's equations of T = 1/2 (m a^2 + (m_h + m) l^2) std^2 + 1/2 m b^2 swd^2
// - m l b cos(st - sw) std swd and V = g ((m a + m_h l + m l) cos(st) - m b cos(sw))).
// Heelstrike is the swing foot on the slope, 2 slope - st - sw = 0, with the swing leg in
// front (sw < st, Drake's condition; swing_in_front = false drops it). The reset is a plastic
// impact of the swing foot (velocities of the floating-base model (x, z, st, sw) projected so
// that the swing foot stops), then the exchange of the legs; just after it
// sw = 2 slope - st, so that (st, std, swd) is a section.
struct CompassGaitParams {
  double mass_hip = 10.0, mass_leg = 5.0, a = 0.5, b = 0.5, gravity = 9.81, slope = 0.0525;
};

class CompassGait final : public LeafSystem {
 public:
  using Params = CompassGaitParams;

  explicit CompassGait(bool swing_in_front = true, Params p = {}) : p_(p) {
    // Drake's examples/compass_gait/simulate.cc start.
    DeclareContinuousState(Eigen::Vector4d(0.0, 0.0, 0.4, -2.0), {"st", "sw", "std", "swd"});
    DeclareGuard(
        "heelstrike", CrossingDirection::kFalling,
        [swing_in_front, slope = p.slope](const LeafContext& c) {
          const auto& x = c.get_continuous_state();
          const double height = 2 * slope - x[0] - x[1];  // > 0 while the swing foot is above
          return swing_in_front ? std::max(height, x[1] - x[0]) : height;
        },
        [this](LeafContext* c) { Impact(&c->GetMutableContinuousState()); });
  }
  const Params& params() const { return p_; }

  static PoincareSection MakeSection(double slope, bool with_embedding) {
    PoincareSection s = PoincareSection::AtGuard("heelstrike");
    s.AddContinuousCoordinate("st").AddContinuousCoordinate("std").AddContinuousCoordinate("swd");
    if (with_embedding)
      s.SetEmbedding([slope](const Eigen::Ref<const Eigen::VectorXd>& point, Context* context) {
        Eigen::VectorXd x = context->CopyContinuousStateVector();
        x[1] = 2 * slope - point[0];
        context->SetContinuousStateVector(x);
      });
    return s;
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const auto& x = c.get_continuous_state();
    const double m = p_.mass_leg, mh = p_.mass_hip, a = p_.a, b = p_.b, l = a + b, g = p_.gravity;
    const double co = std::cos(x[1] - x[0]), s = std::sin(x[0] - x[1]);
    Eigen::Matrix2d M;
    M << mh * l * l + m * (l * l + a * a), -m * l * b * co, -m * l * b * co, m * b * b;
    const Eigen::Vector2d bias(-m * l * b * s * x[3] * x[3] - (mh * l + m * (a + l)) * g * std::sin(x[0]),
                               m * l * b * s * x[2] * x[2] + m * b * g * std::sin(x[1]));
    xdot->head(2) = x.tail(2);
    xdot->tail(2) = M.ldlt().solve(-bias);
  }

  void Impact(LeafContext::StateView* x) const {
    const double m = p_.mass_leg, mh = p_.mass_hip, a = p_.a, b = p_.b, l = a + b;
    const double st = (*x)[0], sw = (*x)[1];
    const double cst = std::cos(st), sst = std::sin(st), csw = std::cos(sw), ssw = std::sin(sw);
    const double k = m * a + m * l + mh * l;
    // Floating base (x, z) at the stance foot: positions of the stance leg's mass
    // foot + a (sin st, cos st), the hip foot + l (sin st, cos st), the swing leg's mass
    // hip - b (sin sw, cos sw); the swing foot is foot + l (sin st - sin sw, cos st - cos sw).
    Eigen::Matrix4d M;
    M << 2 * m + mh, 0, k * cst, -m * b * csw,
         0, 2 * m + mh, -k * sst, m * b * ssw,
         k * cst, -k * sst, m * a * a + (m + mh) * l * l, -m * l * b * std::cos(sw - st),
         -m * b * csw, m * b * ssw, -m * l * b * std::cos(sw - st), m * b * b;
    Eigen::Matrix<double, 2, 4> J;  // d(swing foot)/d(x, z, st, sw)
    J << 1, 0, l * cst, -l * csw, 0, 1, -l * sst, l * ssw;
    const Eigen::Vector4d v(0, 0, (*x)[2], (*x)[3]);
    const Eigen::Matrix4d Minv = M.inverse();
    const Eigen::Vector4d v_post =
        v - Minv * J.transpose() * (J * Minv * J.transpose()).inverse() * J * v;
    *x << sw, st, v_post[3], v_post[2];
  }

  Params p_;
};

}  // namespace poincare::test
