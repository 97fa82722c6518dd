// Names of the motion enums, for replies, logs and the command line: the one copy, used by
// the controller, the DDS bridge, helixd and helixctl.
#pragma once

#include <cstring>

#include "types/motion_types.hpp"

namespace helix::runtime {

inline const char* to_string(RequestKind kind) { return is_known(kind) ? info(kind).name : "unknown"; }

inline const char* to_string(ControllerState state) {
  switch (state) {
    case ControllerState::kIdle: return "idle";
    case ControllerState::kMoving: return "moving";
    case ControllerState::kHolding: return "holding";
    case ControllerState::kFault: return "fault";
  }
  return "unknown";
}

inline const char* to_string(ReplyKind kind) {
  switch (kind) {
    case ReplyKind::kAccepted: return "accepted";
    case ReplyKind::kRejected: return "rejected";
    case ReplyKind::kCompleted: return "completed";
    case ReplyKind::kFailed: return "failed";
  }
  return "unknown";
}

inline const char* to_string(IkMethod method) {
  switch (method) {
    case IkMethod::kNewton: return "newton";
    case IkMethod::kTranspose: return "transpose";
    case IkMethod::kRedundancy: return "redundancy";
    case IkMethod::kDls: return "dls";
    case IkMethod::kBest: return "best";
  }
  return "unknown";
}

inline bool is_known(IkMethod method) {
  return static_cast<uint8_t>(method) <= static_cast<uint8_t>(IkMethod::kBest);
}

// "newton", "transpose", "redundancy", "dls", "best"; false for anything else.
inline bool parse_ik_method(const char* name, IkMethod& method) {
  for (uint8_t i = 0; is_known(static_cast<IkMethod>(i)); ++i) {
    if (std::strcmp(name, to_string(static_cast<IkMethod>(i))) == 0) {
      method = static_cast<IkMethod>(i);
      return true;
    }
  }
  return false;
}

}  // namespace helix::runtime
