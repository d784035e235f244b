#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "poincare/systems/multibody/internal/description_check.h"
#include "poincare/systems/multibody/multibody_description.h"

namespace poincare {

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "unknown";
}

void ValidateMultibodyDescription(const MultibodyDescription& description) {
  multibody_internal::CheckDescription(
      description,
      multibody_internal::MakeCodeLocator("ValidateMultibodyDescription()", description));
}

namespace multibody_internal {
namespace {

[[noreturn]] void Throw(const SourceLocator& where, const std::string& what) {
  throw std::invalid_argument(where.function + ": " + what);
}

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

std::string JoinQuoted(const std::vector<std::string>& names, std::size_t max_names = 12) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max_names; ++i) {
    if (i > 0) out += ", ";
    out += Quoted(names[i]);
  }
  if (names.size() > max_names) out += ", ...";
  return out;
}

std::string FormatVector(const Eigen::Vector3d& v) {
  return "(" + FormatDouble(v.x()) + ", " + FormatDouble(v.y()) + ", " + FormatDouble(v.z()) +
         ")";
}

bool HasDof(JointType type) { return type != JointType::kFixed; }

}  // namespace

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string SourceLocator::Prefix() const { return function + ": " + source + ": "; }

std::string SourceLocator::WhereLink(const std::string& name) const {
  const auto it = link_lines.find(name);
  std::string out = source;
  if (it != link_lines.end()) out += " line " + std::to_string(it->second);
  return out + ", link " + Quoted(name);
}

std::string SourceLocator::WhereJoint(const std::string& name) const {
  const auto it = joint_lines.find(name);
  std::string out = source;
  if (it != joint_lines.end()) out += " line " + std::to_string(it->second);
  return out + ", joint " + Quoted(name);
}

SourceLocator MakeCodeLocator(const std::string& function,
                              const MultibodyDescription& description) {
  SourceLocator where;
  where.function = function;
  where.source = "description " + Quoted(description.name);
  where.from_urdf = false;
  return where;
}

void CheckTopology(const MultibodyDescription& d, const SourceLocator& where) {
  const bool urdf = where.from_urdf;
  if (d.links.empty()) {
    Throw(where, where.source + ": the robot has no links; expected at least one " +
                     std::string(urdf ? "<link>" : "LinkDescription") + ".");
  }
  // Link names: non-empty, unique, not the world.
  std::unordered_map<std::string, int> link_index;
  std::vector<std::string> link_names;
  for (int i = 0; i < static_cast<int>(d.links.size()); ++i) {
    const std::string& name = d.links[i].name;
    if (name.empty()) {
      Throw(where, where.source + ": link number " + std::to_string(i + 1) +
                       " has an empty name; every link needs a unique name.");
    }
    if (name == kWorldLinkName) {
      Throw(where, where.WhereLink(name) +
                       ": the name 'world' is reserved for the world frame; rename the link, "
                       "or use 'world' only as a joint's parent.");
    }
    if (!link_index.emplace(name, i).second) {
      Throw(where, where.WhereLink(name) + ": two links have the name " + Quoted(name) +
                       "; link names must be unique. Rename one of them.");
    }
    link_names.push_back(name);
  }
  // Joints: names unique; parent and child known; one parent per link.
  std::unordered_set<std::string> joint_names;
  std::unordered_map<std::string, int> parent_joint_of;  // child link -> joint index
  bool has_world_joint = false;
  for (int j = 0; j < static_cast<int>(d.joints.size()); ++j) {
    const JointDescription& joint = d.joints[j];
    if (joint.name.empty()) {
      Throw(where, where.source + ": joint number " + std::to_string(j + 1) +
                       " has an empty name; every joint needs a unique name.");
    }
    if (!joint_names.insert(joint.name).second) {
      Throw(where, where.WhereJoint(joint.name) + ": two joints have the name " +
                       Quoted(joint.name) + "; joint names must be unique. Rename one of them.");
    }
    const bool parent_is_world = joint.parent_link == kWorldLinkName;
    if (!parent_is_world && link_index.count(joint.parent_link) == 0) {
      Throw(where, where.WhereJoint(joint.name) + ": unknown parent link " +
                       Quoted(joint.parent_link) + "; expected one of " +
                       JoinQuoted(link_names) + " or 'world'. Fix the joint's " +
                       (urdf ? "<parent link=...>." : "parent_link."));
    }
    if (joint.child_link == kWorldLinkName) {
      Throw(where, where.WhereJoint(joint.name) +
                       ": the child is 'world'; the world can only be a parent. Swap parent "
                       "and child.");
    }
    if (link_index.count(joint.child_link) == 0) {
      Throw(where, where.WhereJoint(joint.name) + ": unknown child link " +
                       Quoted(joint.child_link) + "; expected one of " +
                       JoinQuoted(link_names) + ". Fix the joint's " +
                       (urdf ? "<child link=...>." : "child_link."));
    }
    if (joint.child_link == joint.parent_link) {
      Throw(where, where.WhereJoint(joint.name) + ": parent and child are the same link " +
                       Quoted(joint.child_link) + "; a joint connects two different links.");
    }
    const auto [it, inserted] = parent_joint_of.emplace(joint.child_link, j);
    if (!inserted) {
      const std::string& first = d.joints[it->second].name;
      Throw(where, where.WhereLink(joint.child_link) + ": the link has two parents: it is the " +
                       "child of joint " + Quoted(first) + " and of joint " +
                       Quoted(joint.name) + "; in a tree each link has one parent joint " +
                       "(closed kinematic loops are not supported). Remove one of the joints.");
    }
    has_world_joint = has_world_joint || parent_is_world;
  }
  // Roots: links without a parent joint.
  std::vector<std::string> roots;
  for (const LinkDescription& link : d.links) {
    if (parent_joint_of.count(link.name) == 0) roots.push_back(link.name);
  }
  if (has_world_joint && d.base == BaseJoint::kFloating) {
    std::string world_joint;
    for (const JointDescription& joint : d.joints) {
      if (joint.parent_link == kWorldLinkName) {
        world_joint = joint.name;
        break;
      }
    }
    Throw(where, where.WhereJoint(world_joint) +
                     ": the joint attaches its child to 'world', but the base is "
                     "BaseJoint::kFloating; a floating base needs a root link without a joint "
                     "to the world. Remove the joint or use BaseJoint::kWelded.");
  }
  if (has_world_joint && !roots.empty()) {
    Throw(where, where.WhereLink(roots.front()) +
                     ": more than one root: 'world' is the root, but link " +
                     Quoted(roots.front()) +
                     " has no parent joint either; every link must descend from 'world'. "
                     "Add a joint with the link as its child.");
  }
  if (!has_world_joint && roots.size() > 1) {
    Throw(where, where.WhereLink(roots[1]) + ": more than one root: links " +
                     JoinQuoted(roots) +
                     " have no parent joint; a tree has exactly one root link. Connect the "
                     "others with joints.");
  }
  // Loops: every link must reach a root by following parents. Each link is walked once
  // (state: 0 not seen, 1 on the current walk, 2 known to reach a root), so this is linear
  // in the number of links however deep the tree is.
  std::vector<int> state(d.links.size(), 0);
  std::vector<int> path;
  for (int start = 0; start < static_cast<int>(d.links.size()); ++start) {
    path.clear();
    int current = start;
    while (state[current] == 0) {
      state[current] = 1;
      path.push_back(current);
      const auto it = parent_joint_of.find(d.links[current].name);
      if (it == parent_joint_of.end()) break;  // reached a root link
      const std::string& parent = d.joints[it->second].parent_link;
      if (parent == kWorldLinkName) break;
      current = link_index.at(parent);
      if (state[current] == 1) {
        // The cycle is the part of the walk from `current` on.
        const auto first = std::find(path.begin(), path.end(), current);
        std::string cycle;
        for (auto p = first; p != path.end(); ++p) cycle += Quoted(d.links[*p].name) + " -> ";
        const std::string& name = d.links[current].name;
        cycle += Quoted(name);
        Throw(where, where.WhereLink(name) + ": kinematic loop: following parent joints " +
                         "from link " + Quoted(name) + " leads back to it (" + cycle +
                         "), so these links never reach the root; closed chains are not "
                         "supported. Remove a joint of the loop.");
      }
    }
    for (const int link : path) state[link] = 2;
  }
}

void CheckDescription(const MultibodyDescription& d, const SourceLocator& where) {
  CheckTopology(d, where);
  const bool urdf = where.from_urdf;
  std::unordered_map<std::string, const JointDescription*> parent_joint_of;
  for (const JointDescription& joint : d.joints) parent_joint_of[joint.child_link] = &joint;

  if (!d.gravity_W.allFinite()) {
    Throw(where, where.source + ": gravity " + FormatVector(d.gravity_W) +
                     " m/s^2 is not finite.");
  }
  for (const LinkDescription& link : d.links) {
    const auto parent_it = parent_joint_of.find(link.name);
    const JointDescription* parent =
        parent_it == parent_joint_of.end() ? nullptr : parent_it->second;
    // The root link moves if the base is floating; a link behind a joint with a
    // coordinate moves. Those need mass.
    const bool moves = parent == nullptr ? d.base == BaseJoint::kFloating : HasDof(parent->type);
    const std::string mover =
        parent == nullptr ? std::string("the floating base")
                          : std::string(JointTypeName(parent->type)) + " joint " +
                                Quoted(parent->name);
    if (!std::isfinite(link.mass_kg)) {
      Throw(where, where.WhereLink(link.name) + ": mass " + FormatDouble(link.mass_kg) +
                       " kg is not finite.");
    }
    if (link.mass_kg < 0.0) {
      Throw(where, where.WhereLink(link.name) + ": negative mass " +
                       FormatDouble(link.mass_kg) + " kg; a mass must be >= 0 kg. Fix the " +
                       (urdf ? "<mass value=...>." : "mass_kg."));
    }
    if (moves && link.mass_kg == 0.0) {
      Throw(where, where.WhereLink(link.name) + ": mass is 0 kg, but the link is moved by " +
                       mover + " and needs a mass > 0 kg. Give it its mass, or weld it with " +
                       "a fixed joint if it is a massless frame.");
    }
    if (!link.p_LoLcm_L.allFinite()) {
      Throw(where, where.WhereLink(link.name) + ": centre of mass " +
                       FormatVector(link.p_LoLcm_L) + " m is not finite.");
    }
    const Eigen::Matrix3d& I = link.I_Lcm_L;
    if (!I.allFinite()) {
      Throw(where, where.WhereLink(link.name) + ": the inertia has a non-finite entry.");
    }
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, I.cwiseAbs().maxCoeff())) {
      Throw(where, where.WhereLink(link.name) +
                       ": the inertia matrix is not symmetric; I_Lcm_L must equal its "
                       "transpose.");
    }
    if (I.isZero(0.0)) continue;  // a point mass
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d m = eig.eigenvalues();  // ascending
    const std::string moments = "(" + FormatDouble(m[0]) + ", " + FormatDouble(m[1]) + ", " +
                                FormatDouble(m[2]) + ") kg m^2";
    if (!(m[0] > 0.0)) {
      Throw(where, where.WhereLink(link.name) +
                       ": the inertia about the centre of mass is not positive definite: its "
                       "principal moments are " + moments +
                       "; expected all > 0 (or an all-zero inertia for a point mass). Check "
                       "the signs and values of " +
                       (urdf ? "<inertia ixx iyy izz ixy ixz iyz>." : "I_Lcm_L."));
    }
    // Triangle inequality: the largest moment must not exceed the sum of the other two.
    const double tolerance = 1e-12 * (m[0] + m[1] + m[2]);
    if (m[2] > m[0] + m[1] + tolerance) {
      Throw(where, where.WhereLink(link.name) +
                       ": the inertia violates the triangle inequality: principal moments " +
                       moments + ", and the largest exceeds the sum of the other two by " +
                       FormatDouble(m[2] - m[0] - m[1]) +
                       " kg m^2; no rigid body has such an inertia. Check for a typo in " +
                       (urdf ? "<inertia>." : "I_Lcm_L."));
    }
  }

  // Joints: origins, axes, reflected inertias.
  for (const JointDescription& joint : d.joints) {
    if (!joint.origin_xyz_m.allFinite() || !joint.origin_rpy_rad.allFinite()) {
      Throw(where, where.WhereJoint(joint.name) + ": the origin (xyz " +
                       FormatVector(joint.origin_xyz_m) + " m, rpy " +
                       FormatVector(joint.origin_rpy_rad) + " rad) is not finite.");
    }
    if (HasDof(joint.type) && (!joint.axis.allFinite() || joint.axis.norm() < 1e-12)) {
      Throw(where, where.WhereJoint(joint.name) + ": the axis " + FormatVector(joint.axis) +
                       " has no direction; expected a nonzero vector such as (0, 0, 1).");
    }
    if (!std::isfinite(joint.reflected_inertia) || joint.reflected_inertia < 0.0) {
      Throw(where, where.WhereJoint(joint.name) + ": reflected inertia " +
                       FormatDouble(joint.reflected_inertia) + " is not a number >= 0.");
    }
    if (!HasDof(joint.type) && joint.reflected_inertia != 0.0) {
      Throw(where, where.WhereJoint(joint.name) +
                       ": a fixed joint has no coordinate, so its reflected inertia must be 0 "
                       "(it is " + FormatDouble(joint.reflected_inertia) + ").");
    }
  }

  if (!d.planar) return;
  // Planar: joint axes at zero coordinates, expressed in W.
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  if (std::abs(d.gravity_W.dot(y)) > 1e-12 * std::max(1.0, d.gravity_W.norm())) {
    Throw(where, where.source + ": the model is planar (x-z plane) but gravity " +
                     FormatVector(d.gravity_W) +
                     " m/s^2 has a y component; expected gravity in the x-z plane.");
  }
  // Orientations at zero coordinates, parents before children (the tree is valid here):
  // from each root, down the joints, with an explicit stack (linear, any depth).
  std::unordered_map<std::string, std::vector<const JointDescription*>> child_joints;
  std::vector<const JointDescription*> stack;
  for (const JointDescription& joint : d.joints) {
    if (joint.parent_link == kWorldLinkName) {
      stack.push_back(&joint);
    } else {
      child_joints[joint.parent_link].push_back(&joint);
    }
  }
  std::unordered_map<std::string, Eigen::Matrix3d> R_WL;
  for (const LinkDescription& link : d.links) {
    if (parent_joint_of.count(link.name) != 0) continue;  // not a root
    R_WL[link.name] = Eigen::Matrix3d::Identity();
    for (const JointDescription* joint : child_joints[link.name]) stack.push_back(joint);
  }
  while (!stack.empty()) {
    const JointDescription& joint = *stack.back();
    stack.pop_back();
    const Eigen::Matrix3d R_WP = joint.parent_link == kWorldLinkName
                                     ? Eigen::Matrix3d::Identity()
                                     : R_WL.at(joint.parent_link);
    const Eigen::Matrix3d R_WC = R_WP * RotationFromRpy(joint.origin_rpy_rad);
    R_WL[joint.child_link] = R_WC;
    for (const JointDescription* child : child_joints[joint.child_link]) stack.push_back(child);
    if (!HasDof(joint.type)) continue;
    const Eigen::Vector3d a_W = R_WC * joint.axis.normalized();
    const bool revolute = joint.type != JointType::kPrismatic;
    const double off_plane = revolute ? a_W.cross(y).norm() : std::abs(a_W.dot(y));
    if (off_plane > 1e-9) {
      Throw(where, where.WhereJoint(joint.name) + ": the model is planar (x-z plane) but " +
                       "this " + JointTypeName(joint.type) + " joint's axis is " +
                       FormatVector(a_W) + " in the world at zero coordinates; expected " +
                       (revolute ? "(0, +-1, 0)" : "a direction with no y component") +
                       ". Fix the axis or the joint origins' rpy, or set planar = false.");
    }
  }
}

}  // namespace multibody_internal
}  // namespace poincare
