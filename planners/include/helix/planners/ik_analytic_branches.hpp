// What the closed-form IK solvers return: a fixed set of branches, each with its status and,
// when it has one, a configuration that forward kinematics has checked against the target.
//
// A branch is one choice of sign at each square root of the solver (three binary choices, so
// eight branches); its index keeps its meaning as the target moves, away from the sets where
// two branches meet. A joint that can turn a full circle or more has several values for one
// branch: the one inside the limits nearest a hint (the seed) is returned.
//
// Real-time safe: fixed-size storage, no allocation, no throw.
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/planners/ik_solver_base.hpp"
#include "helix/planners/rotation_subproblems.hpp"

namespace helix {

// Every returned branch reproduces the target to this (position in m, rotation angle in rad).
inline constexpr double kAnalyticVerifyTolerance = 1e-10;

enum class BranchStatus {
  kOk,             // verified by FK, inside the joint limits
  kOutsideLimits,  // verified by FK, but some joint has no value inside its limits
  kUnreachable,    // no real root on this branch: no configuration of it reaches the pose
  kSingular,       // the branch is a continuum here (a degenerate frame); no isolated solution
  kFkMismatch,     // a root was computed but FK misses the target by more than 1e-10
};

inline const char* to_string(BranchStatus status) {
  switch (status) {
    case BranchStatus::kOk: return "ok";
    case BranchStatus::kOutsideLimits: return "outside_limits";
    case BranchStatus::kUnreachable: return "unreachable";
    case BranchStatus::kSingular: return "singular";
    case BranchStatus::kFkMismatch: return "fk_mismatch";
  }
  return "unknown";
}

template <int N>
struct AnalyticBranch {
  BranchStatus status = BranchStatus::kUnreachable;
  JointVector<N> q = JointVector<N>::Constant(std::numeric_limits<double>::quiet_NaN());
  double position_error_m = std::numeric_limits<double>::quiet_NaN();
  double orientation_error_rad = std::numeric_limits<double>::quiet_NaN();
};

template <int N>
struct AnalyticBranchSet {
  static constexpr int kBranches = 8;
  std::array<AnalyticBranch<N>, kBranches> branch{};
  bool valid_input = true;  // false: NaN/Inf or non-rigid target; every branch unreachable

  int count(BranchStatus status) const {
    int n = 0;
    for (const auto& b : branch) n += b.status == status ? 1 : 0;
    return n;
  }
};

// Raw roots before the limits and the FK check: joint values in (-pi, pi] (or the given free
// value), `real` false for a branch without a root, `singular` for a degenerate one.
template <int N>
struct RawBranches {
  std::array<JointVector<N>, 8> q;
  std::array<bool, 8> real{};
  std::array<bool, 8> singular{};
};

// Moves each joint of q by whole turns to the value inside [q_min, q_max] nearest hint(i).
// Returns false when some joint has no such value (q then holds the nearest-turn value anyway).
template <int N>
bool into_limits_near(const ArmModel<N>& model, const JointVector<N>& hint, JointVector<N>& q) {
  constexpr double kTurn = 2.0 * subproblem::kPi;
  bool inside = true;
  for (int i = 0; i < N; ++i) {
    const double lo = model.q_min_rad(i);
    const double hi = model.q_max_rad(i);
    const double h = std::isfinite(hint(i)) ? std::clamp(hint(i), lo, hi) : 0.5 * (lo + hi);
    double x = q(i) + kTurn * std::round((h - q(i)) / kTurn);
    if (x < lo) x += kTurn;
    if (x > hi) x -= kTurn;
    if (x < lo || x > hi) {
      inside = false;
    } else if (x + kTurn <= hi && std::abs(x + kTurn - h) < std::abs(x - h)) {
      x += kTurn;
    } else if (x - kTurn >= lo && std::abs(x - kTurn - h) < std::abs(x - h)) {
      x -= kTurn;
    }
    q(i) = x;
  }
  return inside;
}

// Fills one branch from a raw root: limits, then the FK check.
template <int N>
void finish_branch(const ArmModel<N>& model, const Mat4& T_sd, const JointVector<N>& hint, bool real,
                   bool singular, const JointVector<N>& q_raw, AnalyticBranch<N>& out) {
  out = AnalyticBranch<N>{};
  if (singular) {
    out.status = BranchStatus::kSingular;
    return;
  }
  if (!real) return;
  JointVector<N> q = q_raw;
  const bool inside = into_limits_near(model, hint, q);
  pose_errors(fk(model, q), T_sd, out.position_error_m, out.orientation_error_rad);
  if (!(out.position_error_m <= kAnalyticVerifyTolerance && out.orientation_error_rad <= kAnalyticVerifyTolerance)) {
    out.status = BranchStatus::kFkMismatch;
    return;
  }
  out.q = q;
  out.status = inside ? BranchStatus::kOk : BranchStatus::kOutsideLimits;
}

// The result of a nearest-to-seed search.
template <int N>
struct AnalyticSolution {
  bool found = false;     // q is verified by FK and inside the limits
  bool reachable = false; // some branch had a root (inside the limits or not)
  int branch = -1;
  double free_joint_rad = 0.0;  // q7 for the Panda-like solver; unused for six joints
  int branch_sets = 0;          // how many free-joint values were evaluated
  JointVector<N> q = JointVector<N>::Zero();
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

}  // namespace helix
