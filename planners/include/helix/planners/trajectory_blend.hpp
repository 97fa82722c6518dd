// An untimed joint trajectory whose interior waypoints are passed within a blend tolerance
// instead of exactly. A dense path (a sampled planner's output, a recorded demonstration)
// timed through every waypoint passes each at the speed that can still stop within the
// shorter neighbouring distance (joint_trajectory.hpp), so short steps make it slow; dropping
// the waypoints that the motion passes close to anyway lets it run at the speed of the path's
// shape instead.
//
// The tolerance is in joint space, the largest joint's distance: a waypoint w counts as passed
// when some commanded sample q(m dt) has max_i |q_i - w_i| <= tolerance. Which waypoints stay:
//   1. Ramer-Douglas-Peucker (Ramer 1972; Douglas & Peucker 1973) on the polyline from the
//      start through the waypoints, with the tolerance as the distance to a chord; the last
//      waypoint always stays (the trajectory ends exactly there). The motion through the kept
//      waypoints is not the chord, so this is only the first guess:
//   2. The trajectory through those is planned, and every dropped waypoint's distance is
//      measured on the commanded samples between its kept neighbours' pass times.
//   3. Those beyond the tolerance stay as well, and it is planned again, until every dropped
//      waypoint is within; at most one round a waypoint, since with every waypoint kept the
//      trajectory passes each exactly.
// When the plan through fewer waypoints fails where the exact one would not (say a faster
// pass that leaves the position range), the exact trajectory is planned instead and nothing
// is blended. Set-up work, like JointTrajectory::plan (off the control loop); allocation-free.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "helix/planners/joint_trajectory.hpp"

namespace helix {

struct BlendReport {
  int blended = 0;             // interior waypoints passed within the tolerance, not exactly
  double max_distance = 0.0;   // the largest of their distances (rad)
  int rounds = 0;              // plans made
};

namespace blend_detail {

// The largest joint's distance from p to the segment a-b (the point of the segment nearest
// to p in the Euclidean sense).
template <typename Vec>
double distance_to_chord(const Vec& p, const Vec& a, const Vec& b) {
  const Vec d = b - a;
  const double dd = d.squaredNorm();
  const double s = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p - (a + s * d)).cwiseAbs().maxCoeff();
}

}  // namespace blend_detail

// Plans `out` (cleared first) through waypoints[0..count) (count <= its capacity) from `start`, blending interior
// waypoints within `tolerance` (rad, > 0; 0 passes every waypoint exactly). The waypoints must
// be untimed and without velocities. Returns plan()'s result; `report` says what was blended.
template <int N, int MaxPoints>
TrajectoryResult plan_blended(const JointWaypoint<N>* waypoints, int count, double tolerance,
                              const OtgState<N>& start, const OtgLimits<N>& limits,
                              const Eigen::Matrix<double, N, 1>& q_min, const Eigen::Matrix<double, N, 1>& q_max,
                              double dt, JointTrajectory<N, MaxPoints>& out, BlendReport& report) {
  using Vec = Eigen::Matrix<double, N, 1>;
  report = BlendReport{};
  count = std::clamp(count, 0, MaxPoints);
  std::array<bool, MaxPoints> kept{};
  const auto point = [&](int k) -> const Vec& { return k < 0 ? start.q : waypoints[static_cast<size_t>(k)].q; };
  const auto plan_kept = [&]() {
    out.clear();
    for (int k = 0; k < count; ++k) {
      if (kept[static_cast<size_t>(k)]) (void)out.push_back(waypoints[static_cast<size_t>(k)]);
    }
    ++report.rounds;
    return out.plan(start, limits, q_min, q_max);
  };
  const bool blend = tolerance > 0.0 && std::isfinite(tolerance) && dt > 0.0 && count > 1 &&
                     !waypoints[0].time_from_start_s.has_value() && !waypoints[0].dq.has_value();
  if (!blend) {
    std::fill(kept.begin(), kept.begin() + count, true);
    return plan_kept();
  }

  // 1. Douglas-Peucker over points -1 (the start) .. count - 1, with an explicit stack of
  //    spans (first, last), both ends kept.
  if (count > 0) kept[static_cast<size_t>(count - 1)] = true;
  std::array<std::array<int, 2>, MaxPoints + 1> spans{};
  int depth = 0;
  spans[static_cast<size_t>(depth++)] = {-1, count - 1};
  while (depth > 0) {
    const auto [first, last] = spans[static_cast<size_t>(--depth)];
    double worst = 0.0;
    int at = -1;
    for (int k = first + 1; k < last; ++k) {
      const double d = blend_detail::distance_to_chord(point(k), point(first), point(last));
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (at < 0 || worst <= tolerance) continue;
    kept[static_cast<size_t>(at)] = true;
    spans[static_cast<size_t>(depth++)] = {first, at};
    spans[static_cast<size_t>(depth++)] = {at, last};
  }

  // 2, 3. Plan, measure the dropped ones, keep those too far, again.
  for (;;) {
    TrajectoryResult r = plan_kept();
    if (!r.ok()) break;
    bool all_within = true;
    double largest = 0.0;
    int blended = 0;
    int segment = 0;  // out's index of the next kept waypoint
    for (int k = 0; k < count; ++k) {
      if (kept[static_cast<size_t>(k)]) {
        ++segment;
        continue;
      }
      // Between the kept neighbours' pass times, on the command ticks.
      const double t_from = segment == 0 ? 0.0 : out.waypoint_time(segment - 1);
      const double t_to = out.waypoint_time(segment);
      const long m_from = static_cast<long>(std::floor(t_from / dt));
      const long m_to = static_cast<long>(std::ceil(t_to / dt));
      double nearest = INFINITY;
      for (long m = m_from; m <= m_to; ++m) {
        const double t = std::min(static_cast<double>(m) * dt, out.duration());
        nearest = std::min(nearest, (out.at(t).q - point(k)).cwiseAbs().maxCoeff());
      }
      if (nearest > tolerance) {
        kept[static_cast<size_t>(k)] = true;
        all_within = false;
      } else {
        ++blended;
        largest = std::max(largest, nearest);
      }
    }
    if (all_within) {
      report.blended = blended;
      report.max_distance = largest;
      return r;
    }
  }
  // The plan through fewer waypoints failed: exactly through all of them instead.
  std::fill(kept.begin(), kept.begin() + count, true);
  report.blended = 0;
  report.max_distance = 0.0;
  return plan_kept();
}

}  // namespace helix
