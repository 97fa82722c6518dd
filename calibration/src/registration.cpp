#include "helix/calibration/registration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace helix::calibration {
namespace {

// A point set whose second singular value (of the centred coordinates) is below this fraction
// of its first is treated as collinear: the rotation about that line is then undetermined.
constexpr double kCollinearRatio = 1e-9;
// Absolute spread (mm or m, whatever the data uses) below which all points coincide.
constexpr double kCoincidentSpread = 1e-12;
// Centred coordinates beyond this magnitude are scaled by a power of two before the products of
// H and M_i (which square them: 1e155 would overflow to inf and the SVD return a zero
// "rotation"). A power of two scales exactly, so the rotation is the one of the unscaled data.
// (Spreads below kCoincidentSpread are refused, so tiny sets need no scaling.)
constexpr double kLargestUnscaled = 1e100;
// A result whose rotation is further than this from orthonormal with det +1 is not a frame.
constexpr double kRigidTolerance = 1e-9;

void check_spread(const Points& P, const char* which, const ErrorContext& where) {
  const Points centred = P.colwise() - P.rowwise().mean();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Points>(centred).singularValues();
  if (s(0) <= kCoincidentSpread) where.fail(std::string("the ") + which + " points all coincide");
  if (s(1) <= kCollinearRatio * s(0)) {
    where.fail(std::string("the ") + which +
               " points are collinear: the rotation about their line is undetermined");
  }
}

Mat3 rotation_svd(const Mat3& H) {
  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 V = svd.matrixV();
  const Mat3& U = svd.matrixU();
  // A reflection fits better than any rotation when the data is planar or very noisy: flip
  // the axis of the smallest singular value to get the best proper rotation (Arun, Umeyama).
  if ((V * U.transpose()).determinant() < 0.0) V.col(2) = -V.col(2);
  return V * U.transpose();
}

Mat3 rotation_quaternion(const Points& a, const Points& b) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const Vec3 d = b.col(i) - a.col(i);
    const Vec3 s = b.col(i) + a.col(i);
    Eigen::Matrix4d Mi;
    Mi(0, 0) = 0.0;
    Mi.block<1, 3>(0, 1) = d.transpose();
    Mi.block<3, 1>(1, 0) = d;
    Mi.block<3, 3>(1, 1) = skew(s);
    M.noalias() += Mi.transpose() * Mi;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
  return rotation_from_quaternion(eig.eigenvectors().col(0));  // eigenvalues ascending
}

Mat3 rotation_g_matrix(const Mat3& H) {
  const double trace = H.trace();
  const Vec3 delta(H(1, 2) - H(2, 1), H(2, 0) - H(0, 2), H(0, 1) - H(1, 0));
  Eigen::Matrix4d G;
  G(0, 0) = trace;
  G.block<1, 3>(0, 1) = delta.transpose();
  G.block<3, 1>(1, 0) = delta;
  G.block<3, 3>(1, 1) = H + H.transpose() - trace * Mat3::Identity();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(G);
  return rotation_from_quaternion(eig.eigenvectors().col(3));
}

}  // namespace

RegistrationMethod parse_registration_method(const std::string& name, const ErrorContext& where) {
  if (name == "svd") return RegistrationMethod::kSvd;
  if (name == "quaternion") return RegistrationMethod::kQuaternion;
  if (name == "eigen") return RegistrationMethod::kEigen;
  where.fail("unknown registration method '" + name + "' (expected svd, quaternion or eigen)");
}

const char* to_string(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::kSvd:
      return "svd";
    case RegistrationMethod::kQuaternion:
      return "quaternion";
    case RegistrationMethod::kEigen:
      return "eigen";
  }
  return "?";
}

void check_registration_input(const Points& from, const Points& to, const ErrorContext& where) {
  if (from.cols() != to.cols()) {
    where.fail("mismatched point counts: " + std::to_string(from.cols()) + " source points, " +
               std::to_string(to.cols()) + " target points");
  }
  if (from.cols() < 3) {
    where.fail("fewer than 3 points (got " + std::to_string(from.cols()) +
               "): a rigid frame needs 3 non-collinear points");
  }
  if (!from.allFinite() || !to.allFinite()) where.fail("a coordinate is NaN or infinite");
  if (!from.rowwise().mean().allFinite() || !to.rowwise().mean().allFinite()) {
    where.fail("coordinates too large to compute with: their mean overflows");
  }
  check_spread(from, "source", where);
  check_spread(to, "target", where);
}

Registration register_points(const Points& from, const Points& to, RegistrationMethod method,
                             const ErrorContext& where) {
  check_registration_input(from, to, where);
  const Vec3 from_mean = from.rowwise().mean();
  const Vec3 to_mean = to.rowwise().mean();
  Points a = from.colwise() - from_mean;
  Points b = to.colwise() - to_mean;
  const double largest = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  double scale = 1.0;
  if (std::isfinite(largest) && largest > kLargestUnscaled) {
    int exponent = 0;
    std::frexp(largest, &exponent);  // largest = m 2^exponent, m in [0.5, 1)
    scale = std::ldexp(1.0, exponent - 1);  // scaled into [1, 2); 2^1023 at most, finite
    a /= scale;
    b /= scale;
  }
  const Mat3 H = a * b.transpose();

  Mat3 R;
  switch (method) {
    case RegistrationMethod::kSvd:
      R = rotation_svd(H);
      break;
    case RegistrationMethod::kQuaternion:
      R = rotation_quaternion(a, b);
      break;
    case RegistrationMethod::kEigen:
      R = rotation_g_matrix(H);
      break;
  }
  Registration out{make_transform(R, to_mean - R * from_mean), 0.0};
  // R from + p - to = R a - b for the centred sets; in the scaled units, so it cannot overflow.
  const Points residual = R * a - b;
  out.rms_residual = scale * std::sqrt(residual.colwise().squaredNorm().mean());
  // The last line of defence against data no scaling can save (coordinates near the largest
  // double overflow in the means): never print a NaN or non-rigid frame as a result.
  if (!is_rigid_transform(out.F, kRigidTolerance) || !std::isfinite(out.rms_residual)) {
    char largest_text[32];
    std::snprintf(largest_text, sizeof largest_text, "%.3g",
                  std::max(from.cwiseAbs().maxCoeff(), to.cwiseAbs().maxCoeff()));
    where.fail(std::string("the registration is not a finite rigid transform: coordinates up to ") +
               largest_text + " too large to compute with");
  }
  return out;
}

Mat3 rotation_from_quaternion(const Eigen::Vector4d& q_wxyz) {
  return Eigen::Quaterniond(q_wxyz(0), q_wxyz(1), q_wxyz(2), q_wxyz(3)).normalized().toRotationMatrix();
}

Eigen::Vector4d quaternion_from_rotation(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  Eigen::Vector4d out(q.w(), q.x(), q.y(), q.z());
  out.normalize();
  return out(0) < 0.0 ? Eigen::Vector4d(-out) : out;
}

}  // namespace helix::calibration
