// move_linear: the tool frame's origin on the straight segment to T_target, its orientation on
// the geodesic, both on one jerk-limited time-optimal path parameter s(t) under the Cartesian
// limits (planners' LinearPath), scaled by the speed scale.
//
// The whole line is followed in joint space before the arm moves (LinearPlanning, off the loop
// as trajectories are: trajectory_move.hpp): for every command tick, from the previous tick's
// q, Newton steps onto the pose T(s(t)) with, for a redundant arm, a null-space motion that takes
// the last joint toward the middle of its range (at a rate proportional to s's, so it starts and
// ends at rest with the path). Every tick's q is checked: inside the position range, away from
// singularities (the smallest singular value of the space Jacobian), and the stream's backward
// differences within the joints' velocity, acceleration and jerk limits (Franka's checks).
// Where only the joint limits fail, the path parameter is slowed down (the speed scale times
// 0.8, up to ten times; the path itself never changes); a position limit, a singularity or an
// IK that does not converge refuse the line with the path fraction and the reason. Near a
// singularity the joints' speed grows without bound, so there the joint checks fail first at
// every factor: when the slowest still fails, the line's geometry is followed to the end
// without them, and a singularity or limit it meets is the reason given.
//
// As for trajectories, the command first brakes to rest (at once when at rest) and the line
// starts from that rest. While the arm follows the planned ticks, the measured tool pose is
// compared with the line every tick (distance to the segment, rotation against the geodesic
// at the measured position's own path fraction); beyond 1 mm or 10 mrad the move fails and the
// controller brakes to rest. The completion reply gives the length, the duration, the speed
// factor the joints needed and the largest deviations.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "controller/controller_io.hpp"
#include "controller/motion.hpp"
#include "controller/planned_start.hpp"
#include "controller/request_validation.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/planners/linear_path.hpp"
#include "loop/off_loop_job.hpp"

namespace helix::runtime {

inline constexpr double kLinearMaxSeconds = 60.0;           // planned ticks kept at most (at rate_hz)
inline constexpr double kLinearTrackingLimit_m = 1e-3;      // measured tool off the line: fail
inline constexpr double kLinearTrackingLimit_rad = 10e-3;   // measured rotation off the geodesic: fail
inline constexpr double kLinearSingularSigma = 5e-3;        // smallest singular value of J_s: singular
inline constexpr double kLinearIkTolerance = 1e-10;         // |pose error twist| at every tick
inline constexpr double kLinearNullSpaceShare = 0.5;        // of the last joint's way to mid-range
// Lines shorter than this drift the last joint by (duration / it)^3 of the full share: the
// drift follows the path parameter, whose jerk grows as 1/duration^3, so the drift's jerk stays
// bounded however short the line (a line of 0.35 um once moved joint 1 at 3366 times its jerk
// limit in its single tick).
inline constexpr double kLinearNullSpaceFullDuration_s = 1.0;

enum class LinearPlanStatus : uint8_t {
  kOk,
  kPathRefused,     // LinearPath refused the poses or limits
  kTooLong,         // more ticks than kLinearMaxSeconds at rate_hz (raise the speed scale)
  kIkFailed,        // Newton did not reach the pose of some tick
  kPositionLimit,   // a joint leaves its range
  kSingular,        // the Jacobian's smallest singular value falls below kLinearSingularSigma
  kJointsTooSlow,   // the joints' v, a or j limits fail even at the slowest speed factor tried
};

inline const char* to_string(LinearPlanStatus s) {
  switch (s) {
    case LinearPlanStatus::kOk: return "ok";
    case LinearPlanStatus::kPathRefused: return "path_refused";
    case LinearPlanStatus::kTooLong: return "too_long";
    case LinearPlanStatus::kIkFailed: return "ik_failed";
    case LinearPlanStatus::kPositionLimit: return "position_limit";
    case LinearPlanStatus::kSingular: return "singular";
    case LinearPlanStatus::kJointsTooSlow: return "joints_too_slow";
  }
  return "unknown";
}

struct LinearPlanResult {
  LinearPlanStatus status = LinearPlanStatus::kOk;
  double fraction = 0.0;  // of the path where it failed
  int joint = -1;         // the joint that failed, -1 when none applies
  double value = 0.0;     // what was found (a position, a singular value, a share of a limit)
  double speed_factor = 1.0;  // the speed scale's share the joints needed (1: none)
  bool ok() const { return status == LinearPlanStatus::kOk; }
};

template <int N>
class LinearPlanning final : public OffLoopJob {
 public:
  // Set-up: room for kLinearMaxSeconds of ticks (the only allocation; never on the loop).
  explicit LinearPlanning(double rate_hz)
      : capacity_(static_cast<size_t>(std::ceil(kLinearMaxSeconds * rate_hz)) + 1), q_(capacity_) {}

  // The loop, while !busy().
  void set_problem(const ArmModel<N>& model, const JointVector<N>& q_start, const Mat4& T_goal,
                   const CartesianLimits& limits, double speed_scale, const OtgLimits<N>& joint_limits,
                   const JointVector<N>& q_min, const JointVector<N>& q_max, double dt) {
    model_ = &model;
    q_start_ = q_start;
    T_goal_ = T_goal;
    cartesian_ = limits;
    speed_scale_ = speed_scale;
    joint_limits_ = joint_limits;
    q_min_ = q_min;
    q_max_ = q_max;
    dt_ = dt;
  }

  // Valid once !busy() after a hand-over.
  const LinearPlanResult& result() const { return result_; }
  const LinearPath& path() const { return path_; }
  size_t ticks() const { return ticks_; }
  // The command of tick m (1 .. ticks()) after the start.
  const JointVector<N>& q(size_t m) const { return q_[m - 1]; }

 protected:
  void run() override {
    result_ = {};
    double factor = 1.0;
    for (int attempt = 0; attempt < 10; ++attempt, factor *= 0.8) {
      const LinearPlanResult r = follow(factor, true);
      result_ = r;
      result_.speed_factor = factor;
      if (r.status != LinearPlanStatus::kJointsTooSlow) return;
    }
    // Still too fast for the joints at the slowest factor: a joint speed that grows without
    // bound as the line goes on is the sign of a singularity (or a limit) ahead. The line's
    // geometry alone, followed to the end, names that cause where there is one.
    const LinearPlanResult geometry = follow(factor / 0.8, false);
    if (geometry.status != LinearPlanStatus::kOk) {
      result_ = geometry;
      result_.speed_factor = factor / 0.8;
    }
  }

 private:
  static LinearPlanResult fail(LinearPlanStatus s, double fraction, int joint = -1, double value = 0.0) {
    LinearPlanResult r;
    r.status = s;
    r.fraction = fraction;
    r.joint = joint;
    r.value = value;
    return r;
  }

  // joint_speed: whether Franka's joint checks apply (false: only the range, the IK and the
  // singular values).
  LinearPlanResult follow(double factor, bool joint_speed) {
    const Mat4 T0 = fk(*model_, q_start_);
    if (path_.plan(T0, T_goal_, cartesian_, speed_scale_ * factor) != LinearPathStatus::kOk) {
      return fail(LinearPlanStatus::kPathRefused, 0.0);
    }
    const double ticks = std::ceil(path_.duration() / dt_ - 1e-9);
    if (!(ticks <= static_cast<double>(capacity_))) return fail(LinearPlanStatus::kTooLong, 0.0, -1, ticks);
    ticks_ = static_cast<size_t>(ticks);
    const int last = N - 1;
    const double mid_last = 0.5 * (q_min_(last) + q_max_(last));
    const double drift_share =
        kLinearNullSpaceShare * std::pow(std::min(1.0, path_.duration() / kLinearNullSpaceFullDuration_s), 3);
    JointVector<N> q = q_start_, q1 = q_start_, q2 = q_start_, q3 = q_start_;
    double s_prev = 0.0;
    for (size_t m = 1; m <= ticks_; ++m) {
      const double s = m == ticks_ ? 1.0 : path_.s_at(static_cast<double>(m) * dt_).s;
      const Mat4 T_d = path_.pose_at(s);
      Mat4 T;
      Jacobian<N> J;
      // The null-space share of this tick: the last joint moves drift_share of its way to
      // mid-range over the whole line, as s does.
      JointVector<N> z = JointVector<N>::Zero();
      if (N > 6) z(last) = drift_share * (s - s_prev) * (mid_last - q(last));
      s_prev = s;
      bool converged = false;
      for (int iteration = 0; iteration < 8 && !converged; ++iteration) {
        fk_jacobian_space(*model_, q, T, J);
        const Twist e = adjoint_apply(T, log6(compose(inverse_transform(T), T_d)));
        if (e.norm() <= kLinearIkTolerance && iteration > 0) {
          converged = true;
          break;
        }
        // J^+ = J^T (J J^T)^-1 (full row rank away from singularities, checked below).
        const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
        const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solve(JJt);
        JointVector<N> dq = J.transpose() * solve.solve(e);
        if (iteration == 0 && N > 6) dq += z - J.transpose() * solve.solve(J * z);
        q += dq;
        if (!q.allFinite()) return fail(LinearPlanStatus::kIkFailed, s);
      }
      if (!converged) {
        fk_jacobian_space(*model_, q, T, J);
        const double residual = adjoint_apply(T, log6(compose(inverse_transform(T), T_d))).norm();
        if (residual > kLinearIkTolerance * 1e3) return fail(LinearPlanStatus::kIkFailed, s, -1, residual);
      }
      for (int i = 0; i < N; ++i) {
        if (q(i) < q_min_(i) || q(i) > q_max_(i)) return fail(LinearPlanStatus::kPositionLimit, s, i, q(i));
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(J * J.transpose(),
                                                                               Eigen::EigenvaluesOnly);
      const double sigma_min = std::sqrt(std::max(eigen.eigenvalues()(0), 0.0));
      if (N >= 6 && sigma_min < kLinearSingularSigma) return fail(LinearPlanStatus::kSingular, s, -1, sigma_min);
      // Franka's backward differences (from rest at the start), against the joints' limits.
      const JointVector<N> v = (q - q1) / dt_;
      const JointVector<N> a = (q - 2.0 * q1 + q2) / (dt_ * dt_);
      const JointVector<N> j = (q - 3.0 * q1 + 3.0 * q2 - q3) / (dt_ * dt_ * dt_);
      for (int i = 0; i < N && joint_speed; ++i) {
        const double share = std::max({std::abs(v(i)) / joint_limits_.v_max(i), std::abs(a(i)) / joint_limits_.a_max(i),
                                       std::abs(j(i)) / joint_limits_.j_max(i)});
        if (share > 1.0) return fail(LinearPlanStatus::kJointsTooSlow, s, i, share);
      }
      q3 = q2;
      q2 = q1;
      q1 = q;
      q_[m - 1] = q;
    }
    // The end at rest: three more ticks holding the last q keep the differences inside too.
    for (int hold = 0; hold < 3 && joint_speed; ++hold) {
      const JointVector<N> a = (q - 2.0 * q1 + q2) / (dt_ * dt_);
      const JointVector<N> j = (q - 3.0 * q1 + 3.0 * q2 - q3) / (dt_ * dt_ * dt_);
      for (int i = 0; i < N; ++i) {
        const double share = std::max(std::abs(a(i)) / joint_limits_.a_max(i), std::abs(j(i)) / joint_limits_.j_max(i));
        if (share > 1.0) return fail(LinearPlanStatus::kJointsTooSlow, 1.0, i, share);
      }
      q3 = q2;
      q2 = q1;
      q1 = q;
    }
    return {};
  }

  size_t capacity_;
  std::vector<JointVector<N>> q_;  // ticks_ in use
  size_t ticks_ = 0;
  const ArmModel<N>* model_ = nullptr;
  JointVector<N> q_start_ = JointVector<N>::Zero();
  Mat4 T_goal_ = Mat4::Identity();
  CartesianLimits cartesian_{};
  double speed_scale_ = 1.0;
  OtgLimits<N> joint_limits_{};
  JointVector<N> q_min_ = JointVector<N>::Zero();
  JointVector<N> q_max_ = JointVector<N>::Zero();
  double dt_ = 0.001;
  LinearPath path_;
  LinearPlanResult result_{};
};

template <int N>
class LinearMove {
 public:
  static constexpr RequestKind kKind = RequestKind::kMoveLinear;

  LinearMove(const MotionRequest& request, const MotionSetup<N>& setup)
      : model_(setup.model),
        limits_(setup.cartesian_limits),
        speed_scale_(request.speed_scale),
        planning_(setup.linear_planning),
        io_(setup.io) {
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T_goal_(r, c) = request.T_target[static_cast<size_t>(4 * r + c)];
    }
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason& why) {
    const StartStep start = start_.step(
        t, planning_, io_,
        [&](const JointVector<N>& rest_q) {
          planning_.set_problem(model_, rest_q, T_goal_, limits_, speed_scale_, t.otg, t.limits.q_min_rad,
                                t.limits.q_max_rad, t.dt);
        },
        [&] { return planning_.result().ok(); }, q_next);
    if (start == StartStep::kBraking) return MotionStatus::kRunning;
    if (start == StartStep::kRefused) {
      describe(planning_.result(), why);
      return MotionStatus::kFailed;
    }
    const size_t m = static_cast<size_t>(start_.moving_ticks());
    if (!track(t.q_meas, planning_.path().s_at(static_cast<double>(m) * t.dt).s, why)) return MotionStatus::kFailed;
    if (m >= planning_.ticks()) {
      q_next = planning_.q(planning_.ticks());
      const LinearPath& p = planning_.path();
      set_reason(why, "line %.4f m, %.4f rad in %.4f s (speed factor %.3g); max deviation %.4f mm, %.4f mrad",
                 p.length_m(), p.angle_rad(), p.duration(), planning_.result().speed_factor, 1e3 * max_line_m_,
                 1e3 * max_rotation_rad_);
      return MotionStatus::kArrived;
    }
    q_next = planning_.q(m);
    return MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>& q_meas, const JointVector<N>& dq_cmd) const {
    if (!start_.started()) return dq_cmd.norm();
    return (fk(model_, q_meas).template topRightCorner<3, 1>() - T_goal_.topRightCorner<3, 1>()).norm();
  }

 private:
  // The measured tool against the line (its distance to the segment; its rotation against the
  // geodesic at its own path fraction, or at the commanded s_cmd for a rotation in place).
  bool track(const JointVector<N>& q_meas, double s_cmd, Reason& why) {
    const LinearPath& p = planning_.path();
    const Mat4 T = fk(model_, q_meas);
    const Vec3 p0 = p.pose_at(0.0).template topRightCorner<3, 1>();
    const Vec3 d = p.pose_at(1.0).template topRightCorner<3, 1>() - p0;
    const double L2 = d.squaredNorm();
    const double along = L2 > 0.0 ? std::clamp((T.topRightCorner<3, 1>() - p0).dot(d) / L2, 0.0, 1.0) : s_cmd;
    const PathDeviation e = p.deviation(T, along);
    max_line_m_ = std::max(max_line_m_, e.line_m);
    max_rotation_rad_ = std::max(max_rotation_rad_, e.rotation_rad);
    if (e.line_m > kLinearTrackingLimit_m || e.rotation_rad > kLinearTrackingLimit_rad) {
      set_reason(why, "the tool left the line at fraction %.3f: %.3f mm off it, %.3f mrad off the geodesic "
                 "(limits %.3g mm, %.3g mrad)", along, 1e3 * e.line_m, 1e3 * e.rotation_rad,
                 1e3 * kLinearTrackingLimit_m, 1e3 * kLinearTrackingLimit_rad);
      return false;
    }
    return true;
  }

  static void describe(const LinearPlanResult& r, Reason& why) {
    if (r.joint >= 0) {
      set_reason(why, "line refused before moving: %s at fraction %.3f, joint %d (%.6g)", to_string(r.status),
                 r.fraction, r.joint + 1, r.value);
    } else {
      set_reason(why, "line refused before moving: %s at fraction %.3f (%.6g)", to_string(r.status), r.fraction,
                 r.value);
    }
  }

  const ArmModel<N>& model_;
  CartesianLimits limits_;
  double speed_scale_;
  LinearPlanning<N>& planning_;
  ControllerIo& io_;
  Mat4 T_goal_ = Mat4::Identity();
  PlannedStart<N> start_;
  double max_line_m_ = 0.0;
  double max_rotation_rad_ = 0.0;
};

}  // namespace helix::runtime
