#include "helix/calibration/hand_eye.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "helix/calibration/registration.hpp"
#include "helix/calibration/text_lines.hpp"

namespace helix::calibration {
namespace {

// A motion turning less than this (rad) carries no axis; two axes whose sine is below
// kMinAxisSine count as parallel.
constexpr double kMinMotionAngle = 1e-3;
constexpr double kMinAxisSine = 1e-3;
// Scalar parts below this leave the sign pairing of q_A and q_B undecided by w >= 0 alone
// (rotations near pi); such motions are signed against a first estimate of q_X.
constexpr double kSignAmbiguousW = 0.05;

Eigen::Matrix4d motion_matrix(const Eigen::Vector4d& qa, const Eigen::Vector4d& qb) {
  const double ds = qa(0) - qb(0);
  const Vec3 va = qa.tail<3>();
  const Vec3 vb = qb.tail<3>();
  Eigen::Matrix4d M;
  M(0, 0) = ds;
  M.block<1, 3>(0, 1) = -(va - vb).transpose();
  M.block<3, 1>(1, 0) = va - vb;
  M.block<3, 3>(1, 1) = ds * Mat3::Identity() + skew(va + vb);
  return M;
}

Eigen::Vector4d smallest_singular_vector(const std::vector<Eigen::Vector4d>& qa,
                                         const std::vector<Eigen::Vector4d>& qb,
                                         const std::vector<bool>& use) {
  int rows = 0;
  for (bool u : use) rows += u ? 4 : 0;
  Eigen::MatrixXd M(rows, 4);
  int r = 0;
  for (size_t k = 0; k < qa.size(); ++k) {
    if (!use[k]) continue;
    M.block<4, 4>(r, 0) = motion_matrix(qa[k], qb[k]);
    r += 4;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  return svd.matrixV().col(3);
}

}  // namespace

HandEyeResult solve_hand_eye(const std::vector<Mat4>& A, const std::vector<Mat4>& B,
                             const ErrorContext& where) {
  if (A.size() != B.size()) {
    where.fail("mismatched motion counts: " + std::to_string(A.size()) + " robot motions, " +
               std::to_string(B.size()) + " camera motions");
  }
  const size_t n = A.size();
  std::vector<Vec3> axes;
  for (size_t k = 0; k < n; ++k) {
    if (!is_rigid_transform(A[k]) || !is_rigid_transform(B[k])) {
      where.fail("motion " + std::to_string(k + 1) + " is not a rigid transform");
    }
    const Vec3 w = log3(A[k].topLeftCorner<3, 3>());
    if (w.norm() > kMinMotionAngle) axes.push_back(w.normalized());
  }
  bool spans = false;
  for (size_t i = 0; i < axes.size() && !spans; ++i) {
    for (size_t j = i + 1; j < axes.size() && !spans; ++j)
      spans = axes[i].cross(axes[j]).norm() > kMinAxisSine;
  }
  if (!spans) {
    where.fail("hand-eye calibration needs at least two motions with non-parallel rotation axes (got " +
               std::to_string(n) + " motions, " + std::to_string(axes.size()) + " of them rotating)");
  }

  // q and -q are the same rotation, but q_A q_X = q_X q_B holds only for one sign pairing:
  // conjugate rotations have equal scalar parts, so take both with w >= 0.
  std::vector<Eigen::Vector4d> qa(n), qb(n);
  std::vector<bool> clear(n), all(n, true);
  int clear_count = 0;
  for (size_t k = 0; k < n; ++k) {
    qa[k] = quaternion_from_rotation(A[k].topLeftCorner<3, 3>());
    qb[k] = quaternion_from_rotation(B[k].topLeftCorner<3, 3>());
    clear[k] = qa[k](0) > kSignAmbiguousW || qb[k](0) > kSignAmbiguousW;
    clear_count += clear[k] ? 1 : 0;
  }
  Eigen::Vector4d qx = smallest_singular_vector(qa, qb, clear_count >= 2 ? clear : all);
  if (clear_count >= 2 && clear_count < static_cast<int>(n)) {
    // Near pi, w >= 0 does not decide the pairing: keep the sign that the first estimate fits.
    for (size_t k = 0; k < n; ++k) {
      if (clear[k]) continue;
      if ((motion_matrix(qa[k], -qb[k]) * qx).norm() < (motion_matrix(qa[k], qb[k]) * qx).norm())
        qb[k] = -qb[k];
    }
    qx = smallest_singular_vector(qa, qb, all);
  }
  const Mat3 R_X = rotation_from_quaternion(qx);

  Eigen::MatrixXd C(3 * static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd d(3 * static_cast<Eigen::Index>(n));
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Index r = 3 * static_cast<Eigen::Index>(k);
    C.block<3, 3>(r, 0) = A[k].topLeftCorner<3, 3>() - Mat3::Identity();
    d.segment<3>(r) = R_X * B[k].topRightCorner<3, 1>() - A[k].topRightCorner<3, 1>();
  }
  const Vec3 p_hand_eye = C.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(d);

  HandEyeResult out;
  out.X = make_transform(R_X, p_hand_eye);
  out.motions = static_cast<int>(n);
  double rot_sq = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const Mat4 lhs = compose(A[k], out.X);
    const Mat4 rhs = compose(out.X, B[k]);
    const double angle = rotation_angle(lhs.topLeftCorner<3, 3>().transpose() * rhs.topLeftCorner<3, 3>());
    rot_sq += angle * angle;
  }
  out.rotation_rms_rad = std::sqrt(rot_sq / static_cast<double>(n));
  out.translation_rms = std::sqrt((C * p_hand_eye - d).squaredNorm() / static_cast<double>(n));
  return out;
}

std::vector<Mat4> robot_motions(const std::vector<Mat4>& E) {
  std::vector<Mat4> A;
  for (size_t k = 0; k + 1 < E.size(); ++k) A.push_back(compose(inverse_transform(E[k]), E[k + 1]));
  return A;
}

std::vector<Mat4> camera_motions(const std::vector<Mat4>& S) {
  std::vector<Mat4> B;
  for (size_t k = 0; k + 1 < S.size(); ++k) B.push_back(compose(S[k], inverse_transform(S[k + 1])));
  return B;
}

std::vector<Mat4> read_pose_file(const std::string& path) {
  std::vector<Mat4> poses;
  for (const NumberRow& row : read_number_rows(path, 7, "pose", "qw qx qy qz tx ty tz")) {
    const std::vector<double>& v = row.values;
    Eigen::Vector4d q(v[0], v[1], v[2], v[3]);
    if (q.norm() < 1e-6) throw InputError(path, row.line, "pose", "the quaternion is zero");
    // Scaled before it is normalised: components of 1e155 would square to inf, and the
    // "normalised" quaternion come out zero, an identity rotation nobody gave.
    q /= q.cwiseAbs().maxCoeff();
    poses.push_back(make_transform(rotation_from_quaternion(q), Vec3(v[4], v[5], v[6])));
  }
  return poses;
}

std::vector<Mat4> select_poses(const std::vector<Mat4>& poses, const std::vector<int>& one_based,
                               const ErrorContext& where) {
  std::vector<Mat4> out;
  for (int i : one_based) {
    if (i < 1 || i > static_cast<int>(poses.size())) {
      where.fail("configuration " + std::to_string(i) + " is out of range 1.." +
                 std::to_string(poses.size()));
    }
    out.push_back(poses[static_cast<size_t>(i - 1)]);
  }
  return out;
}

}  // namespace helix::calibration
