// What every IK solver returns, and the per-iteration trace they can record.
//
// Statuses, not exceptions (DESIGN.md): an unreachable target or an answer outside the joint
// limits is a normal outcome the caller branches on.
#pragma once

#include "helix/kinematics/arm_model.hpp"

namespace helix {

enum class IkStatus {
  kRunning,        // stepwise API only: no verdict yet, call step() again
  kConverged,      // pose within tolerance and q inside the joint limits
  kMaxIterations,  // iteration (or restart, or time) budget spent without converging
  kStalled,        // the step vanished before the error did (local minimum, singularity)
  kJointLimit,     // pose within tolerance but q outside the joint limits
  kInfeasible,     // the bounded step problem had no solution (not produced by box-only steps)
  kInvalidInput,   // NaN/Inf in the target or seed, or a target that is not a rigid transform
  kUnreachable,    // closed form only: no configuration reaches the pose (joint limits aside)
};

inline const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kRunning: return "running";
    case IkStatus::kConverged: return "converged";
    case IkStatus::kMaxIterations: return "max_iterations";
    case IkStatus::kStalled: return "stalled";
    case IkStatus::kJointLimit: return "joint_limit";
    case IkStatus::kInfeasible: return "infeasible";
    case IkStatus::kInvalidInput: return "invalid_input";
    case IkStatus::kUnreachable: return "unreachable";
  }
  return "unknown";
}

template <int N>
struct IkResult {
  IkStatus status = IkStatus::kRunning;
  int iterations = 0;
  double position_error_m = 0.0;     // |p_sd - p_sb|
  double orientation_error_rad = 0.0;  // rotation angle of R_sb^T R_sd
  JointVector<N> q = JointVector<N>::Zero();  // never NaN: the seed when the input was invalid
};

template <int N>
struct IkTraceRow {
  int iteration = 0;
  JointVector<N> q;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

// Receives one row per iteration when a solver has a sink set. The solver never allocates for
// tracing; what the sink does with a row is its business (tests and tools store them, the
// real-time loop sets no sink).
template <int N>
class IkTraceSink {
 public:
  virtual ~IkTraceSink() = default;
  virtual void record(const IkTraceRow<N>& row) = 0;
};

}  // namespace helix
