// Time-optimal jerk-limited braking to rest, joint by joint: from the commanded state (q, dq,
// ddq) every joint brings its velocity and acceleration to 0 in its own shortest time (first
// back inside its limits if the state is outside them, then the three-phase velocity change
// to 0 of jerk_limited_profile.hpp). The joints are deliberately not synchronised: a stop is
// about standing still soon, and each joint's own shortest brake is also its shortest
// stopping distance; a synchronised brake would stretch every joint to the slowest one's time
// and carry the faster-stopping joints further. The brake's duration is the slowest joint's,
// the same as a synchronised one's would be. The path may leave the straight line in joint
// space by the differences between the joints' stopping distances.
//
// Used by stop, hold, the brake while move_pose solves, failed motions and fault stops.
//
// plan_synchronised is the other choice, for a motion whose path matters while it stops
// (move_point's tool tip next to a wall): every joint ends at the slowest one's time T. A
// joint that would stop sooner brakes with its acceleration and jerk limits scaled down by a
// common factor, found by bisection so that its brake lasts T; from a start at zero
// acceleration that is the slowest joint's velocity profile scaled to the joint's own
// velocity, so the joint velocities stay proportional and the tool tip stays on its tangent,
// travelling about v T / 2. A joint keeps its own shortest brake where the stretched one would
// leave its position range, and ends before T where it is already decelerating harder than the
// scaled-down acceleration limit allows.
// Real-time safe: fixed-size, no allocation, no exceptions.
#pragma once

#include <algorithm>
#include <array>

#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/jerk_limited_profile.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace helix::runtime {

template <int N>
class JerkBrake {
 public:
  // Brakes from `start`; a start at rest stays there.
  void plan(const OtgState<N>& start, const OtgLimits<N>& limits) {
    duration_s_ = 0.0;
    for (int i = 0; i < N; ++i) {
      const size_t u = static_cast<size_t>(i);
      const otg::AxisLimits l{limits.v_max(i), limits.a_max(i), limits.j_max(i)};
      start_[u] = {start.q(i), start.dq(i), start.ddq(i)};
      otg::Phases<11> phases;
      otg::Phases<8> into_limits;
      const otg::AxisState inside = otg::brake_into_limits(start_[u], l, into_limits);
      for (int p = 0; p < into_limits.count; ++p) {
        phases.push(into_limits.t[static_cast<size_t>(p)], into_limits.j[static_cast<size_t>(p)]);
      }
      to_rest_from_[u] = -1;
      if (inside.v != 0.0 || inside.a != 0.0) {
        to_rest_from_[u] = phases.count;
        const otg::Phases<3> to_rest = otg::velocity_change(inside.v, inside.a, 0.0, l);
        for (int p = 0; p < to_rest.count; ++p) phases.push(to_rest.t[static_cast<size_t>(p)], to_rest.j[static_cast<size_t>(p)]);
      }
      phases_[u] = phases;
      otg::AxisState end = phases.run(start_[u]);
      end_q_(i) = end.p;
      duration_s_ = std::max(duration_s_, phases.duration());
    }
  }

  // Every joint at rest at the same instant (see the top of the file); q_min, q_max: the range
  // a stretched brake must stay in.
  void plan_synchronised(const OtgState<N>& start, const OtgLimits<N>& limits, const JointVector<N>& q_min,
                         const JointVector<N>& q_max) {
    plan(start, limits);
    for (int i = 0; i < N; ++i) {
      const size_t u = static_cast<size_t>(i);
      const otg::AxisLimits l{limits.v_max(i), limits.a_max(i), limits.j_max(i)};
      otg::Phases<11>& phases = phases_[u];
      const double own_s = phases.duration();
      if (own_s >= duration_s_ * (1.0 - 1e-12)) continue;
      // The to-rest part is the last velocity change; what precedes it brings the joint inside
      // its limits and is kept as it is.
      const int prefix = to_rest_from_[u];
      if (prefix < 0) continue;
      otg::AxisState inside = start_[u];
      for (int p = 0; p < prefix; ++p) {
        inside = otg::advance(inside, phases.j[static_cast<size_t>(p)], phases.t[static_cast<size_t>(p)]);
      }
      double prefix_s = 0.0;
      for (int p = 0; p < prefix; ++p) prefix_s += phases.t[static_cast<size_t>(p)];
      const double target_s = duration_s_ - prefix_s;
      // Scales below lo would need an acceleration below the present one, or (accelerating
      // away from rest) ramp the acceleration down so slowly that the velocity passes v_max.
      double lo = std::abs(inside.a) / l.a_max;
      if (inside.a * inside.v > 0.0) {
        const double room = l.v_max - std::abs(inside.v);
        if (!(room > 0.0)) continue;
        lo = std::max(lo, inside.a * inside.a / (2.0 * l.j_max * room));
      }
      lo = std::max(lo, 1e-9);
      if (!(lo < 1.0)) continue;
      const auto stretched = [&](double scale) {
        return otg::velocity_change(inside.v, inside.a, 0.0, {l.v_max, scale * l.a_max, scale * l.j_max});
      };
      double hi = 1.0;
      if (stretched(lo).duration() <= target_s) {
        hi = lo;
      } else {
        for (int k = 0; k < 40; ++k) {
          const double mid = 0.5 * (lo + hi);
          (stretched(mid).duration() > target_s ? lo : hi) = mid;
        }
      }
      const otg::Phases<3> to_rest = stretched(hi);
      const double end_q = to_rest.run(inside).p;
      if (!(end_q >= q_min(i) && end_q <= q_max(i))) continue;
      phases.count = prefix;
      for (int p = 0; p < to_rest.count; ++p) phases.push(to_rest.t[static_cast<size_t>(p)], to_rest.j[static_cast<size_t>(p)]);
      end_q_(i) = end_q;
    }
  }

  // At rest at q from the start.
  void hold(const JointVector<N>& q) {
    duration_s_ = 0.0;
    end_q_ = q;
    for (auto& p : phases_) p.count = 0;
  }

  double duration_s() const { return duration_s_; }
  const JointVector<N>& end_q() const { return end_q_; }

  // The commanded position t seconds into the brake (the end position from each joint's own
  // end on: exactly at rest there).
  JointVector<N> q_at(double t) const {
    if (t >= duration_s_) return end_q_;
    JointVector<N> q;
    for (int i = 0; i < N; ++i) {
      const size_t u = static_cast<size_t>(i);
      const otg::Phases<11>& ph = phases_[u];
      otg::AxisState s = start_[u];
      double left = std::max(t, 0.0);
      bool done = true;
      for (int p = 0; p < ph.count; ++p) {
        const double length = ph.t[static_cast<size_t>(p)];
        if (left < length) {
          s = otg::advance(s, ph.j[static_cast<size_t>(p)], left);
          done = false;
          break;
        }
        s = otg::advance(s, ph.j[static_cast<size_t>(p)], length);
        left -= length;
      }
      q(i) = done ? end_q_(i) : s.p;
    }
    return q;
  }

 private:
  std::array<otg::AxisState, N> start_{};
  std::array<otg::Phases<11>, N> phases_{};
  std::array<int, N> to_rest_from_{};  // the first phase of the velocity change to rest, -1: none
  JointVector<N> end_q_ = JointVector<N>::Zero();
  double duration_s_ = 0.0;
};

}  // namespace helix::runtime
