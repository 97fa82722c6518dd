// A dense convex QP solver for small problems (up to about 20 variables):
//
//   minimize 0.5 x^T H x + g^T x   subject to   lb <= x <= ub,   A x <= b
//
// Method: Goldfarb-Idnani's dual active-set method (1983). It starts from the unconstrained
// minimum, adds the most violated constraint at each step and drops constraints whose
// multiplier would turn negative, so every iterate is dual feasible and no phase-1 problem
// is needed; a violated constraint that no step can satisfy (its normal is a nonnegative
// combination of the active normals with the wrong sign) proves infeasibility, so
// "infeasible" is a Farkas certificate, not a guess. Each step solves the equality-
// constrained KKT system [G N^T; N 0] directly by LU (sizes are tiny, and this is simpler and
// better conditioned than the classic factor updates), with the active bounds eliminated
// first (a bound fixes its variable), then a final KKT solve on the optimal active set
// "polishes" x and the multipliers.
//
// Positive semidefinite H (rank-deficient least squares): when the Cholesky factor of H fails or
// its reciprocal condition estimate is below kDefiniteRatio, the solver runs the proximal-point method on top: it
// solves min f(x) + rho/2 |x - x_k|^2 with rho = kProximalWeight * max(1, max H_ii), each
// subproblem strictly convex and warm-started from the previous active set, until the KKT
// residuals of the ORIGINAL problem (rho = 0) are below the tolerance. So the answer satisfies
// the unregularised KKT conditions; among several minimisers it returns one near the start
// point (x = 0 on a cold start, the previous x on a warm start). An unbounded problem (a
// descent ray with zero curvature) never converges there and ends with kMaxIterations.
//
// Real-time use: the solver's workspace is fixed-size storage sized by the template
// arguments; solve() allocates nothing and throws nothing.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace helix {

enum class QpStatus {
  kOptimal,        // KKT conditions hold to the tolerance
  kInfeasible,     // the constraints have no common point (certificate found)
  kMaxIterations,  // iteration budget spent (also: unbounded PSD problems)
  kInvalidInput,   // NaN/Inf in H, g, A or a bound, lb > ub, H not symmetric PSD, bad sizes
};

inline const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

// The problem, with fixed-capacity storage. Only the leading n (variables) and m (general
// inequalities) rows/columns are read. Bounds may be +-infinity (no bound); b may be +infinity.
template <int MaxN, int MaxM>
struct QpProblem {
  static_assert(MaxN > 0 && MaxM >= 0);
  int n = 0;
  int m = 0;
  Eigen::Matrix<double, MaxN, MaxN> H = Eigen::Matrix<double, MaxN, MaxN>::Zero();
  Eigen::Matrix<double, MaxN, 1> g = Eigen::Matrix<double, MaxN, 1>::Zero();
  Eigen::Matrix<double, MaxN, 1> lb = Eigen::Matrix<double, MaxN, 1>::Constant(-kInf);
  Eigen::Matrix<double, MaxN, 1> ub = Eigen::Matrix<double, MaxN, 1>::Constant(kInf);
  Eigen::Matrix<double, MaxM, MaxN> A = Eigen::Matrix<double, MaxM, MaxN>::Zero();
  Eigen::Matrix<double, MaxM, 1> b = Eigen::Matrix<double, MaxM, 1>::Zero();

  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // Sets the sizes and clears everything: H = 0, g = 0, no bounds, no inequalities.
  void reset(int variables, int inequalities) {
    n = variables;
    m = inequalities;
    H.setZero();
    g.setZero();
    lb.setConstant(-kInf);
    ub.setConstant(kInf);
    A.setZero();
    b.setZero();
  }

  // Objective 0.5 |C x - d|^2 + 0.5 regularisation |x|^2, i.e. H = C^T C + reg I, g = -C^T d.
  // C has n columns (its row count is free). Leaves bounds and inequalities alone.
  template <typename MatC, typename VecD>
  void set_least_squares(const Eigen::MatrixBase<MatC>& C, const Eigen::MatrixBase<VecD>& d,
                         double regularisation = 0.0) {
    H.topLeftCorner(n, n).noalias() = C.transpose() * C;
    H.topLeftCorner(n, n).diagonal().array() += regularisation;
    g.head(n).noalias() = -(C.transpose() * d);
  }
};

// Final KKT residuals of the original problem (max norms, absolute):
//   stationarity     |H x + g + sum_c lambda_c n_c|
//   primal           max violation of any bound or inequality (0 when feasible)
//   dual             max(0, -min lambda)
//   complementarity  max |lambda_c * slack_c|
struct QpKktResiduals {
  double stationarity = 0.0;
  double primal = 0.0;
  double dual = 0.0;
  double complementarity = 0.0;
  double max() const { return std::max({stationarity, primal, dual, complementarity}); }
};

template <int MaxN, int MaxM>
struct QpResult {
  QpStatus status = QpStatus::kInvalidInput;
  int iterations = 0;           // active-set steps (adds, drops, warm-start solves), all rounds
  int proximal_rounds = 0;      // 0 for positive definite H
  Eigen::Matrix<double, MaxN, 1> x = Eigen::Matrix<double, MaxN, 1>::Zero();
  // Multipliers, all >= 0: of x >= lb, of x <= ub, of A x <= b.
  Eigen::Matrix<double, MaxN, 1> lambda_lower = Eigen::Matrix<double, MaxN, 1>::Zero();
  Eigen::Matrix<double, MaxN, 1> lambda_upper = Eigen::Matrix<double, MaxN, 1>::Zero();
  Eigen::Matrix<double, MaxM, 1> lambda_ineq = Eigen::Matrix<double, MaxM, 1>::Zero();
  double objective = 0.0;
  QpKktResiduals kkt;
  // The active set at the end, as constraint ids (QpSolver's "Constraint ids"); a warm start
  // reads it back.
  std::array<int, MaxN> active{};
  int active_count = 0;
};

struct QpSettings {
  int max_iterations = 0;        // 0: 10 (n + 2n + m) + 20
  int max_proximal_rounds = 200;
  double tolerance = 1e-11;      // feasibility/stationarity target, scaled by the problem size
};

template <int MaxN, int MaxM>
class QpSolver {
 public:
  using Problem = QpProblem<MaxN, MaxM>;
  using Result = QpResult<MaxN, MaxM>;

  static constexpr double kDefiniteRatio = 1e-10;   // reciprocal condition of H counted as PD
  static constexpr double kConvexTolerance = 1e-9;  // eigenvalue >= -this * max(1, lambda_max)
  static constexpr double kProximalWeight = 1e-6;   // rho relative to max(1, max H_ii)
  // An inconsistency smaller than this (relative, see violation_size) is rounding at a
  // degenerate vertex: tolerated, reported in the primal residual, never called infeasible.
  static constexpr double kInfeasibleMargin = 1e-9;

  // Constraint ids: upper bound of x_i is i, lower bound is MaxN + i, inequality j is 2 MaxN + j.

  QpSolver() = default;
  explicit QpSolver(const QpSettings& settings) : settings_(settings) {}

  QpSettings& settings() { return settings_; }

  // Cold start. Real-time safe.
  QpStatus solve(const Problem& problem, Result& result) {
    result.active_count = 0;
    result.x.setZero();
    return run(problem, result);
  }

  // Warm start from a previous result: its active set is tried first (one KKT solve when it is
  // still the optimal one) and its x is the proximal centre for semidefinite H. Real-time safe.
  QpStatus solve_warm(const Problem& problem, Result& result) { return run(problem, result); }

 private:
  static constexpr int kMaxK = 2 * MaxN;  // active set size <= n, plus n variables
  using VecN = Eigen::Matrix<double, MaxN, 1>;
  using MatK = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxK, kMaxK>;
  using VecK = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxK, 1>;

  QpStatus run(const Problem& p, Result& r) {
    r.iterations = 0;
    r.proximal_rounds = 0;
    r.kkt = QpKktResiduals{};
    if (!valid(p)) {
      r.status = QpStatus::kInvalidInput;
      r.active_count = 0;
      return r.status;
    }
    n_ = p.n;
    m_ = p.m;
    max_iterations_ = settings_.max_iterations > 0 ? settings_.max_iterations : 10 * (3 * n_ + m_) + 20;
    // Warm-start ids must name existing constraints of this problem.
    int kept = 0;
    for (int k = 0; k < r.active_count && k < MaxN; ++k) {
      const int c = r.active[static_cast<size_t>(k)];
      if (exists(p, c)) r.active[static_cast<size_t>(kept++)] = c;
    }
    r.active_count = kept;
    for (int i = 0; i < n_; ++i) {
      if (!std::isfinite(r.x(i))) r.x(i) = 0.0;
    }

    // Scale for the tolerances: the size of the numbers in the problem.
    scale_ = 1.0;
    for (int i = 0; i < n_; ++i) {
      scale_ = std::max(scale_, std::abs(p.g(i)));
      for (int j = 0; j < n_; ++j) scale_ = std::max(scale_, std::abs(p.H(i, j)));
    }
    tol_ = settings_.tolerance;

    double h_max = 0.0;
    for (int i = 0; i < n_; ++i) h_max = std::max(h_max, p.H(i, i));
    // Cholesky first (the common, definite case); when it fails or its estimated reciprocal
    // condition number is below kDefiniteRatio, the eigenvalues decide: clearly negative means H is not convex
    // (invalid input), otherwise semidefinite, handled by the proximal rounds. (Pivoted LDL^T
    // is not trusted for this: on singular PSD matrices its pivots go negative by ~1e-6.)
    llt_.compute(p.H.topLeftCorner(n_, n_));
    bool definite = false;
    if (llt_.info() == Eigen::Success && h_max > 0.0) definite = llt_.rcond() >= kDefiniteRatio;
    if (!definite) {
      eigen_.compute(p.H.topLeftCorner(n_, n_), Eigen::EigenvaluesOnly);
      const double e_min = eigen_.eigenvalues()(0);
      const double e_max = std::max(0.0, eigen_.eigenvalues()(n_ - 1));
      if (eigen_.info() != Eigen::Success || e_min < -kConvexTolerance * std::max(1.0, e_max)) {
        r.status = QpStatus::kInvalidInput;
        r.active_count = 0;
        return r.status;
      }
    }
    rho_ = definite ? 0.0 : kProximalWeight * std::max(1.0, h_max);

    QpStatus status = QpStatus::kMaxIterations;
    if (rho_ == 0.0) {
      center_.setZero();
      status = dual_active_set(p, r);
    } else {
      for (int round = 0; round < settings_.max_proximal_rounds; ++round) {
        center_.head(n_) = r.x.head(n_);
        ++r.proximal_rounds;
        status = dual_active_set(p, r);
        if (status != QpStatus::kOptimal) break;
        compute_residuals(p, r);
        if (r.kkt.stationarity <= tol_ * scale_) break;
        status = QpStatus::kMaxIterations;
        if (r.iterations >= max_iterations_) break;
      }
    }
    compute_residuals(p, r);
    r.objective = 0.5 * r.x.head(n_).dot(p.H.topLeftCorner(n_, n_) * r.x.head(n_)) +
                  p.g.head(n_).dot(r.x.head(n_));
    r.status = status;
    return status;
  }

  static bool finite(double v) { return std::isfinite(v); }

  bool valid(const Problem& p) const {
    if (p.n <= 0 || p.n > MaxN || p.m < 0 || p.m > MaxM) return false;
    for (int i = 0; i < p.n; ++i) {
      if (!finite(p.g(i)) || std::isnan(p.lb(i)) || std::isnan(p.ub(i))) return false;
      if (p.lb(i) == QpProblem<MaxN, MaxM>::kInf || p.ub(i) == -QpProblem<MaxN, MaxM>::kInf) return false;
      if (p.lb(i) > p.ub(i)) return false;
      for (int j = 0; j < p.n; ++j) {
        if (!finite(p.H(i, j))) return false;
      }
    }
    for (int i = 0; i < p.n; ++i) {
      for (int j = 0; j < i; ++j) {
        if (std::abs(p.H(i, j) - p.H(j, i)) > 1e-9 * (1.0 + std::abs(p.H(i, j)))) return false;
      }
    }
    for (int k = 0; k < p.m; ++k) {
      if (std::isnan(p.b(k)) || p.b(k) == -QpProblem<MaxN, MaxM>::kInf) return false;
      for (int j = 0; j < p.n; ++j) {
        if (!finite(p.A(k, j))) return false;
      }
    }
    return true;
  }

  bool exists(const Problem& p, int c) const {
    if (c >= 0 && c < p.n) return finite(p.ub(c));
    if (c >= MaxN && c < MaxN + p.n) return finite(p.lb(c - MaxN));
    if (c >= 2 * MaxN && c < 2 * MaxN + p.m) return finite(p.b(c - 2 * MaxN));
    return false;
  }

  // Violation n_c^T x - b_c of constraint c (positive: violated), and |n_c|.
  double violation(const Problem& p, int c, const VecN& x, double& normal_norm) const {
    if (c < MaxN) {
      normal_norm = 1.0;
      return x(c) - p.ub(c);
    }
    if (c < 2 * MaxN) {
      normal_norm = 1.0;
      return p.lb(c - MaxN) - x(c - MaxN);
    }
    const int k = c - 2 * MaxN;
    normal_norm = p.A.row(k).head(n_).norm();
    return p.A.row(k).head(n_).dot(x.head(n_)) - p.b(k);
  }

  double rhs_bound(const Problem& p, int c) const {
    if (c < MaxN) return p.ub(c);
    if (c < 2 * MaxN) return -p.lb(c - MaxN);
    return p.b(c - 2 * MaxN);
  }

  // Factors K = [G N_A^T; N_A 0] for the current active set, with the active bounds eliminated:
  // a bound fixes its variable, so only the free variables and the active general
  // inequalities are left ([G_FF N_EF^T; N_EF 0], usually far smaller: the per-tick box of
  // move_point keeps most variables at a bound), and each bound's multiplier follows from its
  // variable's row of G x + N^T u = r afterwards. The LU of the full K cost most of a solve.
  void factor(const Problem& p, int count) {
    free_count_ = 0;
    general_count_ = 0;
    fixed_by_.fill(-1);
    for (int a = 0; a < count; ++a) {
      const int c = active_[static_cast<size_t>(a)];
      if (c < 2 * MaxN) {
        fixed_by_[static_cast<size_t>(c < MaxN ? c : c - MaxN)] = a;
      } else {
        general_[static_cast<size_t>(general_count_++)] = a;
      }
    }
    for (int i = 0; i < n_; ++i) {
      if (fixed_by_[static_cast<size_t>(i)] < 0) free_[static_cast<size_t>(free_count_++)] = i;
    }
    const int k = free_count_ + general_count_;
    K_.resize(k, k);
    for (int r = 0; r < free_count_; ++r) {
      const int i = free_[static_cast<size_t>(r)];
      for (int c = 0; c < free_count_; ++c) K_(r, c) = p.H(i, free_[static_cast<size_t>(c)]);
      K_(r, r) += rho_;
    }
    for (int e = 0; e < general_count_; ++e) {
      const int j = active_[static_cast<size_t>(general_[static_cast<size_t>(e)])] - 2 * MaxN;
      for (int c = 0; c < free_count_; ++c) {
        K_(free_count_ + e, c) = p.A(j, free_[static_cast<size_t>(c)]);
        K_(c, free_count_ + e) = K_(free_count_ + e, c);
      }
    }
    K_.bottomRightCorner(general_count_, general_count_).setZero();
    if (k > 0) lu_.compute(K_);
  }

  // Solves K sol = rhs (both [x (n); u (count)], K as factor() left it); with `refine`, one step
  // of iterative refinement on the reduced system: at a near-degenerate vertex (multipliers
  // ~1e4) plain LU leaves constraint residuals of ~1e-9; one correction brings them to rounding.
  void kkt_solve(const Problem& p, int count, bool refine) {
    sol_.resize(n_ + count);
    // The fixed variables: n_c^T x = r_c with n_c = +-e_i.
    for (int i = 0; i < n_; ++i) {
      const int a = fixed_by_[static_cast<size_t>(i)];
      if (a >= 0) sol_(i) = active_[static_cast<size_t>(a)] < MaxN ? rhs_(n_ + a) : -rhs_(n_ + a);
    }
    const int k = free_count_ + general_count_;
    reduced_rhs_.resize(k);
    for (int r = 0; r < free_count_; ++r) {
      const int i = free_[static_cast<size_t>(r)];
      double v = rhs_(i);
      for (int c = 0; c < n_; ++c) {
        if (fixed_by_[static_cast<size_t>(c)] >= 0) v -= p.H(i, c) * sol_(c);
      }
      reduced_rhs_(r) = v;
    }
    for (int e = 0; e < general_count_; ++e) {
      const int a = general_[static_cast<size_t>(e)];
      const int j = active_[static_cast<size_t>(a)] - 2 * MaxN;
      double v = rhs_(n_ + a);
      for (int c = 0; c < n_; ++c) {
        if (fixed_by_[static_cast<size_t>(c)] >= 0) v -= p.A(j, c) * sol_(c);
      }
      reduced_rhs_(free_count_ + e) = v;
    }
    if (k > 0) {
      reduced_sol_.resize(k);
      reduced_sol_.noalias() = lu_.solve(reduced_rhs_);
      if (refine) {
        residual_.resize(k);
        residual_ = reduced_rhs_;
        residual_.noalias() -= K_ * reduced_sol_;
        reduced_sol_.noalias() += lu_.solve(residual_);
      }
    }
    for (int r = 0; r < free_count_; ++r) sol_(free_[static_cast<size_t>(r)]) = reduced_sol_(r);
    for (int e = 0; e < general_count_; ++e) sol_(n_ + general_[static_cast<size_t>(e)]) = reduced_sol_(free_count_ + e);
    // Each bound's multiplier from its variable's row: (G x)_i + s u_a + sum_E A_ji u_j = r_i.
    for (int i = 0; i < n_; ++i) {
      const int a = fixed_by_[static_cast<size_t>(i)];
      if (a < 0) continue;
      double v = rhs_(i) - rho_ * sol_(i);
      for (int c = 0; c < n_; ++c) v -= p.H(i, c) * sol_(c);
      for (int e = 0; e < general_count_; ++e) {
        const int b = general_[static_cast<size_t>(e)];
        v -= p.A(active_[static_cast<size_t>(b)] - 2 * MaxN, i) * sol_(n_ + b);
      }
      sol_(n_ + a) = active_[static_cast<size_t>(a)] < MaxN ? v : -v;
    }
  }

  // Solves the equality-constrained problem on the active set: x and its multipliers u.
  void solve_eqp(const Problem& p, int count, VecN& x, VecN& u) {
    factor(p, count);
    rhs_.resize(n_ + count);
    rhs_.head(n_) = -(p.g.head(n_) - rho_ * center_.head(n_));
    for (int a = 0; a < count; ++a) rhs_(n_ + a) = rhs_bound(p, active_[static_cast<size_t>(a)]);
    kkt_solve(p, count, true);
    x.head(n_) = sol_.head(n_);
    for (int a = 0; a < count; ++a) u(a) = sol_(n_ + a);
  }

  void remove_active(int index, int& count) {
    for (int a = index; a + 1 < count; ++a) {
      active_[static_cast<size_t>(a)] = active_[static_cast<size_t>(a + 1)];
      u_(a) = u_(a + 1);
    }
    --count;
  }

  bool violated(const Problem& p, int c, const VecN& x, double& scaled) const {
    double nn = 0.0;
    const double v = violation(p, c, x, nn);
    if (nn == 0.0) {  // 0 <= b: either always true or never
      scaled = v > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
      return v > 0.0;
    }
    scaled = v / nn;
    return scaled > tol_ * violation_size(p, c, x);
  }

  // The size a (normalised) violation of constraint c is measured against.
  double violation_size(const Problem& p, int c, const VecN& x) const {
    double nn = 1.0;
    if (c >= 2 * MaxN) nn = std::max(1e-300, p.A.row(c - 2 * MaxN).head(n_).norm());
    return std::max(1.0, std::abs(rhs_bound(p, c)) / nn + x.head(n_).template lpNorm<Eigen::Infinity>());
  }

  // Goldfarb-Idnani on the (possibly proximally regularised) strictly convex problem.
  QpStatus dual_active_set(const Problem& p, Result& r) {
    int count = 0;
    // Warm start: take the previous active constraints whose normals are independent.
    for (int k = 0; k < r.active_count; ++k) {
      const int c = r.active[static_cast<size_t>(k)];
      if (count >= n_) break;
      if (independent(p, c, count)) active_[static_cast<size_t>(count++)] = c;
    }
    // x = minimiser on {N_A x = b_A}; drop the most negative multiplier until all are >= 0, which
    // establishes the method's invariant (x optimal for the active constraints as inequalities).
    for (;;) {
      solve_eqp(p, count, x_, u_);
      ++r.iterations;
      if (count == 0) break;
      int worst = -1;
      double most_negative = 0.0;
      for (int a = 0; a < count; ++a) {
        if (u_(a) < most_negative) {
          most_negative = u_(a);
          worst = a;
        }
      }
      if (worst < 0) break;
      remove_active(worst, count);
      if (r.iterations >= max_iterations_) return finish(r, count, QpStatus::kMaxIterations);
    }

    const int total = 2 * MaxN + m_;
    tolerated_.fill(false);
    for (;;) {
      // Most violated constraint (normalised).
      int pick = -1;
      double worst = 0.0;
      for (int c = 0; c < total; ++c) {
        if (c >= n_ && c < MaxN) continue;
        if (c >= MaxN + n_ && c < 2 * MaxN) continue;
        if (!exists(p, c) || is_active(c, count) || tolerated_[static_cast<size_t>(c)]) continue;
        double scaled = 0.0;
        if (violated(p, c, x_, scaled) && scaled > worst) {
          worst = scaled;
          pick = c;
        }
      }
      if (pick < 0) {
        polish(p, count);
        return finish(r, count, QpStatus::kOptimal);
      }
      double u_pick = 0.0;
      for (;;) {  // steps on the same constraint until it is added
        if (r.iterations >= max_iterations_) return finish(r, count, QpStatus::kMaxIterations);
        ++r.iterations;
        // Directions: G z + N_A^T dr + n_p = 0, N_A z = 0.
        factor(p, count);
        rhs_.resize(n_ + count);
        rhs_.setZero();
        put_normal_rhs(p, pick);
        kkt_solve(p, count, false);
        z_.head(n_) = sol_.head(n_);
        for (int a = 0; a < count; ++a) dr_(a) = sol_(n_ + a);
        double nn = 0.0;
        const double v = violation(p, pick, x_, nn);
        const double curvature = -normal_dot(p, pick, z_);  // = z^T G z >= 0
        const double z_size = z_.head(n_).template lpNorm<Eigen::Infinity>();
        const double g_size = std::max(1.0, rho_) * scale_;
        // With n active constraints the null space is empty: z is rounding, whatever its size.
        const bool dependent = count >= n_ || z_size * g_size <= 1e-11 * nn || curvature <= 0.0;
        // Partial step: the largest t keeping u_A + t dr >= 0.
        double t_partial = std::numeric_limits<double>::infinity();
        int block = -1;
        // Multiplier directions at rounding level (|dr| ~ 1e-16 |dr|_max) are zero: treating
        // them as negative would take huge partial steps.
        const double dr_noise = 1e-12 * (1.0 + (count > 0 ? dr_.head(count).template lpNorm<Eigen::Infinity>() : 0.0));
        for (int a = 0; a < count; ++a) {
          if (dr_(a) < -dr_noise) {
            const double t = u_(a) / -dr_(a);
            if (t < t_partial) {
              t_partial = t;
              block = a;
            }
          }
        }
        if (dependent) {
          if (block < 0) {
            // A Farkas certificate: n_p is a nonnegative combination of the active normals with
            // the wrong sign, so the constraints are inconsistent by about v. Below the noise
            // level of a near-singular vertex that is rounding, not infeasibility: accept the
            // constraint as met (its violation shows in the primal residual) and go on.
            if (v / nn > kInfeasibleMargin * violation_size(p, pick, x_)) {
              return finish(r, count, QpStatus::kInfeasible);
            }
            tolerated_[static_cast<size_t>(pick)] = true;
            break;
          }
          for (int a = 0; a < count; ++a) u_(a) += t_partial * dr_(a);
          u_pick += t_partial;
          remove_active(block, count);
          continue;
        }
        const double t_full = v / curvature;
        if (t_partial < t_full) {
          x_.head(n_) += t_partial * z_.head(n_);
          for (int a = 0; a < count; ++a) u_(a) += t_partial * dr_(a);
          u_pick += t_partial;
          remove_active(block, count);
          continue;
        }
        x_.head(n_) += t_full * z_.head(n_);
        for (int a = 0; a < count; ++a) u_(a) += t_full * dr_(a);
        u_pick += t_full;
        if (count >= n_) {  // cannot happen with independent normals; guard the storage
          return finish(r, count, QpStatus::kMaxIterations);
        }
        active_[static_cast<size_t>(count)] = pick;
        u_(count) = u_pick;
        ++count;
        // Re-solve on the new active set instead of trusting x + t z: a step from far away (the
        // unconstrained minimum of a nearly flat problem) leaves an absolute error of
        // |x| * eps, enough to make the next constraint look violated.
        solve_eqp(p, count, x_, u_);
        for (int a = 0; a < count; ++a) u_(a) = std::max(0.0, u_(a));
        break;
      }
    }
  }

  void put_normal_rhs(const Problem& p, int c) {
    // rhs = [-n_p; 0]
    if (c < MaxN) {
      rhs_(c) = -1.0;
    } else if (c < 2 * MaxN) {
      rhs_(c - MaxN) = 1.0;
    } else {
      rhs_.head(n_) = -p.A.row(c - 2 * MaxN).head(n_).transpose();
    }
  }

  double normal_dot(const Problem& p, int c, const VecN& v) const {
    if (c < MaxN) return v(c);
    if (c < 2 * MaxN) return -v(c - MaxN);
    return p.A.row(c - 2 * MaxN).head(n_).dot(v.head(n_));
  }

  bool is_active(int c, int count) const {
    for (int a = 0; a < count; ++a) {
      if (active_[static_cast<size_t>(a)] == c) return true;
    }
    return false;
  }

  // Gram-Schmidt test of n_c against the normals already accepted for the warm start.
  bool independent(const Problem& p, int c, int count) {
    if (is_active(c, count)) return false;
    VecN v = VecN::Zero();
    if (c < MaxN) {
      v(c) = 1.0;
    } else if (c < 2 * MaxN) {
      v(c - MaxN) = -1.0;
    } else {
      v.head(n_) = p.A.row(c - 2 * MaxN).head(n_).transpose();
    }
    const double norm0 = v.head(n_).norm();
    if (norm0 == 0.0) return false;
    for (int k = 0; k < count; ++k) v.head(n_) -= basis_.col(k).head(n_).dot(v.head(n_)) * basis_.col(k).head(n_);
    const double norm = v.head(n_).norm();
    if (norm <= 1e-8 * norm0) return false;
    basis_.col(count).head(n_) = v.head(n_) / norm;
    return true;
  }

  // Re-solves the KKT system on the final active set: removes the drift of the incremental
  // updates. Kept only if it is at least as feasible as the incremental answer.
  void polish(const Problem& p, int count) {
    VecN x = VecN::Zero();
    VecN u = VecN::Zero();
    solve_eqp(p, count, x, u);
    for (int a = 0; a < count; ++a) {
      if (!(u(a) >= -tol_ * scale_)) return;
    }
    const int total = 2 * MaxN + m_;
    for (int c = 0; c < total; ++c) {
      if (!exists(p, c)) continue;
      double scaled = 0.0;
      if (violated(p, c, x, scaled)) return;
    }
    x_.head(n_) = x.head(n_);
    for (int a = 0; a < count; ++a) u_(a) = std::max(0.0, u(a));
  }

  QpStatus finish(Result& r, int count, QpStatus status) {
    r.x.head(n_) = x_.head(n_);
    r.lambda_lower.setZero();
    r.lambda_upper.setZero();
    r.lambda_ineq.setZero();
    for (int a = 0; a < count; ++a) {
      const int c = active_[static_cast<size_t>(a)];
      r.active[static_cast<size_t>(a)] = c;
      const double u = status == QpStatus::kOptimal ? std::max(0.0, u_(a)) : u_(a);
      if (c < MaxN) {
        r.lambda_upper(c) = u;
      } else if (c < 2 * MaxN) {
        r.lambda_lower(c - MaxN) = u;
      } else {
        r.lambda_ineq(c - 2 * MaxN) = u;
      }
    }
    r.active_count = count;
    return status;
  }

  void compute_residuals(const Problem& p, Result& r) const {
    const auto x = r.x.head(n_);
    VecN grad = VecN::Zero();
    grad.head(n_).noalias() = p.H.topLeftCorner(n_, n_) * x;
    grad.head(n_) += p.g.head(n_);
    grad.head(n_) += r.lambda_upper.head(n_) - r.lambda_lower.head(n_);
    QpKktResiduals k;
    double dual_min = 0.0;
    for (int i = 0; i < n_; ++i) {
      if (finite(p.ub(i))) {
        k.primal = std::max(k.primal, x(i) - p.ub(i));
        k.complementarity = std::max(k.complementarity, std::abs(r.lambda_upper(i) * (p.ub(i) - x(i))));
      }
      if (finite(p.lb(i))) {
        k.primal = std::max(k.primal, p.lb(i) - x(i));
        k.complementarity = std::max(k.complementarity, std::abs(r.lambda_lower(i) * (x(i) - p.lb(i))));
      }
      dual_min = std::min({dual_min, r.lambda_upper(i), r.lambda_lower(i)});
    }
    for (int j = 0; j < m_; ++j) {
      grad.head(n_) += r.lambda_ineq(j) * p.A.row(j).head(n_).transpose();
      if (finite(p.b(j))) {
        const double slack = p.b(j) - p.A.row(j).head(n_).dot(x);
        k.primal = std::max(k.primal, -slack);
        k.complementarity = std::max(k.complementarity, std::abs(r.lambda_ineq(j) * slack));
      }
      dual_min = std::min(dual_min, r.lambda_ineq(j));
    }
    k.stationarity = grad.head(n_).template lpNorm<Eigen::Infinity>();
    k.dual = -dual_min;
    r.kkt = k;
  }

  QpSettings settings_{};
  int n_ = 0;
  int m_ = 0;
  int max_iterations_ = 0;
  double scale_ = 1.0;
  double tol_ = 1e-11;
  double rho_ = 0.0;
  VecN center_ = VecN::Zero();
  VecN x_ = VecN::Zero();
  VecN z_ = VecN::Zero();
  VecN u_ = VecN::Zero();
  VecN dr_ = VecN::Zero();
  std::array<int, MaxN> active_{};
  std::array<bool, 2 * MaxN + MaxM> tolerated_{};
  Eigen::Matrix<double, MaxN, MaxN> basis_ = Eigen::Matrix<double, MaxN, MaxN>::Zero();
  Eigen::LLT<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>> llt_{MaxN};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>> eigen_{MaxN};
  MatK K_ = MatK::Zero(kMaxK, kMaxK);
  VecK rhs_ = VecK::Zero(kMaxK);
  VecK sol_ = VecK::Zero(kMaxK);
  VecK residual_ = VecK::Zero(kMaxK);
  Eigen::PartialPivLU<MatK> lu_{kMaxK};
  // The reduced KKT system of factor(): free variables, active general inequalities (their
  // indices into active_), and which active constraint fixes each variable (-1: free).
  std::array<int, MaxN> free_{};
  std::array<int, MaxN> general_{};
  std::array<int, MaxN> fixed_by_{};
  int free_count_ = 0;
  int general_count_ = 0;
  VecK reduced_rhs_ = VecK::Zero(kMaxK);
  VecK reduced_sol_ = VecK::Zero(kMaxK);
};

}  // namespace helix
