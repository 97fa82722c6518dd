// The small geometric problems on one revolute axis that the closed-form IK solvers are made of
// (Paden-Kahan subproblems, R. M. Murray, Z. Li, S. S. Sastry, "A Mathematical Introduction to
// Robotic Manipulation", 1994, section 3.2), written so that no step loses digits it does not
// have to: a square root of a difference is taken of a product of two sums instead (a cosine
// near +-1 becomes an angle through atan2 of two half-angle terms), and angles come from atan2
// of a sine and a cosine that are both computed, never from acos alone.
//
// Real-time safe: fixed-size Eigen only, no allocation, no throw.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "helix/kinematics/lie_group.hpp"

namespace helix::subproblem {

inline constexpr double kPi = std::numbers::pi;

// x wrapped into (-pi, pi].
inline double wrap_angle(double x) {
  if (x > -kPi && x <= kPi) return x;
  x = std::remainder(x, 2.0 * kPi);
  return x <= -kPi ? x + 2.0 * kPi : x;
}

// Rot(w, angle) from its cosine and sine (w a unit vector): Rodrigues' formula.
inline Mat3 rotation_about(const Vec3& w, double c, double s) {
  const Mat3 W = skew(w);
  return Mat3::Identity() + s * W + (1.0 - c) * (W * W);
}

inline Mat3 rotation_about(const Vec3& w, double angle) {
  return rotation_about(w, std::cos(angle), std::sin(angle));
}

// The angle about the unit axis w that turns p's part perpendicular to w onto the direction of
// q's (subproblem 1). Meaningful when both perpendicular parts are non-zero; callers check.
// The parts are projected first: p.q - (w.p)(w.q) would cancel to a relative error of
// eps / sin^2 when p and q lie almost along w, the projections only to eps / sin.
inline double angle_about(const Vec3& w, const Vec3& p, const Vec3& q) {
  const Vec3 p_perp = p - w * w.dot(p);
  const Vec3 q_perp = q - w * w.dot(q);
  return std::atan2(w.dot(p_perp.cross(q_perp)), p_perp.dot(q_perp));
}

// angle_about with the rotation itself: the cosine and sine come from the same two numbers as
// the angle, so no further trigonometry is needed to build Rot(w, angle).
struct AngleAbout {
  double angle = 0.0;
  double c = 1.0;
  double s = 0.0;
};

inline AngleAbout angle_about_with_cs(const Vec3& w, const Vec3& p, const Vec3& q) {
  const Vec3 p_perp = p - w * w.dot(p);
  const Vec3 q_perp = q - w * w.dot(q);
  const double y = w.dot(p_perp.cross(q_perp));
  const double x = p_perp.dot(q_perp);
  const double r = std::sqrt(x * x + y * y);
  AngleAbout out;
  out.angle = std::atan2(y, x);
  if (r > 0.0) {
    out.c = x / r;
    out.s = y / r;
  }
  return out;
}

// Solutions t of a cos t + b sin t = c, as t = atan2(b, a) -+ d with d in [0, pi].
// The half-width d = atan2(sqrt((r - c)(r + c)), c), r = hypot(a, b): the product keeps the
// digits a difference of squares would lose near a double root. `real` is false when
// |c| > r (1 + slack); within the slack the double root is returned.
struct CosineRoots {
  double center = 0.0;
  double half_width = 0.0;
  bool real = false;
};

inline CosineRoots solve_cosine(double a, double b, double c, double slack = 1e-12) {
  CosineRoots roots;
  const double r = std::hypot(a, b);
  if (!(r > 0.0)) return roots;  // no dependence on t: not a subproblem the callers pose
  const double gap = (r - c) * (r + c);
  if (gap < -slack * r * r) return roots;
  roots.center = std::atan2(b, a);
  roots.half_width = std::atan2(std::sqrt(std::max(gap, 0.0)), c);
  roots.real = true;
  return roots;
}

// Orthonormal frame [x, y', x cross y'] with y' the part of y perpendicular to the unit vector
// x, normalised. Returns false when that part is shorter than min_norm (x and y parallel).
inline bool frame_from(const Vec3& x, const Vec3& y, Mat3& F, double min_norm = 1e-12) {
  Vec3 y_perp = y - x * x.dot(y);
  const double n = y_perp.norm();
  if (!(n > min_norm)) return false;
  y_perp /= n;
  F.col(0) = x;
  F.col(1) = y_perp;
  F.col(2) = x.cross(y_perp);
  return true;
}

// The point of line (p1, d1) nearest to line (p2, d2) (unit directions), and their distance.
// Returns false for parallel lines (|d1 x d2| below parallel_tolerance).
inline bool nearest_point_on_line(const Vec3& p1, const Vec3& d1, const Vec3& p2, const Vec3& d2,
                                  Vec3& nearest, double& distance, double parallel_tolerance = 1e-9) {
  const Vec3 n = d1.cross(d2);
  const double n2 = n.squaredNorm();
  if (!(n2 > parallel_tolerance * parallel_tolerance)) return false;
  const Vec3 r = p2 - p1;
  const double t1 = r.cross(d2).dot(n) / n2;
  nearest = p1 + t1 * d1;
  distance = std::abs(r.dot(n)) / std::sqrt(n2);
  return true;
}

// Distance from point x to the line through p with unit direction d.
inline double distance_to_line(const Vec3& x, const Vec3& p, const Vec3& d) {
  return (x - p).cross(d).norm();
}

}  // namespace helix::subproblem
