#include "poincare/systems/multibody_manipulator.h"

#include <memory>
#include <mutex>
#include <utility>

#include "poincare/framework/error.h"

namespace poincare {
namespace {

// Workspaces for concurrent calls: each call borrows one and gives it back.
class WorkspacePool {
 public:
  explicit WorkspacePool(MultibodyModel model) : model_(std::move(model)) {}

  class Lease {
   public:
    Lease(WorkspacePool* pool, std::unique_ptr<MultibodyWorkspace> ws)
        : pool_(pool), ws_(std::move(ws)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { pool_->Return(std::move(ws_)); }
    MultibodyWorkspace* get() const { return ws_.get(); }

   private:
    WorkspacePool* pool_;
    std::unique_ptr<MultibodyWorkspace> ws_;
  };

  Lease Borrow() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<MultibodyWorkspace> ws = std::move(free_.back());
        free_.pop_back();
        return Lease(this, std::move(ws));
      }
    }
    return Lease(this, model_.MakeWorkspace());
  }
  const MultibodyModel& model() const { return model_; }

 private:
  void Return(std::unique_ptr<MultibodyWorkspace> ws) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(ws));
  }

  MultibodyModel model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<MultibodyWorkspace>> free_;
};

}  // namespace

ManipulatorDynamics MakeMultibodyManipulatorDynamics(
    const MultibodyModel& model, const std::vector<std::string>& actuated_joint_names) {
  POINCARE_THROW_UNLESS(model.num_positions() == model.num_velocities(),
                        "MakeMultibodyManipulatorDynamics(): model '", model.name(), "' has ",
                        model.num_positions(), " positions and ", model.num_velocities(),
                        " velocities; expected nq = nv (no 3-D floating base).");
  auto pool = std::make_shared<WorkspacePool>(model);
  ManipulatorDynamics d;
  d.num_positions = model.num_positions();
  model.CalcActuationMatrix(actuated_joint_names, &d.actuation_matrix);
  d.calc_mass_matrix = [pool](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::MatrixXd* M) {
    const auto ws = pool->Borrow();
    pool->model().CalcMassMatrix(ws.get(), q, M);
  };
  d.calc_bias_term = [pool](const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* Cv) {
    const auto ws = pool->Borrow();
    pool->model().CalcBiasTerm(ws.get(), q, v, Cv);
  };
  d.calc_gravity_term = [pool](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd* G) {
    const auto ws = pool->Borrow();
    pool->model().CalcGravityTerm(ws.get(), q, G);
  };
  d.calc_ground_reaction = [pool](const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& v,
                                  const Eigen::Ref<const Eigen::VectorXd>& vdot,
                                  Eigen::Vector2d* f) {
    const auto ws = pool->Borrow();
    Eigen::Vector3d f_W;
    pool->model().CalcBaseReactionForce(ws.get(), q, v, vdot, &f_W);
    *f = Eigen::Vector2d(f_W.x(), f_W.z());
  };
  return d;
}

}  // namespace poincare
