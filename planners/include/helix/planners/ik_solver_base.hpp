// The iteration scaffolding the seed's four IK solvers share (seed 1.2 h-j, Algorithm 1):
//   evaluate T_sb, J_s and e_s = Ad(T_sb) log(T_sb^-1 T_sd) at q; q <- q + f(e); repeat.
// A solver supplies f as `bool direction(JointVector<N>& dq)` (CRTP, no virtual call); this
// base gives it the stepwise API (init, then one iteration per step()) and solve().
// Real-time safe after construction: fixed-size Eigen only, no allocation, no I/O, no throw.
#pragma once

#include <Eigen/SVD>
#include <cmath>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/lie_group.hpp"
#include "helix/planners/ik_result.hpp"

namespace helix {

struct IkOptions {
  double tolerance = 1e-4;        // on both |p error| (m) and the rotation error angle (rad)
  int max_iterations = 100;
  double min_step_norm = 1e-14;   // a step shorter than this, unconverged, means stalled
  double rigid_tolerance = 1e-6;  // targets must be rigid transforms to this (is_rigid_transform)
};

// Position error |p_sd - p_sb| and rotation error angle of R_sb^T R_sd: the two numbers every
// solver reports and converges on.
inline void pose_errors(const Mat4& T_sb, const Mat4& T_sd, double& position_error_m,
                        double& orientation_error_rad) {
  position_error_m = (T_sd.topRightCorner<3, 1>() - T_sb.topRightCorner<3, 1>()).norm();
  const Mat3 R_err = T_sb.topLeftCorner<3, 3>().transpose() * T_sd.topLeftCorner<3, 3>();
  orientation_error_rad = rotation_angle(R_err);
}

// dq = J^+ e with the SVD pseudo-inverse (singular values below max(6, N) eps sigma_max are
// dropped, as MATLAB's pinv does, so the seed's behaviour near singularities is reproduced).
template <int N>
JointVector<N> pinv_solve(const Jacobian<N>& J, const Twist& e) {
  const Eigen::JacobiSVD<Jacobian<N>> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double cutoff = std::max(6, N) * 2.220446049250313e-16 * s(0);
  const Eigen::Matrix<double, (N < 6 ? N : 6), 1> Ut_e =
      svd.matrixU().transpose().template topRows<(N < 6 ? N : 6)>() * e;
  JointVector<N> dq = JointVector<N>::Zero();
  for (int i = 0; i < s.size(); ++i) {
    if (s(i) > cutoff) dq += svd.matrixV().col(i) * (Ut_e(i) / s(i));
  }
  return dq;
}

// J^+ itself (N x 6), for solvers that also need the null-space projector I - J^+ J.
template <int N>
Eigen::Matrix<double, N, 6> pseudo_inverse(const Jacobian<N>& J) {
  const Eigen::JacobiSVD<Jacobian<N>> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double cutoff = std::max(6, N) * 2.220446049250313e-16 * s(0);
  Eigen::Matrix<double, N, 6> J_pinv = Eigen::Matrix<double, N, 6>::Zero();
  for (int i = 0; i < s.size(); ++i) {
    if (s(i) > cutoff) J_pinv += (svd.matrixV().col(i) / s(i)) * svd.matrixU().col(i).transpose();
  }
  return J_pinv;
}

template <int N, typename Derived>
class IkSolverBase {
 public:
  explicit IkSolverBase(const ArmModel<N>& model, const IkOptions& options = {})
      : model_(&model), options_(options) {}

  // Starts a solve. Returns kInvalidInput (and leaves q at a finite value) for a NaN/Inf or
  // non-rigid target or a non-finite start; kConverged when q_start already solves it;
  // otherwise kRunning.
  IkStatus init(const Mat4& T_sd, const JointVector<N>& q_start) {
    result_ = IkResult<N>{};
    result_.q = q_start.allFinite() ? q_start : JointVector<N>::Zero();
    if (!q_start.allFinite() || !is_rigid_transform(T_sd, options_.rigid_tolerance)) {
      result_.status = IkStatus::kInvalidInput;
      return result_.status;
    }
    T_sd_ = T_sd;
    evaluate();
    derived().on_init();
    record_trace();
    if (within_tolerance()) finish_converged();
    return result_.status;
  }

  // Exactly one iteration; returns the status so far (kRunning until a verdict).
  IkStatus step() {
    if (result_.status != IkStatus::kRunning) return result_.status;
    JointVector<N> dq;
    const bool ok = derived().direction(dq);
    if (!ok || !dq.allFinite()) {
      result_.status = IkStatus::kStalled;
      return result_.status;
    }
    result_.q += dq;
    ++result_.iterations;
    evaluate();
    record_trace();
    if (within_tolerance()) {
      finish_converged();
    } else if (dq.norm() < options_.min_step_norm) {
      result_.status = IkStatus::kStalled;
    } else if (result_.iterations >= options_.max_iterations) {
      result_.status = IkStatus::kMaxIterations;
    }
    return result_.status;
  }

  IkResult<N> solve(const Mat4& T_sd, const JointVector<N>& q_seed) {
    init(T_sd, q_seed);
    while (step() == IkStatus::kRunning) {
    }
    return result_;
  }

  const IkResult<N>& result() const { return result_; }
  const IkOptions& options() const { return options_; }
  void set_options(const IkOptions& options) { options_ = options; }
  // nullptr (the default) switches tracing off.
  void set_trace(IkTraceSink<N>* sink) { trace_ = sink; }

 protected:
  Derived& derived() { return static_cast<Derived&>(*this); }
  void on_init() {}

  void evaluate() {
    fk_jacobian_space(*model_, result_.q, T_sb_, J_s_);
    const Twist V_b = log6(compose(inverse_transform(T_sb_), T_sd_));
    e_s_ = adjoint_apply(T_sb_, V_b);
    pose_errors(T_sb_, T_sd_, result_.position_error_m, result_.orientation_error_rad);
  }

  bool within_tolerance() const {
    return result_.position_error_m <= options_.tolerance &&
           result_.orientation_error_rad <= options_.tolerance;
  }

  void finish_converged() {
    result_.status = within_limits(*model_, result_.q) ? IkStatus::kConverged : IkStatus::kJointLimit;
  }

  void record_trace() {
    if (trace_ == nullptr) return;
    IkTraceRow<N> row;
    row.iteration = result_.iterations;
    row.q = result_.q;
    row.position_error_m = result_.position_error_m;
    row.orientation_error_rad = result_.orientation_error_rad;
    trace_->record(row);
  }

  const ArmModel<N>* model_;
  IkOptions options_;
  IkResult<N> result_;
  Mat4 T_sd_ = Mat4::Identity();
  Mat4 T_sb_ = Mat4::Identity();
  Jacobian<N> J_s_ = Jacobian<N>::Zero();
  Twist e_s_ = Twist::Zero();
  IkTraceSink<N>* trace_ = nullptr;
};

}  // namespace helix
