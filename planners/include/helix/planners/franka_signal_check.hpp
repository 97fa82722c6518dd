// Franka's checks on a stream of commanded joint positions, as the arm applies them to the
// joint position interface of the FCI (1 kHz). The arm differentiates each command by backward
// differences,
//
//   dq_k = (q_k - q_{k-1}) / dt,   ddq_k = (dq_k - dq_{k-1}) / dt,   dddq_k = (ddq_k - ddq_{k-1}) / dt,
//
// and stops with a reflex error when one leaves its limit (the "necessary conditions" of
// Franka's control-parameter documentation; the jerk check is the one libfranka reports as
// joint_motion_generator_acceleration_discontinuity). A motion must also begin and end with
// dq = 0 and ddq = 0 ("initial and final trajectory requirements").
//
// Feed it one command per tick. reset() puts the stream at a known state; begin_motion() marks
// a motion's first command (the stream must be at rest there); end_motion() marks its last
// (the stream must be able to stop there: holding the last command for the next ticks may
// break no check, which is what dq = ddq = 0 means for a stream sampled at dt). Counts are per
// tick and kind: a tick where two joints exceed the velocity limit counts once.
//
// Rounding: the third backward difference of positions near 3 rad carries about 3e-6 rad/s^3
// at 1 kHz (4e-10 of a 7500 rad/s^3 limit, but more than all of the 0.0075 rad/s^3 a speed scale
// of 0.01 leaves), so a value counts only above limit * (1 + relative_tolerance), 1e-9 by
// default, plus the rounding its difference may carry (DifferenceRounding): a value at its limit
// is inside it however small the limit. "At rest" means below relative_tolerance * limit.
//
// Real-time safe: fixed-size, no allocation, no exceptions. Preconditions (set-up): positive
// limits and period.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace helix {

// The rounding a k-th backward difference of commanded positions may carry (k = 0: the position
// itself): each position near q is rounded by up to eps |q|, so the k-th difference errs by up to
// 2^k eps |q| / dt^k. Allowed: eight times that, with |q| taken as at least 1. One rule for every
// check of a commanded stream (Franka's, the trajectories' before they run), so what one passes
// the other passes.
class DifferenceRounding {
 public:
  explicit DifferenceRounding(double dt) {
    for (int k = 0; k < 4; ++k) {
      factor_[static_cast<size_t>(k)] =
          8.0 * std::numeric_limits<double>::epsilon() * static_cast<double>(1 << k) / std::pow(dt, k);
    }
  }
  // The allowance above a limit for the k-th difference (0..3) at position q.
  double of(int k, double q) const { return factor_[static_cast<size_t>(k)] * std::max(std::abs(q), 1.0); }
  double factor(int k) const { return factor_[static_cast<size_t>(k)]; }

 private:
  std::array<double, 4> factor_{};
};

template <int N>
class FrankaSignalCheck {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;

  struct Counts {
    std::int64_t velocity = 0;      // ticks with some |dq| above v_max
    std::int64_t acceleration = 0;  // ticks with some |ddq| above a_max
    std::int64_t jerk = 0;          // ticks with some |dddq| above j_max
    std::int64_t start = 0;         // motions begun while the stream was not at rest
    std::int64_t end = 0;           // motions ended where the stream could not stop
    std::int64_t total() const { return velocity + acceleration + jerk + start + end; }
  };

  // The largest |value| / limit seen, per kind (over all joints and ticks).
  struct Peaks {
    double velocity = 0.0;
    double acceleration = 0.0;
    double jerk = 0.0;
  };

  FrankaSignalCheck(const Vec& v_max, const Vec& a_max, const Vec& j_max, double period_s,
                    double relative_tolerance = 1e-9)
      : v_max_(v_max), a_max_(a_max), j_max_(j_max), dt_(period_s), tolerance_(relative_tolerance), rounding_(period_s) {
    reset(Vec::Zero());
  }

  // The stream's last command was q, on a motion with velocity dq and acceleration ddq there
  // (0, 0: at rest), at constant acceleration before it: the history the next command's
  // backward differences are taken against. Leaves the counts.
  void reset(const Vec& q, const Vec& dq = Vec::Zero(), const Vec& ddq = Vec::Zero()) {
    q_ = q;
    dq_ = dq - 0.5 * dt_ * ddq;  // (q(0) - q(-dt)) / dt at constant acceleration
    ddq_ = ddq;
  }

  // The next command is a motion's first: counts a start violation unless the stream is at rest.
  void begin_motion() {
    if (!at_rest(dq_, v_max_) || !at_rest(ddq_, a_max_)) ++counts_.start;
  }

  void push(const Vec& q_cmd) {
    Step s = step(q_cmd);
    if (s.velocity) ++counts_.velocity;
    if (s.acceleration) ++counts_.acceleration;
    if (s.jerk) ++counts_.jerk;
    peaks_.velocity = std::max(peaks_.velocity, s.velocity_ratio);
    peaks_.acceleration = std::max(peaks_.acceleration, s.acceleration_ratio);
    peaks_.jerk = std::max(peaks_.jerk, s.jerk_ratio);
    q_ = q_cmd;
    dq_ = s.dq;
    ddq_ = s.ddq;
  }

  // The last command was a motion's last: counts an end violation if holding it would break a
  // check within the next three ticks (after which all three differences are 0).
  void end_motion() {
    Vec q = q_, dq = dq_, ddq = ddq_;
    bool broken = false;
    for (int tick = 0; tick < 3; ++tick) {
      const Step s = step_from(q, dq, ddq, q_);
      broken = broken || s.velocity || s.acceleration || s.jerk;
      dq = s.dq;
      ddq = s.ddq;
    }
    if (broken) ++counts_.end;
  }

  const Counts& counts() const { return counts_; }
  const Peaks& peaks() const { return peaks_; }
  double period_s() const { return dt_; }

 private:
  struct Step {
    Vec dq, ddq;
    bool velocity = false, acceleration = false, jerk = false;
    double velocity_ratio = 0.0, acceleration_ratio = 0.0, jerk_ratio = 0.0;
  };

  Step step(const Vec& q_cmd) const { return step_from(q_, dq_, ddq_, q_cmd); }

  Step step_from(const Vec& q, const Vec& dq, const Vec& ddq, const Vec& q_cmd) const {
    Step s;
    s.dq = (q_cmd - q) / dt_;
    s.ddq = (s.dq - dq) / dt_;
    const Vec dddq = (s.ddq - ddq) / dt_;
    s.velocity_ratio = (s.dq.cwiseAbs().array() / v_max_.array()).maxCoeff();
    s.acceleration_ratio = (s.ddq.cwiseAbs().array() / a_max_.array()).maxCoeff();
    s.jerk_ratio = (dddq.cwiseAbs().array() / j_max_.array()).maxCoeff();
    // Within limit * (1 + tolerance) plus the rounding; a NaN compares false: a violation.
    const Eigen::Array<double, N, 1> Q = q_cmd.cwiseAbs().array().max(1.0);
    const double loose = 1.0 + tolerance_;
    s.velocity = !(s.dq.cwiseAbs().array() <= v_max_.array() * loose + rounding_.factor(1) * Q).all();
    s.acceleration = !(s.ddq.cwiseAbs().array() <= a_max_.array() * loose + rounding_.factor(2) * Q).all();
    s.jerk = !(dddq.cwiseAbs().array() <= j_max_.array() * loose + rounding_.factor(3) * Q).all();
    return s;
  }

  bool at_rest(const Vec& x, const Vec& limit) const { return (x.cwiseAbs().array() <= tolerance_ * limit.array()).all(); }

  Vec v_max_, a_max_, j_max_;
  double dt_;
  double tolerance_;
  DifferenceRounding rounding_;
  Vec q_, dq_, ddq_;
  Counts counts_;
  Peaks peaks_;
};

}  // namespace helix
