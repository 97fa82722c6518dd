// A joint trajectory given as waypoints (up to MaxPoints), each with positions and optionally
// velocities, accelerations and a time from the start: timed when every waypoint has a time,
// untimed when none has.
//
//   JointTrajectory<7> tr;
//   tr.push_back({q1, dq1, std::nullopt, 0.5});  ...
//   TrajectoryResult r = tr.plan(current, limits, q_min, q_max);   // structure, timing
//   if (r.ok()) r = tr.check(limits, q_min, q_max, 0.001);        // every command tick
//   if (r.ok()) { OtgSample<7> x = tr.at(t); ... }                // t in [0, duration()]
//
// Timed: each segment between consecutive waypoints (the first from the caller's current
// state (q, dq, ddq) at t = 0) is interpolated as ros2_control's JointTrajectoryController
// interpolates it: a quintic where the waypoints give positions, velocities and accelerations
// (the current state supplies all three), a cubic where they give positions and velocities
// (the start's acceleration is then not matched: Franka's jerk check decides whether that
// jump is acceptable). Where they give positions only, the segment is the jerk-limited
// generator's motion to the waypoint at rest, stretched to the segment's duration T: not by
// scaling time (that would change a moving start's velocity), but by the generator's own
// time-synchronisation step (jerk_limited_profile.hpp's profile_of_duration) with T in place
// of the motion's shortest duration. For a target at rest every duration at least the
// shortest is reachable, and that profile is a convex blend of the two extremal profiles of
// duration T, both inside the velocity, acceleration and jerk limits, so it is too; plan()
// refuses a segment shorter than some joint's shortest motion (kSegmentTooShort).
//
// Untimed: helix times it, jerk-limited, through every waypoint (accelerations may not be
// given: it passes each waypoint at zero acceleration). Unless the waypoints give their
// velocities, each gets one (0 at the last, and wherever a joint turns around): the mean of
// the neighbouring segments' rest-to-rest speeds, capped at v_max and at the speed that can
// still stop within the shorter neighbouring distance. Each segment is then the generator's
// shortest motion to the waypoint at that velocity (with the position range); a segment whose
// motion would leave the range is planned again with the waypoint at rest. The trajectory's
// duration is the sum. Generator segments pass their waypoint to rounding (about 1e-12 rad),
// and the next one starts from there, so the commanded stream is continuous.
//
// check() samples the trajectory at the command period and applies Franka's backward
// differences (franka_signal_check.hpp: v, a, jerk; the differences' history starts from the
// current state as FrankaSignalCheck::reset takes it) plus the position range, and holds the
// last sample three ticks (the end must be at rest). It names the first failing segment
// (segment k ends at waypoint k; segment 0 runs from the current state to the first
// waypoint, so a failure there means the first waypoint is not reachable from the current
// state within the limits) and joint. It computes the differences itself rather than through
// FrankaSignalCheck, which counts violating ticks but does not say which joint; the tests hold
// the two to the same verdict on every trajectory they sample.
//
// at(t) is allocation-free, lock-free and deterministic; its cost is bounded by one
// profile_of_duration per joint when t enters a new generator segment (the profile of the
// current segment is cached: sample from one thread only).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "helix/planners/franka_signal_check.hpp"
#include "helix/planners/jerk_limited_profile.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace helix {

enum class TrajectoryStatus : std::uint8_t {
  kOk,
  kEmpty,                     // no waypoint
  kTooManyWaypoints,          // more than MaxPoints
  kNonFiniteInput,            // a NaN or infinity in a waypoint, the start, the limits or the range
  kInvalidLimits,             // a limit not positive, q_min > q_max, or a period not positive
  kInconsistentWaypoints,     // timed and untimed waypoints mixed, or fields differing between them
  kNonIncreasingTime,         // a time not after the previous one (or a negative first time)
  kWaypointOutsideRange,      // a waypoint outside [q_min, q_max]
  kFirstWaypointUnreachable,  // the first waypoint not reachable from the current state in its time
  kSegmentTooShort,           // a positions-only segment shorter than a joint's shortest motion
  kPositionLimitExceeded,     // a sample outside [q_min, q_max]
  kVelocityLimitExceeded,     // a backward-difference velocity above v_max
  kAccelerationLimitExceeded,
  kJerkLimitExceeded,
  kEndNotAtRest,              // holding the last sample breaks a check
  kTooLong,                   // more than kMaxCheckTicks command periods to check
  kNoProfile,                 // the generator found no motion (a numerical failure)
  kNotPlanned,                // check() or at() before a successful plan()
};

inline const char* to_string(TrajectoryStatus status) {
  switch (status) {
    case TrajectoryStatus::kOk: return "ok";
    case TrajectoryStatus::kEmpty: return "empty";
    case TrajectoryStatus::kTooManyWaypoints: return "too_many_waypoints";
    case TrajectoryStatus::kNonFiniteInput: return "non_finite_input";
    case TrajectoryStatus::kInvalidLimits: return "invalid_limits";
    case TrajectoryStatus::kInconsistentWaypoints: return "inconsistent_waypoints";
    case TrajectoryStatus::kNonIncreasingTime: return "non_increasing_time";
    case TrajectoryStatus::kWaypointOutsideRange: return "waypoint_outside_range";
    case TrajectoryStatus::kFirstWaypointUnreachable: return "first_waypoint_unreachable";
    case TrajectoryStatus::kSegmentTooShort: return "segment_too_short";
    case TrajectoryStatus::kPositionLimitExceeded: return "position_limit_exceeded";
    case TrajectoryStatus::kVelocityLimitExceeded: return "velocity_limit_exceeded";
    case TrajectoryStatus::kAccelerationLimitExceeded: return "acceleration_limit_exceeded";
    case TrajectoryStatus::kJerkLimitExceeded: return "jerk_limit_exceeded";
    case TrajectoryStatus::kEndNotAtRest: return "end_not_at_rest";
    case TrajectoryStatus::kTooLong: return "too_long";
    case TrajectoryStatus::kNoProfile: return "no_profile";
    case TrajectoryStatus::kNotPlanned: return "not_planned";
  }
  return "unknown";
}

// The outcome of plan() or check(): where it failed, when it did.
struct TrajectoryResult {
  TrajectoryStatus status = TrajectoryStatus::kOk;
  int segment = -1;  // the failing segment (it ends at this waypoint), -1 when none applies
  int joint = -1;    // the failing joint, -1 when none applies
  double t_s = 0.0;  // the failing sample's time (check), 0 otherwise
  double value = 0.0;  // what was found (a difference, a position, a needed duration)
  double limit = 0.0;  // what it had to stay within
  bool ok() const { return status == TrajectoryStatus::kOk; }
};

template <int N>
struct JointWaypoint {
  Eigen::Matrix<double, N, 1> q = Eigen::Matrix<double, N, 1>::Zero();
  std::optional<Eigen::Matrix<double, N, 1>> dq;   // rad/s
  std::optional<Eigen::Matrix<double, N, 1>> ddq;  // rad/s^2, only with dq
  std::optional<double> time_from_start_s;
};

enum class TrajectoryInterpolation : std::uint8_t {
  kProfile,  // the jerk-limited generator's motion (positions only, or untimed)
  kCubic,    // positions and velocities
  kQuintic,  // positions, velocities and accelerations
};

template <int N, int MaxPoints = 256>
class JointTrajectory {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  static constexpr int kMaxPoints = MaxPoints;
  // check() refuses a trajectory of more ticks (about 28 h at 1 kHz; a check takes about
  // 0.1 us a tick): a time_from_start of 1e300 must not keep it busy for ever.
  static constexpr double kMaxCheckTicks = 1e8;

  void clear() {
    count_ = 0;
    planned_ = false;
  }
  TrajectoryStatus push_back(const JointWaypoint<N>& waypoint) {
    if (count_ >= MaxPoints) return TrajectoryStatus::kTooManyWaypoints;
    waypoints_[static_cast<size_t>(count_++)] = waypoint;
    planned_ = false;
    return TrajectoryStatus::kOk;
  }
  int size() const { return count_; }
  const JointWaypoint<N>& waypoint(int k) const { return waypoints_[static_cast<size_t>(k)]; }

  bool planned() const { return planned_; }
  bool timed() const { return timed_; }
  TrajectoryInterpolation interpolation() const { return interpolation_; }
  double duration() const { return planned_ && count_ > 0 ? end_s_[static_cast<size_t>(count_ - 1)] : 0.0; }
  // When the trajectory passes waypoint k.
  double waypoint_time(int k) const { return end_s_[static_cast<size_t>(k)]; }
  // The velocity the trajectory passes waypoint k with (the given one, or the chosen one).
  const Vec& waypoint_velocity(int k) const { return v_[static_cast<size_t>(k)]; }

  // Validates the waypoints against the current state, the limits and the range, and times
  // an untimed trajectory. Set-up work (not for the control loop's tick: an untimed plan runs
  // the generator once per segment).
  TrajectoryResult plan(const OtgState<N>& start, const OtgLimits<N>& limits, const Vec& q_min, const Vec& q_max) {
    planned_ = false;
    cached_segment_ = -1;
    if (count_ == 0) return fail(TrajectoryStatus::kEmpty);
    if (!start.q.allFinite() || !start.dq.allFinite() || !start.ddq.allFinite() || !q_min.allFinite() ||
        !q_max.allFinite() || !limits.v_max.allFinite() || !limits.a_max.allFinite() || !limits.j_max.allFinite()) {
      return fail(TrajectoryStatus::kNonFiniteInput);
    }
    if (!(limits.v_max.array() > 0.0).all() || !(limits.a_max.array() > 0.0).all() ||
        !(limits.j_max.array() > 0.0).all() || (q_min.array() > q_max.array()).any()) {
      return fail(TrajectoryStatus::kInvalidLimits);
    }
    start_ = start;
    for (int i = 0; i < N; ++i) axis_[static_cast<size_t>(i)] = {limits.v_max(i), limits.a_max(i), limits.j_max(i)};

    const JointWaypoint<N>& first = waypoints_[0];
    timed_ = first.time_from_start_s.has_value();
    const bool with_dq = first.dq.has_value();
    const bool with_ddq = first.ddq.has_value();
    interpolation_ = !timed_ || !with_dq ? TrajectoryInterpolation::kProfile
                     : with_ddq          ? TrajectoryInterpolation::kQuintic
                                         : TrajectoryInterpolation::kCubic;
    for (int k = 0; k < count_; ++k) {
      const JointWaypoint<N>& w = waypoints_[static_cast<size_t>(k)];
      if (w.time_from_start_s.has_value() != timed_ || w.dq.has_value() != with_dq ||
          w.ddq.has_value() != with_ddq || (with_ddq && !with_dq) || (!timed_ && with_ddq)) {
        return fail(TrajectoryStatus::kInconsistentWaypoints, k);
      }
      if (!w.q.allFinite() || (with_dq && !w.dq->allFinite()) || (with_ddq && !w.ddq->allFinite()) ||
          (timed_ && !std::isfinite(*w.time_from_start_s))) {
        return fail(TrajectoryStatus::kNonFiniteInput, k);
      }
      for (int i = 0; i < N; ++i) {
        if (w.q(i) < q_min(i)) return fail(TrajectoryStatus::kWaypointOutsideRange, k, i, w.q(i), q_min(i));
        if (w.q(i) > q_max(i)) return fail(TrajectoryStatus::kWaypointOutsideRange, k, i, w.q(i), q_max(i));
      }
      v_[static_cast<size_t>(k)] = with_dq ? *w.dq : Vec::Zero();
      a_[static_cast<size_t>(k)] = with_ddq ? *w.ddq : Vec::Zero();
    }
    const TrajectoryResult r = timed_ ? plan_timed() : plan_untimed(q_min, q_max);
    if (!r.ok()) return r;
    planned_ = true;
    return r;
  }

  // Samples every dt (the command period) up to the end and three ticks past it, and refuses
  // the first sample that leaves [q_min, q_max] or whose backward-difference velocity,
  // acceleration or jerk leaves its limit (by more than 1e-9 of it, FrankaSignalCheck's
  // rounding allowance). Set-up work: its cost is the trajectory's tick count.
  TrajectoryResult check(const OtgLimits<N>& limits, const Vec& q_min, const Vec& q_max, double dt) const {
    if (!planned_) return fail(TrajectoryStatus::kNotPlanned);
    if (!(dt > 0.0) || !std::isfinite(dt)) return fail(TrajectoryStatus::kInvalidLimits);
    constexpr double kTolerance = 1.0 + 1e-9;
    // A value at its limit is inside it: on top of the relative tolerance, the rounding its
    // backward difference may carry (DifferenceRounding, the rule Franka's check here applies),
    // which at --speed 0.01 is more than all of the jerk limit, and by which the sampled path
    // may pass a waypoint that sits on the range's end. A NaN compares false: refused.
    const DifferenceRounding rounding(dt);
    const auto slack = [&](const Vec& q, int i, int k) { return rounding.of(k, q(i)); };
    const double T = duration();
    if (!(T / dt <= kMaxCheckTicks)) return fail(TrajectoryStatus::kTooLong, count_ - 1, -1, T / dt, kMaxCheckTicks);
    const long ticks = static_cast<long>(std::ceil(T / dt - 1e-9));
    Vec q_prev = start_.q;
    Vec dq_prev = start_.dq - 0.5 * dt * start_.ddq;  // (q(0) - q(-dt)) / dt at constant acceleration
    Vec ddq_prev = start_.ddq;
    for (long m = 1; m <= ticks + 3; ++m) {
      const double t = static_cast<double>(m) * dt;
      const bool past_end = m > ticks;
      const int segment = past_end ? count_ - 1 : segment_at(t);
      const OtgSample<N> x = at(t);
      const Vec dq = (x.q - q_prev) / dt;
      const Vec ddq = (dq - dq_prev) / dt;
      const Vec dddq = (ddq - ddq_prev) / dt;
      const auto refuse = [&](TrajectoryStatus s, int i, double value, double limit) {
        TrajectoryResult r;
        r.status = past_end ? TrajectoryStatus::kEndNotAtRest : s;
        r.segment = segment;
        r.joint = i;
        r.t_s = t;
        r.value = value;
        r.limit = limit;
        return r;
      };
      for (int i = 0; i < N; ++i) {
        if (!(x.q(i) >= q_min(i) - slack(x.q, i, 0))) return refuse(TrajectoryStatus::kPositionLimitExceeded, i, x.q(i), q_min(i));
        if (!(x.q(i) <= q_max(i) + slack(x.q, i, 0))) return refuse(TrajectoryStatus::kPositionLimitExceeded, i, x.q(i), q_max(i));
      }
      for (int i = 0; i < N; ++i) {
        if (!(std::abs(dq(i)) <= limits.v_max(i) * kTolerance + slack(x.q, i, 1))) {
          return refuse(TrajectoryStatus::kVelocityLimitExceeded, i, dq(i), limits.v_max(i));
        }
      }
      for (int i = 0; i < N; ++i) {
        if (!(std::abs(ddq(i)) <= limits.a_max(i) * kTolerance + slack(x.q, i, 2))) {
          return refuse(TrajectoryStatus::kAccelerationLimitExceeded, i, ddq(i), limits.a_max(i));
        }
      }
      for (int i = 0; i < N; ++i) {
        if (!(std::abs(dddq(i)) <= limits.j_max(i) * kTolerance + slack(x.q, i, 3))) {
          return refuse(TrajectoryStatus::kJerkLimitExceeded, i, dddq(i), limits.j_max(i));
        }
      }
      q_prev = x.q;
      dq_prev = dq;
      ddq_prev = ddq;
    }
    return {};
  }

  // The segment t lies in: k with waypoint_time(k - 1) < t <= waypoint_time(k) (0 before the
  // first waypoint, the last one after the end).
  int segment_at(double t) const {
    const double* begin = end_s_.data();
    const double* end = begin + count_;
    const double* it = std::lower_bound(begin, end, t);
    return it == end ? count_ - 1 : static_cast<int>(it - begin);
  }

  // q, dq, ddq and jerk at t: the start before 0, the last waypoint (its given velocity and
  // acceleration, or at rest) from duration() on. Holds the start before a successful plan.
  OtgSample<N> at(double t) const {
    OtgSample<N> out;
    out.jerk.setZero();
    if (!planned_ || !(t > 0.0)) {
      out.q = start_.q;
      out.dq = start_.dq;
      out.ddq = start_.ddq;
      return out;
    }
    const int last = count_ - 1;
    if (t >= end_s_[static_cast<size_t>(last)]) {
      out.q = pass_q_[static_cast<size_t>(last)];
      out.dq = v_[static_cast<size_t>(last)];
      out.ddq = a_[static_cast<size_t>(last)];
      return out;
    }
    // The segment with t0 <= t < t1 (a sample exactly at a waypoint's time is the next
    // segment's start: the waypoint itself).
    const double* begin = end_s_.data();
    const int k = static_cast<int>(std::upper_bound(begin, begin + count_, t) - begin);
    const double t0 = k == 0 ? 0.0 : end_s_[static_cast<size_t>(k - 1)];
    const double tau = t - t0;
    if (interpolation_ == TrajectoryInterpolation::kProfile) {
      if (cached_segment_ != k) {
        make_profile(k, cache_count_, cache_);
        cached_segment_ = k;
      }
      for (int i = 0; i < N; ++i) {
        const size_t u = static_cast<size_t>(i);
        const int count = cache_count_[u];
        if (count == 0) {
          out.q(i) = segment_start(k, i).p;
          out.dq(i) = 0.0;
          out.ddq(i) = 0.0;
          continue;
        }
        const otg::AxisSample x = otg::sample_segments(cache_[u].data(), count, tau);
        out.q(i) = x.state.p;
        out.dq(i) = x.state.v;
        out.ddq(i) = x.state.a;
        out.jerk(i) = x.jerk;
      }
      return out;
    }
    const double T = end_s_[static_cast<size_t>(k)] - t0;
    const JointWaypoint<N>& b = waypoints_[static_cast<size_t>(k)];
    for (int i = 0; i < N; ++i) {
      const otg::AxisState s = segment_start(k, i);
      std::array<double, 6> c{};
      polynomial(s, {b.q(i), v_[static_cast<size_t>(k)](i), a_[static_cast<size_t>(k)](i)}, T,
                 interpolation_ == TrajectoryInterpolation::kQuintic, c);
      // Horner for the value and its first three derivatives.
      out.q(i) = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
      out.dq(i) = c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
      out.ddq(i) = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
      out.jerk(i) = 6.0 * c[3] + tau * (24.0 * c[4] + tau * 60.0 * c[5]);
    }
    return out;
  }

 private:
  using Profiles = std::array<std::array<otg::JerkSegment, otg::kBlendSegments>, N>;

  static TrajectoryResult fail(TrajectoryStatus s, int segment = -1, int joint = -1, double value = 0.0,
                               double limit = 0.0) {
    TrajectoryResult r;
    r.status = s;
    r.segment = segment;
    r.joint = joint;
    r.value = value;
    r.limit = limit;
    return r;
  }

  // Where segment k starts for joint i: the current state for the first, else waypoint k - 1.
  otg::AxisState segment_start(int k, int i) const {
    if (k == 0) return {start_.q(i), start_.dq(i), start_.ddq(i)};
    const size_t u = static_cast<size_t>(k - 1);
    const double p = interpolation_ == TrajectoryInterpolation::kProfile ? pass_q_[u](i) : waypoints_[u].q(i);
    return {p, v_[u](i), a_[u](i)};
  }

  // Coefficients of the polynomial in tau in [0, T] from (p, v, a) to (p, v, a) (quintic) or
  // from (p, v) to (p, v) (cubic, c4 = c5 = 0).
  static void polynomial(const otg::AxisState& s0, const otg::AxisState& s1, double T, bool quintic,
                         std::array<double, 6>& c) {
    const double h = s1.p - s0.p;
    const double T2 = T * T, T3 = T2 * T;
    c[0] = s0.p;
    c[1] = s0.v;
    if (!quintic) {
      c[2] = (3.0 * h - (2.0 * s0.v + s1.v) * T) / T2;
      c[3] = (-2.0 * h + (s0.v + s1.v) * T) / T3;
      c[4] = c[5] = 0.0;
      return;
    }
    const double T4 = T3 * T, T5 = T4 * T;
    c[2] = 0.5 * s0.a;
    c[3] = (20.0 * h - (8.0 * s1.v + 12.0 * s0.v) * T - (3.0 * s0.a - s1.a) * T2) / (2.0 * T3);
    c[4] = (-30.0 * h + (14.0 * s1.v + 16.0 * s0.v) * T + (3.0 * s0.a - 2.0 * s1.a) * T2) / (2.0 * T4);
    c[5] = (12.0 * h - 6.0 * (s1.v + s0.v) * T + (s1.a - s0.a) * T2) / (2.0 * T5);
  }

  // Segment k's generator profile for every joint (times relative to the segment's start):
  // from its start to waypoint k at the waypoint's velocity and zero acceleration, of the
  // segment's duration. False when some joint has none (plan() makes sure every one has).
  bool make_profile(int k, std::array<int, N>& count, Profiles& out) const {
    const double t0 = k == 0 ? 0.0 : end_s_[static_cast<size_t>(k - 1)];
    const double T = end_s_[static_cast<size_t>(k)] - t0;
    bool all = true;
    for (int i = 0; i < N; ++i) {
      const size_t u = static_cast<size_t>(i);
      const otg::AxisState s = segment_start(k, i);
      const double d = waypoints_[static_cast<size_t>(k)].q(i) - s.p;
      const double vf = v_[static_cast<size_t>(k)](i);
      count[u] = 0;
      if (d == 0.0 && s.v == 0.0 && s.a == 0.0 && vf == 0.0) continue;
      if (!(T > 0.0) || !otg::profile_of_duration(s, d, vf, T, axis_[u], 0.0, out[u].data(), count[u])) {
        count[u] = 0;
        all = false;
      }
    }
    return all;
  }

  // Where segment k's profiles end: the waypoint to rounding (the blend of the two extremal
  // profiles reaches it within about 1e-12 rad). The next segment starts there rather than at
  // the waypoint itself: a step of 1e-12 rad would be a jerk of 1e-3 rad/s^3 in Franka's third
  // difference at 1 kHz.
  void store_pass(int k, const std::array<int, N>& count, const Profiles& profiles) {
    const double T = end_s_[static_cast<size_t>(k)] - (k == 0 ? 0.0 : end_s_[static_cast<size_t>(k - 1)]);
    Vec& pass = pass_q_[static_cast<size_t>(k)];
    for (int i = 0; i < N; ++i) {
      const int c = count[static_cast<size_t>(i)];
      pass(i) = c == 0 ? segment_start(k, i).p
                       : otg::state_at(profiles[static_cast<size_t>(i)][static_cast<size_t>(c - 1)], T).p;
    }
  }

  TrajectoryResult plan_timed() {
    double previous = 0.0;
    for (int k = 0; k < count_; ++k) {
      const double t = *waypoints_[static_cast<size_t>(k)].time_from_start_s;
      if (!(t > previous) && !(k == 0 && t == 0.0)) return fail(TrajectoryStatus::kNonIncreasingTime, k, -1, t, previous);
      end_s_[static_cast<size_t>(k)] = t;
      previous = t;
    }
    // A first waypoint at time 0 must be where the arm is.
    if (end_s_[0] == 0.0) {
      for (int i = 0; i < N; ++i) {
        const double gap = std::abs(waypoints_[0].q(i) - start_.q(i));
        if (gap > 1e-9) return fail(TrajectoryStatus::kFirstWaypointUnreachable, 0, i, gap, 1e-9);
      }
    }
    for (int k = 0; k < count_; ++k) pass_q_[static_cast<size_t>(k)] = waypoints_[static_cast<size_t>(k)].q;
    if (end_s_[0] == 0.0) pass_q_[0] = start_.q;  // within 1e-9 of it: continue from where the arm is
    if (interpolation_ != TrajectoryInterpolation::kProfile) return {};
    for (int k = 0; k < count_; ++k) {
      const double T = end_s_[static_cast<size_t>(k)] - (k == 0 ? 0.0 : end_s_[static_cast<size_t>(k - 1)]);
      if (!(T > 0.0)) continue;
      for (int i = 0; i < N; ++i) {
        const size_t u = static_cast<size_t>(i);
        const otg::AxisState s = segment_start(k, i);
        const TrajectoryStatus too_short =
            k == 0 ? TrajectoryStatus::kFirstWaypointUnreachable : TrajectoryStatus::kSegmentTooShort;
        if (!otg::can_stay_inside(s, axis_[u])) return fail(too_short, k, i, s.v, axis_[u].v_max);
        double shortest = 0.0;
        if (!otg::shortest_duration(s.v, s.a, waypoints_[static_cast<size_t>(k)].q(i) - s.p, 0.0, axis_[u], shortest)) {
          return fail(TrajectoryStatus::kNoProfile, k, i);
        }
        if (shortest > T * (1.0 + 1e-12)) return fail(too_short, k, i, shortest, T);
      }
      std::array<int, N> count{};
      if (!make_profile(k, count, cache_)) return fail(TrajectoryStatus::kNoProfile, k);
      store_pass(k, count, cache_);
    }
    return {};
  }

  // The largest speed from which a stop at full jerk and acceleration fits in distance d:
  // the inverse of d(v) = v^(3/2) / sqrt(j) (no acceleration hold, v <= a^2 / j) and of
  // d(v) = v^2 / (2a) + v a / (2j) (with one).
  static double stoppable_speed(double d, const otg::AxisLimits& l) {
    const double A = l.a_max, J = l.j_max;
    if (d <= A * A * A / (J * J)) return std::cbrt(d * d * J);
    const double b = A * A / J;
    return 0.5 * (-b + std::sqrt(b * b + 8.0 * A * d));
  }

  TrajectoryResult plan_untimed(const Vec& q_min, const Vec& q_max) {
    for (int i = 0; i < N; ++i) {
      if (!otg::can_stay_inside({start_.q(i), start_.dq(i), start_.ddq(i)}, axis_[static_cast<size_t>(i)])) {
        return fail(TrajectoryStatus::kFirstWaypointUnreachable, 0, i, start_.dq(i), axis_[static_cast<size_t>(i)].v_max);
      }
    }
    // Each segment's rest-to-rest duration (its slowest joint), for the velocity heuristic.
    std::array<double, MaxPoints> rest{};
    for (int k = 0; k < count_; ++k) {
      double T = 0.0;
      for (int i = 0; i < N; ++i) {
        const double from = k == 0 ? start_.q(i) : waypoints_[static_cast<size_t>(k - 1)].q(i);
        T = std::max(T, otg::rest_to_rest_duration(waypoints_[static_cast<size_t>(k)].q(i) - from,
                                                   axis_[static_cast<size_t>(i)]));
      }
      rest[static_cast<size_t>(k)] = T;
    }
    // Given velocities are the ones to pass with; otherwise the heuristic chooses them.
    for (int k = 0; !waypoints_[0].dq.has_value() && k < count_; ++k) {
      Vec& v = v_[static_cast<size_t>(k)];
      v.setZero();
      if (k + 1 >= count_) continue;
      const double T_in = rest[static_cast<size_t>(k)], T_out = rest[static_cast<size_t>(k + 1)];
      if (!(T_in > 0.0) || !(T_out > 0.0)) continue;
      for (int i = 0; i < N; ++i) {
        const double from = k == 0 ? start_.q(i) : waypoints_[static_cast<size_t>(k - 1)].q(i);
        const double d_in = waypoints_[static_cast<size_t>(k)].q(i) - from;
        const double d_out = waypoints_[static_cast<size_t>(k + 1)].q(i) - waypoints_[static_cast<size_t>(k)].q(i);
        if (!(d_in * d_out > 0.0)) continue;  // turns around or stands: at rest here
        const otg::AxisLimits& l = axis_[static_cast<size_t>(i)];
        const double speed = std::min({0.5 * (std::abs(d_in) / T_in + std::abs(d_out) / T_out), l.v_max,
                                       stoppable_speed(std::min(std::abs(d_in), std::abs(d_out)), l)});
        v(i) = std::copysign(speed, d_in);
      }
    }
    // Consecutive velocities a rounding apart are made equal: the generator finds no profile
    // for a velocity change of a few 1e-16 rad/s (its shortest-duration search degenerates
    // there), and such a change is no change.
    if (!waypoints_[0].dq.has_value()) {
      for (int k = 0; k < count_; ++k) {
        const Vec& previous = k == 0 ? start_.dq : v_[static_cast<size_t>(k - 1)];
        for (int i = 0; i < N; ++i) {
          double& v = v_[static_cast<size_t>(k)](i);
          if (std::abs(v - previous(i)) <= 1e-13 * axis_[static_cast<size_t>(i)].v_max) v = previous(i);
        }
      }
    }
    JerkLimitedTrajectory<N> generator;
    OtgLimits<N> limits;
    for (int i = 0; i < N; ++i) {
      limits.v_max(i) = axis_[static_cast<size_t>(i)].v_max;
      limits.a_max(i) = axis_[static_cast<size_t>(i)].a_max;
      limits.j_max(i) = axis_[static_cast<size_t>(i)].j_max;
    }
    double t = 0.0;
    for (int k = 0; k < count_; ++k) {
      OtgState<N> s;
      if (k == 0) {
        s = start_;
      } else {
        s.q = pass_q_[static_cast<size_t>(k - 1)];
        s.dq = v_[static_cast<size_t>(k - 1)];
        s.ddq.setZero();
      }
      const Vec& q_target = waypoints_[static_cast<size_t>(k)].q;
      OtgStatus status = generator.plan(s, q_target, limits, q_min, q_max, v_[static_cast<size_t>(k)]);
      // A waypoint passed moving whose motion leaves the range (or has no profile): at rest.
      if ((status == OtgStatus::kPositionLimitExceeded || status == OtgStatus::kNoProfile) &&
          !v_[static_cast<size_t>(k)].isZero()) {
        v_[static_cast<size_t>(k)].setZero();
        status = generator.plan(s, q_target, limits, q_min, q_max, v_[static_cast<size_t>(k)]);
      }
      if (status == OtgStatus::kPositionLimitExceeded) {
        return fail(k == 0 ? TrajectoryStatus::kFirstWaypointUnreachable : TrajectoryStatus::kPositionLimitExceeded, k);
      }
      if (status == OtgStatus::kTargetVelocityOutsideLimits) return fail(TrajectoryStatus::kVelocityLimitExceeded, k);
      if (status != OtgStatus::kOk) return fail(TrajectoryStatus::kNoProfile, k);
      t += generator.duration();
      end_s_[static_cast<size_t>(k)] = t;
      std::array<int, N> count{};
      if (generator.duration() > 0.0 && !make_profile(k, count, cache_)) return fail(TrajectoryStatus::kNoProfile, k);
      store_pass(k, count, cache_);
    }
    return {};
  }

  std::array<JointWaypoint<N>, MaxPoints> waypoints_{};
  int count_ = 0;
  bool planned_ = false;
  bool timed_ = false;
  TrajectoryInterpolation interpolation_ = TrajectoryInterpolation::kProfile;
  OtgState<N> start_{};
  std::array<otg::AxisLimits, N> axis_{};
  std::array<Vec, MaxPoints> v_{};  // each waypoint's velocity (given, chosen, or 0)
  std::array<Vec, MaxPoints> a_{};  // each waypoint's acceleration (given, or 0)
  std::array<double, MaxPoints> end_s_{};  // when the trajectory passes each waypoint
  std::array<Vec, MaxPoints> pass_q_{};    // where it passes each (generator segments: see store_pass)
  mutable int cached_segment_ = -1;
  mutable std::array<int, N> cache_count_{};
  mutable Profiles cache_{};

};

}  // namespace helix
