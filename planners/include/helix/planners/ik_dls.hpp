// Damped-least-squares IK (seed 1.17): the Newton step while the manipulability volume
// sqrt(det(J J^T)) is at least 0.01, and near singularities
//   dq = J^T (J J^T + k^2 I)^-1 e,
// which bounds the step where J^+ would explode. Real-time safe after construction.
#pragma once

#include <Eigen/Cholesky>

#include "helix/kinematics/manipulability.hpp"
#include "helix/planners/ik_solver_base.hpp"

namespace helix {

template <int N>
class IkDls : public IkSolverBase<N, IkDls<N>> {
  using Base = IkSolverBase<N, IkDls<N>>;
  friend Base;

 public:
  static constexpr double kDefaultVolumeThreshold = 0.01;  // the seed's switch
  static constexpr double kDefaultDamping = 0.1;           // k; the seed does not give one

  explicit IkDls(const ArmModel<N>& model, const IkOptions& options = {},
                 double damping = kDefaultDamping, double volume_threshold = kDefaultVolumeThreshold)
      : Base(model, options), damping_(damping), volume_threshold_(volume_threshold) {}

  // How many iterations took the damped branch in the current solve.
  int damped_iterations() const { return damped_iterations_; }

 private:
  void on_init() { damped_iterations_ = 0; }

  bool direction(JointVector<N>& dq) {
    const Jacobian<N>& J = this->J_s_;
    if (manipulability_volume<N>(J) >= volume_threshold_) {
      dq = pinv_solve<N>(J, this->e_s_);
      return true;
    }
    ++damped_iterations_;
    Mat6 A = J * J.transpose();
    A.diagonal().array() += damping_ * damping_;
    dq = J.transpose() * Eigen::LLT<Mat6>(A).solve(this->e_s_);
    return true;
  }

  double damping_;
  double volume_threshold_;
  int damped_iterations_ = 0;
};

}  // namespace helix
