// The motion kinds as one value: the controller's active motion. A new kind is a new file
// with the interface of controller/motion.hpp (kKind, the (request, MotionSetup) constructor,
// step, distance_to_go) and one entry here; begin_motion finds it by its kind.
#pragma once

#include <type_traits>
#include <utility>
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

namespace detail {

template <int N, class M>
bool begin_if_kind(Motion<N>& motion, const MotionRequest& request, const MotionSetup<N>& setup) {
  if (request.kind != M::kKind) return false;
  motion.template emplace<M>(request, setup);
  return true;
}

template <int N, size_t... I>
bool begin_first_of_kind(Motion<N>& motion, const MotionRequest& request, const MotionSetup<N>& setup,
                         std::index_sequence<I...>) {
  // I + 1: alternative 0 is std::monostate.
  return (begin_if_kind<N, std::variant_alternative_t<I + 1, Motion<N>>>(motion, request, setup) || ...);
}

template <int N, size_t... I>
constexpr int motions_of_kind(RequestKind kind, std::index_sequence<I...>) {
  return ((std::variant_alternative_t<I + 1, Motion<N>>::kKind == kind ? 1 : 0) + ... + 0);
}

template <int N>
using MotionIndices = std::make_index_sequence<std::variant_size_v<Motion<N>> - 1>;

// Every kind of the table is served by exactly one motion type, but hold and recover, which
// the controller answers itself (they change its state, not the command's course).
template <int N>
constexpr bool every_kind_has_one_motion() {
  for (const RequestKindInfo& row : kRequestKinds) {
    const int served = motions_of_kind<N>(row.kind, MotionIndices<N>{});
    const bool controller_verb = row.kind == RequestKind::kHold || row.kind == RequestKind::kRecover;
    if (served != (controller_verb ? 0 : 1)) return false;
  }
  return true;
}

}  // namespace detail

// Begins the motion that serves request.kind in place; false for a kind no motion serves.
template <int N>
bool begin_motion(Motion<N>& motion, const MotionRequest& request, const MotionSetup<N>& setup) {
  static_assert(detail::every_kind_has_one_motion<N>(),
                "every request kind but hold and recover needs exactly one motion type in Motion<N>");
  return detail::begin_first_of_kind<N>(motion, request, setup, detail::MotionIndices<N>{});
}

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
