// The online trajectory generator: from any joint state (q, dq, ddq) to a target position (with
// velocity 0, or a given target velocity, and acceleration 0), per-joint limits on velocity,
// acceleration and jerk; the limiting joint time-optimal, every other joint finishing at the
// same instant. The method follows Berscheid & Kroeger, "Jerk-limited Real-time Trajectory
// Generation with Arbitrary Target States", RSS 2021 (Ruckig); jerk_limited_profile.hpp holds
// one joint's part and says where we compute it differently.
//
//   JerkLimitedTrajectory<7> trajectory;
//   OtgStatus s = trajectory.plan(start, q_target, limits);            // or with q_min, q_max
//   s = trajectory.plan(start, q_target, limits, q_min, q_max, dq_target);
//   if (s == OtgStatus::kOk) { OtgSample<7> x = trajectory.at(t); ... }  // t in [0, duration()]
//
// plan() computes the whole motion once. Steps:
//   1. Every joint whose start is outside its limits, or cannot stay inside them (its velocity
//      would pass v_max before its acceleration could be ramped to 0), first brakes into them
//      (Ruckig's brake pre-trajectory); those phases are necessarily outside the limits.
//   2. Each joint's shortest duration; the motion's duration is the longest of them (with a
//      target velocity, the first duration every joint can reach: see the profile header).
//   3. Phase synchronisation when it does not lengthen the motion: if no joint brakes and every
//      joint's displacement, start velocity, start acceleration and target velocity are the
//      same multiple of the limiting joint's, every joint follows the limiting joint's profile
//      scaled by that multiple (a straight line in joint space), provided the scaled profile
//      stays inside that joint's limits. Otherwise time synchronisation: each joint gets a
//      profile of exactly the motion's duration.
//   4. With a position range: a motion whose continuous-time extrema leave [q_min, q_max]
//      (or, for a joint that starts outside it, go further out than the start) is refused as
//      kPositionLimitExceeded, before any sample is taken.
//
// at(t) gives q, dq, ddq and the jerk at any t; t >= duration() gives exactly the target (q,
// dq_target, 0), t <= 0 the start. Replanning every tick from the current command (or from
// at(dt) of the previous plan) continues the same motion: the limiting joint's remaining time
// shrinks by dt each tick. A start outside the limits is braked, never refused.
//
// Real-time safe: fixed-size storage, no allocation, no exceptions; every outcome is a status.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "helix/planners/jerk_limited_profile.hpp"

namespace helix {

enum class OtgStatus : std::uint8_t {
  kOk,
  kNonFiniteInput,               // a NaN or infinity in the start or the target, a NaN in the range
  kInvalidLimits,                // a velocity, acceleration or jerk limit not positive and finite
  kTargetOutsideRange,           // the target outside [q_min, q_max], or q_min > q_max
  kTargetVelocityOutsideLimits,  // |dq_target| above v_max
  kPositionLimitExceeded,        // the motion would leave the joint range on the way
  kNoProfile,                    // no profile found: a numerical failure (never expected)
};

inline const char* to_string(OtgStatus status) {
  switch (status) {
    case OtgStatus::kOk: return "ok";
    case OtgStatus::kNonFiniteInput: return "non_finite_input";
    case OtgStatus::kInvalidLimits: return "invalid_limits";
    case OtgStatus::kTargetOutsideRange: return "target_outside_range";
    case OtgStatus::kTargetVelocityOutsideLimits: return "target_velocity_outside_limits";
    case OtgStatus::kPositionLimitExceeded: return "position_limit_exceeded";
    case OtgStatus::kNoProfile: return "no_profile";
  }
  return "unknown";
}

enum class OtgSynchronization : std::uint8_t {
  kNone,   // no motion (already at the target, at rest)
  kPhase,  // every joint on the limiting joint's profile, scaled: a straight line in joint space
  kTime,   // one profile per joint, all of the same duration
};

template <int N>
struct OtgLimits {
  Eigen::Matrix<double, N, 1> v_max;  // rad/s
  Eigen::Matrix<double, N, 1> a_max;  // rad/s^2
  Eigen::Matrix<double, N, 1> j_max;  // rad/s^3
};

template <int N>
struct OtgState {
  Eigen::Matrix<double, N, 1> q = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, 1> dq = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, 1> ddq = Eigen::Matrix<double, N, 1>::Zero();
};

template <int N>
struct OtgSample {
  Eigen::Matrix<double, N, 1> q;
  Eigen::Matrix<double, N, 1> dq;
  Eigen::Matrix<double, N, 1> ddq;
  Eigen::Matrix<double, N, 1> jerk;
};

template <int N>
class JerkLimitedTrajectory {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  // Brake (up to 8) plus a blend of two seven-phase profiles (up to 13).
  static constexpr int kMaxSegments = 8 + otg::kBlendSegments;

  OtgStatus plan(const OtgState<N>& start, const Vec& q_target, const OtgLimits<N>& limits) {
    return plan_impl(start, q_target, limits, nullptr, nullptr, nullptr);
  }
  OtgStatus plan(const OtgState<N>& start, const Vec& q_target, const OtgLimits<N>& limits, const Vec& q_min,
                 const Vec& q_max) {
    return plan_impl(start, q_target, limits, &q_min, &q_max, nullptr);
  }
  OtgStatus plan(const OtgState<N>& start, const Vec& q_target, const OtgLimits<N>& limits, const Vec& q_min,
                 const Vec& q_max, const Vec& dq_target) {
    return plan_impl(start, q_target, limits, &q_min, &q_max, &dq_target);
  }

  // The last plan's status; every accessor below describes that plan (after a refusal: no
  // motion, at() holds the start).
  OtgStatus status() const { return status_; }
  double duration() const { return duration_; }
  OtgSynchronization synchronization() const { return sync_; }
  // The joint whose own shortest duration is the motion's (-1 without motion).
  int limiting_joint() const { return limiting_; }
  // How long joint i brakes into its limits before its profile proper (0 for a start inside).
  double brake_duration(int i) const { return brake_s_[static_cast<size_t>(i)]; }

  OtgSample<N> at(double t) const {
    OtgSample<N> out;
    if (t >= duration_) {
      out.q = end_q_;
      out.dq = end_dq_;
      out.ddq.setZero();
      out.jerk.setZero();
      return out;
    }
    t = std::max(t, 0.0);
    for (int i = 0; i < N; ++i) {
      const auto& segs = segments_[static_cast<size_t>(i)];
      const int count = count_[static_cast<size_t>(i)];
      if (count == 0) {
        out.q(i) = end_q_(i);
        out.dq(i) = end_dq_(i);
        out.ddq(i) = 0.0;
        out.jerk(i) = 0.0;
        continue;
      }
      const otg::AxisSample x = otg::sample_segments(segs.data(), count, t);
      out.q(i) = x.state.p;
      out.dq(i) = x.state.v;
      out.ddq(i) = x.state.a;
      out.jerk(i) = x.jerk;
    }
    return out;
  }

  // Joint i's constant-jerk segments (absolute positions, times from the start); the last one
  // runs until duration(). For tests and plots.
  std::span<const otg::JerkSegment> segments(int i) const {
    return {segments_[static_cast<size_t>(i)].data(), static_cast<size_t>(count_[static_cast<size_t>(i)])};
  }

 private:
  OtgStatus refuse(OtgStatus s, const OtgState<N>& start) {
    status_ = s;
    duration_ = 0.0;
    sync_ = OtgSynchronization::kNone;
    limiting_ = -1;
    count_.fill(0);
    brake_s_.fill(0.0);
    end_q_ = start.q;
    end_dq_ = start.dq;
    return s;
  }

  static bool positive_finite(const Vec& v) { return v.allFinite() && (v.array() > 0.0).all(); }

  OtgStatus plan_impl(const OtgState<N>& start, const Vec& q_target, const OtgLimits<N>& limits, const Vec* q_min,
                      const Vec* q_max, const Vec* dq_target) {
    if (!start.q.allFinite() || !start.dq.allFinite() || !start.ddq.allFinite() || !q_target.allFinite() ||
        // An infinite bound is no bound (a continuous joint); a NaN is a mistake.
        (q_min != nullptr && (q_min->hasNaN() || q_max->hasNaN())) ||
        (dq_target != nullptr && !dq_target->allFinite())) {
      return refuse(OtgStatus::kNonFiniteInput, start);
    }
    if (!positive_finite(limits.v_max) || !positive_finite(limits.a_max) || !positive_finite(limits.j_max)) {
      return refuse(OtgStatus::kInvalidLimits, start);
    }
    if (q_min != nullptr && ((q_min->array() > q_max->array()).any() || (q_target.array() < q_min->array()).any() ||
                             (q_target.array() > q_max->array()).any())) {
      return refuse(OtgStatus::kTargetOutsideRange, start);
    }
    const Vec vf = dq_target != nullptr ? *dq_target : Vec::Zero();
    if ((vf.cwiseAbs().array() > limits.v_max.array()).any()) return refuse(OtgStatus::kTargetVelocityOutsideLimits, start);
    const bool moving_target = dq_target != nullptr && (vf.array() != 0.0).any();

    // 1. Brakes, 2. each joint's shortest duration.
    std::array<otg::AxisState, N> after_brake{};
    std::array<double, N> own{};
    bool any_brake = false;
    for (int i = 0; i < N; ++i) {
      const size_t u = static_cast<size_t>(i);
      limits_[u] = {limits.v_max(i), limits.a_max(i), limits.j_max(i)};
      otg::Phases<8> brake;
      after_brake[u] = otg::brake_into_limits({start.q(i), start.dq(i), start.ddq(i)}, limits_[u], brake);
      brake_phases_[u] = brake;
      brake_s_[u] = brake.duration();
      any_brake = any_brake || brake.count > 0;
      const otg::AxisState& s = after_brake[u];
      double T = 0.0;
      if (!otg::shortest_duration(s.v, s.a, q_target(i) - s.p, vf(i), limits_[u], T)) {
        return refuse(OtgStatus::kNoProfile, start);
      }
      own[u] = brake_s_[u] + T;
    }
    int k = 0;
    for (int i = 1; i < N; ++i) {
      if (own[static_cast<size_t>(i)] > own[static_cast<size_t>(k)]) k = i;
    }
    double T = own[static_cast<size_t>(k)];
    if (moving_target) {
      // Durations past a joint's shortest one may be out of its reach: move on to the first
      // duration every joint can reach.
      for (int round = 0; round < 4 * N; ++round) {
        bool all = true;
        for (int i = 0; i < N; ++i) {
          const size_t u = static_cast<size_t>(i);
          const otg::AxisState& s = after_brake[u];
          const double d = q_target(i) - s.p;
          if (otg::reachable_in(s.v, s.a, d, vf(i), T - brake_s_[u], limits_[u])) continue;
          double T_i = 0.0;
          if (!otg::first_reachable_from(s.v, s.a, d, vf(i), limits_[u], T - brake_s_[u], T_i)) {
            return refuse(OtgStatus::kNoProfile, start);
          }
          T = T_i + brake_s_[u];
          k = i;
          all = false;
        }
        if (all) break;
      }
    }

    duration_ = T;
    limiting_ = k;
    end_q_ = q_target;
    end_dq_ = vf;
    if (!(T > 0.0)) {
      count_.fill(0);
      sync_ = OtgSynchronization::kNone;
      status_ = OtgStatus::kOk;
      return status_;
    }

    // 3. Phase synchronisation, else a profile of duration T per joint.
    if (any_brake || !try_phase_synchronization(start, q_target, vf, k, T)) {
      sync_ = OtgSynchronization::kTime;
      for (int i = 0; i < N; ++i) {
        const size_t u = static_cast<size_t>(i);
        int count = 0;
        append_brake(start, i, count);
        const otg::AxisState& s = after_brake[u];
        const double d = q_target(i) - s.p;
        if (!(d == 0.0 && s.v == 0.0 && s.a == 0.0 && vf(i) == 0.0)) {
          if (!otg::profile_of_duration(s, d, vf(i), T - brake_s_[u], limits_[u], brake_s_[u], segments_[u].data(),
                                        count)) {
            return refuse(OtgStatus::kNoProfile, start);
          }
        }
        count_[u] = count;
      }
    }

    // 4. The position range, in continuous time.
    if (q_min != nullptr) {
      for (int i = 0; i < N; ++i) {
        const double lo = std::min((*q_min)(i), start.q(i));
        const double hi = std::max((*q_max)(i), start.q(i));
        double p_lo = 0.0, p_hi = 0.0;
        position_extrema(i, start.q(i), p_lo, p_hi);
        const double slack = 1e-12 * std::max(1.0, std::abs(hi - lo));
        if (p_lo < lo - slack || p_hi > hi + slack) return refuse(OtgStatus::kPositionLimitExceeded, start);
      }
    }
    status_ = OtgStatus::kOk;
    return status_;
  }

  void append_brake(const OtgState<N>& start, int i, int& count) {
    const size_t u = static_cast<size_t>(i);
    otg::AxisState s{start.q(i), start.dq(i), start.ddq(i)};
    double t = 0.0;
    const otg::Phases<8>& b = brake_phases_[u];
    for (int p = 0; p < b.count; ++p) {
      const double length = b.t[static_cast<size_t>(p)];
      if (length <= 0.0) continue;
      segments_[u][static_cast<size_t>(count++)] = {t, s.p, s.v, s.a, b.j[static_cast<size_t>(p)]};
      s = otg::advance(s, b.j[static_cast<size_t>(p)], length);
      t += length;
    }
  }

  // Whether every joint's problem is the limiting joint's times one factor (within rounding),
  // and that factor times the limiting joint's profile stays inside the joint's limits; if so,
  // writes the scaled profiles.
  bool try_phase_synchronization(const OtgState<N>& start, const Vec& q_target, const Vec& vf, int k, double T) {
    const size_t uk = static_cast<size_t>(k);
    const otg::AxisLimits& lk = limits_[uk];
    const std::array<double, 4> ref{q_target(k) - start.q(k), start.dq(k), start.ddq(k), vf(k)};
    const std::array<double, 4> scale{std::max(1.0, std::abs(ref[0])), lk.v_max, lk.a_max, lk.v_max};
    int c = 0;
    for (int m = 1; m < 4; ++m) {
      if (std::abs(ref[static_cast<size_t>(m)]) / scale[static_cast<size_t>(m)] >
          std::abs(ref[static_cast<size_t>(c)]) / scale[static_cast<size_t>(c)]) {
        c = m;
      }
    }
    if (ref[static_cast<size_t>(c)] == 0.0) return false;
    std::array<double, N> ratio{};
    for (int i = 0; i < N; ++i) {
      const std::array<double, 4> x{q_target(i) - start.q(i), start.dq(i), start.ddq(i), vf(i)};
      const double r = x[static_cast<size_t>(c)] / ref[static_cast<size_t>(c)];
      for (size_t m = 0; m < 4; ++m) {
        const double expected = r * ref[m];
        if (std::abs(x[m] - expected) > 1e-12 * (std::abs(x[m]) + std::abs(expected)) + 1e-15 * scale[m]) return false;
      }
      ratio[static_cast<size_t>(i)] = r;
    }
    // The limiting joint's own profile of duration T, and its peaks.
    int count = 0;
    const otg::AxisState s0{start.q(k), start.dq(k), start.ddq(k)};
    if (!otg::profile_of_duration(s0, ref[0], vf(k), T, lk, 0.0, segments_[uk].data(), count)) return false;
    double v_peak = 0.0, a_peak = 0.0, j_peak = 0.0;
    for (int m = 0; m < count; ++m) {
      const otg::JerkSegment& s = segments_[uk][static_cast<size_t>(m)];
      const double t1 = m + 1 < count ? segments_[uk][static_cast<size_t>(m + 1)].t0 : T;
      const otg::AxisState e = otg::state_at(s, t1);
      v_peak = std::max({v_peak, std::abs(s.v), std::abs(e.v)});
      a_peak = std::max({a_peak, std::abs(s.a), std::abs(e.a)});
      j_peak = std::max(j_peak, std::abs(s.j));
      if (s.j != 0.0) {
        const double t_zero = -s.a / s.j;  // the velocity's extremum inside the segment
        if (t_zero > 0.0 && t_zero < t1 - s.t0) v_peak = std::max(v_peak, std::abs(otg::state_at(s, s.t0 + t_zero).v));
      }
    }
    for (int i = 0; i < N; ++i) {
      const double r = std::abs(ratio[static_cast<size_t>(i)]);
      const otg::AxisLimits& li = limits_[static_cast<size_t>(i)];
      constexpr double kSlack = 1.0 + 1e-12;
      if (r * v_peak > li.v_max * kSlack || r * a_peak > li.a_max * kSlack || r * j_peak > li.j_max * kSlack) return false;
    }
    for (int i = 0; i < N; ++i) {
      if (i == k) continue;
      const size_t u = static_cast<size_t>(i);
      const double r = ratio[u];
      for (int m = 0; m < count; ++m) {
        const otg::JerkSegment& s = segments_[uk][static_cast<size_t>(m)];
        segments_[u][static_cast<size_t>(m)] = {s.t0, start.q(i) + r * (s.p - start.q(k)), r * s.v, r * s.a, r * s.j};
      }
      count_[u] = r == 0.0 ? 0 : count;
    }
    count_[uk] = count;
    sync_ = OtgSynchronization::kPhase;
    return true;
  }

  // The lowest and highest position joint i passes, in continuous time.
  void position_extrema(int i, double q_start, double& lo, double& hi) const {
    const size_t u = static_cast<size_t>(i);
    lo = hi = q_start;
    lo = std::min(lo, end_q_(i));
    hi = std::max(hi, end_q_(i));
    const int count = count_[u];
    for (int m = 0; m < count; ++m) {
      const otg::JerkSegment& s = segments_[u][static_cast<size_t>(m)];
      const double length = (m + 1 < count ? segments_[u][static_cast<size_t>(m + 1)].t0 : duration_) - s.t0;
      const otg::AxisState e = otg::state_at(s, s.t0 + length);
      lo = std::min({lo, s.p, e.p});
      hi = std::max({hi, s.p, e.p});
      // Interior extrema where v(tau) = v + a tau + j tau^2 / 2 = 0.
      std::array<double, 2> roots{-1.0, -1.0};
      if (s.j == 0.0) {
        if (s.a != 0.0) roots[0] = -s.v / s.a;
      } else {
        const double disc = s.a * s.a - 2.0 * s.j * s.v;
        if (disc >= 0.0) {
          const double sq = std::sqrt(disc);
          roots[0] = (-s.a - sq) / s.j;
          roots[1] = (-s.a + sq) / s.j;
        }
      }
      for (double tau : roots) {
        if (tau > 0.0 && tau < length) {
          const double p = otg::state_at(s, s.t0 + tau).p;
          lo = std::min(lo, p);
          hi = std::max(hi, p);
        }
      }
    }
  }

  OtgStatus status_ = OtgStatus::kNoProfile;
  double duration_ = 0.0;
  OtgSynchronization sync_ = OtgSynchronization::kNone;
  int limiting_ = -1;
  Vec end_q_ = Vec::Zero();
  Vec end_dq_ = Vec::Zero();
  std::array<otg::AxisLimits, N> limits_{};
  std::array<otg::Phases<8>, N> brake_phases_{};
  std::array<double, N> brake_s_{};
  std::array<int, N> count_{};
  std::array<std::array<otg::JerkSegment, kMaxSegments>, N> segments_{};
};

}  // namespace helix
