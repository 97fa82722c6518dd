#include "helix/calibration/pivot.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace helix::calibration {
namespace {

// Relative size of the smallest singular value of the stacked [R_k -I] below which the tip and
// post are not determined (all rotations about one axis leave a line of solutions).
constexpr double kRankRatio = 1e-9;

}  // namespace

PivotResult pivot_calibration(const std::vector<Mat4>& frames, const ErrorContext& where) {
  if (frames.size() < 2) {
    where.fail("pivot calibration needs at least 2 frames, got " + std::to_string(frames.size()));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(frames.size());
  Eigen::MatrixXd A(3 * n, 6);
  Eigen::VectorXd rhs(3 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Mat4& F = frames[static_cast<size_t>(k)];
    if (!is_rigid_transform(F)) where.fail("frame " + std::to_string(k + 1) + " is not a rigid transform");
    A.block<3, 3>(3 * k, 0) = F.topLeftCorner<3, 3>();
    A.block<3, 3>(3 * k, 3) = -Mat3::Identity();
    rhs.segment<3>(3 * k) = -F.topRightCorner<3, 1>();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s(5) <= kRankRatio * s(0)) {
    where.fail(
        "the pivot rotations do not determine the tip: they need at least two different rotation axes");
  }
  const Eigen::VectorXd x = svd.solve(rhs);
  PivotResult out{x.head<3>(), x.tail<3>(), 0.0};
  // stableNorm: large positions (1e155) would overflow a sum of squares.
  out.rms_residual = (A * x - rhs).stableNorm() / std::sqrt(static_cast<double>(n));
  if (!x.allFinite() || !std::isfinite(out.rms_residual)) {
    where.fail("the pivot solution is not finite (positions too large to compute with)");
  }
  return out;
}

PivotResult pivot_from_markers(const std::vector<Points>& frames, RegistrationMethod method,
                               const ErrorContext& where) {
  if (frames.empty()) where.fail("no pivot frames");
  const Points g = frames.front().colwise() - frames.front().rowwise().mean();
  std::vector<Mat4> poses;
  poses.reserve(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    ErrorContext frame_where = where;
    frame_where.field = "frame " + std::to_string(k + 1) + " " + where.field;
    poses.push_back(register_points(g, frames[k], method, frame_where).F);
  }
  return pivot_calibration(poses, where);
}

}  // namespace helix::calibration
