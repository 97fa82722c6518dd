// Hand-eye calibration AX = XB (seed 2.2, equations 2.2-2.6).
//
// Rotation: with unit quaternions q_A, q_B of each motion pair, q_A q_X = q_X q_B is linear in
// q_X: M(q_A, q_B) q_X = 0 with M = L(q_A) - R(q_B) (left / right quaternion product
// matrices). q_X is the right singular vector of the stacked M with the smallest singular value.
// Translation: (R_A,k - I) p_X = R_X p_B,k - p_A,k stacked and solved by least squares.
#pragma once

#include <string>
#include <vector>

#include "helix/calibration/error_context.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix::calibration {

struct HandEyeResult {
  Mat4 X;
  int motions = 0;
  // Residuals of A_k X = X B_k over the motions: RMS rotation angle of (A_k X)^-1 (X B_k), and
  // RMS norm of its translation equation (R_A,k - I) p_X - (R_X p_B,k - p_A,k).
  double rotation_rms_rad = 0.0;
  double translation_rms = 0.0;
};

// Throws InputError when A and B differ in count, a pose is not rigid, or fewer than two motions
// have non-parallel rotation axes (then X is not unique: a rotation about, and a translation
// along, the common axis are free).
HandEyeResult solve_hand_eye(const std::vector<Mat4>& A, const std::vector<Mat4>& B,
                             const ErrorContext& where = {});

// A_k = E_k^-1 E_(k+1) for consecutive robot poses E (base -> end effector).
std::vector<Mat4> robot_motions(const std::vector<Mat4>& E);
// B_k = S_k S_(k+1)^-1 for consecutive camera poses S (camera -> target).
std::vector<Mat4> camera_motions(const std::vector<Mat4>& S);

// Reads poses "qw qx qy qz tx ty tz" one a line (whitespace or commas; '#' starts a comment;
// blank lines skipped); the quaternion is normalised. InputError(path, line) on bad lines.
std::vector<Mat4> read_pose_file(const std::string& path);

// Picks configurations by one-based index, in the given order (InputError when out of range).
std::vector<Mat4> select_poses(const std::vector<Mat4>& poses, const std::vector<int>& one_based,
                               const ErrorContext& where = {});

}  // namespace helix::calibration
