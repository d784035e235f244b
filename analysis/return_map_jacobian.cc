#include "poincare/analysis/return_map_jacobian.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include "poincare/analysis/parallel_for.h"
#include "poincare/framework/error.h"
#include "poincare/framework/integrator.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/hybrid_system.h"

namespace poincare {

const char* to_string(JacobianMethod method) {
  switch (method) {
    case JacobianMethod::kCentralDifferences:
      return "central differences";
    case JacobianMethod::kVariational:
      return "variational";
  }
  return "unknown";
}

double CalcAutomaticRelativeStep(const SimulatorOptions* options, double return_time_sec) {
  double eps = std::numeric_limits<double>::epsilon();
  if (options != nullptr) {
    if (options->scheme == IntegrationScheme::kRungeKutta4) {
      eps = std::max(eps, std::pow(options->integrator.fixed_step_sec, 4));
    } else {
      eps = std::max({eps, options->integrator.relative_tolerance,
                      options->integrator.absolute_tolerance});
    }
    if (return_time_sec > 0.0) eps = std::max(eps, options->event_time_tolerance_sec / return_time_sec);
  }
  return std::cbrt(eps);
}

namespace {

Eigen::VectorXd StepsFor(const Eigen::VectorXd& point, double eta) {
  const double scale = point.size() > 0 ? 0.1 * point.cwiseAbs().maxCoeff() : 0.0;
  Eigen::VectorXd h(point.size());
  for (int j = 0; j < point.size(); ++j) h[j] = eta * std::max({std::abs(point[j]), scale, 1e-8});
  return h;
}

// ---------------------------------------------------------------------------------------------
// The extended state z = (t, continuous state, the discrete-state elements) of a root
// context. The mode group of a HybridSystem holds an integer that selects the flow; it is not
// a differentiable quantity and stays out of z.
class ExtendedState {
 public:
  explicit ExtendedState(const Context& context) {
    num_xc_ = context.num_continuous_states();
    int offset = 1 + num_xc_;
    for (int k = 0; k < context.num_leaf_contexts(); ++k) {
      const LeafContext& leaf = context.get_leaf_context(k);
      const auto* hybrid = dynamic_cast<const HybridSystem*>(&leaf.get_leaf_system());
      for (int g = 0; g < leaf.num_discrete_state_groups(); ++g) {
        if (hybrid != nullptr && g == hybrid->mode_state_group()) continue;
        groups_.push_back({k, g, offset, static_cast<int>(leaf.get_discrete_state(g).size())});
        offset += groups_.back().size;
      }
    }
    size_ = offset;
  }
  int size() const { return size_; }
  int num_xc() const { return num_xc_; }
  bool has_discrete() const { return size_ > 1 + num_xc_; }
  // The z index of discrete element (leaf, group, element).
  int DiscreteIndex(int leaf, int group, int element) const {
    for (const Group& g : groups_)
      if (g.leaf == leaf && g.group == group) return g.offset + element;
    return -1;
  }
  Eigen::VectorXd Get(const Context& context) const {
    Eigen::VectorXd z(size_);
    z[0] = context.get_time();
    z.segment(1, num_xc_) = context.CopyContinuousStateVector();
    for (const Group& g : groups_)
      z.segment(g.offset, g.size) = context.get_leaf_context(g.leaf).get_discrete_state(g.group);
    return z;
  }
  // Sets element j of z (only that element's source is touched).
  void SetElement(int j, double value, Context* context) const {
    if (j == 0) {
      context->SetTime(value);
    } else if (j <= num_xc_) {
      Eigen::VectorXd x = context->CopyContinuousStateVector();
      x[j - 1] = value;
      context->SetContinuousStateVector(x);
    } else {
      for (const Group& g : groups_)
        if (j >= g.offset && j < g.offset + g.size) {
          LeafContext& leaf = context->GetMutableLeafContext(g.leaf);
          Eigen::VectorXd v = leaf.get_discrete_state(g.group);
          v[j - g.offset] = value;
          leaf.SetDiscreteState(g.group, v);
        }
    }
  }
  static double LocalStep(double z) {
    return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(z));
  }
  // F(z) = (1, xdot, 0).
  Eigen::VectorXd CalcField(const System& system, const Context& context) const {
    Eigen::VectorXd F = Eigen::VectorXd::Zero(size_);
    F[0] = 1.0;
    Eigen::VectorXd xdot;
    system.CalcTimeDerivatives(context, &xdot);
    F.segment(1, num_xc_) = xdot;
    return F;
  }

 private:
  struct Group {
    int leaf, group, offset, size;
  };
  int num_xc_ = 0;
  int size_ = 0;
  std::vector<Group> groups_;
};

// Integrates Phi along the run and applies saltation matrices at its events.
class VariationalObserver final : public ReturnMapObserver {
 public:
  VariationalObserver(const ReturnMap& map, const Context& start)
      : map_(map), system_(map.get_system()), layout_(start) {
    phi_ = Eigen::MatrixXd::Identity(layout_.size(), layout_.size());
    map.get_system().GetLeafSystems(&leaves_);
  }
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }
  const Eigen::MatrixXd& phi() const { return phi_; }
  const ExtendedState& layout() const { return layout_; }

 private:
  // dg/dz at `context` of a guard (or, if null, of the section function).
  Eigen::VectorXd CalcGuardGradient(const Guard* guard, int leaf, const Context& context) const {
    const PoincareSection& to = map_.to_chart().get_section();
    auto g_of = [&](const Context& c) {
      return guard != nullptr ? guard->Evaluate(c.get_leaf_context(leaf)) : to.function()(c);
    };
    const Eigen::VectorXd z = layout_.Get(context);
    Eigen::VectorXd grad(layout_.size());
    std::unique_ptr<Context> work = context.Clone();
    for (int j = 0; j < layout_.size(); ++j) {
      const double h = ExtendedState::LocalStep(z[j]);
      layout_.SetElement(j, z[j] + h, work.get());
      const double gp = g_of(*work);
      layout_.SetElement(j, z[j] - h, work.get());
      const double gm = g_of(*work);
      layout_.SetElement(j, z[j], work.get());
      grad[j] = (gp - gm) / (2.0 * h);
    }
    return grad;
  }

  // Applies the reset of `guard` (if it has one, and unless this is the final crossing of a
  // section that keeps the state before its reset) to `state`; returns its dR/dz there.
  Eigen::MatrixXd ApplyReset(const Guard* guard, int leaf, bool is_final, Context* state) const {
    const PoincareSection& to = map_.to_chart().get_section();
    const int n = layout_.size();
    const bool reset = guard != nullptr && guard->has_reset() &&
                       !(is_final && to.kind() == PoincareSection::Kind::kGuard && !to.apply_reset());
    if (!reset) return Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd z = layout_.Get(*state);
    Eigen::MatrixXd dR(n, n);
    for (int j = 0; j < n; ++j) {
      const double h = ExtendedState::LocalStep(z[j]);
      std::unique_ptr<Context> plus = state->Clone();
      layout_.SetElement(j, z[j] + h, plus.get());
      guard->ApplyReset(&plus->GetMutableLeafContext(leaf));
      std::unique_ptr<Context> minus = state->Clone();
      layout_.SetElement(j, z[j] - h, minus.get());
      guard->ApplyReset(&minus->GetMutableLeafContext(leaf));
      dR.col(j) = (layout_.Get(*plus) - layout_.Get(*minus)) / (2.0 * h);
    }
    guard->ApplyReset(&state->GetMutableLeafContext(leaf));
    return dR;
  }

  // The guard of an event record (null for the section function) and its leaf's index.
  const Guard* FindGuard(const EventRecord& record, int* leaf) const {
    *leaf = -1;
    if (record.system_path.empty()) {
      POINCARE_DEMAND(map_.to_chart().get_section().kind() == PoincareSection::Kind::kFunction &&
                      record.guard_name == map_.to_chart().get_section().name());
      return nullptr;
    }
    for (int k = 0; k < static_cast<int>(leaves_.size()); ++k)
      if (leaves_[k]->GetPathName() == record.system_path && leaves_[k]->HasGuard(record.guard_name)) {
        *leaf = k;
        return &leaves_[k]->GetGuard(record.guard_name);
      }
    POINCARE_DEMAND(false);
    return nullptr;
  }

 public:

  // One group of simultaneous events. Events whose guards have parallel gradients at the
  // state before the group cross one surface together (a hopper's bottom and its phase
  // estimator's crossing): they form a cluster, timed by its first guard g, whose resets
  // R_1 ... R_m compose into one map R applied at that time. Its saltation (or, for the
  // cluster that ends the map, its section projection) uses dg/dz of that first guard and the
  // field F+ after all its resets. Events on other surfaces that happen to cross at the same
  // time (two balls hit together) are independent crossings, each a cluster of its own,
  // applied in the firing order.
  void OnEvents(const Context& segment_start, const Context& after,
                const std::vector<EventRecord>& events, int final_record) final {
    (void)after;
    if (failed()) return;
    try {
      const double t_event = events.front().time_sec;
      Integrate(segment_start, t_event);
      if (failed()) return;
      std::unique_ptr<Context> pre = segment_start.Clone();
      pre->SetTime(t_event);
      pre->SetContinuousStateVector(events.front().state_before);
      const int num = static_cast<int>(events.size());
      std::vector<const Guard*> guards(num);
      std::vector<int> leaves(num);
      std::vector<Eigen::VectorXd> grad_before(num);
      for (int i = 0; i < num; ++i) {
        guards[i] = FindGuard(events[i], &leaves[i]);
        grad_before[i] = CalcGuardGradient(guards[i], leaves[i], *pre);
      }
      std::unique_ptr<Context> state = std::move(pre);
      int i = 0;
      while (i < num && !failed()) {
        // The cluster that starts at event i.
        const Eigen::VectorXd grad = CalcGuardGradient(guards[i], leaves[i], *state);
        const Eigen::VectorXd F_minus = layout_.CalcField(system_, *state);
        const int n = layout_.size();
        Eigen::MatrixXd dR = Eigen::MatrixXd::Identity(n, n);
        bool has_final = false;
        int j = i;
        for (; j < num; ++j) {
          if (j > i) {
            const double cosine = std::abs(grad_before[j].dot(grad_before[i])) /
                                  std::max(1e-300, grad_before[j].norm() * grad_before[i].norm());
            if (cosine < 1.0 - 1e-6) break;
          }
          if (j == final_record) has_final = true;
          dR = ApplyReset(guards[j], leaves[j], j == final_record, state.get()) * dR;
        }
        const double rate = grad.dot(F_minus);
        if (!(std::abs(rate) > 1e-12 * grad.norm() * F_minus.norm())) {
          failure_ = internal::StrCat(
              "variational Jacobian: the orbit grazes ",
              guards[i] != nullptr ? guards[i]->GetDescription()
                                   : map_.to_chart().get_section().GetDescription(),
              " at t = ", FormatNumber(t_event), " s (dg/dt = ", rate,
              "), where the return map is not differentiable.");
          return;
        }
        Eigen::MatrixXd D;
        if (has_final) {
          D = dR * (Eigen::MatrixXd::Identity(n, n) - F_minus * grad.transpose() / rate);
        } else {
          const Eigen::VectorXd F_plus = layout_.CalcField(system_, *state);
          D = dR + (F_plus - dR * F_minus) * grad.transpose() / rate;
        }
        phi_ = D * phi_;
        i = j;
      }
    } catch (const std::exception& e) {
      failure_ = std::string("variational Jacobian: ") + e.what();
    }
  }

  void OnEndTime(const Context& segment_start, const Context& end) final {
    if (failed()) return;
    try {
      Integrate(segment_start, end.get_time());
    } catch (const std::exception& e) {
      failure_ = std::string("variational Jacobian: ") + e.what();
    }
  }

 private:
  // Integrates (x, Phi_x) from the segment start to t_end with the segment's discrete and
  // abstract state.
  void Integrate(const Context& segment_start, double t_end) {
    const double t_start = segment_start.get_time();
    if (!(t_end > t_start)) return;
    const int n = layout_.size();
    const int nx = layout_.num_xc();
    if (nx == 0) return;
    std::unique_ptr<Context> context = segment_start.Clone();
    const Eigen::VectorXd z_seg = layout_.Get(*context);
    Eigen::MatrixXd phi = phi_;
    OdeFunction f = [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
      context->SetTime(t);
      context->SetContinuousStateVector(y.head(nx));
      Eigen::VectorXd xdot;
      system_.CalcTimeDerivatives(*context, &xdot);
      // A = dxdot/dz by central differences.
      Eigen::MatrixXd A(nx, n);
      Eigen::VectorXd z = z_seg;
      z[0] = t;
      z.segment(1, nx) = y.head(nx);
      Eigen::VectorXd fp, fm;
      for (int j = 0; j < n; ++j) {
        const double h = ExtendedState::LocalStep(z[j]);
        layout_.SetElement(j, z[j] + h, context.get());
        system_.CalcTimeDerivatives(*context, &fp);
        layout_.SetElement(j, z[j] - h, context.get());
        system_.CalcTimeDerivatives(*context, &fm);
        layout_.SetElement(j, z[j], context.get());
        A.col(j) = (fp - fm) / (2.0 * h);
      }
      phi.middleRows(1, nx) = Eigen::Map<const Eigen::MatrixXd>(y.data() + nx, nx, n);
      ydot->resize(y.size());
      ydot->head(nx) = xdot;
      Eigen::Map<Eigen::MatrixXd>(ydot->data() + nx, nx, n) = A * phi;
    };
    const SimulatorOptions& options = map_.get_options().simulator;
    std::unique_ptr<Integrator> integrator =
        Integrator::Make(options.scheme, f, options.integrator);
    Eigen::VectorXd y0(nx + nx * n);
    y0.head(nx) = z_seg.segment(1, nx);
    Eigen::Map<Eigen::MatrixXd>(y0.data() + nx, nx, n) = phi_.middleRows(1, nx);
    integrator->Reset(t_start, y0);
    while (integrator->time() < t_end) {
      const StepOutcome outcome = integrator->Step(t_end);
      if (outcome != StepOutcome::kAccepted) {
        failure_ = internal::StrCat("variational Jacobian: the integration of the variational "
                                    "equations failed at t = ", FormatNumber(integrator->time()),
                                    " s (",
                                    outcome == StepOutcome::kStepSizeTooSmall
                                        ? "step size too small"
                                        : "non-finite derivative",
                                    ").");
        return;
      }
    }
    const Eigen::VectorXd& y = integrator->state();
    phi_.middleRows(1, nx) = Eigen::Map<const Eigen::MatrixXd>(y.data() + nx, nx, n);
  }

  const ReturnMap& map_;
  const System& system_;
  ExtendedState layout_;
  std::vector<const LeafSystem*> leaves_;
  Eigen::MatrixXd phi_;
  std::string failure_;
};

// The index in z of a coordinate's own element.
int ExtendedIndex(const SectionChart::Coordinate& c, const ExtendedState& layout) {
  if (c.kind == SectionCoordinateSpec::Kind::kContinuousState) return 1 + c.root_index;
  const int index = layout.DiscreteIndex(c.leaf_index, c.group, c.element);
  POINCARE_THROW_UNLESS(index >= 0, "the variational method holds coordinate '", c.name,
                        "' fixed (the mode group of a HybridSystem); drop it from the "
                        "section's coordinates or use central differences.");
  return index;
}

// The embedding dz/dxi of a chart's coordinates at `point` (dim n_z x size). The rows of the
// coordinates' own elements are unit vectors; with a section embedding, the other rows are
// central differences of the embedding (a user function; no simulation).
Eigen::MatrixXd CalcEmbedding(const SectionChart& chart, const ExtendedState& layout,
                              const Context& template_context, const Eigen::VectorXd& point) {
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(layout.size(), chart.size());
  std::vector<int> own_rows;
  for (int i = 0; i < chart.size(); ++i) {
    const int row = ExtendedIndex(chart.coordinates()[i], layout);
    E(row, i) = 1.0;
    own_rows.push_back(row);
  }
  if (!chart.get_section().has_embedding()) return E;
  for (int i = 0; i < chart.size(); ++i) {
    const double h = ExtendedState::LocalStep(point[i]);
    Eigen::VectorXd plus = point, minus = point;
    plus[i] += h;
    minus[i] -= h;
    const Eigen::VectorXd column = (layout.Get(*chart.MakeContext(template_context, plus)) -
                                    layout.Get(*chart.MakeContext(template_context, minus))) /
                                   (2.0 * h);
    for (int row = 0; row < layout.size(); ++row)
      if (std::find(own_rows.begin(), own_rows.end(), row) == own_rows.end()) E(row, i) = column[row];
  }
  return E;
}

Eigen::MatrixXd CalcReading(const SectionChart& chart, const ExtendedState& layout) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(chart.size(), layout.size());
  for (int i = 0; i < chart.size(); ++i) {
    const SectionChart::Coordinate& c = chart.coordinates()[i];
    C(i, ExtendedIndex(c, layout)) = 1.0;
    if (c.kind == SectionCoordinateSpec::Kind::kDiscreteState &&
        c.discrete_kind == DiscreteCoordinateKind::kTimeRelative)
      C(i, 0) = -1.0;
  }
  return C;
}

// "coordinate 1 ('walker/th') by +2e-05".
std::string DescribeStep(const SectionChart& chart, int j, double step) {
  return internal::StrCat("coordinate ", j, " ('", chart.GetCoordinateNames()[j], "') by ",
                          step > 0 ? "+" : "-", FormatNumber(std::abs(step)));
}

// The perturbed runs of one set of steps: the columns, the step each column used, and per
// column the first failure or event change.
struct Columns {
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd steps;
  std::vector<std::string> failures;
  std::vector<std::string> changes;
};

// A central difference on a smooth map has one-sided slopes that agree to first order:
// |P(x + h) + P(x - h) - 2 P(x)| ~ h^2 |P''| is small beside |P(x + h) - P(x - h)| ~ 2 h |P'|.
// Where the step straddles a jump of the map (a guard grazed within the step: one side sees a
// crossing pair, the other does not, and the same guard fires far earlier on one side) the two
// are equal, to the jump's size. The column is taken as straddling when the second
// difference exceeds half the first by more than the map's noise (a column that P does not
// depend on is noise on both).
constexpr double kJumpRatio = 0.5;
// Halvings of a straddling column's step before it is reported as not smooth: the step ends
// 2^-6 of the automatic one (1.5 digits of the Jacobian's accuracy lost to its noise at most).
constexpr int kMaxStepHalvings = 6;

bool StraddlesAJump(const SectionChart& chart, const Eigen::VectorXd& plus,
                    const Eigen::VectorXd& minus, const Eigen::VectorXd& nominal, double noise,
                    double* second, double* first) {
  *second = (chart.Difference(plus, nominal) + chart.Difference(minus, nominal)).cwiseAbs().maxCoeff();
  *first = chart.Difference(plus, minus).cwiseAbs().maxCoeff();
  return *second > kJumpRatio * *first + noise;
}

// What the two sides' event times say about a jump of the map with the same events: a guard
// grazed within the step (crossed on one side only, so that an event moves far more than the
// step moves the state), or a reset or flow that is discontinuous in the state (every event
// where it was).
std::string DescribeEventTimeShift(const EventSequence& plus, const EventSequence& minus,
                                   double h) {
  double shift = 0.0;
  size_t worst = 0;
  for (size_t k = 0; k < std::min(plus.times_sec.size(), minus.times_sec.size()); ++k) {
    const double d = std::abs(plus.times_sec[k] - minus.times_sec[k]);
    if (d > shift) {
      shift = d;
      worst = k;
    }
  }
  // A smooth map moves event times by about its step (times a rate of order 1); a graze
  // moves one by a finite time.
  const double small = 1e3 * std::max(h, 1e-12);
  if (shift > small)
    return internal::StrCat("; event ", worst + 1, " ('", plus.names[worst],
                            "') is ", FormatNumber(shift), " s apart on the two sides: a guard "
                            "grazed within the step, crossed on one side only");
  return internal::StrCat("; the two sides' event times are within ", FormatNumber(shift),
                          " s of each other: a reset or flow discontinuous in the state there");
}

// The columns of steps `steps`; a column whose step straddles a jump of the map is computed
// again with half the step, up to max_halvings times (then it is an event change: the map is
// not smooth there). `noise` bounds the map's own noise in the coordinates' units.
Columns RunColumns(const ReturnMap& map, const Context& template_context,
                   const Eigen::VectorXd& point, const Eigen::VectorXd& steps,
                   const ReturnMapResult& nominal, const EventSequence& nominal_events,
                   double noise, int max_halvings, int num_threads, std::atomic<int>* runs) {
  const int n = static_cast<int>(point.size());
  Columns out;
  out.jacobian.resize(map.to_chart().size(), n);
  out.steps = steps;
  out.failures.resize(n);
  out.changes.resize(n);
  internal::ParallelFor(n, num_threads, [&](long long jj) {
    const int j = static_cast<int>(jj);
    for (int halvings = 0;; ++halvings) {
      const double h = out.steps[j];
      Eigen::VectorXd image[2];
      EventSequence events[2];
      for (int side = 0; side < 2; ++side) {
        const double step = side == 0 ? h : -h;
        Eigen::VectorXd xi = point;
        xi[j] += step;
        const ReturnMapResult r = map.Calc(template_context, xi);
        ++*runs;
        if (!r.succeeded()) {
          out.failures[j] = internal::StrCat("the return map failed at ",
                                             DescribeStep(map.from_chart(), j, step), ": ",
                                             r.message);
          return;
        }
        events[side] = GetEventSequence(map.get_system(), r);
        const std::string change = DescribeEventSequenceDifference(nominal_events, events[side]);
        if (!change.empty() && out.changes[j].empty())
          out.changes[j] = internal::StrCat("a step of ", DescribeStep(map.from_chart(), j, step),
                                            " changes the events: ", change);
        image[side] = r.point;
      }
      out.jacobian.col(j) = map.to_chart().Difference(image[0], image[1]) / (2.0 * h);
      if (!out.changes[j].empty()) return;
      double second = 0.0, first = 0.0;
      if (!StraddlesAJump(map.to_chart(), image[0], image[1], nominal.point, noise, &second,
                          &first))
        return;
      if (halvings == max_halvings) {
        out.changes[j] = internal::StrCat(
            "a step of ", DescribeStep(map.from_chart(), j, h), " (either sign",
            halvings > 0 ? internal::StrCat(", after ", halvings, " halvings") : std::string(),
            ") jumps the return map with the same events: |P(x + h) + P(x - h) - 2 P(x)| = ",
            FormatNumber(second), " is more than half of |P(x + h) - P(x - h)| = ",
            FormatNumber(first), DescribeEventTimeShift(events[0], events[1], h));
        return;
      }
      out.steps[j] = 0.5 * h;
    }
  });
  return out;
}

// Whether the map is a discrete-time system's update (no integration).
bool IsDiscreteMap(const ReturnMap& map) {
  return map.to_chart().get_section().kind() == PoincareSection::Kind::kDiscreteUpdate &&
         map.get_system().num_continuous_states() == 0;
}

// The map's noise in the coordinates' units for the straddling test: 100 eps_sim (the
// relative error of one simulated return, file comment) times the size of the image.
double MapNoise(const ReturnMap& map, const ReturnMapResult& nominal) {
  const double eta = CalcAutomaticRelativeStep(
      IsDiscreteMap(map) ? nullptr : &map.get_options().simulator, nominal.return_time_sec);
  const double scale =
      nominal.point.size() > 0 ? std::max(1.0, nominal.point.cwiseAbs().maxCoeff()) : 1.0;
  return 100.0 * eta * eta * eta * scale;
}

std::string FirstNonEmpty(const std::vector<std::string>& list) {
  for (const std::string& s : list)
    if (!s.empty()) return s;
  return "";
}

constexpr const char* kNotSmooth =
    ": the return map is not smooth at this point (a central difference would mix two of its "
    "branches, and the variational equations follow one of them only)";

ReturnMapJacobian CentralDifferences(const ReturnMap& map, const Context& template_context,
                                     const Eigen::VectorXd& point,
                                     const ReturnMapJacobianOptions& options,
                                     const ReturnMapResult& nominal, int extra_simulations) {
  ReturnMapJacobian out;
  const double eta =
      options.relative_step > 0.0
          ? options.relative_step
          : CalcAutomaticRelativeStep(IsDiscreteMap(map) ? nullptr : &map.get_options().simulator,
                                      nominal.return_time_sec);
  out.relative_step = eta;
  const EventSequence nominal_events = GetEventSequence(map.get_system(), nominal);
  std::atomic<int> runs{0};
  Columns fine = RunColumns(map, template_context, point, StepsFor(point, eta), nominal,
                            nominal_events, MapNoise(map, nominal), kMaxStepHalvings,
                            options.num_threads, &runs);
  out.steps = fine.steps;
  out.num_simulations = runs + extra_simulations;
  const std::string failure = FirstNonEmpty(fine.failures);
  if (!failure.empty()) {
    out.message = "CalcReturnMapJacobian(): " + failure;
    return out;
  }
  out.jacobian = std::move(fine.jacobian);
  out.event_change = FirstNonEmpty(fine.changes);
  if (!out.event_change.empty() && options.require_same_events) {
    out.not_smooth = true;
    out.message = "CalcReturnMapJacobian(): " + out.event_change + kNotSmooth + ".";
    return out;
  }
  out.succeeded = true;
  out.message = internal::StrCat("CalcReturnMapJacobian(): central differences with eta = ",
                                 FormatNumber(eta), ".");
  if (options.extrapolate)
    return ExtrapolateReturnMapJacobian(map, template_context, point, options, nominal, out);
  return out;
}

// Variational method: whether a perturbed start, unlike the nominal one, lies on the
// pre-crossing side of a guard with a reset that the flow then crosses at once (within the
// map's min_return_time_sec, on the linear prediction g + g' tau). Such a start takes another
// branch of the map (the reset fires at the start) that the variational equations, which
// follow the nominal run only, cannot see. Returns the first such case, or "".
std::string FindImmediateCrossingChange(const ReturnMap& map, const Context& template_context,
                                        const Eigen::VectorXd& point, const Eigen::VectorXd& steps) {
  const System& system = map.get_system();
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  const double window = map.get_options().min_return_time_sec;
  if (!(window > 0.0) || system.num_continuous_states() == 0) return "";
  auto predicts_crossing = [&](const Context& context, int leaf, const Guard& guard) {
    const double g = guard.Evaluate(context.get_leaf_context(leaf));
    const double dt = 1e-7 * std::max(1.0, window);
    std::unique_ptr<Context> ahead = context.Clone();
    Eigen::VectorXd xdot;
    system.CalcTimeDerivatives(context, &xdot);
    ahead->SetTime(context.get_time() + dt);
    ahead->SetContinuousStateVector(context.CopyContinuousStateVector() + dt * xdot);
    const double rate = (guard.Evaluate(ahead->get_leaf_context(leaf)) - g) / dt;
    return guard.IsTriggered(g, g + rate * window);
  };
  const std::unique_ptr<Context> start = map.from_chart().MakeContext(template_context, point);
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k)
    for (int q = 0; q < leaves[k]->num_guards(); ++q) {
      const Guard& guard = leaves[k]->get_guard(q);
      if (!guard.has_reset()) continue;
      const bool nominal = predicts_crossing(*start, k, guard);
      for (int j = 0; j < point.size(); ++j)
        for (const double step : {steps[j], -steps[j]}) {
          Eigen::VectorXd xi = point;
          xi[j] += step;
          const std::unique_ptr<Context> perturbed = map.from_chart().MakeContext(template_context, xi);
          if (predicts_crossing(*perturbed, k, guard) == nominal) continue;
          return internal::StrCat(
              "a step of ", DescribeStep(map.from_chart(), j, step), " ",
              nominal ? "takes the start off" : "puts the start on",
              " the pre-crossing side of ", guard.GetDescription(), ", which the ",
              nominal ? "nominal" : "perturbed", " run then crosses at once (g = ",
              FormatNumber(guard.Evaluate(
                  (nominal ? *start : *perturbed).get_leaf_context(k))),
              " at its start): the perturbed run's events differ from the nominal run's");
        }
    }
  return "";
}

}  // namespace

ReturnMapJacobian CalcReturnMapJacobian(const ReturnMap& map, const Context& template_context,
                                        const Eigen::Ref<const Eigen::VectorXd>& point_in,
                                        const ReturnMapJacobianOptions& options,
                                        const ReturnMapResult* nominal) {
  ReturnMapJacobian out;
  const Eigen::VectorXd point = point_in;
  try {
    if (options.num_threads < 1) {
      out.message = internal::StrCat("CalcReturnMapJacobian(): num_threads must be >= 1; it is ",
                                     options.num_threads, ".");
      return out;
    }
    if (point.size() != map.from_chart().size()) {
      out.message = internal::StrCat("CalcReturnMapJacobian(): the point has ", point.size(),
                                     " elements but the section has ", map.from_chart().size(),
                                     " coordinates.");
      return out;
    }
    const bool discrete_section =
        map.to_chart().get_section().kind() == PoincareSection::Kind::kDiscreteUpdate;
    if (options.method == JacobianMethod::kCentralDifferences ||
        (discrete_section && map.get_system().num_continuous_states() == 0)) {
      ReturnMapResult own;
      int extra = 0;
      if (nominal == nullptr) {
        own = map.Calc(template_context, point);
        extra = 1;
        if (!own.succeeded()) {
          out.message = "CalcReturnMapJacobian(): at the point itself: " + own.message;
          out.num_simulations = 1;
          return out;
        }
        nominal = &own;
      }
      // A discrete-time map has no integration error: its central differences are the local
      // derivatives the variational method would take, so both methods are this one.
      return CentralDifferences(map, template_context, point, options, *nominal, extra);
    }
    // Variational equations.
    std::unique_ptr<Context> start = map.from_chart().MakeContext(template_context, point);
    VariationalObserver observer(map, *start);
    const ReturnMapResult run = map.CalcFromContext(*start, &observer);
    out.num_simulations = 1;
    if (!run.succeeded()) {
      out.message = "CalcReturnMapJacobian(): " + run.message;
      return out;
    }
    if (observer.failed()) {
      out.message = "CalcReturnMapJacobian(): " + observer.failure();
      return out;
    }
    if (run.num_discrete_updates > 0) {
      out.message = internal::StrCat(
          "CalcReturnMapJacobian(): the variational method does not support periodic discrete "
          "updates inside a continuous run (", run.num_discrete_updates,
          " happened); use JacobianMethod::kCentralDifferences.");
      return out;
    }
    const Eigen::VectorXd steps =
        StepsFor(point, CalcAutomaticRelativeStep(&map.get_options().simulator, run.return_time_sec));
    out.event_change = FindImmediateCrossingChange(map, template_context, point, steps);
    if (!out.event_change.empty() && options.require_same_events) {
      out.not_smooth = true;
      out.message = "CalcReturnMapJacobian(): " + out.event_change + kNotSmooth + ".";
      return out;
    }
    const Eigen::MatrixXd E = CalcEmbedding(map.from_chart(), observer.layout(), template_context, point);
    const Eigen::MatrixXd C = CalcReading(map.to_chart(), observer.layout());
    out.jacobian = C * observer.phi() * E;
    out.succeeded = true;
    out.message = "CalcReturnMapJacobian(): variational equations with saltation matrices.";
    return out;
  } catch (const std::logic_error&) {
    internal::RethrowWithContext("CalcReturnMapJacobian()");
  } catch (const std::exception& e) {
    out.succeeded = false;
    out.message = std::string("CalcReturnMapJacobian(): ") + e.what();
    return out;
  }
}

ReturnMapJacobian ExtrapolateReturnMapJacobian(const ReturnMap& map,
                                               const Context& template_context,
                                               const Eigen::Ref<const Eigen::VectorXd>& point_in,
                                               const ReturnMapJacobianOptions& options,
                                               const ReturnMapResult& nominal,
                                               const ReturnMapJacobian& fine) {
  ReturnMapJacobian out = fine;
  const Eigen::VectorXd point = point_in;
  const EventSequence nominal_events = GetEventSequence(map.get_system(), nominal);
  Eigen::MatrixXd level[2];  // J(h / 2), J(h / 4)
  for (int k = 0; k < 2; ++k) {
    std::atomic<int> runs{0};
    const Columns columns = RunColumns(map, template_context, point, fine.steps / (2.0 * (k + 1)),
                                       nominal, nominal_events,
                                       MapNoise(map, nominal), 0,
                                       options.num_threads, &runs);
    out.num_simulations += runs;
    std::string why = FirstNonEmpty(columns.failures);
    if (why.empty()) why = FirstNonEmpty(columns.changes);
    if (!why.empty()) {
      out.message += internal::StrCat(" Not extrapolated: with steps h / ", 2 * (k + 1), ", ",
                                      why, ".");
      return out;
    }
    level[k] = columns.jacobian;
  }
  // R(h / 2) has no h^2 error; when the noise (~ eps_sim / h, amplified by the extrapolation)
  // dominates instead, J(h) is better. Keep the one whose estimate is smaller.
  const Eigen::MatrixXd extrapolated = (4.0 * level[0] - fine.jacobian) / 3.0;
  const Eigen::MatrixXd partner = (4.0 * level[1] - level[0]) / 3.0;
  const double extrapolated_error = (extrapolated - partner).cwiseAbs().maxCoeff();
  const double plain_error = (fine.jacobian - level[0]).cwiseAbs().maxCoeff();
  out.extrapolated = extrapolated_error < plain_error;
  if (out.extrapolated) {
    out.jacobian = extrapolated;
    out.coarse_jacobian = partner;
    out.error_estimate = extrapolated_error;
  } else {
    out.coarse_jacobian = level[0];
    out.error_estimate = plain_error;
  }
  out.message += internal::StrCat(
      out.extrapolated ? " Richardson-extrapolated from steps h, h / 2, h / 4"
                       : " Not extrapolated (J(h) is the better estimate: noise dominates)",
      "; error estimate ", FormatNumber(out.error_estimate), ".");
  return out;
}

MonodromyMatrix CalcMonodromyMatrix(const ReturnMap& map, const Context& start, double period_sec,
                                    const ReturnMapJacobianOptions& options) {
  MonodromyMatrix out;
  try {
    const int n = start.num_continuous_states();
    if (options.method == JacobianMethod::kVariational) {
      VariationalObserver observer(map, start);
      const ReturnMapResult run = map.CalcFixedTime(start, period_sec, &observer);
      out.num_simulations = 1;
      if (!run.succeeded() || observer.failed()) {
        out.message = "CalcMonodromyMatrix(): " + (run.succeeded() ? observer.failure() : run.message);
        return out;
      }
      out.matrix = observer.phi().block(1, 1, n, n);
    } else {
      const Eigen::VectorXd x0 = start.CopyContinuousStateVector();
      const double eta = options.relative_step > 0.0
                             ? options.relative_step
                             : CalcAutomaticRelativeStep(&map.get_options().simulator, period_sec);
      const Eigen::VectorXd h = StepsFor(x0, eta);
      out.matrix.resize(n, n);
      std::vector<std::string> failures(n);
      internal::ParallelFor(n, options.num_threads, [&](long long jj) {
        const int j = static_cast<int>(jj);
        Eigen::VectorXd xp = x0, xm = x0;
        xp[j] += h[j];
        xm[j] -= h[j];
        std::unique_ptr<Context> cp = start.Clone(), cm = start.Clone();
        cp->SetContinuousStateVector(xp);
        cm->SetContinuousStateVector(xm);
        const ReturnMapResult rp = map.CalcFixedTime(*cp, period_sec);
        const ReturnMapResult rm = map.CalcFixedTime(*cm, period_sec);
        if (!rp.succeeded() || !rm.succeeded()) {
          failures[j] = !rp.succeeded() ? rp.message : rm.message;
          return;
        }
        out.matrix.col(j) = (rp.context->CopyContinuousStateVector() -
                             rm.context->CopyContinuousStateVector()) / (2.0 * h[j]);
      });
      out.num_simulations = 2 * n;
      for (const std::string& f : failures)
        if (!f.empty()) {
          out.message = "CalcMonodromyMatrix(): " + f;
          return out;
        }
    }
    out.succeeded = true;
    out.message = internal::StrCat("CalcMonodromyMatrix(): ", to_string(options.method), ".");
    return out;
  } catch (const std::logic_error&) {
    internal::RethrowWithContext("CalcMonodromyMatrix()");
  } catch (const std::exception& e) {
    out.message = std::string("CalcMonodromyMatrix(): ") + e.what();
    return out;
  }
}

}  // namespace poincare
