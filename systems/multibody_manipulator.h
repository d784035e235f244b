#pragma once
/// @file
/// MakeMultibodyManipulatorDynamics(): a MultibodyModel (Simbody, behind an opaque header)
/// seen as ManipulatorDynamics, the form that ReducedDynamics and
/// VirtualConstraintController take. Units: SI.

#include <string>
#include <vector>

#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/multibody/multibody_model.h"

namespace poincare {

/// M(q), C(q, v) v, G(q) and the ground reaction of `model` (a copy, which shares the
/// model's immutable internals), with B the actuation matrix of the named joints
/// (MultibodyModel::CalcActuationMatrix()).
///
/// The ground reaction is MultibodyModel::CalcBaseReactionForce() in the world x-z plane:
/// (f_x, f_z) = m_total (a_Scm - g) in W, the force the world exerts through the joint that
/// pins the mechanism (for a walker pinned at its stance foot, the ground reaction on the
/// foot).
///
/// The functions are thread-safe: they draw MultibodyWorkspace objects from a pool shared by
/// the copies of the returned struct (one per concurrent call, made on demand).
/// @throws std::exception if the model has nq != nv (a 3-D floating base) or a joint name
///         is unknown (the message lists the joints).
ManipulatorDynamics MakeMultibodyManipulatorDynamics(
    const MultibodyModel& model, const std::vector<std::string>& actuated_joint_names);

}  // namespace poincare
