// Newton-Raphson IK with the space-Jacobian pseudo-inverse (seed 1.6):
//   e = Ad(T_sb) log(T_sb^-1 T_sd),  dq = J_s^+ e.
// No joint limits in the step (that is the seed's point: near a singularity the answer leaves
// them, and the status says kJointLimit). Real-time safe after construction.
#pragma once

#include "helix/planners/ik_solver_base.hpp"

namespace helix {

template <int N>
class IkNewton : public IkSolverBase<N, IkNewton<N>> {
  using Base = IkSolverBase<N, IkNewton<N>>;
  friend Base;

 public:
  using Base::Base;

 private:
  bool direction(JointVector<N>& dq) {
    dq = pinv_solve<N>(this->J_s_, this->e_s_);
    return true;
  }
};

}  // namespace helix
