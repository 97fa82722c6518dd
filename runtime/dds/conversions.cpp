#include "dds/conversions.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <type_traits>

namespace helix::dds {

namespace {

using runtime::kMaxJoints;
using runtime::kMaxWalls;

static_assert(std::tuple_size_v<std::remove_reference_t<decltype(msg::JointState{}.q())>> == kMaxJoints);
static_assert(std::tuple_size_v<std::remove_reference_t<decltype(msg::MotionRequest{}.q_target())>> == kMaxJoints);
static_assert(std::tuple_size_v<std::remove_reference_t<decltype(msg::MotionRequest{}.walls())>> == kMaxWalls);

template <typename Sample, typename Idl>
void stream_to_idl(const Sample& in, uint64_t stamp_ns, Idl& out) {
  out.sequence_number(in.sequence);
  out.time_s(in.time_s);
  out.stamp_monotonic_ns(stamp_ns);
  out.joint_count(in.joint_count);
  out.q() = in.q;
  out.dq() = in.dq;
}

template <typename Idl, typename Sample>
bool stream_from_idl(const Idl& in, Sample& out) {
  if (in.joint_count() > kMaxJoints) return false;
  out.sequence = in.sequence_number();
  out.time_s = in.time_s();
  out.joint_count = in.joint_count();
  out.q = in.q();
  out.dq = in.dq();
  return true;
}

}  // namespace

void to_idl(const JointStateSample& in, uint64_t stamp_monotonic_ns, msg::JointState& out) {
  stream_to_idl(in, stamp_monotonic_ns, out);
}
bool from_idl(const msg::JointState& in, JointStateSample& out) {
  return stream_from_idl(in, out);
}
void to_idl(const JointCommandSample& in, uint64_t stamp_monotonic_ns, msg::JointCommand& out) {
  stream_to_idl(in, stamp_monotonic_ns, out);
}
bool from_idl(const msg::JointCommand& in, JointCommandSample& out) {
  return stream_from_idl(in, out);
}

void to_idl(const ControllerStatus& in, const BridgeCounters& counters,
            msg::ControllerStatus& out) {
  out.sequence_number(in.sequence);
  out.time_s(in.time_s);
  out.state(static_cast<msg::ControllerState>(in.state));
  out.active_request_id(in.active_request_id);
  out.distance_to_go(in.distance_to_go);
  out.fault_reason(reason_text(in.fault_reason));
  out.enforcer_cuts(in.enforcer_cuts);
  msg::LoopStatistics& loop = out.loop();
  loop.ticks(in.loop.ticks);
  loop.overruns(in.loop.overruns);
  loop.log_records_dropped(in.loop.log_records_dropped);
  loop.wakeup_latency_p50_us(in.loop.wakeup_latency_p50_us);
  loop.wakeup_latency_p99_us(in.loop.wakeup_latency_p99_us);
  loop.wakeup_latency_max_us(in.loop.wakeup_latency_max_us);
  loop.compute_p50_us(in.loop.compute_p50_us);
  loop.compute_p99_us(in.loop.compute_p99_us);
  loop.compute_max_us(in.loop.compute_max_us);
  out.dropped_samples(counters.dropped_samples);
  out.rejected_requests(counters.rejected_requests);
  out.refused_requests(counters.refused_requests);
  out.signal_violations(in.signal_violations);
  out.ros2_trajectories_refused(counters.ros2_trajectories_refused);
  out.ros2_trajectories_superseded(counters.ros2_trajectories_superseded);
}

void from_idl(const msg::ControllerStatus& in, ControllerStatus& out, BridgeCounters& counters) {
  out.sequence = in.sequence_number();
  out.time_s = in.time_s();
  const auto state = static_cast<uint32_t>(in.state());
  out.state = state <= static_cast<uint32_t>(ControllerState::kFault)
                  ? static_cast<ControllerState>(state)
                  : ControllerState::kFault;
  out.active_request_id = in.active_request_id();
  out.distance_to_go = in.distance_to_go();
  set_reason(out.fault_reason, in.fault_reason().c_str());
  out.enforcer_cuts = in.enforcer_cuts();
  out.signal_violations = in.signal_violations();
  const msg::LoopStatistics& loop = in.loop();
  out.loop.ticks = loop.ticks();
  out.loop.overruns = loop.overruns();
  out.loop.log_records_dropped = loop.log_records_dropped();
  out.loop.wakeup_latency_p50_us = loop.wakeup_latency_p50_us();
  out.loop.wakeup_latency_p99_us = loop.wakeup_latency_p99_us();
  out.loop.wakeup_latency_max_us = loop.wakeup_latency_max_us();
  out.loop.compute_p50_us = loop.compute_p50_us();
  out.loop.compute_p99_us = loop.compute_p99_us();
  out.loop.compute_max_us = loop.compute_max_us();
  counters.dropped_samples = in.dropped_samples();
  counters.rejected_requests = in.rejected_requests();
  counters.refused_requests = in.refused_requests();
  counters.ros2_trajectories_refused = in.ros2_trajectories_refused();
  counters.ros2_trajectories_superseded = in.ros2_trajectories_superseded();
}

void to_idl(const MotionReply& in, msg::MotionReply& out) {
  out.request_id(in.request_id);
  out.kind(static_cast<msg::ReplyKind>(in.kind));
  out.reason(reason_text(in.reason));
}

void from_idl(const msg::MotionReply& in, MotionReply& out) {
  out.request_id = in.request_id();
  const auto kind = static_cast<uint32_t>(in.kind());
  out.kind = kind <= static_cast<uint32_t>(ReplyKind::kFailed) ? static_cast<ReplyKind>(kind)
                                                              : ReplyKind::kFailed;
  set_reason(out.reason, in.reason().c_str());
}

namespace {

// The wire enumerator of each kind: the table's WIRE column (types/request_kinds.hpp) names
// it, so a row whose enumerator idl/MotionRequest.idl lacks does not compile.
constexpr msg::RequestKind wire_kind(RequestKind kind) {
  switch (kind) {
#define HELIX_WIRE_KIND_CASE(Enum, name, wire, uses, command, help) \
  case RequestKind::k##Enum:                                        \
    return msg::REQUEST_##wire;
    HELIX_REQUEST_KINDS(HELIX_WIRE_KIND_CASE)
#undef HELIX_WIRE_KIND_CASE
  }
  return msg::REQUEST_PING;  // not a kind: never reached for a known one
}

// No two kinds share an enumerator and none is the bridge's own ping.
constexpr bool wire_kinds_distinct() {
  for (size_t i = 0; i < runtime::kRequestKinds.size(); ++i) {
    const msg::RequestKind w = wire_kind(runtime::kRequestKinds[i].kind);
    if (w == msg::REQUEST_PING) return false;
    for (size_t j = 0; j < i; ++j) {
      if (wire_kind(runtime::kRequestKinds[j].kind) == w) return false;
    }
  }
  return true;
}
static_assert(wire_kinds_distinct(), "each request kind needs its own wire enumerator, not REQUEST_PING");

bool kind_of_wire(uint32_t wire, RequestKind& kind) {
  for (const runtime::RequestKindInfo& row : runtime::kRequestKinds) {
    if (static_cast<uint32_t>(wire_kind(row.kind)) == wire) {
      kind = row.kind;
      return true;
    }
  }
  return false;
}

}  // namespace

void to_idl(const MotionRequest& in, msg::MotionRequest& out) {
  out.id(in.id);
  out.kind(wire_kind(in.kind));
  out.joint_count(in.joint_count);
  out.q_target() = in.q_target;
  out.speed_scale(in.speed_scale);
  out.T_target() = in.T_target;
  out.ik_method(static_cast<msg::IkMethod>(in.ik_method));
  out.p_goal() = in.p_goal;
  out.keep_axis(in.keep_axis);
  out.wall_count(in.wall_count);
  for (int i = 0; i < kMaxWalls; ++i) {
    out.walls()[i].normal() = in.walls[i].normal;
    out.walls()[i].point() = in.walls[i].point;
  }
}

// Conversion only: what the plain type cannot hold is refused here; every value it can hold,
// non-finite numbers included, goes on to the controller's one validation
// (controller/request_validation.hpp), which checks the fields the kind uses.
bool from_idl(const msg::MotionRequest& in, MotionRequest& out, Reason& why) {
  const auto wire = static_cast<uint32_t>(in.kind());
  RequestKind kind{};
  if (!kind_of_wire(wire, kind)) {
    set_reason(why, "unknown request kind " + std::to_string(wire));
    return false;
  }
  if (runtime::uses(kind, runtime::kUsesWaypoints)) {  // this topic carries no waypoints
    set_reason(why, std::string(runtime::to_string(kind)) + " comes on the trajectory_request topic");
    return false;
  }
  const auto method = static_cast<uint32_t>(in.ik_method());
  if (method > 255 || !runtime::is_known(static_cast<IkMethod>(method))) {
    set_reason(why, "unknown IK method " + std::to_string(method) +
                        " (newton, transpose, redundancy, dls, best)");
    return false;
  }
  if (in.joint_count() > kMaxJoints) {
    set_reason(why, "joint_count " + std::to_string(in.joint_count()) + " exceeds " +
                        std::to_string(kMaxJoints));
    return false;
  }
  if (in.wall_count() > kMaxWalls) {
    set_reason(why, "wall_count " + std::to_string(in.wall_count()) + " exceeds " +
                        std::to_string(kMaxWalls));
    return false;
  }
  out.id = in.id();
  out.kind = kind;
  out.joint_count = in.joint_count();
  out.q_target = in.q_target();
  out.speed_scale = in.speed_scale();
  out.T_target = in.T_target();
  out.ik_method = static_cast<IkMethod>(method);
  out.p_goal = in.p_goal();
  out.keep_axis = in.keep_axis();
  out.wall_count = in.wall_count();
  for (int i = 0; i < kMaxWalls; ++i) {
    out.walls[i].normal = in.walls()[i].normal();
    out.walls[i].point = in.walls()[i].point();
  }
  return true;
}

void set_reason(Reason& reason, const std::string& text) {
  const size_t n = std::min(text.size(), reason.size() - 1);
  std::memcpy(reason.data(), text.data(), n);
  reason[n] = '\0';
}

std::string reason_text(const Reason& reason) {
  return std::string(reason.data(), strnlen(reason.data(), reason.size()));
}

uint64_t monotonic_now_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<uint64_t>(now.tv_sec) * 1000000000ULL + static_cast<uint64_t>(now.tv_nsec);
}

void to_idl(const MotionRequest& in, msg::TrajectoryRequest& out) {
  out.id(in.id);
  out.speed_scale(in.speed_scale);
  out.blend_tolerance(in.trajectory != nullptr ? in.trajectory->blend_tolerance_rad : 0.0);
  out.points().clear();
  if (in.trajectory == nullptr) {
    out.joint_count(0);
    out.has_times(false);
    out.has_velocities(false);
    out.has_accelerations(false);
    return;
  }
  const runtime::TrajectoryPayload& t = *in.trajectory;
  out.joint_count(t.joint_count);
  out.has_times(t.has_times);
  out.has_velocities(t.has_velocities);
  out.has_accelerations(t.has_accelerations);
  out.points().resize(std::min<size_t>(t.point_count, runtime::kMaxTrajectoryPoints));
  for (size_t k = 0; k < out.points().size(); ++k) {
    msg::TrajectoryPoint& p = out.points()[k];
    p.positions() = t.q[k];
    p.velocities() = t.dq[k];
    p.accelerations() = t.ddq[k];
    p.time_from_start(t.time_from_start_s[k]);
  }
}

bool from_idl(const msg::TrajectoryRequest& in, runtime::TrajectoryPayload& points, MotionRequest& out,
              Reason& why) {
  if (in.joint_count() > kMaxJoints) {
    set_reason(why, "joint_count " + std::to_string(in.joint_count()) + " exceeds " + std::to_string(kMaxJoints));
    return false;
  }
  if (in.points().size() > static_cast<size_t>(runtime::kMaxTrajectoryPoints)) {
    set_reason(why, std::to_string(in.points().size()) + " waypoints: at most " +
                        std::to_string(runtime::kMaxTrajectoryPoints));
    return false;
  }
  out = MotionRequest{};
  out.id = in.id();
  out.kind = RequestKind::kExecuteTrajectory;
  out.speed_scale = in.speed_scale();
  out.trajectory = &points;
  points.point_count = static_cast<uint16_t>(in.points().size());
  points.joint_count = in.joint_count();
  points.has_times = in.has_times();
  points.has_velocities = in.has_velocities();
  points.has_accelerations = in.has_accelerations();
  points.blend_tolerance_rad = in.blend_tolerance();  // judged with the waypoints (NaN too)
  for (size_t k = 0; k < in.points().size(); ++k) {
    const msg::TrajectoryPoint& p = in.points()[k];
    points.q[k] = p.positions();
    points.dq[k] = p.velocities();
    points.ddq[k] = p.accelerations();
    points.time_from_start_s[k] = p.time_from_start();  // judged by the controller, as every number
  }
  return true;
}

}  // namespace helix::dds
