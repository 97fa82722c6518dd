// The limit enforcer: the last stage before the arm backend. Every command the controller
// sends goes through apply(), which keeps, in this order of priority,
//   1. the commanded position inside [q_min + margin, q_max - margin],
//   2. the joint velocities inside the velocity limits,
//   3. the joint accelerations inside the acceleration limits (when configured),
//   4. the joint jerks inside the jerk limits (when configured, with the acceleration limits).
// Velocity, acceleration and jerk are the command's backward differences at the loop period,
// as Franka's arm takes them. The jerk stage is the last resort: the motion generators plan
// jerk-limited trajectories themselves, so it should never cut (jerk_cuts() counts it); where
// keeping the jerk would break the velocity limit, the velocity limit wins.
// A step that is too fast (or accelerates too hard) is scaled as a whole vector, so the motion
// keeps its direction in joint space; only the position clamp works joint by joint, and it can
// only shorten a step, so it never breaks the velocity limit (at a position limit it may stop a
// joint harder than the acceleration limit: the position limit wins). A joint that starts
// outside the band (the arm was switched on there) may move back inward, never further out.
// Real-time safe: fixed-size Eigen, no allocation, no I/O.
#pragma once

#include <cstdint>
#include <optional>

#include "helix/kinematics/arm_model.hpp"

namespace helix::runtime {

template <int N>
struct JointLimits {
  JointVector<N> q_min_rad;  // margin already applied
  JointVector<N> q_max_rad;
  JointVector<N> v_max_rad_s;
  std::optional<JointVector<N>> a_max_rad_s2;
  std::optional<JointVector<N>> j_max_rad_s3;  // only with a_max_rad_s2

  // From the model, with the daemon's margin and fractions.
  static JointLimits from_model(const ArmModel<N>& model, double position_margin_rad,
                                double velocity_fraction, bool use_acceleration,
                                double acceleration_fraction) {
    JointLimits l;
    l.q_min_rad = model.q_min_rad.array() + position_margin_rad;
    l.q_max_rad = model.q_max_rad.array() - position_margin_rad;
    l.v_max_rad_s = model.v_max_rad_s * velocity_fraction;
    if (use_acceleration && model.a_max_rad_s2) {
      l.a_max_rad_s2 = *model.a_max_rad_s2 * acceleration_fraction;
      // Jerk: the published limit (what the arm checks), no fraction: the fractions only
      // narrow what the planners use.
      if (model.j_max_rad_s3) l.j_max_rad_s3 = *model.j_max_rad_s3;
    }
    return l;
  }
};

struct EnforcerReport {
  bool non_finite = false;          // the desired q had a NaN/Inf: the previous command is held
  bool position_clamped = false;
  bool velocity_scaled = false;
  bool acceleration_scaled = false;
  double velocity_scale = 1.0;      // factor applied to the step (1: untouched)
  double acceleration_scale = 1.0;  // factor applied to the velocity change
  bool jerk_scaled = false;
  double jerk_scale = 1.0;          // factor applied to the acceleration change
};

template <int N>
class LimitEnforcer {
 public:
  // A step exactly at a limit computes as (q + v dt - q) / dt, a few ulps off v: not a violation.
  static constexpr double kRatioTolerance = 1e-12;
  // A third backward difference carries about 4e-10 of the limit in rounding (positions near
  // 3 rad at 1 kHz; franka_signal_check.hpp): the same 1e-9 as the signal check.
  static constexpr double kJerkRatioTolerance = 1e-9;

  LimitEnforcer(const JointLimits<N>& limits, double period_s) : limits_(limits), dt_(period_s) {
    q_.setZero();
    dq_.setZero();
    ddq_.setZero();
  }

  // At rest at q (start-up, recover).
  void reset(const JointVector<N>& q) {
    q_ = q;
    dq_.setZero();
    ddq_.setZero();
  }

  // The command for this tick toward q_desired; returns what was limited.
  EnforcerReport apply(const JointVector<N>& q_desired, JointVector<N>& q_cmd, JointVector<N>& dq_cmd) {
    EnforcerReport report;
    if (!q_desired.allFinite()) {
      report.non_finite = true;
      q_cmd = q_;  // hold; the controller faults on the report
      dq_.setZero();
      ddq_.setZero();
      dq_cmd = dq_;
      return report;
    }
    JointVector<N> lo, hi;
    position_band(lo, hi);
    JointVector<N> q_target = q_desired.cwiseMax(lo).cwiseMin(hi);
    report.position_clamped = (q_target.array() != q_desired.array()).any();

    JointVector<N> v = (q_target - q_) / dt_;
    const double v_ratio = (v.cwiseAbs().array() / limits_.v_max_rad_s.array()).maxCoeff();
    if (v_ratio > 1.0 + kRatioTolerance) {
      report.velocity_scaled = true;
      report.velocity_scale = 1.0 / v_ratio;
      v /= v_ratio;
    }
    if (limits_.a_max_rad_s2) {
      // dq_ is within the velocity limits, and so is v: every point between them is too.
      const JointVector<N> dv = v - dq_;
      const double a_ratio = (dv.cwiseAbs().array() / (limits_.a_max_rad_s2->array() * dt_)).maxCoeff();
      if (a_ratio > 1.0 + kRatioTolerance) {
        report.acceleration_scaled = true;
        report.acceleration_scale = 1.0 / a_ratio;
        v = dq_ + dv / a_ratio;
      }
      if (limits_.j_max_rad_s3) limit_jerk(v, report);
    }
    // Untouched steps go out bit-exact (no round trip through a velocity).
    JointVector<N> q_next = report.velocity_scaled || report.acceleration_scaled || report.jerk_scaled
                                ? JointVector<N>(q_ + v * dt_)
                                : q_target;
    const JointVector<N> q_band = q_next.cwiseMax(lo).cwiseMin(hi);
    if ((q_band.array() != q_next.array()).any()) {
      report.position_clamped = true;
      q_next = q_band;
    }
    if (report.position_clamped || report.velocity_scaled || report.acceleration_scaled || report.jerk_scaled) ++cuts_;
    if (report.jerk_scaled) ++jerk_cuts_;
    const JointVector<N> dq_next = (q_next - q_) / dt_;
    ddq_ = (dq_next - dq_) / dt_;
    dq_ = dq_next;
    q_ = q_next;
    q_cmd = q_;
    dq_cmd = dq_;
    return report;
  }

  const JointVector<N>& last_q() const { return q_; }
  const JointVector<N>& last_dq() const { return dq_; }
  const JointVector<N>& last_ddq() const { return ddq_; }  // backward difference of last_dq
  const JointLimits<N>& limits() const { return limits_; }
  double period_s() const { return dt_; }
  // Commands it changed (clamped or scaled) since construction: the motion generators plan
  // within these limits themselves, so in normal operation this stays 0.
  uint64_t cuts() const { return cuts_; }
  // Of those, the commands whose jerk was limited.
  uint64_t jerk_cuts() const { return jerk_cuts_; }

 private:
  // The acceleration change toward the velocity v scaled as a whole vector into the jerk
  // limits; kept only where the velocity limits allow it (they win).
  void limit_jerk(JointVector<N>& v, EnforcerReport& report) const {
    const JointVector<N> dddq = ((v - dq_) / dt_ - ddq_) / dt_;
    const double ratio = (dddq.cwiseAbs().array() / limits_.j_max_rad_s3->array()).maxCoeff();
    if (!(ratio > 1.0 + kJerkRatioTolerance)) return;
    const JointVector<N> v_jerk = dq_ + (ddq_ + dddq * (dt_ / ratio)) * dt_;
    if ((v_jerk.cwiseAbs().array() > limits_.v_max_rad_s.array() * (1.0 + kRatioTolerance)).any()) return;
    report.jerk_scaled = true;
    report.jerk_scale = 1.0 / ratio;
    v = v_jerk;
  }

  void position_band(JointVector<N>& lo, JointVector<N>& hi) const {
    lo = limits_.q_min_rad.cwiseMin(q_);
    hi = limits_.q_max_rad.cwiseMax(q_);
  }

  JointLimits<N> limits_;
  double dt_;
  JointVector<N> q_;   // last command
  JointVector<N> dq_;  // its velocity
  JointVector<N> ddq_;  // its acceleration
  uint64_t cuts_ = 0;
  uint64_t jerk_cuts_ = 0;
};

extern template class LimitEnforcer<6>;
extern template class LimitEnforcer<7>;

}  // namespace helix::runtime
