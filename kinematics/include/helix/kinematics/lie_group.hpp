// so(3)/SO(3) and se(3)/SE(3): the only copy of this math in helix.
//
// Twists are ordered [omega; v] (Modern Robotics order, as in the seed document). KDL and
// Pinocchio use [v; omega]: convert at their boundary, never here.
//
// Every function here is real-time safe: fixed-size Eigen types only, no allocation, no I/O.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <Eigen/LU>        // determinant
#include <algorithm>
#include <cmath>
#include <numbers>

namespace helix {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Twist = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Below this rotation angle the closed forms divide by ~0, so Taylor series take over.
inline constexpr double kSmallAngle = 1e-4;
// Within this distance of pi, log3 reads the axis from the symmetric part of R instead of
// the vanishing skew part (R - R^T) / (2 sin theta).
inline constexpr double kNearPiAngle = 1e-2;

inline Mat3 skew(const Vec3& w) {
  Mat3 W;
  W << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return W;
}

inline Vec3 unskew(const Mat3& W) { return Vec3(W(2, 1), W(0, 2), W(1, 0)); }

// Rodrigues' coefficients A = sin(t)/t, B = (1 - cos t)/t^2, C = (t - sin t)/t^3.
// C (and log6's coefficient below) cancel catastrophically up to t ~ 0.1, so they switch to
// their Taylor series there; A and B are exact in closed form once t is not tiny.
struct RodriguesCoefficients {
  double a;
  double b;
  double c;
};

inline constexpr double kSeriesAngle = 0.1;

inline RodriguesCoefficients rodrigues_coefficients(double theta) {
  const double t2 = theta * theta;
  RodriguesCoefficients k{};
  if (theta < kSmallAngle) {
    k.a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
    k.b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
  } else {
    const double half_sin = std::sin(0.5 * theta);
    k.a = std::sin(theta) / theta;
    k.b = 2.0 * half_sin * half_sin / t2;  // 1 - cos t = 2 sin^2(t/2): no cancellation
  }
  if (theta < kSeriesAngle) {
    k.c = 1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0)));
  } else {
    k.c = (theta - std::sin(theta)) / (t2 * theta);
  }
  return k;
}

// exp: so(3) -> SO(3) for the exponential coordinates omega_theta = omega * theta.
inline Mat3 exp3(const Vec3& omega_theta) {
  const double theta = omega_theta.norm();
  const RodriguesCoefficients k = rodrigues_coefficients(theta);
  const Mat3 W = skew(omega_theta);
  return Mat3::Identity() + k.a * W + k.b * W * W;
}

// log: SO(3) -> so(3), returning omega * theta with theta in [0, pi].
inline Vec3 log3(const Mat3& R) {
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const Vec3 two_sin_axis = unskew(R - R.transpose());  // = 2 sin(theta) * omega
  const double sin_theta = 0.5 * two_sin_axis.norm();
  const double theta = std::atan2(sin_theta, cos_theta);

  if (theta < kSmallAngle) {
    // theta / (2 sin theta) = 1/2 (1 + theta^2/6 + 7 theta^4/360)
    const double t2 = theta * theta;
    return 0.5 * (1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0) * two_sin_axis;
  }
  if (theta > std::numbers::pi - kNearPiAngle) {
    // (R + R^T)/2 - cos(theta) I = (1 - cos theta) omega omega^T: take the best-conditioned column.
    const Mat3 B = 0.5 * (R + R.transpose()) - cos_theta * Mat3::Identity();
    Eigen::Index k = 0;
    B.diagonal().maxCoeff(&k);
    Vec3 axis = B.col(k) / std::sqrt(std::max(B(k, k), 0.0) * (1.0 - cos_theta));
    axis.normalize();
    // The symmetric part fixes the axis only up to sign; the skew part (tiny but exact in
    // sign) picks it, except at exactly pi where both signs are the same rotation.
    if (axis.dot(two_sin_axis) < 0.0) axis = -axis;
    return theta * axis;
  }
  return theta / (2.0 * sin_theta) * two_sin_axis;
}

// Homogeneous transform helpers. T is a 4x4 rigid transform [R p; 0 1].
inline Mat4 make_transform(const Mat3& R, const Vec3& p) {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

inline Mat4 inverse_transform(const Mat4& T) {
  const Mat3 Rt = T.topLeftCorner<3, 3>().transpose();
  return make_transform(Rt, -Rt * T.topRightCorner<3, 1>());
}

// Composes two rigid transforms using only their 3x4 parts (a 4x4 product would waste work on
// the constant last row).
inline Mat4 compose(const Mat4& A, const Mat4& B) {
  Mat4 T;
  T.topLeftCorner<3, 3>().noalias() = A.topLeftCorner<3, 3>() * B.topLeftCorner<3, 3>();
  T.topRightCorner<3, 1>().noalias() = A.topLeftCorner<3, 3>() * B.topRightCorner<3, 1>();
  T.topRightCorner<3, 1>() += A.topRightCorner<3, 1>();
  T.row(3) << 0.0, 0.0, 0.0, 1.0;
  return T;
}

// exp: se(3) -> SE(3) for the exponential coordinates S * theta = [omega; v] * theta
// (any twist: unit omega for revolute joints, omega = 0 for prismatic ones).
inline Mat4 exp6(const Twist& twist_theta) {
  const Vec3 w = twist_theta.head<3>();
  const Vec3 v = twist_theta.tail<3>();
  const double theta = w.norm();
  const RodriguesCoefficients k = rodrigues_coefficients(theta);
  const Mat3 W = skew(w);
  const Mat3 W2 = W * W;
  const Mat3 R = Mat3::Identity() + k.a * W + k.b * W2;
  const Mat3 V = Mat3::Identity() + k.b * W + k.c * W2;
  return make_transform(R, V * v);
}

// log: SE(3) -> se(3), returning the twist S * theta with the rotation angle in [0, pi].
inline Twist log6(const Mat4& T) {
  const Vec3 w = log3(T.topLeftCorner<3, 3>());
  const double theta = w.norm();
  const Mat3 W = skew(w);
  // V^-1 = I - W/2 + d W^2 with d = 1/theta^2 - cot(theta/2) / (2 theta).
  double d = 0.0;
  if (theta < kSeriesAngle) {
    const double t2 = theta * theta;
    d = 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 * (1.0 / 1209600.0 + t2 / 47900160.0)));
  } else {
    const double half = 0.5 * theta;
    d = 1.0 / (theta * theta) - std::cos(half) / (2.0 * theta * std::sin(half));
  }
  const Mat3 V_inv = Mat3::Identity() - 0.5 * W + d * W * W;
  Twist out;
  out.head<3>() = w;
  out.tail<3>().noalias() = V_inv * T.topRightCorner<3, 1>();
  return out;
}

// Ad_T = [R 0; [p]R R] for twists ordered [omega; v].
inline Mat6 adjoint(const Mat4& T) {
  const Mat3 R = T.topLeftCorner<3, 3>();
  const Vec3 p = T.topRightCorner<3, 1>();
  Mat6 Ad = Mat6::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.bottomRightCorner<3, 3>() = R;
  Ad.bottomLeftCorner<3, 3>().noalias() = skew(p) * R;
  return Ad;
}

// Ad_T * twist without forming the 6x6 matrix: the form the Jacobians use.
inline Twist adjoint_apply(const Mat3& R, const Vec3& p, const Twist& twist) {
  Twist out;
  const Vec3 w = R * twist.head<3>();
  out.head<3>() = w;
  out.tail<3>() = p.cross(w) + R * twist.tail<3>();
  return out;
}

inline Twist adjoint_apply(const Mat4& T, const Twist& twist) {
  return adjoint_apply(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>(), twist);
}

// Rotation angle of R in [0, pi], robust at both ends.
inline double rotation_angle(const Mat3& R) { return log3(R).norm(); }

// True when T is a rigid transform to the given tolerance: finite, orthonormal R with det +1,
// last row [0 0 0 1]. Used to validate targets that arrive from outside.
inline bool is_rigid_transform(const Mat4& T, double tolerance = 1e-6) {
  if (!T.allFinite()) return false;
  const Mat3 R = T.topLeftCorner<3, 3>();
  if (!(R.transpose() * R - Mat3::Identity()).isZero(tolerance)) return false;
  if (std::abs(R.determinant() - 1.0) > tolerance) return false;
  return (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= tolerance;
}

}  // namespace helix
