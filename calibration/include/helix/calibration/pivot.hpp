// Pivot calibration (seed 2.1.2): a tool pivots about a fixed post; each frame F_k = [R_k p_k]
// satisfies R_k b_tip + p_k = b_post. Stacking [R_k -I][b_tip; b_post] = -p_k over frames
// gives a least-squares problem for the tip (tool coordinates) and the post (tracker coordinates).
#pragma once

#include <vector>

#include "helix/calibration/error_context.hpp"
#include "helix/calibration/registration.hpp"

namespace helix::calibration {

struct PivotResult {
  Vec3 b_tip;           // tip in the tool (marker) frame
  Vec3 b_post;          // pivot point in the tracker frame
  double rms_residual;  // sqrt(mean_k |R_k b_tip + p_k - b_post|^2)
};

// Throws InputError when there are fewer than 2 frames, a frame is not a rigid transform, or
// the rotations do not span enough directions for a unique solution (all about one axis), or
// the solution is not finite.
PivotResult pivot_calibration(const std::vector<Mat4>& frames, const ErrorContext& where = {});

// Algorithm 3: marker frames G_k (same markers in every frame). The tool frame is the first
// frame's markers about their centroid, g_j = G_j(1) - mean(G(1)); each frame is registered
// g -> G_k, then pivot_calibration. where.field names the markers in messages.
PivotResult pivot_from_markers(const std::vector<Points>& frames,
                               RegistrationMethod method = RegistrationMethod::kSvd,
                               const ErrorContext& where = {});

}  // namespace helix::calibration
