// The immutable description of a serial arm in Product-of-Exponentials form.
//
// Built once at set-up (see model/ for the YAML and URDF loaders) and never changed; every
// algorithm takes it by const reference. The joint count N is a template parameter so that
// nothing sized by it can allocate.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "helix/kinematics/factored_chain.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix {

template <int N>
using JointVector = Eigen::Matrix<double, N, 1>;

template <int N>
using Jacobian = Eigen::Matrix<double, 6, N>;

// What the arm's interface needs kept clear of its published limits (libfranka,
// include/franka/rate_limiting.h: kLimitEps, kTolNumberPacketsLost): every velocity,
// acceleration and jerk limit less limit_eps, every velocity limit also less lost_packets
// command periods at the joint's reduced acceleration limit, because the arm carries a lost
// command on at constant acceleration. planning_limits() applies them.
struct LimitMargins {
  double limit_eps = 0.0;     // in each limit's own unit (rad/s, rad/s^2, rad/s^3)
  double lost_packets = 0.0;  // command periods
};

template <int N>
struct ArmModel {
  static constexpr int kJoints = N;

  std::string name;       // robot name from the model file
  std::string tool_name;  // which of the file's tools M_home belongs to
  Eigen::Matrix<double, 6, N> S_space;  // screw axes at home, space frame, columns [omega; v]
  Eigen::Matrix<double, 6, N> B_body;   // the same axes in the tool frame: B_i = Ad(M^-1) S_i
  Mat4 M_home;                          // tool pose at q = 0
  JointVector<N> q_min_rad;  // -inf / +inf for a joint without position limits (continuous)
  JointVector<N> q_max_rad;
  // The published limits, the ones the arm itself checks against (planning_limits(): less the
  // file's margins).
  JointVector<N> v_max_rad_s;
  std::optional<JointVector<N>> a_max_rad_s2;  // acceleration limits, when the file gives them
  std::optional<JointVector<N>> j_max_rad_s3;  // jerk limits, when the file gives them
  LimitMargins margins;
  double command_rate_hz = 0.0;  // the rate the arm's interface takes commands at (0: not given)
  FactoredChain<N> chain;  // S_space and M_home as constant links, for the fast FK and Jacobians
};

// Fills what follows from S_space and M_home (B_body, chain). Call once after setting those two.
template <int N>
void derive_model_constants(ArmModel<N>& model) {
  const Mat4 M_inv = inverse_transform(model.M_home);
  for (int i = 0; i < N; ++i) {
    model.B_body.col(i) = adjoint_apply(M_inv, Twist(model.S_space.col(i)));
  }
  model.chain = factor_chain<N>(model.S_space, model.M_home);
}

// The limits to plan motions inside: the published ones less the model's margins (the same as
// the published ones for a file without margins).
template <int N>
struct PlanningLimits {
  JointVector<N> v_max_rad_s;
  std::optional<JointVector<N>> a_max_rad_s2;
  std::optional<JointVector<N>> j_max_rad_s3;
};

template <int N>
PlanningLimits<N> planning_limits(const ArmModel<N>& model) {
  const LimitMargins& m = model.margins;
  const double period_s = model.command_rate_hz > 0.0 ? 1.0 / model.command_rate_hz : 0.0;
  PlanningLimits<N> p;
  p.v_max_rad_s = model.v_max_rad_s.array() - m.limit_eps;
  if (model.a_max_rad_s2) {
    p.a_max_rad_s2 = model.a_max_rad_s2->array() - m.limit_eps;
    p.v_max_rad_s -= m.lost_packets * period_s * *p.a_max_rad_s2;
  }
  if (model.j_max_rad_s3) p.j_max_rad_s3 = model.j_max_rad_s3->array() - m.limit_eps;
  return p;
}

template <int N>
bool within_limits(const ArmModel<N>& model, const JointVector<N>& q) {
  return (q.array() >= model.q_min_rad.array()).all() &&
         (q.array() <= model.q_max_rad.array()).all();
}

// Where a solver starts when nobody says: the middle of each joint's range, 0 for a joint
// without position limits (the middle of an infinite range is not a number).
template <int N>
JointVector<N> mid_range(const ArmModel<N>& model) {
  JointVector<N> q;
  for (int i = 0; i < N; ++i) {
    const bool limited = std::isfinite(model.q_min_rad(i)) && std::isfinite(model.q_max_rad(i));
    q(i) = limited ? 0.5 * (model.q_min_rad(i) + model.q_max_rad(i)) : 0.0;
  }
  return q;
}

// The range random configurations are drawn from: the position limits, or one turn [-pi, pi]
// for a joint without them (every angle of a continuous joint is one of these, up to 2 pi).
template <int N>
void sampling_range(const ArmModel<N>& model, JointVector<N>& lower, JointVector<N>& upper) {
  for (int i = 0; i < N; ++i) {
    lower(i) = std::isfinite(model.q_min_rad(i)) ? model.q_min_rad(i) : -std::numbers::pi;
    upper(i) = std::isfinite(model.q_max_rad(i)) ? model.q_max_rad(i) : std::numbers::pi;
  }
}

}  // namespace helix
