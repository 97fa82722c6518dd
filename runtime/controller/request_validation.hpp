// Checks a motion request before the controller accepts it. Every problem is a reason a client
// can act on ("q_target[3] = -3.2 rad is outside joint A4's limits [-3.054, -0.087] rad (with
// margin)"); nothing invalid ever reaches the motion generators. Real-time safe: snprintf into
// the fixed Reason buffer, no allocation.
#pragma once

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "types/motion_names.hpp"
#include "types/motion_types.hpp"
#include "types/trajectory_payload.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix::runtime {

// printf into a Reason, always NUL-terminated (truncated when too long).
[[gnu::format(printf, 2, 3)]] inline void set_reason(Reason& reason, const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::vsnprintf(reason.data(), reason.size(), format, args);
  va_end(args);
}

// Distance of a point to wall w's plane, positive on the allowed side (unit normal assumed).
inline double wall_distance(const Wall& w, const Vec3& p) {
  const Vec3 n(w.normal[0], w.normal[1], w.normal[2]);
  const Vec3 p0(w.point[0], w.point[1], w.point[2]);
  return n.normalized().dot(p - p0);
}

inline constexpr double kWallTolerance_m = 1e-9;

// A goal position farther from the base origin than the arm's reach (kinematics/reach.hpp):
// no IK or QP run can get there, so it is refused before one starts.
inline bool within_reach(const char* what, const Vec3& p, double reach_m, Reason& reason) {
  if (p.norm() <= reach_m) return true;
  set_reason(reason, "%s (%.6g, %.6g, %.6g) is %.6g m from the base, beyond the arm's reach of %.4g m", what, p.x(),
             p.y(), p.z(), p.norm(), reach_m);
  return false;
}

// execute_trajectory's waypoints: the shape and every number (the timing, the limits and the
// reachability are the planner's to judge, off the loop: trajectory_move.hpp). Waypoints and
// joints are named 1-based, as a file's rows and a model's joints count them.
template <int N>
bool validate_trajectory(const TrajectoryPayload* t, const JointVector<N>& q_min, const JointVector<N>& q_max,
                         Reason& reason) {
  if (t == nullptr) {
    set_reason(reason, "execute_trajectory without waypoints");
    return false;
  }
  if (t->point_count > kMaxTrajectoryPoints) {
    set_reason(reason, "%u waypoints: at most %d", static_cast<unsigned>(t->point_count), kMaxTrajectoryPoints);
    return false;
  }
  if (t->point_count == 0) return true;  // an empty trajectory stops
  if (t->joint_count != N) {
    set_reason(reason, "wrong joint count: the waypoints have %u joints, the arm has %d",
               static_cast<unsigned>(t->joint_count), N);
    return false;
  }
  if (t->has_accelerations && !t->has_velocities) {
    set_reason(reason, "waypoint accelerations given without velocities");
    return false;
  }
  if (!(t->blend_tolerance_rad >= 0.0 && t->blend_tolerance_rad <= kMaxBlendTolerance_rad)) {
    set_reason(reason, "blend tolerance %g rad is outside [0, %g] rad", t->blend_tolerance_rad,
               kMaxBlendTolerance_rad);
    return false;
  }
  if (t->blend_tolerance_rad > 0.0 && (t->has_times || t->has_velocities)) {
    set_reason(reason, "a blend tolerance applies to untimed waypoints of positions only (these have %s)",
               t->has_times ? "times" : "velocities");
    return false;
  }
  double t_prev = 0.0;
  for (int k = 0; k < t->point_count; ++k) {
    const size_t u = static_cast<size_t>(k);
    if (t->has_times) {
      const double time = t->time_from_start_s[u];
      // A first point at 0 is allowed (ROS 2 trajectories often start with where the arm is).
      if (!std::isfinite(time) || !(time > t_prev || (k == 0 && time == 0.0))) {
        set_reason(reason, "waypoint %d: time_from_start %.6g s is not after %s (%.6g s)", k + 1, time,
                   k == 0 ? "the start" : "the previous waypoint's", t_prev);
        return false;
      }
      t_prev = time;
    }
    for (int i = 0; i < N; ++i) {
      const size_t j = static_cast<size_t>(i);
      const double q = t->q[u][j];
      if (!std::isfinite(q) || (t->has_velocities && !std::isfinite(t->dq[u][j])) ||
          (t->has_accelerations && !std::isfinite(t->ddq[u][j]))) {
        set_reason(reason, "waypoint %d, joint %d: not a finite number", k + 1, i + 1);
        return false;
      }
      if (q < q_min(i) || q > q_max(i)) {
        set_reason(reason, "waypoint %d: q%d = %.6g rad is outside joint %d's limits [%.6g, %.6g] rad (with margin)",
                   k + 1, i + 1, q, i + 1, q_min(i), q_max(i));
        return false;
      }
    }
  }
  return true;
}

// move_joints' target: one value per joint, each finite and inside the range.
template <int N>
bool validate_joint_target(const MotionRequest& request, const JointVector<N>& q_min, const JointVector<N>& q_max,
                           Reason& reason) {
  if (request.joint_count != N) {
    set_reason(reason, "wrong joint count: q_target has %u values, the arm has %d joints",
               static_cast<unsigned>(request.joint_count), N);
    return false;
  }
  for (int i = 0; i < N; ++i) {
    const double q = request.q_target[static_cast<size_t>(i)];
    if (!std::isfinite(q)) {
      set_reason(reason, "q_target[%d] is not a finite number", i);
      return false;
    }
    if (q < q_min(i) || q > q_max(i)) {
      set_reason(reason, "q_target[%d] = %.6g rad is outside joint %d's limits [%.6g, %.6g] rad (with margin)", i,
                 q, i + 1, q_min(i), q_max(i));
      return false;
    }
  }
  return true;
}

// A goal pose: finite, rigid, its position within reach.
inline bool validate_pose(const MotionRequest& request, double reach_m, Reason& reason) {
  Mat4 T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double v = request.T_target[static_cast<size_t>(4 * r + c)];
      if (!std::isfinite(v)) {
        set_reason(reason, "T_target[%d][%d] is not a finite number", r, c);
        return false;
      }
      T(r, c) = v;
    }
  }
  if (!is_rigid_transform(T, 1e-6)) {
    set_reason(reason, "T_target is not a rigid transform (R must be orthonormal with det +1, last row 0 0 0 1)");
    return false;
  }
  return within_reach("T_target's position", T.topRightCorner<3, 1>(), reach_m, reason);
}

// A goal point within reach and its walls: finite, with a normal, neither the start nor the
// goal behind one.
inline bool validate_point(const MotionRequest& request, const Vec3& tip_position, double reach_m, Reason& reason) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(request.p_goal[static_cast<size_t>(k)])) {
      set_reason(reason, "p_goal[%d] is not a finite number", k);
      return false;
    }
  }
  if (!within_reach("p_goal", Vec3(request.p_goal[0], request.p_goal[1], request.p_goal[2]), reach_m, reason)) {
    return false;
  }
  if (request.wall_count > kMaxWalls) {
    set_reason(reason, "%u walls: at most %d", static_cast<unsigned>(request.wall_count), kMaxWalls);
    return false;
  }
  for (int w = 0; w < request.wall_count; ++w) {
    const Wall& wall = request.walls[static_cast<size_t>(w)];
    double norm2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double n = wall.normal[static_cast<size_t>(k)];
      const double p = wall.point[static_cast<size_t>(k)];
      if (!std::isfinite(n) || !std::isfinite(p)) {
        set_reason(reason, "wall %d has a non-finite normal or point", w);
        return false;
      }
      norm2 += n * n;
    }
    if (!(norm2 > 1e-12)) {
      set_reason(reason, "wall %d has a zero normal", w);
      return false;
    }
    const double d = wall_distance(wall, tip_position);
    if (d < -kWallTolerance_m) {
      set_reason(reason, "the start violates wall %d: the tool tip is %.6g m on the wrong side", w, -d);
      return false;
    }
    // A goal behind a wall can never be reached: refused now rather than after the tip
    // has pressed against the wall until the planner gives up.
    const double d_goal = wall_distance(wall, Vec3(request.p_goal[0], request.p_goal[1], request.p_goal[2]));
    if (d_goal < -kWallTolerance_m) {
      set_reason(reason, "p_goal is %.6g m behind wall %d: it cannot be reached", -d_goal, w);
      return false;
    }
  }
  return true;
}

// Checks the fields of `request` that its kind uses (types/request_kinds.hpp), and only
// those: the one validation of every request, whichever road it came by. q_min/q_max are the
// enforcer's limits (margin applied); tip_position is where the tool tip is now (for the wall
// check); reach_m bounds the tool origin's distance from the base for any q.
template <int N>
bool validate_request(const MotionRequest& request, const JointVector<N>& q_min, const JointVector<N>& q_max,
                      const Vec3& tip_position, double reach_m, Reason& reason) {
  if (request.id == 0) {
    set_reason(reason, "request id 0 is reserved (means \"no request\")");
    return false;
  }
  const RequestKind kind = request.kind;
  if (!is_known(kind)) {
    set_reason(reason, "unknown request kind %u", static_cast<unsigned>(kind));
    return false;
  }
  if (uses(kind, kUsesSpeedScale) && !(request.speed_scale >= kMinSpeedScale && request.speed_scale <= 1.0)) {
    set_reason(reason, "speed_scale %g is outside [%g, 1] (a fraction of the velocity limits)", request.speed_scale,
               kMinSpeedScale);
    return false;
  }
  if (uses(kind, kNeedsSixJoints) && N < 6) {
    set_reason(reason, "%s keeps the tool's orientation too: it needs 6 or more joints, the arm has %d",
               to_string(kind), N);
    return false;
  }
  if (uses(kind, kUsesJointTarget) && !validate_joint_target<N>(request, q_min, q_max, reason)) return false;
  if (uses(kind, kUsesIkMethod) && !is_known(request.ik_method)) {
    set_reason(reason, "unknown IK method %u (known: newton, transpose, redundancy, dls, best)",
               static_cast<unsigned>(request.ik_method));
    return false;
  }
  if (uses(kind, kUsesPose) && !validate_pose(request, reach_m, reason)) return false;
  if (uses(kind, kUsesPoint) && !validate_point(request, tip_position, reach_m, reason)) return false;
  if (uses(kind, kUsesWaypoints) && !validate_trajectory<N>(request.trajectory, q_min, q_max, reason)) return false;
  return true;
}

}  // namespace helix::runtime
