// The search over a free joint (q7 of a seven-joint arm) for the closed-form solution nearest a
// seed: a coarse grid over the joint's range (denser while nothing is inside the limits), every
// branch at each sample, then on the closest branches a local grid and a golden-section
// refinement of the free joint. A sampled search: the nearest point of a feasible interval
// narrower than the grid can be missed. Shared by the closed-form
// solvers; `Solver` provides raw_branches(T_sd, free_value, hint, raw, mask, prune).
//
// Real-time safe: no allocation, no throw.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "helix/planners/ik_analytic_branches.hpp"

namespace helix {

struct AnalyticSearchOptions {
  int free_joint_samples = 12;  // coarse grid over the free joint's range (plus the seed's value)
  int densify = 2;              // times the grid is made 4x denser while nothing is found
  int seed_neighbourhood = 5;   // pairs of samples around the seed's value (1/256 .. 1/16 range)
  int refine_branches = 2;      // branches refined around their closest sample
  int refine_iterations = 16;   // golden-section steps of each refinement
  bool same_branch_as_seed = false;  // only the branch the seed is on (continuous motion)
  // Take the first q7 (the seed's, then outward) at which some branch is inside the limits,
  // its branch nearest the seed, without refinement: what best uses, a few branch sets.
  bool stop_at_first = false;
};

namespace analytic_detail {

template <int N>
struct Candidate {
  double distance2 = std::numeric_limits<double>::infinity();
  double free_value = 0.0;
  int branch = -1;
  JointVector<N> q = JointVector<N>::Zero();
};

// Considers every branch in `mask` at one free-joint value; returns the best distance found
// there (infinity when none is inside the limits).
template <int N, typename Solver>
double consider(const Solver& solver, const ArmModel<N>& model, const Mat4& T_sd, const JointVector<N>& seed,
                double free_value, unsigned mask, Candidate<N>& best, bool& any_root, int& sets) {
  RawBranches<N> raw;
  solver.raw_branches(T_sd, free_value, seed, raw, mask, true);
  ++sets;
  double here = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    if ((mask & (1u << k)) == 0 || !raw.real[static_cast<size_t>(k)] || raw.singular[static_cast<size_t>(k)]) continue;
    any_root = true;
    JointVector<N> q = raw.q[static_cast<size_t>(k)];
    if (!into_limits_near(model, seed, q)) continue;
    const double d2 = (q - seed).squaredNorm();
    here = std::min(here, d2);
    if (d2 < best.distance2) {
      best.distance2 = d2;
      best.free_value = free_value;
      best.branch = k;
      best.q = q;
    }
  }
  return here;
}

}  // namespace analytic_detail

// The branch q lies on: the raw branch at q's own free-joint value nearest q (angles compared
// modulo a turn); -1 when none is within 1e-6 rad (q near a set where branches meet, or FK of q
// not reachable by the solver's construction).
template <int N, typename Solver>
int branch_of(const Solver& solver, const ArmModel<N>& model, const JointVector<N>& q, int free_joint) {
  RawBranches<N> raw;
  const double free_value = free_joint >= 0 ? q(free_joint) : 0.0;
  solver.raw_branches(fk(model, q), free_value, q, raw, 0xffu, false);
  int best = -1;
  double best_d = 1e-6;
  for (int k = 0; k < 8; ++k) {
    if (!raw.real[static_cast<size_t>(k)] || raw.singular[static_cast<size_t>(k)]) continue;
    double d = 0.0;
    for (int i = 0; i < N; ++i) d = std::max(d, std::abs(subproblem::wrap_angle(raw.q[static_cast<size_t>(k)](i) - q(i))));
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

// free_joint: index of the free joint, or -1 when the solver has none (six joints: one set).
template <int N, typename Solver>
AnalyticSolution<N> nearest_solution(const Solver& solver, const ArmModel<N>& model, const Mat4& T_sd,
                                     const JointVector<N>& q_seed, int free_joint, const AnalyticSearchOptions& o) {
  AnalyticSolution<N> out;
  if (!q_seed.allFinite() || !is_rigid_transform(T_sd, 1e-6)) return out;
  unsigned mask = 0xffu;
  if (o.same_branch_as_seed) {
    const int k = branch_of(solver, model, q_seed, free_joint);
    if (k >= 0) mask = 1u << k;
  }
  analytic_detail::Candidate<N> best;
  std::array<analytic_detail::Candidate<N>, 8> per_branch{};
  bool any_root = false;
  int sets = 0;
  auto consider = [&](double free_value, unsigned m) {
    analytic_detail::Candidate<N> here;
    const double d = analytic_detail::consider(solver, model, T_sd, q_seed, free_value, m, here, any_root, sets);
    if (here.branch >= 0) {
      if (here.distance2 < per_branch[static_cast<size_t>(here.branch)].distance2) per_branch[static_cast<size_t>(here.branch)] = here;
      if (here.distance2 < best.distance2) best = here;
    }
    return d;
  };
  if (free_joint < 0) {
    consider(0.0, mask);
  } else {
    const double lo = model.q_min_rad(free_joint);
    const double hi = model.q_max_rad(free_joint);
    const double seed_value = std::clamp(q_seed(free_joint), lo, hi);
    consider(seed_value, mask);
    // Around the seed's own value, at spacings doubling from 1/256 of the range: a seed next to
    // a solution (continuous motion) finds it even where the joint limits leave it only a
    // narrow interval of q7.
    for (int i = 0; i < o.seed_neighbourhood && !(o.stop_at_first && best.branch >= 0); ++i) {
      const double d = (hi - lo) / 256.0 * static_cast<double>(1 << i);
      for (const double x : {seed_value - d, seed_value + d}) {
        if (x >= lo && x <= hi) consider(x, mask);
      }
    }
    // The grid, made four times denser (up to `densify` times) while nothing is inside the
    // limits: a target whose feasible q7 interval is narrow is still found.
    int samples = std::max(o.free_joint_samples, 1);
    double spacing = (hi - lo) / samples;
    // Grid points are visited outward from the seed's value, so stop_at_first takes the
    // solution at the q7 nearest the seed's.
    const bool stop = o.stop_at_first && best.branch >= 0;
    for (int level = 0; level <= o.densify && !stop; ++level) {
      const int i0 = std::clamp(static_cast<int>((seed_value - lo) / spacing), 0, samples - 1);
      for (int j = 0; j < 2 * samples; ++j) {
        const int i = i0 + ((j & 1) != 0 ? (j + 1) / 2 : -(j / 2));
        if (i < 0 || i >= samples) continue;
        if (level > 0 && i % 4 == 1) continue;  // that point was on the coarser grid
        consider(lo + (i + 0.5) * spacing, mask);
        if (o.stop_at_first && best.branch >= 0) break;
      }
      if (best.branch >= 0) break;
      samples *= 4;
      spacing /= 4.0;
    }
    // Refine the branches with the closest samples: a local grid within one spacing, then a
    // golden section around its best point.
    for (int r = 0; r < (o.stop_at_first ? 0 : o.refine_branches) && best.branch >= 0; ++r) {
      int k_best = -1;
      for (int k = 0; k < 8; ++k) {
        const auto& c = per_branch[static_cast<size_t>(k)];
        if (c.branch >= 0 && (k_best < 0 || c.distance2 < per_branch[static_cast<size_t>(k_best)].distance2)) k_best = k;
      }
      if (k_best < 0) break;
      const analytic_detail::Candidate<N> start = per_branch[static_cast<size_t>(k_best)];
      per_branch[static_cast<size_t>(k_best)].branch = -1;  // taken
      per_branch[static_cast<size_t>(k_best)].distance2 = std::numeric_limits<double>::infinity();
      const unsigned one = 1u << k_best;
      constexpr int kLocal = 6;
      const double step = 2.0 * spacing / kLocal;
      double x_best = start.free_value;
      double f_best = start.distance2;
      for (int i = 1; i <= kLocal / 2; ++i) {
        for (const double x : {start.free_value - i * step, start.free_value + i * step}) {
          if (x < lo || x > hi) continue;
          const double f = consider(x, one);
          if (f < f_best) {
            f_best = f;
            x_best = x;
          }
        }
      }
      constexpr double kInvPhi = 0.6180339887498949;
      double a = std::max(lo, x_best - step);
      double b = std::min(hi, x_best + step);
      double x1 = b - kInvPhi * (b - a);
      double x2 = a + kInvPhi * (b - a);
      double f1 = consider(x1, one);
      double f2 = consider(x2, one);
      for (int it = 0; it < o.refine_iterations; ++it) {
        if (f1 <= f2) {
          b = x2;
          x2 = x1;
          f2 = f1;
          x1 = b - kInvPhi * (b - a);
          f1 = consider(x1, one);
        } else {
          a = x1;
          x1 = x2;
          f1 = f2;
          x2 = a + kInvPhi * (b - a);
          f2 = consider(x2, one);
        }
      }
    }
  }
  out.reachable = any_root;
  out.branch_sets = sets;
  if (best.branch < 0) return out;
  pose_errors(fk(model, best.q), T_sd, out.position_error_m, out.orientation_error_rad);
  if (!(out.position_error_m <= kAnalyticVerifyTolerance && out.orientation_error_rad <= kAnalyticVerifyTolerance)) {
    return out;  // never a q that FK has not confirmed
  }
  out.found = true;
  out.branch = best.branch;
  out.free_joint_rad = best.free_value;
  out.q = best.q;
  return out;
}

}  // namespace helix
