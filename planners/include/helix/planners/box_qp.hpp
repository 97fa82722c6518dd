// A strictly convex QP with bounds only, of fixed size N:
//
//   minimize 0.5 x^T H x + g^T x   subject to   lb <= x <= ub,   H symmetric positive definite
//
// the shape of every bounded Levenberg-Marquardt step of IK (H = J^T J + mu I). qp_solver.hpp
// solves it too, but as a general QP (a KKT system by LU per active-set change, a definiteness
// check); here each iteration is one N x N Cholesky solve with the bound variables fixed. On
// the Panda benchmark `best` sent 25 of its 33 iterations a solve through the QP, and those
// dominated its 4 us per iteration.
//
// Method: the primal active-set method for bounds (Nocedal & Wright, Numerical Optimization,
// 2nd ed., 16.5). From a feasible point, solve for the free variables with the fixed ones at
// their bounds; if that point is feasible take it and free the bound variable whose gradient
// points most into the box (its multiplier has the wrong sign), else step to the first bound
// hit and fix that variable. Strict convexity makes the objective fall at every step, so no
// working set repeats and the method ends in finitely many iterations (rarely more than N + 2).
//
// Real-time safe: fixed-size Eigen, no allocation, no throw.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace helix {

enum class BoxQpStatus : std::uint8_t {
  kOptimal,        // KKT conditions hold (to rounding)
  kInvalidInput,   // a non-finite entry, lb > ub, or H not positive definite
  kMaxIterations,  // the iteration cap ended it (x feasible, but not proven optimal)
};

template <int N>
struct BoxQpResult {
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  BoxQpStatus status = BoxQpStatus::kInvalidInput;
  int iterations = 0;
  int active_count = 0;  // variables at a bound at the end
};

template <int N>
BoxQpResult<N> solve_box_qp(const Eigen::Matrix<double, N, N>& H, const Eigen::Matrix<double, N, 1>& g,
                            const Eigen::Matrix<double, N, 1>& lb, const Eigen::Matrix<double, N, 1>& ub,
                            int max_iterations = 4 * N + 10) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  enum class Bound : std::uint8_t { kFree, kLower, kUpper };
  BoxQpResult<N> r;
  if (!H.allFinite() || !g.allFinite() || lb.hasNaN() || ub.hasNaN() || (lb.array() > ub.array()).any()) return r;

  // The feasible point nearest 0 to start from; variables fixed only when a step hits them.
  std::array<Bound, static_cast<size_t>(N)> bound{};
  Vec x = Vec::Zero().cwiseMax(lb).cwiseMin(ub);
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    // The minimiser over the free variables, the fixed ones held: the fixed rows become
    // identity rows (x_i = its bound) so one N x N factorisation serves every working set.
    Mat M = H;
    Vec rhs = -g;
    for (int i = 0; i < N; ++i) {
      if (bound[static_cast<size_t>(i)] == Bound::kFree) continue;
      rhs -= H.col(i) * x(i);
      M.row(i).setZero();
      M.col(i).setZero();
      M(i, i) = 1.0;
    }
    for (int i = 0; i < N; ++i) {
      if (bound[static_cast<size_t>(i)] != Bound::kFree) rhs(i) = x(i);
    }
    const Eigen::LLT<Mat> llt(M);
    if (llt.info() != Eigen::Success) return r;  // H not positive definite on the free set
    const Vec x_eq = llt.solve(rhs);
    if (!x_eq.allFinite()) return r;
    const Vec p = x_eq - x;

    // Ratio test: the first bound the step from x toward x_eq crosses.
    double alpha = 1.0;
    int blocking = -1;
    for (int i = 0; i < N; ++i) {
      if (bound[static_cast<size_t>(i)] != Bound::kFree) continue;
      if (x_eq(i) < lb(i)) {
        const double a = (lb(i) - x(i)) / p(i);
        if (a < alpha) alpha = a, blocking = i;
      } else if (x_eq(i) > ub(i)) {
        const double a = (ub(i) - x(i)) / p(i);
        if (a < alpha) alpha = a, blocking = i;
      }
    }
    if (blocking >= 0) {
      x += std::max(alpha, 0.0) * p;
      x = x.cwiseMax(lb).cwiseMin(ub);  // rounding of the step must not leave the box
      const bool at_lower = x_eq(blocking) < lb(blocking);
      x(blocking) = at_lower ? lb(blocking) : ub(blocking);
      bound[static_cast<size_t>(blocking)] = at_lower ? Bound::kLower : Bound::kUpper;
      continue;
    }
    x = x_eq;
    // Multipliers of the fixed variables: the gradient must push each into its bound. A wrong
    // sign within rounding of the gradient's terms is no reason to move (it would only cycle).
    const Vec gradient = H * x + g;
    const double rounding = 1e-12 * (g.template lpNorm<Eigen::Infinity>() + (H * x).template lpNorm<Eigen::Infinity>());
    int release = -1;
    double worst = rounding;
    for (int i = 0; i < N; ++i) {
      const Bound b = bound[static_cast<size_t>(i)];
      const double wrong_way = b == Bound::kLower ? -gradient(i) : b == Bound::kUpper ? gradient(i) : 0.0;
      if (wrong_way > worst) worst = wrong_way, release = i;
    }
    if (release < 0) {
      r.x = x;
      r.status = BoxQpStatus::kOptimal;
      r.active_count = static_cast<int>(std::count_if(bound.begin(), bound.end(), [](Bound b) { return b != Bound::kFree; }));
      return r;
    }
    bound[static_cast<size_t>(release)] = Bound::kFree;
  }
  r.x = x;
  r.iterations = max_iterations;
  r.status = BoxQpStatus::kMaxIterations;
  return r;
}

}  // namespace helix
