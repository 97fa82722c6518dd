// The request kinds, declared once. Every place that knows about kinds derives from this
// table: RequestKind and its names (replies, logs, scripts), is_known, the fields a kind reads
// (what request_validation.hpp checks and what a script must give), the loop's compute-time
// categories, the wire conversion (runtime/dds/conversions.cpp maps each row to the IDL
// enumerator it names, checked by the compiler) and helixctl's subcommands and help lines.
//
// A new kind is a row here (appended: the order is RequestKind's numbering), its IDL
// enumerator and fields (idl/MotionRequest.idl), its motion file (runtime/controller/, listed
// in motion_variant.hpp), its helixctl options and its tests; docs/design.md lists the files.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace helix::runtime {

// The fields of MotionRequest a kind reads, and what it is. Validation checks exactly the
// fields a kind uses (request_validation.hpp); a field a kind does not use is never read.
enum RequestUse : uint32_t {
  kUsesSpeedScale = 1u << 0,   // speed_scale in [kMinSpeedScale, 1]
  kUsesJointTarget = 1u << 1,  // joint_count, q_target: the arm's joint count, in its range
  kUsesPose = 1u << 2,         // T_target: a rigid transform within reach
  kUsesIkMethod = 1u << 3,     // ik_method: a known method
  kUsesPoint = 1u << 4,        // p_goal within reach, keep_axis, walls
  kUsesWaypoints = 1u << 5,    // trajectory: the waypoints (their own topic on the wire)
  kNeedsSixJoints = 1u << 6,   // holds a whole pose along the way: 6 or more joints
  kBrakes = 1u << 7,           // ends the active motion as a stop ("stopped by", not "preempted by")
};

// X(Enum, "name", WIRE, uses, "helixctl subcommand", "its help line")
//   Enum     RequestKind::k<Enum>
//   name     replies, logs, scripts (`kind: move_joints`)
//   WIRE     the idl/MotionRequest.idl enumerator REQUEST_<WIRE>
// clang-format off
#define HELIX_REQUEST_KINDS(X)                                                                            \
  X(MoveJoints, "move_joints", MOVE_JOINTS, kUsesSpeedScale | kUsesJointTarget,                          \
    "move-joints", "joint-space move to q (rad)")                                                         \
  X(MovePose, "move_pose", MOVE_POSE, kUsesSpeedScale | kUsesPose | kUsesIkMethod,                      \
    "move-pose", "move the tool to pose T (IK in the loop)")                                              \
  X(MovePoint, "move_point", MOVE_POINT, kUsesSpeedScale | kUsesPoint,                                   \
    "move-point", "move the tool tip to a point (m)")                                                     \
  X(Stop, "stop", STOP, kBrakes,                                                                          \
    "stop", "decelerate to rest, then hold")                                                              \
  X(Hold, "hold", HOLD, kBrakes,                                                                          \
    "hold", "hold the current position")                                                                  \
  X(Recover, "recover", RECOVER, 0u,                                                                      \
    "recover", "clear a fault")                                                                           \
  X(ExecuteTrajectory, "execute_trajectory", EXECUTE_TRAJECTORY, kUsesSpeedScale | kUsesWaypoints,       \
    "run-trajectory",                                                                                     \
    "execute a joint trajectory from a CSV file (t,q1..qN[,dq..][,ddq..]; without t: untimed)")          \
  X(MoveLinear, "move_linear", MOVE_LINEAR, kUsesSpeedScale | kUsesPose | kNeedsSixJoints,              \
    "move-linear", "move the tool on a straight line to pose T")
// clang-format on

#define HELIX_REQUEST_KIND_ENUMERATOR(Enum, name, wire, uses, command, help) k##Enum,
enum class RequestKind : uint8_t { HELIX_REQUEST_KINDS(HELIX_REQUEST_KIND_ENUMERATOR) };
#undef HELIX_REQUEST_KIND_ENUMERATOR

struct RequestKindInfo {
  RequestKind kind;
  const char* name;
  uint32_t uses;  // RequestUse bits
  const char* command;
  const char* help;
};

#define HELIX_REQUEST_KIND_ROW(Enum, name, wire, uses, command, help) \
  RequestKindInfo{RequestKind::k##Enum, name, uses, command, help},
inline constexpr std::array kRequestKinds{HELIX_REQUEST_KINDS(HELIX_REQUEST_KIND_ROW)};
#undef HELIX_REQUEST_KIND_ROW

inline constexpr int kRequestKindCount = static_cast<int>(kRequestKinds.size());

constexpr bool rows_in_enum_order() {
  for (size_t i = 0; i < kRequestKinds.size(); ++i) {
    if (static_cast<size_t>(kRequestKinds[i].kind) != i) return false;
  }
  return true;
}
static_assert(rows_in_enum_order(), "kRequestKinds[i] must describe RequestKind value i");

constexpr bool is_known(RequestKind kind) { return static_cast<int>(kind) < kRequestKindCount; }

// The row of a known kind (is_known first).
constexpr const RequestKindInfo& info(RequestKind kind) { return kRequestKinds[static_cast<size_t>(kind)]; }

constexpr bool uses(RequestKind kind, RequestUse use) { return is_known(kind) && (info(kind).uses & use) != 0; }

// A kind by its name ("move_joints"); false for anything else.
constexpr bool parse_request_kind(std::string_view name, RequestKind& kind) {
  for (const RequestKindInfo& row : kRequestKinds) {
    if (name == row.name) {
      kind = row.kind;
      return true;
    }
  }
  return false;
}

// The loop's compute-time categories (FixedRateLoop's compute_by_category): idle (no active
// request, at rest or holding), one per kind in the table's order, then fault.
inline constexpr int kCategoryIdle = 0;
constexpr int tick_category(RequestKind kind) { return 1 + static_cast<int>(kind); }
inline constexpr int kCategoryFault = 1 + kRequestKindCount;
inline constexpr int kTickCategories = 2 + kRequestKindCount;

constexpr const char* category_name(int category) {
  if (category == kCategoryIdle) return "idle";
  if (category == kCategoryFault) return "fault";
  if (category > 0 && category <= kRequestKindCount) return kRequestKinds[static_cast<size_t>(category - 1)].name;
  return "unknown";
}

}  // namespace helix::runtime
