// The arm the loop drives: a simulated arm inside the daemon, or an external driver reached
// over DDS. Called from the loop thread only; implementations are real-time safe.
#pragma once

#include "types/motion_types.hpp"

namespace helix::runtime {

enum class BackendStatus : uint8_t { kOk, kNoData, kError };

class ArmBackend {
 public:
  virtual ~ArmBackend() = default;
  virtual int joint_count() const = 0;
  // Measured joint state at time_s (the start of this tick). kNoData: no new sample yet
  // (the caller keeps the last one and counts how long it has been stale); kError: fault.
  virtual BackendStatus read_state(double time_s, JointStateSample& state) = 0;
  // The limited command for this tick.
  virtual BackendStatus write_command(const JointCommandSample& command) = 0;
};

}  // namespace helix::runtime
