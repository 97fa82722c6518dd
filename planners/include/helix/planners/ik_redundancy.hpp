// Redundancy-resolution IK (seed 1.13, 1.14): the Newton step plus a null-space motion that
// climbs the manipulability volume,
//   dq = J^+ e + alpha (I - J^+ J) grad V,  V = sqrt(det(J J^T)),  alpha = 0.1.
// grad V by central differences of the space Jacobian (2N extra Jacobians an iteration; they
// are cheap, and the closed form would need the Jacobian's derivative). Real-time safe.
#pragma once

#include "helix/kinematics/manipulability.hpp"
#include "helix/planners/ik_solver_base.hpp"

namespace helix {

template <int N>
class IkRedundancy : public IkSolverBase<N, IkRedundancy<N>> {
  using Base = IkSolverBase<N, IkRedundancy<N>>;
  friend Base;

 public:
  static constexpr double kDefaultAlpha = 0.1;
  static constexpr double kGradientStep = 1e-6;  // rad; central differences

  explicit IkRedundancy(const ArmModel<N>& model, const IkOptions& options = {},
                        double alpha = kDefaultAlpha)
      : Base(model, options), alpha_(alpha) {}

  // grad of sqrt(det(J_s J_s^T)) with respect to q at q.
  static JointVector<N> volume_gradient(const ArmModel<N>& model, const JointVector<N>& q) {
    JointVector<N> grad;
    for (int j = 0; j < N; ++j) {
      JointVector<N> q_plus = q;
      JointVector<N> q_minus = q;
      q_plus(j) += kGradientStep;
      q_minus(j) -= kGradientStep;
      grad(j) = (manipulability_volume<N>(jacobian_space(model, q_plus)) -
                 manipulability_volume<N>(jacobian_space(model, q_minus))) /
                (2.0 * kGradientStep);
    }
    return grad;
  }

 private:
  bool direction(JointVector<N>& dq) {
    const Eigen::Matrix<double, N, 6> J_pinv = pseudo_inverse<N>(this->J_s_);
    Eigen::Matrix<double, N, N> null_projector = -J_pinv * this->J_s_;
    null_projector.diagonal().array() += 1.0;
    dq = J_pinv * this->e_s_ + alpha_ * (null_projector * volume_gradient(*this->model_, this->result_.q));
    return true;
  }

  double alpha_;
};

}  // namespace helix
