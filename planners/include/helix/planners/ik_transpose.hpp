// Jacobian-transpose IK with Buss's step length (seed 1.9, 1.10):
//   dq = alpha J_s^T e,  alpha = <e, J J^T e> / <J J^T e, J J^T e>.
// Never inverts J, so it stays tame near singularities, at the price of many iterations
// (default budget 20000). Real-time safe after construction.
#pragma once

#include "helix/planners/ik_solver_base.hpp"

namespace helix {

template <int N>
class IkTranspose : public IkSolverBase<N, IkTranspose<N>> {
  using Base = IkSolverBase<N, IkTranspose<N>>;
  friend Base;

 public:
  static IkOptions default_options() {
    IkOptions o;
    o.max_iterations = 20000;
    return o;
  }
  explicit IkTranspose(const ArmModel<N>& model, const IkOptions& options = default_options())
      : Base(model, options) {}

 private:
  bool direction(JointVector<N>& dq) {
    const JointVector<N> Jt_e = this->J_s_.transpose() * this->e_s_;
    const Twist JJt_e = this->J_s_ * Jt_e;
    const double denominator = JJt_e.squaredNorm();
    if (!(denominator > 0.0)) return false;  // e in the null space of J^T: no descent direction
    dq = (this->e_s_.dot(JJt_e) / denominator) * Jt_e;
    return true;
  }
};

}  // namespace helix
