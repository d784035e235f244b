// MultibodyModel on Simbody 3.7. This file includes Simbody, so the target is C++17 and
// built without NDEBUG (see docs: Simbody's headers are not C++20, and Debian built it
// without NDEBUG). No `using namespace SimTK` at file scope: it breaks Eigen comparisons.

#include "poincare/systems/multibody/multibody_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Simbody.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "poincare/systems/multibody/internal/description_check.h"
#include "poincare/systems/multibody/internal/urdf_io_internal.h"

namespace poincare {

using multibody_internal::FormatDouble;
using multibody_internal::RotationFromRpy;
using multibody_internal::SourceLocator;

// ---------------------------------------------------------------------------------------
// Internals.

namespace multibody_internal {

struct ModelData {
  /// Builds the Simbody system. `where` says where the elements are, for the messages.
  /// @throws std::invalid_argument if the mass matrix at the default configuration is not
  ///         positive definite.
  ModelData(const MultibodyDescription& d, const SourceLocator& where);
  ModelData(const ModelData&) = delete;
  ModelData& operator=(const ModelData&) = delete;

  MultibodyDescription description;
  // Simbody: the subsystems refer to the system, so Impl never moves (held by shared_ptr).
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::State default_state;

  std::vector<SimTK::MobilizedBodyIndex> link_mobod;       // by description link index
  std::unordered_map<std::string, int> link_index;          // name -> description index
  std::unordered_map<std::string, int> joint_q_index;       // joints with a coordinate
  std::unordered_map<std::string, int> joint_v_index;
  std::unordered_map<std::string, bool> joint_is_fixed;     // every joint
  std::vector<std::string> position_names, velocity_names, joint_names, link_names;
  Eigen::VectorXd reflected_inertia;  // dim nv
  bool has_reflected_inertia{false};
  SimTK::Array_<SimTK::MobilizedBodyIndex> mass_bodies;     // links with mass > 0
  SimTK::Array_<SimTK::Vec3> mass_stations;                 // their mass centres, p_LoLcm_L
  std::vector<double> mass_values;
  double total_mass{0.0};
  int nq{0};
  int nv{0};
};

struct WorkspaceData {
  std::shared_ptr<const ModelData> model;
  SimTK::State state;
  Eigen::VectorXd q_set;
  Eigen::VectorXd v_set;
  bool q_known{false};
  bool v_known{false};
  bool gravity_known{false};
  SimTK::Vector_<SimTK::SpatialVec> gravity_forces;  // at the body origins, in Ground
  SimTK::Vector tau;
  SimTK::Vector udot;
  SimTK::Vector residual;
  SimTK::Vector empty;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  SimTK::Vector_<SimTK::Vec3> station_values;
  SimTK::Vector_<SimTK::Vec3> station_bias;
  SimTK::Matrix matrix;
  Eigen::MatrixXd M;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

}  // namespace multibody_internal

using multibody_internal::ModelData;
using multibody_internal::WorkspaceData;

MultibodyWorkspace::MultibodyWorkspace(std::unique_ptr<WorkspaceData> impl) : impl_(std::move(impl)) {}
MultibodyWorkspace::MultibodyWorkspace(MultibodyWorkspace&&) noexcept = default;
MultibodyWorkspace& MultibodyWorkspace::operator=(MultibodyWorkspace&&) noexcept = default;
MultibodyWorkspace::~MultibodyWorkspace() = default;

namespace {

SimTK::Vec3 ToVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

SimTK::Rotation ToRotation(const Eigen::Matrix3d& R) {
  const SimTK::Mat33 m(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                       R(2, 2));
  return SimTK::Rotation(m, true);  // R is orthonormal by construction
}

SimTK::Transform ToTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  return SimTK::Transform(ToRotation(R), ToVec3(p));
}

// F.x = W.x, F.y = W.z, F.z = -W.y: the frame of the planar mobilizer, whose rotation is
// about F.z = -W.y (a positive pitch turns W.x towards W.z) and whose translations are
// along W.x and W.z.
Eigen::Matrix3d PlanarFrameInWorld() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(2) = -Eigen::Vector3d::UnitY();
  return R;
}

// Throws unless M(q0), at the default configuration q0 (every joint coordinate 0, the
// floating base at the identity), is positive definite. O(n): M is positive definite iff
// every mobilizer's articulated inertia D = H^T P H (the pivots of the articulated-body
// factorization of M) is. The D of a direction with no inertia (a point mass on its own
// joint axis) is 0, or rounding of the order of 1e-16 times the D of the links beyond it;
// so a D below 1e-14 times the largest D of the model is taken as no inertia. A
// multi-coordinate D (a floating base) is scaled by its diagonal and its smallest
// eigenvalue must exceed 1e-12. Simbody refuses to invert a singular multi-coordinate D;
// then M itself is decomposed (for models of up to 2000 coordinates) to name the direction.
void CheckMassMatrixIsPositiveDefinite(const ModelData& m, const std::vector<int>& link_of_mobod,
                                       const std::vector<int>& parent_joint,
                                       const SourceLocator& where) {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const auto to_eigen_mat = [](const SimTK::SpatialMat& S) {
    Matrix6 out;
    for (int bi = 0; bi < 2; ++bi)
      for (int bj = 0; bj < 2; ++bj)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) out(3 * bi + r, 3 * bj + c) = S(bi, bj)(r, c);
    return out;
  };
  if (m.nv == 0) return;
  SimTK::State state = m.default_state;
  m.system.realize(state, SimTK::Stage::Position);
  const int num_bodies = m.matter.getNumBodies();
  std::vector<int> link_of_u(m.nv, -1);
  for (int b = 1; b < num_bodies; ++b) {
    const SimTK::MobilizedBody& body = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b));
    for (int k = 0; k < body.getNumU(state); ++k) {
      link_of_u[body.getFirstUIndex(state) + k] = link_of_mobod[b];
    }
  }
  // `u` has no inertia: `amount` says how little.
  const auto fail = [&](int u, const std::string& amount) {
    const int link = link_of_u[u];
    const std::string& link_name = m.description.links[link].name;
    const std::string subject =
        parent_joint[link] < 0
            ? where.WhereLink(link_name) + " (the floating base), velocity '" +
                  m.velocity_names[u] + "'"
            : where.WhereJoint(m.description.joints[parent_joint[link]].name);
    throw std::invalid_argument(
        where.function + ": " + subject +
        ": the mass matrix is singular at the default configuration (every joint "
        "coordinate 0): this coordinate moves no inertia (" + amount +
        "), so its acceleration is undefined. Link '" + link_name +
        "', with the links beyond it, has no inertia in this direction: for example a "
        "point mass (zero <inertia>) whose centre of mass is on its own joint axis. Give "
        "the link an inertia about the axis, move its centre of mass off the axis, or make "
        "the joint fixed.");
  };
  try {
    m.matter.realizeArticulatedBodyInertias(state);
  } catch (const std::exception& e) {
    if (m.nv <= 2000) {
      SimTK::Matrix M_simtk;
      m.matter.calcM(state, M_simtk);
      Eigen::MatrixXd M(m.nv, m.nv);
      for (int i = 0; i < m.nv; ++i)
        for (int j = 0; j < m.nv; ++j) M(i, j) = M_simtk(i, j);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
      if (eig.info() == Eigen::Success) {
        Eigen::Index u = 0;
        eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&u);
        fail(static_cast<int>(u), "the smallest eigenvalue of the mass matrix is " +
                                      FormatDouble(eig.eigenvalues()[0]) + ", the largest " +
                                      FormatDouble(eig.eigenvalues()[m.nv - 1]) +
                                      ", and this coordinate has the largest share of its "
                                      "eigenvector");
      }
    }
    throw std::invalid_argument(where.function + ": " + where.source +
                                ": the mass matrix is singular at the default configuration "
                                "(Simbody: " + e.what() + ").");
  }
  std::vector<Eigen::MatrixXd> D(num_bodies);
  double largest = 0.0;
  for (int b = 1; b < num_bodies; ++b) {
    const SimTK::MobilizedBodyIndex index(b);
    const SimTK::MobilizedBody& body = m.matter.getMobilizedBody(index);
    const int nu = body.getNumU(state);
    Eigen::MatrixXd H(6, nu);  // the hinge matrix, in Ground
    for (int k = 0; k < nu; ++k) {
      const SimTK::SpatialVec h = body.getHCol(state, SimTK::MobilizerUIndex(k));
      H.col(k) << h[0][0], h[0][1], h[0][2], h[1][0], h[1][1], h[1][2];
    }
    const Matrix6 P = to_eigen_mat(m.matter.getArticulatedBodyInertia(state, index).toSpatialMat());
    D[b] = H.transpose() * P * H;
    for (int k = 0; k < nu; ++k) {
      if (std::isfinite(D[b](k, k))) largest = std::max(largest, D[b](k, k));
    }
  }
  const auto unit = [&](int link) {
    return parent_joint[link] >= 0 &&
                   m.description.joints[parent_joint[link]].type == JointType::kPrismatic
               ? " kg"
               : " kg m^2";
  };
  // Outboard bodies first (a child's index is above its parent's): a singular child makes
  // its ancestors' articulated inertias non-finite, and the child is the one to name.
  for (int b = num_bodies - 1; b >= 1; --b) {
    const Eigen::Index nu = D[b].cols();
    if (nu == 0) continue;
    const int u0 = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getFirstUIndex(state);
    for (Eigen::Index k = 0; k < nu; ++k) {
      if (!(D[b](k, k) > 1e-14 * largest) || !std::isfinite(D[b](k, k))) {
        fail(u0 + static_cast<int>(k),
             "its articulated inertia is " + FormatDouble(D[b](k, k)) +
                 (nu == 1 ? unit(link_of_mobod[b]) : "") + ", the largest in the model " +
                 FormatDouble(largest));
      }
    }
    if (nu == 1) continue;
    const Eigen::VectorXd s = D[b].diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd D_scaled = s.asDiagonal() * D[b] * s.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(D_scaled);
    if (eig.info() != Eigen::Success || !(eig.eigenvalues()[0] > 1e-12)) {
      Eigen::Index k = 0;
      if (eig.info() == Eigen::Success) eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&k);
      fail(u0 + static_cast<int>(k),
           "the articulated inertia of the base, scaled by its diagonal, has the smallest "
           "eigenvalue " + FormatDouble(eig.eigenvalues()[0]));
    }
  }
}

}  // namespace

namespace {

// Simbody checks its own invariants (an inertia's triangle inequality after each shift,
// for example) and throws SimTK exceptions; with masses and inertias far apart in
// magnitude, rounding can break them. Turned into a located message.
[[noreturn]] void ThrowSimbodyRefused(const MultibodyDescription& d, const SourceLocator& where,
                                      const std::string& what) {
  const LinkDescription* heaviest = nullptr;
  const LinkDescription* lightest = nullptr;
  for (const LinkDescription& link : d.links) {
    if (!(link.mass_kg > 0.0)) continue;
    if (heaviest == nullptr || link.mass_kg > heaviest->mass_kg) heaviest = &link;
    if (lightest == nullptr || link.mass_kg < lightest->mass_kg) lightest = &link;
  }
  std::string hint;
  std::string subject = where.source;
  if (heaviest != nullptr && heaviest->mass_kg > 1e12 * lightest->mass_kg) {
    subject = where.WhereLink(heaviest->name);
    hint = " The masses range from " + FormatDouble(lightest->mass_kg) + " kg (link '" +
           lightest->name + "') to " + FormatDouble(heaviest->mass_kg) +
           " kg (this link): double precision cannot combine values so far apart. Check "
           "the units.";
  }
  throw std::invalid_argument(where.function + ": " + subject +
                              ": Simbody cannot build the model (" + what + ")." + hint);
}

}  // namespace

ModelData::ModelData(const MultibodyDescription& d, const SourceLocator& where) try
    : description(d),
      matter(system) {
  const int num_links = static_cast<int>(d.links.size());
  for (int i = 0; i < num_links; ++i) {
    link_index[d.links[i].name] = i;
    link_names.push_back(d.links[i].name);
  }
  std::vector<int> parent_joint(num_links, -1);
  std::vector<std::vector<int>> child_joints(num_links);
  std::vector<int> world_joints;
  for (int j = 0; j < static_cast<int>(d.joints.size()); ++j) {
    const JointDescription& joint = d.joints[j];
    joint_is_fixed[joint.name] = joint.type == JointType::kFixed;
    parent_joint[link_index.at(joint.child_link)] = j;
    if (joint.parent_link == kWorldLinkName) {
      world_joints.push_back(j);
    } else {
      child_joints[link_index.at(joint.parent_link)].push_back(j);
    }
  }
  link_mobod.assign(num_links, SimTK::MobilizedBodyIndex());

  const auto make_body = [&](int link) {
    const LinkDescription& l = d.links[link];
    const Eigen::Matrix3d& I = l.I_Lcm_L;
    const SimTK::Inertia I_cm(SimTK::Vec3(I(0, 0), I(1, 1), I(2, 2)),
                              SimTK::Vec3(I(0, 1), I(0, 2), I(1, 2)));
    const SimTK::Vec3 com = ToVec3(l.p_LoLcm_L);
    // Simbody wants the inertia about the body origin (shift from the mass centre to Lo,
    // which is at -com from the mass centre).
    const SimTK::Inertia I_origin = I_cm.shiftFromMassCenter(-com, l.mass_kg);
    return SimTK::Body::Rigid(SimTK::MassProperties(l.mass_kg, com, I_origin));
  };

  // Depth-first, pre-order: a link, then its children in joint order. An explicit stack,
  // not recursion, so that a chain of any length does not overflow the call stack.
  const auto add_joint = [&](int j, SimTK::MobilizedBodyIndex parent_index) {
    SimTK::MobilizedBody& parent = matter.updMobilizedBody(parent_index);
    const JointDescription& joint = d.joints[j];
    const int child = link_index.at(joint.child_link);
    const Eigen::Matrix3d R_PJ = RotationFromRpy(joint.origin_rpy_rad);
    const Eigen::Vector3d& p_PJ = joint.origin_xyz_m;
    const SimTK::Body::Rigid body = make_body(child);
    SimTK::MobilizedBodyIndex index;
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous: {
        // Simbody's pin turns about the common z of F and M: align z with the axis.
        const SimTK::Rotation R_JA(SimTK::UnitVec3(ToVec3(joint.axis)), SimTK::ZAxis);
        const SimTK::Transform X_PF(ToRotation(R_PJ) * R_JA, ToVec3(p_PJ));
        const SimTK::Transform X_BM(R_JA, SimTK::Vec3(0));
        index = SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM).getMobilizedBodyIndex();
        break;
      }
      case JointType::kPrismatic: {
        // Simbody's slider translates along the common x of F and M.
        const SimTK::Rotation R_JA(SimTK::UnitVec3(ToVec3(joint.axis)), SimTK::XAxis);
        const SimTK::Transform X_PF(ToRotation(R_PJ) * R_JA, ToVec3(p_PJ));
        const SimTK::Transform X_BM(R_JA, SimTK::Vec3(0));
        index = SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM).getMobilizedBodyIndex();
        break;
      }
      case JointType::kFixed: {
        index = SimTK::MobilizedBody::Weld(parent, ToTransform(R_PJ, p_PJ), body,
                                           SimTK::Transform())
                    .getMobilizedBodyIndex();
        break;
      }
    }
    link_mobod[child] = index;
    return child;
  };
  // Joints still to add, with their parent's mobilized body; the top is added next.
  std::vector<std::pair<int, SimTK::MobilizedBodyIndex>> pending;
  const auto push_children = [&](int link) {
    const std::vector<int>& joints = child_joints[link];
    for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
      pending.emplace_back(*it, link_mobod[link]);
    }
  };
  const auto add_pending = [&]() {
    while (!pending.empty()) {
      const auto [j, parent_index] = pending.back();
      pending.pop_back();
      push_children(add_joint(j, parent_index));
    }
  };

  SimTK::MobilizedBody& ground = matter.updGround();
  if (!world_joints.empty()) {
    for (auto it = world_joints.rbegin(); it != world_joints.rend(); ++it) {
      pending.emplace_back(*it, SimTK::GroundIndex);
    }
    add_pending();
  } else {
    int root = -1;
    for (int i = 0; i < num_links; ++i) {
      if (parent_joint[i] < 0) root = i;
    }
    const SimTK::Body::Rigid body = make_body(root);
    SimTK::MobilizedBodyIndex index;
    if (d.base == BaseJoint::kWelded) {
      index = SimTK::MobilizedBody::Weld(ground, SimTK::Transform(), body, SimTK::Transform())
                  .getMobilizedBodyIndex();
    } else if (d.planar) {
      const SimTK::Transform X(ToRotation(PlanarFrameInWorld()), SimTK::Vec3(0));
      index = SimTK::MobilizedBody::Planar(ground, X, body, X).getMobilizedBodyIndex();
    } else {
      index = SimTK::MobilizedBody::Free(ground, SimTK::Transform(), body, SimTK::Transform())
                  .getMobilizedBodyIndex();
    }
    link_mobod[root] = index;
    push_children(root);
    add_pending();
  }

  default_state = system.realizeTopology();
  system.realize(default_state, SimTK::Stage::Instance);
  nq = default_state.getNQ();
  nv = default_state.getNU();

  // Coordinate names and indices.
  position_names.assign(nq, "");
  velocity_names.assign(nv, "");
  reflected_inertia = Eigen::VectorXd::Zero(nv);
  std::vector<std::pair<int, std::string>> ordered_joints;
  for (int i = 0; i < num_links; ++i) {
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(link_mobod[i]);
    const int q0 = mobod.getFirstQIndex(default_state);
    const int u0 = mobod.getFirstUIndex(default_state);
    const int num_q = mobod.getNumQ(default_state);
    const int num_u = mobod.getNumU(default_state);
    if (parent_joint[i] < 0) {  // the base
      if (num_u == 6) {
        const char* qn[] = {"base_qw", "base_qx", "base_qy", "base_qz", "base_x", "base_y", "base_z"};
        const char* un[] = {"base_wx", "base_wy", "base_wz", "base_vx", "base_vy", "base_vz"};
        for (int k = 0; k < num_q; ++k) position_names[q0 + k] = qn[k];
        for (int k = 0; k < num_u; ++k) velocity_names[u0 + k] = un[k];
      } else if (num_u == 3) {
        const char* n[] = {"base_pitch", "base_x", "base_z"};
        for (int k = 0; k < 3; ++k) {
          position_names[q0 + k] = n[k];
          velocity_names[u0 + k] = n[k];
        }
      }
      continue;
    }
    const JointDescription& joint = d.joints[parent_joint[i]];
    if (num_u == 0) continue;
    position_names[q0] = joint.name;
    velocity_names[u0] = joint.name;
    joint_q_index[joint.name] = q0;
    joint_v_index[joint.name] = u0;
    reflected_inertia[u0] = joint.reflected_inertia;
    ordered_joints.emplace_back(u0, joint.name);
  }
  std::sort(ordered_joints.begin(), ordered_joints.end());
  for (const auto& [index, name] : ordered_joints) joint_names.push_back(name);
  has_reflected_inertia = (reflected_inertia.array() != 0.0).any();

  for (int i = 0; i < num_links; ++i) {
    const LinkDescription& l = d.links[i];
    total_mass += l.mass_kg;
    if (l.mass_kg > 0.0) {
      mass_bodies.push_back(link_mobod[i]);
      mass_stations.push_back(ToVec3(l.p_LoLcm_L));
      mass_values.push_back(l.mass_kg);
    }
  }

  std::vector<int> link_of_mobod(matter.getNumBodies(), -1);
  for (int i = 0; i < num_links; ++i) link_of_mobod[link_mobod[i]] = i;
  CheckMassMatrixIsPositiveDefinite(*this, link_of_mobod, parent_joint, where);
} catch (const SimTK::Exception::Base& e) {
  ThrowSimbodyRefused(d, where, e.getMessageText());
}

// ---------------------------------------------------------------------------------------
// Checks and state preparation.

namespace {

[[noreturn]] void ThrowSize(const char* function, const std::string& model, const char* what,
                            Eigen::Index actual, int expected, const char* meaning) {
  throw std::invalid_argument(std::string("MultibodyModel::") + function + "(): " + what +
                              " has size " + std::to_string(actual) + " but model '" + model +
                              "' needs " + std::to_string(expected) + " (" + meaning + ").");
}

}  // namespace

namespace {

WorkspaceData& CheckWorkspace(const char* function,
                                         const std::shared_ptr<const ModelData>& model,
                                         WorkspaceData* impl) {
  if (impl == nullptr) {
    throw std::invalid_argument(std::string("MultibodyModel::") + function +
                                "(): the workspace is null (or was moved from); make one with "
                                "MultibodyModel::MakeWorkspace().");
  }
  if (impl->model.get() != model.get()) {
    throw std::invalid_argument(std::string("MultibodyModel::") + function +
                                "(): the workspace was made by model '" +
                                impl->model->description.name + "', not by model '" +
                                model->description.name +
                                "'; use a workspace from this model's MakeWorkspace().");
  }
  return *impl;
}

void SetQ(const ModelData& m, WorkspaceData& ws,
          const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!ws.q_known || (ws.q_set.array() != q.array()).any()) {
    SimTK::Vector& Q = ws.state.updQ();
    for (int i = 0; i < m.nq; ++i) Q[i] = q[i];
    ws.q_set = q;
    ws.q_known = true;
    ws.gravity_known = false;
  }
  m.system.realize(ws.state, SimTK::Stage::Position);
}

// Gravity as spatial forces at the body origins, expressed in Ground: the force m g at
// each mass centre and its moment about the body origin. (Computed here rather than by
// Simbody's Force::Gravity, whose lazily filled cache is not safe when several threads use
// one System with separate States.) Requires SetQ().
const SimTK::Vector_<SimTK::SpatialVec>& GravityForces(const ModelData& m, WorkspaceData& ws) {
  if (ws.gravity_known) return ws.gravity_forces;
  ws.gravity_forces.resize(m.matter.getNumBodies());
  ws.gravity_forces.setToZero();
  const SimTK::Vec3 g = ToVec3(m.description.gravity_W);
  for (int i = 0; i < static_cast<int>(m.mass_values.size()); ++i) {
    const SimTK::MobilizedBody& body = m.matter.getMobilizedBody(m.mass_bodies[i]);
    const SimTK::Vec3 r_G = body.getBodyRotation(ws.state) * m.mass_stations[i];
    const SimTK::Vec3 f_G = m.mass_values[i] * g;
    ws.gravity_forces[m.mass_bodies[i]] = SimTK::SpatialVec(r_G % f_G, f_G);
  }
  ws.gravity_known = true;
  return ws.gravity_forces;
}

void SetQV(const ModelData& m, WorkspaceData& ws,
           const Eigen::Ref<const Eigen::VectorXd>& q,
           const Eigen::Ref<const Eigen::VectorXd>& v) {
  SetQ(m, ws, q);
  if (!ws.v_known || (ws.v_set.array() != v.array()).any()) {
    SimTK::Vector& U = ws.state.updU();
    for (int i = 0; i < m.nv; ++i) U[i] = v[i];
    ws.v_set = v;
    ws.v_known = true;
  }
  m.system.realize(ws.state, SimTK::Stage::Velocity);
}

void ToSimTK(const Eigen::Ref<const Eigen::VectorXd>& x, SimTK::Vector* out) {
  out->resize(static_cast<int>(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) (*out)[static_cast<int>(i)] = x[i];
}

void ToEigenVector(const SimTK::Vector& x, Eigen::VectorXd* out) {
  out->resize(x.size());
  for (int i = 0; i < x.size(); ++i) (*out)[i] = x[i];
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Construction.

MultibodyModel::MultibodyModel(std::shared_ptr<const ModelData> impl) : impl_(std::move(impl)) {}

MultibodyModel::~MultibodyModel() = default;

MultibodyModel::MultibodyModel(const MultibodyDescription& description) {
  const multibody_internal::SourceLocator where =
      multibody_internal::MakeCodeLocator("MultibodyModel::MultibodyModel()", description);
  multibody_internal::CheckDescription(description, where);
  impl_ = std::make_shared<const ModelData>(description, where);
}

MultibodyModel MultibodyModel::FromUrdfFile(const std::string& path, const UrdfOptions& options) {
  const std::string function = "MultibodyModel::FromUrdfFile()";
  multibody_internal::SourceLocator where;
  MultibodyDescription description = multibody_internal::ReadUrdf(
      multibody_internal::ReadFileOrThrow(path, function), options, function, "'" + path + "'",
      &where);
  return MultibodyModel(std::make_shared<const ModelData>(description, where));
}

MultibodyModel MultibodyModel::FromUrdfString(const std::string& xml,
                                              const UrdfOptions& options) {
  multibody_internal::SourceLocator where;
  MultibodyDescription description = multibody_internal::ReadUrdf(
      xml, options, "MultibodyModel::FromUrdfString()", "<string>", &where);
  return MultibodyModel(std::make_shared<const ModelData>(description, where));
}

// ---------------------------------------------------------------------------------------
// Accessors.

const MultibodyDescription& MultibodyModel::description() const { return impl_->description; }
const std::string& MultibodyModel::name() const { return impl_->description.name; }
int MultibodyModel::num_positions() const { return impl_->nq; }
int MultibodyModel::num_velocities() const { return impl_->nv; }
const std::vector<std::string>& MultibodyModel::position_names() const {
  return impl_->position_names;
}
const std::vector<std::string>& MultibodyModel::velocity_names() const {
  return impl_->velocity_names;
}
const std::vector<std::string>& MultibodyModel::joint_names() const { return impl_->joint_names; }
const std::vector<std::string>& MultibodyModel::link_names() const { return impl_->link_names; }
double MultibodyModel::total_mass() const { return impl_->total_mass; }
const Eigen::Vector3d& MultibodyModel::gravity() const { return impl_->description.gravity_W; }

namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += "'" + names[i] + "'";
  }
  return out.empty() ? "(none)" : out;
}

[[noreturn]] void ThrowUnknownJoint(const char* function, const ModelData& m,
                                    const std::string& name, const char* context) {
  const auto fixed = m.joint_is_fixed.find(name);
  if (fixed != m.joint_is_fixed.end() && fixed->second) {
    throw std::invalid_argument(std::string("MultibodyModel::") + function + "(): " + context +
                                "joint '" + name + "' of model '" + m.description.name +
                                "' is a fixed joint and has no coordinate; the joints with a "
                                "coordinate are " + JoinNames(m.joint_names) + ".");
  }
  throw std::invalid_argument(std::string("MultibodyModel::") + function + "(): " + context +
                              "model '" + m.description.name + "' has no joint named '" + name +
                              "'; its joints with a coordinate are " + JoinNames(m.joint_names) +
                              ". Check the spelling.");
}

}  // namespace

int MultibodyModel::GetJointVelocityIndex(const std::string& joint_name) const {
  const auto it = impl_->joint_v_index.find(joint_name);
  if (it == impl_->joint_v_index.end()) {
    ThrowUnknownJoint("GetJointVelocityIndex", *impl_, joint_name, "");
  }
  return it->second;
}

int MultibodyModel::GetJointPositionIndex(const std::string& joint_name) const {
  const auto it = impl_->joint_q_index.find(joint_name);
  if (it == impl_->joint_q_index.end()) {
    ThrowUnknownJoint("GetJointPositionIndex", *impl_, joint_name, "");
  }
  return it->second;
}

void MultibodyModel::CalcActuationMatrix(const std::vector<std::string>& actuated_joint_names,
                                         Eigen::MatrixXd* B) const {
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(impl_->nv,
                                                 static_cast<Eigen::Index>(actuated_joint_names.size()));
  std::unordered_map<std::string, int> seen;
  for (int k = 0; k < static_cast<int>(actuated_joint_names.size()); ++k) {
    const std::string& name = actuated_joint_names[k];
    const std::string context = "actuated joint number " + std::to_string(k + 1) + ": ";
    const auto it = impl_->joint_v_index.find(name);
    if (it == impl_->joint_v_index.end()) {
      ThrowUnknownJoint("CalcActuationMatrix", *impl_, name, context.c_str());
    }
    const auto [previous, inserted] = seen.emplace(name, k);
    if (!inserted) {
      throw std::invalid_argument(
          "MultibodyModel::CalcActuationMatrix(): joint '" + name + "' appears twice in the "
          "actuated-joint list (numbers " + std::to_string(previous->second + 1) + " and " +
          std::to_string(k + 1) + "); each joint can have one actuator input.");
    }
    result(it->second, k) = 1.0;
  }
  *B = std::move(result);
}

std::unique_ptr<MultibodyWorkspace> MultibodyModel::MakeWorkspace() const {
  auto impl = std::make_unique<WorkspaceData>();
  impl->model = impl_;
  impl->state = impl_->default_state;
  impl->tau.resize(impl_->nv);
  impl->q_set = Eigen::VectorXd::Zero(impl_->nq);
  impl->v_set = Eigen::VectorXd::Zero(impl_->nv);
  return std::unique_ptr<MultibodyWorkspace>(new MultibodyWorkspace(std::move(impl)));
}

// ---------------------------------------------------------------------------------------
// Dynamics.

#define POINCARE_MB_WORKSPACE(fn) \
  CheckWorkspace(fn, impl_, workspace == nullptr ? nullptr : workspace->impl_.get())

#define POINCARE_MB_CHECK_SIZE(fn, x, expected, meaning)                                   \
  do {                                                                                     \
    if ((x).size() != (expected)) ThrowSize(fn, impl_->description.name, #x, (x).size(),   \
                                            (expected), meaning);                          \
  } while (false)

void MultibodyModel::CalcForwardDynamics(MultibodyWorkspace* workspace,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v,
                                         const Eigen::Ref<const Eigen::VectorXd>& tau,
                                         Eigen::VectorXd* vdot) const {
  const char* fn = "CalcForwardDynamics";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  POINCARE_MB_CHECK_SIZE(fn, tau, m.nv, "num_velocities()");
  SetQV(m, ws, q, v);
  if (!m.has_reflected_inertia) {
    m.system.realize(ws.state, SimTK::Stage::Dynamics);
    for (int i = 0; i < m.nv; ++i) ws.tau[i] = tau[i];
    m.matter.calcAccelerationIgnoringConstraints(ws.state, ws.tau, GravityForces(m, ws),
                                                 ws.udot, ws.A_GB);
    ToEigenVector(ws.udot, vdot);
    return;
  }
  // (M + diag(reflected)) vdot = tau - (C v + G).
  m.matter.calcResidualForceIgnoringConstraints(ws.state, ws.empty,
                                                GravityForces(m, ws), ws.empty,
                                                ws.residual);
  m.matter.calcM(ws.state, ws.matrix);
  ws.M.resize(m.nv, m.nv);
  for (int i = 0; i < m.nv; ++i) {
    for (int j = 0; j < m.nv; ++j) ws.M(i, j) = ws.matrix(i, j);
    ws.M(i, i) += m.reflected_inertia[i];
  }
  Eigen::VectorXd rhs(m.nv);
  for (int i = 0; i < m.nv; ++i) rhs[i] = tau[i] - ws.residual[i];
  ws.ldlt.compute(ws.M);
  *vdot = ws.ldlt.solve(rhs);
}

void MultibodyModel::CalcInverseDynamics(MultibodyWorkspace* workspace,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v,
                                         const Eigen::Ref<const Eigen::VectorXd>& vdot,
                                         Eigen::VectorXd* tau) const {
  const char* fn = "CalcInverseDynamics";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  POINCARE_MB_CHECK_SIZE(fn, vdot, m.nv, "num_velocities()");
  SetQV(m, ws, q, v);
  ToSimTK(vdot, &ws.udot);
  m.matter.calcResidualForceIgnoringConstraints(ws.state, ws.empty,
                                                GravityForces(m, ws), ws.udot,
                                                ws.residual);
  ToEigenVector(ws.residual, tau);
  if (m.has_reflected_inertia) *tau += m.reflected_inertia.cwiseProduct(vdot);
}

void MultibodyModel::CalcMassMatrix(MultibodyWorkspace* workspace,
                                    const Eigen::Ref<const Eigen::VectorXd>& q,
                                    Eigen::MatrixXd* M) const {
  const char* fn = "CalcMassMatrix";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  SetQ(m, ws, q);
  m.matter.calcM(ws.state, ws.matrix);
  M->resize(m.nv, m.nv);
  for (int i = 0; i < m.nv; ++i) {
    for (int j = 0; j < m.nv; ++j) (*M)(i, j) = ws.matrix(i, j);
    (*M)(i, i) += m.reflected_inertia[i];
  }
}

void MultibodyModel::CalcBiasTerm(MultibodyWorkspace* workspace,
                                  const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& v,
                                  Eigen::VectorXd* Cv) const {
  const char* fn = "CalcBiasTerm";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  SetQV(m, ws, q, v);
  // Inverse dynamics with zero acceleration and no applied force leaves C(q, v) v.
  const SimTK::Vector_<SimTK::SpatialVec> no_body_forces;
  m.matter.calcResidualForceIgnoringConstraints(ws.state, ws.empty, no_body_forces, ws.empty,
                                                ws.residual);
  ToEigenVector(ws.residual, Cv);
}

void MultibodyModel::CalcGravityTerm(MultibodyWorkspace* workspace,
                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                     Eigen::VectorXd* G) const {
  const char* fn = "CalcGravityTerm";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  SetQ(m, ws, q);
  // J^T F_gravity is the generalized gravity force, -G.
  m.matter.multiplyBySystemJacobianTranspose(ws.state, GravityForces(m, ws),
                                             ws.residual);
  ToEigenVector(ws.residual, G);
  *G = -*G;
}

double MultibodyModel::CalcPotentialEnergy(MultibodyWorkspace* workspace,
                                           const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Eigen::Vector3d p_WoScm_W;
  CalcCenterOfMassPositionInWorld(workspace, q, &p_WoScm_W);
  return -impl_->total_mass * impl_->description.gravity_W.dot(p_WoScm_W);
}

double MultibodyModel::CalcKineticEnergy(MultibodyWorkspace* workspace,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& v) const {
  const char* fn = "CalcKineticEnergy";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  SetQV(m, ws, q, v);
  double energy = m.matter.calcKineticEnergy(ws.state);
  if (m.has_reflected_inertia) energy += 0.5 * v.dot(m.reflected_inertia.cwiseProduct(v));
  return energy;
}

// ---------------------------------------------------------------------------------------
// Kinematics.

namespace {

SimTK::MobilizedBodyIndex FindMobod(const char* function, const ModelData& m,
                                    const std::string& link_name) {
  if (link_name == kWorldLinkName) return SimTK::GroundIndex;
  const auto it = m.link_index.find(link_name);
  if (it == m.link_index.end()) {
    throw std::invalid_argument(std::string("MultibodyModel::") + function + "(): model '" +
                                m.description.name + "' has no link named '" + link_name +
                                "'; its links are " + JoinNames(m.link_names) +
                                " (and 'world'). Check the spelling.");
  }
  return m.link_mobod[it->second];
}

}  // namespace

void MultibodyModel::CalcLinkPoseInWorld(MultibodyWorkspace* workspace,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const std::string& link_name,
                                         Eigen::Isometry3d* X_WL) const {
  const char* fn = "CalcLinkPoseInWorld";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  const SimTK::MobilizedBodyIndex index = FindMobod(fn, m, link_name);
  SetQ(m, ws, q);
  const SimTK::Transform& X = m.matter.getMobilizedBody(index).getBodyTransform(ws.state);
  X_WL->setIdentity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X_WL->linear()(i, j) = X.R().asMat33()(i, j);
    X_WL->translation()[i] = X.p()[i];
  }
}

void MultibodyModel::CalcPointPositionInWorld(MultibodyWorkspace* workspace,
                                              const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const std::string& link_name,
                                              const Eigen::Vector3d& p_LoP_L,
                                              Eigen::Vector3d* p_WoP_W) const {
  const char* fn = "CalcPointPositionInWorld";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  const SimTK::MobilizedBodyIndex index = FindMobod(fn, m, link_name);
  SetQ(m, ws, q);
  *p_WoP_W = ToEigen(
      m.matter.getMobilizedBody(index).findStationLocationInGround(ws.state, ToVec3(p_LoP_L)));
}

void MultibodyModel::CalcPointVelocityInWorld(MultibodyWorkspace* workspace,
                                              const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const Eigen::Ref<const Eigen::VectorXd>& v,
                                              const std::string& link_name,
                                              const Eigen::Vector3d& p_LoP_L,
                                              Eigen::Vector3d* v_WP_W) const {
  const char* fn = "CalcPointVelocityInWorld";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  const SimTK::MobilizedBodyIndex index = FindMobod(fn, m, link_name);
  SetQV(m, ws, q, v);
  *v_WP_W = ToEigen(
      m.matter.getMobilizedBody(index).findStationVelocityInGround(ws.state, ToVec3(p_LoP_L)));
}

void MultibodyModel::CalcPointJacobian(MultibodyWorkspace* workspace,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const std::string& link_name,
                                       const Eigen::Vector3d& p_LoP_L,
                                       Eigen::MatrixXd* J_WP) const {
  const char* fn = "CalcPointJacobian";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  const SimTK::MobilizedBodyIndex index = FindMobod(fn, m, link_name);
  SetQ(m, ws, q);
  m.matter.calcStationJacobian(ws.state, index, ToVec3(p_LoP_L), ws.matrix);
  J_WP->resize(3, m.nv);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < m.nv; ++j) (*J_WP)(i, j) = ws.matrix(i, j);
  }
}

void MultibodyModel::CalcCenterOfMassPositionInWorld(MultibodyWorkspace* workspace,
                                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                                     Eigen::Vector3d* p_WoScm_W) const {
  const char* fn = "CalcCenterOfMassPositionInWorld";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  SetQ(m, ws, q);
  *p_WoScm_W = ToEigen(m.matter.calcSystemMassCenterLocationInGround(ws.state));
}

void MultibodyModel::CalcCenterOfMassVelocityInWorld(MultibodyWorkspace* workspace,
                                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                                     Eigen::Vector3d* v_WScm_W) const {
  const char* fn = "CalcCenterOfMassVelocityInWorld";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  SetQV(m, ws, q, v);
  *v_WScm_W = ToEigen(m.matter.calcSystemMassCenterVelocityInGround(ws.state));
}

void MultibodyModel::CalcCenterOfMassAccelerationInWorld(
    MultibodyWorkspace* workspace, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& vdot,
    Eigen::Vector3d* a_WScm_W) const {
  const char* fn = "CalcCenterOfMassAccelerationInWorld";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  POINCARE_MB_CHECK_SIZE(fn, vdot, m.nv, "num_velocities()");
  SetQV(m, ws, q, v);
  a_WScm_W->setZero();
  if (m.mass_bodies.empty()) return;
  // a_i = J_i vdot + Jdot_i v at each link's mass centre.
  ToSimTK(vdot, &ws.udot);
  m.matter.multiplyByStationJacobian(ws.state, m.mass_bodies, m.mass_stations, ws.udot,
                                     ws.station_values);
  m.matter.calcBiasForStationJacobian(ws.state, m.mass_bodies, m.mass_stations,
                                      ws.station_bias);
  for (int i = 0; i < static_cast<int>(m.mass_values.size()); ++i) {
    *a_WScm_W += m.mass_values[i] * ToEigen(ws.station_values[i] + ws.station_bias[i]);
  }
  *a_WScm_W /= m.total_mass;
}

void MultibodyModel::CalcBaseReactionForce(MultibodyWorkspace* workspace,
                                           const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& v,
                                           const Eigen::Ref<const Eigen::VectorXd>& vdot,
                                           Eigen::Vector3d* f_W) const {
  Eigen::Vector3d a_WScm_W;
  CalcCenterOfMassAccelerationInWorld(workspace, q, v, vdot, &a_WScm_W);
  *f_W = impl_->total_mass * (a_WScm_W - impl_->description.gravity_W);
}

void MultibodyModel::MapVelocityToQDot(MultibodyWorkspace* workspace,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       Eigen::VectorXd* qdot) const {
  const char* fn = "MapVelocityToQDot";
  WorkspaceData& ws = POINCARE_MB_WORKSPACE(fn);
  const ModelData& m = *impl_;
  POINCARE_MB_CHECK_SIZE(fn, q, m.nq, "num_positions()");
  POINCARE_MB_CHECK_SIZE(fn, v, m.nv, "num_velocities()");
  if (m.nq == m.nv) {
    *qdot = v;
    return;
  }
  SetQ(m, ws, q);
  ToSimTK(v, &ws.udot);
  m.matter.multiplyByN(ws.state, false, ws.udot, ws.residual);
  ToEigenVector(ws.residual, qdot);
}

#undef POINCARE_MB_WORKSPACE
#undef POINCARE_MB_CHECK_SIZE

}  // namespace poincare
