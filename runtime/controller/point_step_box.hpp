// move_point's per-tick box: the joint steps the next command may take so that the stream's
// backward differences stay inside the velocity, acceleration and jerk limits, and every joint
// can still brake jerk-limited within the travel it is given (to the goal, a wall or its
// position limit).
//
// Per joint, with the last command's velocity v and acceleration a (backward differences) and
// the next acceleration x = (v' - v) / dt (v' the next velocity):
//   - jerk: x in [a - j dt, a + j dt], and |x| <= a_max;
//   - velocity: |v'| <= v_max, also once x is ramped back to 0 at the jerk limit (the velocity
//     keeps rising by about x^2 / (2 j) + x dt / 2 meanwhile), or the limit could only be kept
//     by a jerk beyond j;
//   - braking: the time-optimal jerk-limited brake from (v', x) (jerk_limited_profile.hpp's
//     velocity change to 0) ends within the joint's travel in its direction, one tick of
//     reaction included.
// The velocity and braking conditions hold up to some x (a larger x only raises the velocity
// and the stopping distance), so the bound is the largest such x in the jerk interval, found
// by bisection; where none is (the joint must brake harder than its jerk allows), the box
// keeps the hardest jerk-limited braking: the jerk limit wins over the travel, because the arm
// checks the jerk and the travel is an estimate. The position limits win over all of it.
// Real-time safe: no allocation.
#pragma once

#include <algorithm>
#include <cmath>

#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/jerk_limited_profile.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace helix::runtime {

namespace detail {

// Where a time-optimal jerk-limited brake from (v, a) comes to rest, relative to the start.
inline double stopping_displacement(double v, double a, const otg::AxisLimits& l) {
  return otg::velocity_change(v, a, 0.0, l).run({0.0, v, a}).p;
}

// Whether the next acceleration x keeps the velocity and the brake inside, in the + direction.
inline bool keeps_inside_upward(double v, double x, double travel, const otg::AxisLimits& l, double dt) {
  const double v_next = v + x * dt;
  if (v_next > l.v_max) return false;
  const double ramp = x > 0.0 ? x * x / (2.0 * l.j_max) + 0.5 * x * dt : 0.0;
  if (v_next + ramp > l.v_max) return false;
  if (v_next <= 0.0 && x <= 0.0) return true;
  return stopping_displacement(v_next, x, l) + std::max(0.0, v_next) * dt <= travel;
}

// The largest x in [lo, hi] with keeps_inside_upward (lo when none is).
inline double largest_upward(double v, double lo, double hi, double travel, const otg::AxisLimits& l, double dt) {
  if (keeps_inside_upward(v, hi, travel, l, dt)) return hi;
  if (!keeps_inside_upward(v, lo, travel, l, dt)) return lo;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (keeps_inside_upward(v, mid, travel, l, dt) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace detail

template <int N>
struct StepBox {
  JointVector<N> lower;  // rad per tick
  JointVector<N> upper;
};

// dq, ddq: the last command's backward differences; travel_up / travel_down: how far each joint
// may still go in + / - before it must be at rest (>= 0); q_min, q_max: the position band.
template <int N>
StepBox<N> jerk_limited_step_box(const JointVector<N>& q, const JointVector<N>& dq, const JointVector<N>& ddq,
                                 const JointVector<N>& travel_up, const JointVector<N>& travel_down,
                                 const JointVector<N>& q_min, const JointVector<N>& q_max, const OtgLimits<N>& limits,
                                 double dt) {
  StepBox<N> box;
  for (int i = 0; i < N; ++i) {
    const otg::AxisLimits l{limits.v_max(i), limits.a_max(i), limits.j_max(i)};
    double lo = std::max(ddq(i) - l.j_max * dt, -l.a_max);
    double hi = std::min(ddq(i) + l.j_max * dt, l.a_max);
    if (lo > hi) lo = hi = std::clamp(ddq(i), -l.a_max, l.a_max);
    double x_up = detail::largest_upward(dq(i), lo, hi, travel_up(i), l, dt);
    double x_down = -detail::largest_upward(-dq(i), -hi, -lo, travel_down(i), l, dt);
    if (x_down > x_up) {  // both directions must brake: brake the way it moves
      if (dq(i) >= 0.0) {
        x_down = x_up;
      } else {
        x_up = x_down;
      }
    }
    box.lower(i) = (dq(i) + x_down * dt) * dt;
    box.upper(i) = (dq(i) + x_up * dt) * dt;
  }
  box.lower = box.lower.cwiseMax(q_min - q);
  box.upper = box.upper.cwiseMin(q_max - q);
  box.lower = box.lower.cwiseMin(box.upper);
  return box;
}

}  // namespace helix::runtime
