// Rigid point-set registration (seed 2.1.1): find F = [R p; 0 1] minimising
// sum |to_i - (R from_i + p)|^2 over corresponding points.
//
// Offline code: dynamic sizes, and bad input throws InputError naming what is wrong.
#pragma once

#include <Eigen/Core>
#include <string>

#include "helix/calibration/error_context.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix::calibration {

using Points = Eigen::Matrix3Xd;  // one point a column

enum class RegistrationMethod {
  kSvd,         // Arun et al.: SVD of the cross-covariance, with the reflection fix
  kQuaternion,  // Horn: smallest eigenvector of sum M_i^T M_i (the seed's M_i)
  kEigen,       // Horn: largest eigenvector of the symmetric 4x4 G built from H
};

// Parses "svd", "quaternion" or "eigen"; throws InputError(where) otherwise.
RegistrationMethod parse_registration_method(const std::string& name, const ErrorContext& where = {});
const char* to_string(RegistrationMethod method);

struct Registration {
  Mat4 F;               // to ~= F * from
  double rms_residual;  // sqrt(mean |to_i - F from_i|^2)
};

// Throws InputError (field where.field) when the counts differ, there are fewer than 3
// points, a coordinate is not finite, or either set is collinear (or coincident): in all
// of these the rotation is not determined, and a frame would be silently wrong. Also when the
// result is not a finite rigid transform (coordinates too large to compute with, near 1e308:
// large ones, 1e155 say, are scaled and register correctly).
Registration register_points(const Points& from, const Points& to,
                             RegistrationMethod method = RegistrationMethod::kSvd,
                             const ErrorContext& where = {});

// The checks of register_points on their own.
void check_registration_input(const Points& from, const Points& to, const ErrorContext& where = {});

// Rotation of the unit quaternion q = (w, x, y, z), scalar first (normalised here).
Mat3 rotation_from_quaternion(const Eigen::Vector4d& q_wxyz);
// Unit quaternion (w, x, y, z) of R with w >= 0.
Eigen::Vector4d quaternion_from_rotation(const Mat3& R);

}  // namespace helix::calibration
