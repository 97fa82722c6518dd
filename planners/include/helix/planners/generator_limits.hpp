// The jerk-limited generator's limits for an arm: the model's published limits less its
// margins (planning_limits), what the offline planners stay inside. The daemon's controller
// derives its own from these and the configured fractions (controller_impl.hpp).
#pragma once

#include <string>

#include "helix/input_error.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace helix {

// Throws InputError naming `source` (the model's file) when the model gives no acceleration
// or jerk limits.
template <int N>
OtgLimits<N> generator_limits(const ArmModel<N>& model, const std::string& source) {
  const PlanningLimits<N> p = planning_limits(model);
  if (!p.a_max_rad_s2 || !p.j_max_rad_s3) {
    throw InputError(source, 0, "joints",
                     "the model gives no acceleration and jerk limits (acceleration_limit_rad_s2 and "
                     "jerk_limit_rad_s3 per joint, or joint_defaults)");
  }
  return {p.v_max_rad_s, *p.a_max_rad_s2, *p.j_max_rad_s3};
}

}  // namespace helix
