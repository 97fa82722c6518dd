// The straight line of the tool from pose T0 to pose T1: the origin on the segment p0 -> p1,
// the orientation on the geodesic R(s) = R0 exp(s log(R0^T R1)), both on one path parameter
// s in [0, 1]. s(t) is the time-optimal jerk-limited rest-to-rest motion of one axis
// (jerk_limited_profile.hpp) from 0 to 1 under the tighter of the translation limits divided
// by the length and the rotation limits divided by the angle: a tool moving at s_dot has
// speed s_dot * length and angular speed s_dot * angle, and likewise for the derivatives,
// so each Cartesian limit holds exactly when its share of s's limit does.
//
// The speed scale k in (0, 1] stretches time: s's velocity, acceleration and jerk limits are
// multiplied by k, k^2 and k^3, so the motion has the same shape and lasts 1 / k as long.
//
//   LinearPath path;
//   if (path.plan(T0, T1, CartesianLimits::franka(), 0.5) == LinearPathStatus::kOk) {
//     const PathSample x = path.s_at(t);          // s, s_dot, s_ddot, s_dddot
//     const Mat4 T = path.pose_at(x.s);
//     const PathDeviation e = path.deviation(T_measured, x.s);
//   }
//
// Allocation-free and exception-free throughout; statuses for bad input.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "helix/kinematics/lie_group.hpp"
#include "helix/planners/jerk_limited_profile.hpp"

namespace helix {

// Cartesian limits of the tool: translation (m/s, m/s^2, m/s^3) and rotation (rad/s, ...).
struct CartesianLimits {
  double v_m_s = 0.0;
  double a_m_s2 = 0.0;
  double j_m_s3 = 0.0;
  double w_rad_s = 0.0;
  double dw_rad_s2 = 0.0;
  double ddw_rad_s3 = 0.0;

  // Franka Emika's published Cartesian limits of the Panda (the FR3 documents the same).
  static CartesianLimits franka() { return {1.7, 13.0, 6500.0, 2.5, 25.0, 12500.0}; }
};

enum class LinearPathStatus : std::uint8_t {
  kOk,
  kNonFiniteInput,    // a NaN or infinity in a pose, the limits or the speed scale
  kNotRigid,          // a pose that is not a rigid transform
  kInvalidLimits,     // a limit not positive
  kInvalidSpeedScale, // outside (0, 1]
  kNoProfile,         // no profile found: a numerical failure (never expected)
};

inline const char* to_string(LinearPathStatus status) {
  switch (status) {
    case LinearPathStatus::kOk: return "ok";
    case LinearPathStatus::kNonFiniteInput: return "non_finite_input";
    case LinearPathStatus::kNotRigid: return "not_rigid";
    case LinearPathStatus::kInvalidLimits: return "invalid_limits";
    case LinearPathStatus::kInvalidSpeedScale: return "invalid_speed_scale";
    case LinearPathStatus::kNoProfile: return "no_profile";
  }
  return "unknown";
}

struct PathSample {
  double s = 0.0;
  double s_dot = 0.0;    // 1/s
  double s_ddot = 0.0;   // 1/s^2
  double s_dddot = 0.0;  // 1/s^3
};

// How far a pose is from the path.
struct PathDeviation {
  double line_m = 0.0;       // the origin's distance from the segment p0 -> p1
  double position_m = 0.0;   // the origin's distance from the path's point at s
  double rotation_rad = 0.0; // the angle between the orientation and the geodesic's at s
};

class LinearPath {
 public:
  LinearPathStatus plan(const Mat4& T0, const Mat4& T1, const CartesianLimits& limits, double speed_scale = 1.0) {
    count_ = 0;
    duration_ = 0.0;
    if (!T0.allFinite() || !T1.allFinite() || !std::isfinite(speed_scale) ||
        !std::isfinite(limits.v_m_s + limits.a_m_s2 + limits.j_m_s3 + limits.w_rad_s + limits.dw_rad_s2 +
                       limits.ddw_rad_s3)) {
      return status_ = LinearPathStatus::kNonFiniteInput;
    }
    if (!is_rigid_transform(T0) || !is_rigid_transform(T1)) return status_ = LinearPathStatus::kNotRigid;
    if (!(limits.v_m_s > 0.0 && limits.a_m_s2 > 0.0 && limits.j_m_s3 > 0.0 && limits.w_rad_s > 0.0 &&
          limits.dw_rad_s2 > 0.0 && limits.ddw_rad_s3 > 0.0)) {
      return status_ = LinearPathStatus::kInvalidLimits;
    }
    if (!(speed_scale > 0.0 && speed_scale <= 1.0)) return status_ = LinearPathStatus::kInvalidSpeedScale;
    R0_ = T0.topLeftCorner<3, 3>();
    p0_ = T0.topRightCorner<3, 1>();
    p1_ = T1.topRightCorner<3, 1>();
    omega_ = log3(R0_.transpose() * T1.topLeftCorner<3, 3>());
    length_ = (p1_ - p0_).norm();
    angle_ = omega_.norm();

    // s's limits: the tighter of each translation limit over the length and each rotation
    // limit over the angle (a term of zero extent does not bind).
    const auto tighter = [&](double translation, double rotation) {
      double x = std::numeric_limits<double>::infinity();
      if (length_ > 0.0) x = std::min(x, translation / length_);
      if (angle_ > 0.0) x = std::min(x, rotation / angle_);
      return x;
    };
    const double k = speed_scale;
    limits_s_ = {k * tighter(limits.v_m_s, limits.w_rad_s), k * k * tighter(limits.a_m_s2, limits.dw_rad_s2),
                 k * k * k * tighter(limits.j_m_s3, limits.ddw_rad_s3)};
    if (!(length_ > 0.0) && !(angle_ > 0.0)) return status_ = LinearPathStatus::kOk;  // already there
    duration_ = otg::rest_to_rest_duration(1.0, limits_s_);
    if (!std::isfinite(duration_) || !(duration_ > 0.0) ||
        !otg::profile_of_duration({0.0, 0.0, 0.0}, 1.0, 0.0, duration_, limits_s_, 0.0, segments_.data(), count_)) {
      count_ = 0;
      duration_ = 0.0;
      return status_ = LinearPathStatus::kNoProfile;
    }
    return status_ = LinearPathStatus::kOk;
  }

  LinearPathStatus status() const { return status_; }
  double duration() const { return duration_; }
  double length_m() const { return length_; }
  double angle_rad() const { return angle_; }

  // s and its derivatives at t: 0 before the start (and after a refused plan), 1 (at rest)
  // from duration() on.
  PathSample s_at(double t) const {
    if (status_ != LinearPathStatus::kOk || !(t > 0.0)) return {0.0, 0.0, 0.0, 0.0};
    if (count_ == 0 || t >= duration_) return {1.0, 0.0, 0.0, 0.0};
    const otg::AxisSample x = otg::sample_segments(segments_.data(), count_, t);
    return {x.state.p, x.state.v, x.state.a, x.jerk};
  }

  // The pose at path parameter s (clamped to [0, 1]).
  Mat4 pose_at(double s) const {
    s = std::clamp(s, 0.0, 1.0);
    return make_transform(R0_ * exp3(s * omega_), p0_ + s * (p1_ - p0_));
  }

  PathDeviation deviation(const Mat4& T_actual, double s) const {
    s = std::clamp(s, 0.0, 1.0);
    const Vec3 p = T_actual.topRightCorner<3, 1>();
    const Vec3 d = p1_ - p0_;
    const double L2 = d.squaredNorm();
    const double along = L2 > 0.0 ? std::clamp((p - p0_).dot(d) / L2, 0.0, 1.0) : 0.0;
    PathDeviation e;
    e.line_m = (p - (p0_ + along * d)).norm();
    e.position_m = (p - (p0_ + s * d)).norm();
    const Mat3 R_path = R0_ * exp3(s * omega_);
    e.rotation_rad = rotation_angle(R_path.transpose() * T_actual.topLeftCorner<3, 3>());
    return e;
  }

 private:
  LinearPathStatus status_ = LinearPathStatus::kNoProfile;
  Mat3 R0_ = Mat3::Identity();
  Vec3 p0_ = Vec3::Zero();
  Vec3 p1_ = Vec3::Zero();
  Vec3 omega_ = Vec3::Zero();  // log(R0^T R1)
  double length_ = 0.0;
  double angle_ = 0.0;
  double duration_ = 0.0;
  otg::AxisLimits limits_s_{};
  std::array<otg::JerkSegment, otg::kBlendSegments> segments_{};
  int count_ = 0;
};

}  // namespace helix
