// The motion kinds as one value: the controller's active motion. A new kind is a new file
// with the interface of controller/motion.hpp (step, distance_to_go) and one entry here.
#pragma once

#include <type_traits>
#include <variant>

#include "controller/joint_move.hpp"
#include "controller/linear_move.hpp"
#include "controller/point_move.hpp"
#include "controller/pose_move.hpp"
#include "controller/stop_move.hpp"
#include "controller/trajectory_move.hpp"

namespace helix::runtime {

// std::monostate: no motion (the state before one is begun in place).
template <int N>
using Motion = std::variant<std::monostate, JointMove<N>, PoseMove<N>, PointMove<N>, StopMove<N>, TrajectoryMove<N>,
                            LinearMove<N>>;

template <int N>
MotionStatus step_motion(Motion<N>& motion, const MotionTick<N>& tick, JointVector<N>& q_next, Reason& why) {
  return std::visit(
      [&](auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) {
          q_next = tick.q;
          return MotionStatus::kCompleted;
        } else {
          return m.step(tick, q_next, why);
        }
      },
      motion);
}

template <int N>
double motion_distance_to_go(const Motion<N>& motion, const JointVector<N>& q_meas, const JointVector<N>& dq_cmd) {
  return std::visit(
      [&](const auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) {
          return 0.0;
        } else {
          return m.distance_to_go(q_meas, dq_cmd);
        }
      },
      motion);
}

}  // namespace helix::runtime
