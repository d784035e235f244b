#pragma once
/// @file
/// PoincareSection: where a return map of a diagram starts and ends, and which numbers
/// describe a point there.
///
/// A section is one of
///  - a guard of a leaf system, by name (`PoincareSection::AtGuard("hopper1/bottom")`): a
///    crossing is a firing of that guard, in the guard's own direction (guard.h). By default
///    the point on the section is the state just after the event (every reset of the event
///    applied), which is a complete state to restart from;
///  - a scalar function g(root context) with a direction (`AtFunction`): a crossing is a zero
///    crossing of g, detected and isolated by the simulator like a witness;
///  - a periodic discrete update of a leaf (`AtDiscreteUpdate`): for a discrete-time system
///    (an iterated map written as a LeafSystem) the "section" is the update itself, and the
///    return map is k steps of the map.
///
/// Coordinates. The unknowns of a return map are a few numbers, not a whole Context. A
/// section lists them: elements of the root continuous state ("hopper2/x"), and elements of
/// discrete-state groups, either as values or as time stamps kept relative to the current
/// time (a "time of the last touchdown" becomes "how long ago", so that a periodic orbit has
/// a fixed point). A coordinate may be periodic (a phase in [0, 1)): differences between two
/// points are then wrapped into [-period/2, period/2). Without any coordinate, a section uses
/// the whole continuous state (guard and function sections) or the whole discrete state of
/// the updated leaf (discrete-update sections).
///
/// Reconstruction. A point on the section is turned back into a full Context by copying a
/// *template context* (one taken on the section, e.g. at a previous crossing) and writing
/// the coordinates into it: the template supplies time, every state element that is not a
/// coordinate (the abstract state, e.g. a hybrid mode), the parameters and the fixed inputs.
/// For this to be exact, the elements left to the template must be the same at every
/// crossing of the cycle (the mode after the event, a velocity that is zero at a bottom).
///
/// Embedding. Where elements that are not coordinates are functions of them on the section
/// (the swing angle of a walker just after heelstrike is twice the stance angle), the section
/// can carry an *embedding*: a user function called after the coordinates are written, which
/// writes those elements from the coordinates. The section is then a reduced one: its return
/// map, Jacobian and multipliers are those of the map of the coordinates alone. Whether the
/// whole state (not only the coordinates) returns at a fixed point is checked by
/// CheckStateReturn() (return_map.h), which FindLimitCycle() runs after every solve.
///
/// A PoincareSection is a description by names; SectionChart binds it to a System.
/// Units: SI (seconds for time-relative coordinates).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/context.h"
#include "poincare/framework/guard.h"
#include "poincare/framework/system.h"

namespace poincare {

/// How a discrete-state element is carried as a section coordinate.
enum class DiscreteCoordinateKind {
  kValue,         ///< The element itself.
  kTimeRelative,  ///< A time stamp [s]: the coordinate is (element - t); reconstruction adds
                  ///< the template context's time back.
};

/// One coordinate of a section, as named by the user (before binding to a system).
struct SectionCoordinateSpec {
  enum class Kind { kContinuousState, kDiscreteState };
  Kind kind = Kind::kContinuousState;
  /// kContinuousState: an element name ("hopper1/x", see FindContinuousState()), or empty
  /// to use root_index. kDiscreteState: the leaf's path ("coupler").
  std::string name;
  int root_index = -1;  ///< kContinuousState by index into the root continuous state.
  int group = 0;        ///< kDiscreteState: the discrete-state group.
  int element = 0;      ///< kDiscreteState: the element in that group.
  DiscreteCoordinateKind discrete_kind = DiscreteCoordinateKind::kValue;
  /// > 0: the coordinate is periodic with this period (a phase: 1); differences wrap.
  double wrap_period = 0.0;
};

/// Writes, into `context` (a root context whose section coordinates have just been set to
/// `point`), every state element that is a function of the coordinates on the section. It must
/// not change the coordinates themselves, must be a pure function of (point, template) and is
/// called from several threads at once (each with its own context).
using SectionEmbedding =
    std::function<void(const Eigen::Ref<const Eigen::VectorXd>& point, Context* context)>;

class PoincareSection {
 public:
  enum class Kind {
    kGuard,           ///< A guard of a leaf system, by name.
    kFunction,        ///< A user function of the root context with a direction.
    kDiscreteUpdate,  ///< The periodic discrete update of a leaf.
  };

  /// An empty section; use the factories below.
  PoincareSection() = default;

  /// The section at guard `guard` of a leaf: its own name if unique in the diagram, or
  /// "leaf_path/guard" ("hopper1/bottom"), as Simulator::StopAtGuard() accepts.
  /// @param apply_reset true: the point is the state after the event's resets (the default,
  ///        a state to restart from); false: the state at the crossing, before the reset of
  ///        this guard.
  static PoincareSection AtGuard(std::string guard, bool apply_reset = true);

  /// The section {g(root context) = 0}, crossed in `direction` (guard.h's semantics).
  /// @param name used in messages and in the event log (must not be the name of a guard).
  static PoincareSection AtFunction(std::string name, CrossingDirection direction,
                                    std::function<double(const Context&)> function);

  /// The periodic discrete update of the leaf at `leaf_path` (its first declared periodic
  /// update). With an empty path, the diagram must have exactly one leaf with periodic
  /// updates.
  static PoincareSection AtDiscreteUpdate(std::string leaf_path = "");

  /// Adds a continuous-state coordinate by name ("hopper1/x"). Returns *this.
  PoincareSection& AddContinuousCoordinate(std::string name, double wrap_period = 0.0);
  /// Adds a continuous-state coordinate by its index in the root continuous state.
  PoincareSection& AddContinuousCoordinate(int root_index, double wrap_period = 0.0);
  /// Adds element `element` of discrete group `group` of the leaf at `leaf_path`.
  PoincareSection& AddDiscreteCoordinate(std::string leaf_path, int group, int element,
                                         DiscreteCoordinateKind kind =
                                             DiscreteCoordinateKind::kValue,
                                         double wrap_period = 0.0);
  /// Adds a coordinate as specified.
  PoincareSection& AddCoordinate(SectionCoordinateSpec spec);
  /// Sets the embedding (see the file comment): the function that rebuilds the elements that
  /// are not coordinates from the coordinates. Returns *this.
  PoincareSection& SetEmbedding(SectionEmbedding embedding);
  /// Leaves a state element out of the check that the whole state returns
  /// (CheckStateReturn()): an element that does not act on the flow and need not come back,
  /// such as an odometer, a step counter or a log. `name` is as the check reports it:
  /// "walker/toe" (continuous), "walker/d1[0]" (discrete group 1, element 0), "walker/a0"
  /// (abstract state 0). Returns *this.
  PoincareSection& IgnoreInStateCheck(std::string name);

  Kind kind() const { return kind_; }
  /// The guard name, the function's name or the leaf path.
  const std::string& name() const { return name_; }
  CrossingDirection direction() const { return direction_; }
  const std::function<double(const Context&)>& function() const { return function_; }
  bool apply_reset() const { return apply_reset_; }
  bool is_empty() const { return kind_ == Kind::kFunction && !function_; }
  const std::vector<SectionCoordinateSpec>& coordinate_specs() const { return coordinates_; }
  const SectionEmbedding& embedding() const { return embedding_; }
  bool has_embedding() const { return static_cast<bool>(embedding_); }
  const std::vector<std::string>& ignored_in_state_check() const { return ignored_; }
  /// "guard 'hopper1/bottom'", "section function 'y=0' (falling)", "the discrete update of
  /// 'map'".
  std::string GetDescription() const;

 private:
  Kind kind_ = Kind::kFunction;
  std::string name_;
  CrossingDirection direction_ = CrossingDirection::kBoth;
  std::function<double(const Context&)> function_;
  bool apply_reset_ = true;
  std::vector<SectionCoordinateSpec> coordinates_;
  SectionEmbedding embedding_;
  std::vector<std::string> ignored_;
};

/// A PoincareSection bound to a System: its coordinates resolved to indices, so that points
/// can be read from and written into contexts of that system. Immutable after construction;
/// the system must outlive it.
class SectionChart {
 public:
  /// One resolved coordinate.
  struct Coordinate {
    SectionCoordinateSpec::Kind kind;
    std::string name;     ///< "hopper1/x", "coupler/d0[1]", "estimator/d0[0]-t".
    int root_index = -1;  ///< Continuous: index in the root continuous state.
    int leaf_index = -1;  ///< Discrete: index in GetLeafSystems() order.
    int group = 0;
    int element = 0;
    DiscreteCoordinateKind discrete_kind = DiscreteCoordinateKind::kValue;
    double wrap_period = 0.0;
  };

  /// Resolves `section` against `system`.
  /// @throws std::exception if a name does not resolve (the message lists the valid names),
  ///         an index is out of range, or the section's guard or leaf does not exist.
  SectionChart(const System& system, PoincareSection section);

  const System& get_system() const { return *system_; }
  const PoincareSection& get_section() const { return section_; }
  int size() const { return static_cast<int>(coordinates_.size()); }
  const std::vector<Coordinate>& coordinates() const { return coordinates_; }
  std::vector<std::string> GetCoordinateNames() const;

  /// For a discrete-update section: the leaf index, the update's period [s] and offset [s].
  int update_leaf_index() const { return update_leaf_index_; }
  double update_period_sec() const { return update_period_sec_; }
  double update_offset_sec() const { return update_offset_sec_; }

  /// Reads the coordinates of `context` (a root context of the system). O(size()).
  Eigen::VectorXd CalcCoordinates(const Context& context) const;
  /// Writes `point` (dim size()) into `context`, then calls the section's embedding, if it
  /// has one; everything else is left as it is. Time-relative coordinates are written
  /// relative to the context's current time; periodic coordinates are written reduced to
  /// [0, period).
  /// @throws std::exception (std::logic_error) on a size mismatch or if the embedding
  ///         changes a coordinate; std::runtime_error, with the embedding's message, if the
  ///         embedding throws (the point is outside where it defines a state).
  void SetCoordinates(const Eigen::Ref<const Eigen::VectorXd>& point, Context* context) const;
  /// A copy of `template_context` with `point` written in: the reconstruction of a point on
  /// the section.
  std::unique_ptr<Context> MakeContext(const Context& template_context,
                                       const Eigen::Ref<const Eigen::VectorXd>& point) const;
  /// a - b, with periodic coordinates wrapped into [-period/2, period/2).
  Eigen::VectorXd Difference(const Eigen::Ref<const Eigen::VectorXd>& a,
                             const Eigen::Ref<const Eigen::VectorXd>& b) const;

 private:
  double Wrapped(int i, double value) const;

  const System* system_;
  PoincareSection section_;
  std::vector<Coordinate> coordinates_;
  int update_leaf_index_ = -1;
  double update_period_sec_ = 0.0;
  double update_offset_sec_ = 0.0;
};

}  // namespace poincare
