// Which closed-form IK fits an arm, decided from its screw axes alone (any link lengths, any
// home pose, any tool; a model imported from URDF is judged like one written by hand):
//
//   panda-like  seven revolute joints; axes 1, 2, 3 through one point (the shoulder), 1 and 2
//               perpendicular, 2 and 3 perpendicular; axes 5 and 6 intersecting (the wrist
//               point) and not parallel; axis 4 through neither point. The Panda and FR3 (axis
//               7 offset from the wrist point), and the SRS arms (iiwa-like) too: with q7
//               given, joints 1-6 are solved in closed form whatever axis 7 is.
//   ur-like     six revolute joints; axes 2, 3, 4 parallel and distinct, axis 1 not parallel
//               to them; axes 5 and 6 intersecting, axis 5 perpendicular to axes 4 and 6.
//               UR3/UR5/UR10/UR16 and their e-series.
//
// Every "through", "parallel" and "perpendicular" is within kArmFamilyTolerance (1e-9, in
// metres for distances and in cosines/sines for directions). classify_arm_family allocates
// nothing; detect_arm_family adds the text.
#pragma once

#include <cmath>
#include <string>

#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/rotation_subproblems.hpp"

namespace helix {

inline constexpr double kArmFamilyTolerance = 1e-9;

enum class ArmFamily { kGeneric, kPandaLike, kUrLike };

inline const char* to_string(ArmFamily family) {
  switch (family) {
    case ArmFamily::kGeneric: return "generic";
    case ArmFamily::kPandaLike: return "panda-like";
    case ArmFamily::kUrLike: return "ur-like";
  }
  return "unknown";
}

// What the Panda-like solver needs, at home, in the space frame.
struct PandaLikeGeometry {
  Vec3 shoulder;  // the point on axes 1, 2, 3
  Vec3 wrist;     // the point on axes 5, 6
  // Axis 3 at home is axis 1 turned by this angle about axis 2 (0 for the Panda: collinear).
  double axis3_angle_rad = 0.0;
};

// What the UR-like solver needs, at home, in the space frame.
struct UrLikeGeometry {
  Vec3 wrist;  // the point on axes 5, 6
};

struct ArmFamilyReport {
  ArmFamily family = ArmFamily::kGeneric;
  std::string detail;  // for generic: the first structural test that failed, per family
  PandaLikeGeometry panda;
  UrLikeGeometry ur;
};

namespace arm_family_detail {

template <int N>
Vec3 axis_direction(const ArmModel<N>& m, int i) {
  return m.S_space.col(i).template head<3>();
}

// The point on axis i nearest the space origin: omega x v for a unit omega.
template <int N>
Vec3 axis_point(const ArmModel<N>& m, int i) {
  return axis_direction(m, i).cross(Vec3(m.S_space.col(i).template tail<3>()));
}

template <int N>
bool all_revolute(const ArmModel<N>& m, std::string* why) {
  for (int i = 0; i < N; ++i) {
    if (m.chain.prismatic[static_cast<size_t>(i)]) {
      if (why != nullptr) *why = "joint " + std::to_string(i + 1) + " is prismatic";
      return false;
    }
  }
  return true;
}

// Axes i and j meet: not parallel and their distance within the tolerance; `point` is on axis i.
template <int N>
bool axes_intersect(const ArmModel<N>& m, int i, int j, Vec3& point, std::string* why) {
  double distance = 0.0;
  if (!subproblem::nearest_point_on_line(axis_point(m, i), axis_direction(m, i), axis_point(m, j),
                                         axis_direction(m, j), point, distance, 1e-6)) {
    if (why != nullptr) *why = "axes " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " are parallel";
    return false;
  }
  if (distance > kArmFamilyTolerance) {
    if (why != nullptr) *why = "axes " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " do not intersect (" +
          std::to_string(distance) + " m apart)";
    return false;
  }
  return true;
}

template <int N>
bool perpendicular(const ArmModel<N>& m, int i, int j, std::string* why) {
  const double c = std::abs(axis_direction(m, i).dot(axis_direction(m, j)));
  if (c > kArmFamilyTolerance) {
    if (why != nullptr) *why = "axes " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " are not perpendicular";
    return false;
  }
  return true;
}

template <int N>
bool parallel(const ArmModel<N>& m, int i, int j, std::string* why) {
  if (axis_direction(m, i).cross(axis_direction(m, j)).norm() > kArmFamilyTolerance) {
    if (why != nullptr) *why = "axes " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " are not parallel";
    return false;
  }
  return true;
}

template <int N>
bool panda_like(const ArmModel<N>& m, PandaLikeGeometry& g, std::string* why) {
  if (N != 7) {
    if (why != nullptr) *why = "not seven joints";
    return false;
  }
  if (!all_revolute(m, why)) return false;
  if (!axes_intersect(m, 0, 1, g.shoulder, why)) return false;
  if (subproblem::distance_to_line(g.shoulder, axis_point(m, 2), axis_direction(m, 2)) > kArmFamilyTolerance) {
    if (why != nullptr) *why = "axis 3 does not pass through the point of axes 1 and 2";
    return false;
  }
  if (!perpendicular(m, 0, 1, why) || !perpendicular(m, 1, 2, why)) return false;
  if (!axes_intersect(m, 4, 5, g.wrist, why)) return false;
  const Vec3 p4 = axis_point(m, 3);
  const Vec3 w4 = axis_direction(m, 3);
  if (subproblem::distance_to_line(g.shoulder, p4, w4) <= kArmFamilyTolerance ||
      subproblem::distance_to_line(g.wrist, p4, w4) <= kArmFamilyTolerance) {
    if (why != nullptr) *why = "axis 4 passes through the shoulder or the wrist point";
    return false;
  }
  g.axis3_angle_rad = subproblem::angle_about(axis_direction(m, 1), axis_direction(m, 0), axis_direction(m, 2));
  return true;
}

template <int N>
bool ur_like(const ArmModel<N>& m, UrLikeGeometry& g, std::string* why) {
  if (N != 6) {
    if (why != nullptr) *why = "not six joints";
    return false;
  }
  if (!all_revolute(m, why)) return false;
  if (!parallel(m, 1, 2, why) || !parallel(m, 1, 3, why)) return false;
  if (axis_direction(m, 0).cross(axis_direction(m, 1)).norm() < 1e-6) {
    if (why != nullptr) *why = "axis 1 is parallel to axis 2";
    return false;
  }
  for (int i : {1, 2}) {
    const Vec3 d = axis_direction(m, i);
    if (subproblem::distance_to_line(axis_point(m, i + 1), axis_point(m, i), d) <= kArmFamilyTolerance) {
      if (why != nullptr) *why = "axes " + std::to_string(i + 1) + " and " + std::to_string(i + 2) + " coincide";
      return false;
    }
  }
  if (!perpendicular(m, 3, 4, why) || !perpendicular(m, 4, 5, why)) return false;
  if (!axes_intersect(m, 4, 5, g.wrist, why)) return false;
  return true;
}

}  // namespace arm_family_detail

// The family and its geometry without the report text: allocation-free, for solvers that
// are built where nothing may allocate (helixd builds one per move_pose request).
template <int N>
ArmFamilyReport classify_arm_family(const ArmModel<N>& model, std::string* why = nullptr) {
  ArmFamilyReport report;
  if constexpr (N == 7) {
    if (arm_family_detail::panda_like(model, report.panda, why)) report.family = ArmFamily::kPandaLike;
  } else if constexpr (N == 6) {
    if (arm_family_detail::ur_like(model, report.ur, why)) report.family = ArmFamily::kUrLike;
  }
  return report;
}

// The same with a one-line description (what `helix model show` prints): set-up code.
template <int N>
ArmFamilyReport detect_arm_family(const ArmModel<N>& model) {
  std::string why;
  ArmFamilyReport report = classify_arm_family(model, &why);
  if (report.family == ArmFamily::kPandaLike) {
    report.detail = "spherical shoulder (axes 1-3), axes 5 and 6 intersecting";
  } else if (report.family == ArmFamily::kUrLike) {
    report.detail = "axes 2, 3, 4 parallel, axes 5 and 6 intersecting";
  } else if (N == 7) {
    report.detail = "not panda-like: " + why;
  } else if (N == 6) {
    report.detail = "not ur-like: " + why;
  } else {
    report.detail = "no closed form for " + std::to_string(N) + " joints";
  }
  return report;
}

}  // namespace helix
