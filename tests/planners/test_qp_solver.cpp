// The dense QP solver against the KKT conditions on seeded random problems, plus the
// degenerate, infeasible, warm-start and allocation cases.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "allocation_counter.hpp"
#include "helix/planners/qp_solver.hpp"

namespace helix {
namespace {

constexpr int kMaxN = 20;
constexpr int kMaxM = 30;
using Problem = QpProblem<kMaxN, kMaxM>;
using Result = QpResult<kMaxN, kMaxM>;
using Solver = QpSolver<kMaxN, kMaxM>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kKktTolerance = 1e-9;

struct Generator {
  std::mt19937_64 rng;
  explicit Generator(unsigned long long seed) : rng(seed) {}
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(rng); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
};

// A random feasible problem: sizes 1..20 variables, 0..30 inequalities, box bounds of every
// kind, rank-deficient H in a fifth of the cases (then every bound is finite so the problem is
// bounded), and degenerate inequalities (duplicates, scaled copies, redundant combinations,
// constraints active at the feasible point used to build them).
void random_feasible(Generator& gen, Problem& p) {
  const int n = gen.integer(1, kMaxN);
  const int m = gen.integer(0, kMaxM);
  p.reset(n, m);
  const bool deficient = gen.chance(0.2);
  const int rows = deficient ? gen.integer(0, n - 1) : n + gen.integer(0, 5);
  Eigen::MatrixXd C(rows, n);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < n; ++c) C(r, c) = gen.normal();
  }
  Eigen::VectorXd d(rows);
  for (int r = 0; r < rows; ++r) d(r) = 2.0 * gen.normal();
  p.set_least_squares(C, d, deficient ? 0.0 : (gen.chance(0.5) ? 1e-3 : 0.0));
  if (!deficient && rows < n) p.H.topLeftCorner(n, n).diagonal().array() += 0.1;
  for (int i = 0; i < n; ++i) p.g(i) += gen.normal();

  Eigen::VectorXd x_feasible(n);
  for (int i = 0; i < n; ++i) {
    const double centre = gen.normal();
    x_feasible(i) = centre;
    const int kind = deficient ? 0 : gen.integer(0, 4);
    switch (kind) {
      case 0:
        p.lb(i) = centre - gen.uniform(0.0, 2.0);
        p.ub(i) = centre + gen.uniform(0.0, 2.0);
        break;
      case 1: p.lb(i) = centre - gen.uniform(0.0, 2.0); break;
      case 2: p.ub(i) = centre + gen.uniform(0.0, 2.0); break;
      case 3: break;
      case 4: p.lb(i) = p.ub(i) = centre; break;  // zero-width box
    }
    if (deficient && gen.chance(0.1)) p.lb(i) = p.ub(i) = centre;
  }
  for (int k = 0; k < m; ++k) {
    const int kind = k == 0 ? 0 : gen.integer(0, 9);
    if (kind <= 5) {
      for (int c = 0; c < n; ++c) p.A(k, c) = gen.normal();
      const double slack = gen.chance(0.3) ? 0.0 : gen.uniform(0.0, 1.0);
      p.b(k) = p.A.row(k).head(n).dot(x_feasible) + slack;
    } else if (kind <= 7) {  // duplicate or scaled copy of an earlier row
      const int from = gen.integer(0, k - 1);
      const double s = kind == 6 ? 1.0 : gen.uniform(0.1, 10.0);
      p.A.row(k) = s * p.A.row(from);
      p.b(k) = s * p.b(from);
    } else {  // nonnegative combination of two earlier rows: redundant
      const int a = gen.integer(0, k - 1);
      const int b = gen.integer(0, k - 1);
      const double wa = gen.uniform(0.0, 1.0);
      const double wb = gen.uniform(0.0, 1.0);
      p.A.row(k) = wa * p.A.row(a) + wb * p.A.row(b);
      p.b(k) = wa * p.b(a) + wb * p.b(b) + (kind == 8 ? 0.0 : gen.uniform(0.0, 0.5));
    }
  }
}

// Independent KKT check (does not trust the solver's own residuals).
QpKktResiduals check_kkt(const Problem& p, const Result& r) {
  const int n = p.n;
  const Eigen::VectorXd x = r.x.head(n);
  Eigen::VectorXd grad = p.H.topLeftCorner(n, n) * x + p.g.head(n);
  QpKktResiduals k;
  for (int i = 0; i < n; ++i) {
    grad(i) += r.lambda_upper(i) - r.lambda_lower(i);
    k.dual = std::max({k.dual, -r.lambda_upper(i), -r.lambda_lower(i)});
    if (std::isfinite(p.ub(i))) {
      k.primal = std::max(k.primal, x(i) - p.ub(i));
      k.complementarity = std::max(k.complementarity, std::abs(r.lambda_upper(i) * (p.ub(i) - x(i))));
    } else {
      k.complementarity = std::max(k.complementarity, std::abs(r.lambda_upper(i)));
    }
    if (std::isfinite(p.lb(i))) {
      k.primal = std::max(k.primal, p.lb(i) - x(i));
      k.complementarity = std::max(k.complementarity, std::abs(r.lambda_lower(i) * (x(i) - p.lb(i))));
    } else {
      k.complementarity = std::max(k.complementarity, std::abs(r.lambda_lower(i)));
    }
  }
  for (int j = 0; j < p.m; ++j) {
    grad += r.lambda_ineq(j) * p.A.row(j).head(n).transpose();
    k.dual = std::max(k.dual, -r.lambda_ineq(j));
    const double slack = p.b(j) - p.A.row(j).head(n).dot(x);
    k.primal = std::max(k.primal, -slack);
    k.complementarity = std::max(k.complementarity, std::abs(r.lambda_ineq(j) * slack));
  }
  k.stationarity = grad.lpNorm<Eigen::Infinity>();
  return k;
}

TEST(QpSolver, RandomProblemsSatisfyKkt) {
  Generator gen(20261212);
  Solver solver;
  Problem p;
  Result r;
  QpKktResiduals worst;
  int optimal = 0;
  int deficient_rounds = 0;
  long iterations = 0;
  constexpr int kProblems = 100000;
  for (int t = 0; t < kProblems; ++t) {
    random_feasible(gen, p);
    const QpStatus status = solver.solve(p, r);
    ASSERT_EQ(status, QpStatus::kOptimal) << "problem " << t << " n " << p.n << " m " << p.m;
    ++optimal;
    iterations += r.iterations;
    deficient_rounds += r.proximal_rounds > 0 ? 1 : 0;
    const QpKktResiduals k = check_kkt(p, r);
    ASSERT_LE(k.max(), kKktTolerance) << "problem " << t << ": stationarity " << k.stationarity << " primal "
                                      << k.primal << " dual " << k.dual << " complementarity "
                                      << k.complementarity;
    // The solver's own report agrees with the independent check.
    ASSERT_NEAR(r.kkt.stationarity, k.stationarity, 1e-12);
    worst.stationarity = std::max(worst.stationarity, k.stationarity);
    worst.primal = std::max(worst.primal, k.primal);
    worst.dual = std::max(worst.dual, k.dual);
    worst.complementarity = std::max(worst.complementarity, k.complementarity);
  }
  EXPECT_EQ(optimal, kProblems);
  std::printf("[qp] %d random problems optimal (%d semidefinite), mean %.2f iterations\n", optimal,
              deficient_rounds, static_cast<double>(iterations) / kProblems);
  std::printf("[qp] worst KKT residuals: stationarity %.3g primal %.3g dual %.3g complementarity %.3g\n",
              worst.stationarity, worst.primal, worst.dual, worst.complementarity);
}

TEST(QpSolver, UnconstrainedLeastSquaresMatchesNormalEquations) {
  Problem p;
  p.reset(3, 0);
  Eigen::Matrix3d C;
  C << 2, 1, 0, 0, 3, 1, 1, 0, 4;
  const Eigen::Vector3d d(1, 2, 3);
  p.set_least_squares(C, d);
  Solver solver;
  Result r;
  ASSERT_EQ(solver.solve(p, r), QpStatus::kOptimal);
  const Eigen::Vector3d expected = C.colPivHouseholderQr().solve(d);
  EXPECT_LT((r.x.head(3) - expected).norm(), 1e-12);
  EXPECT_EQ(r.active_count, 0);
}

TEST(QpSolver, BoxClampsSeparableProblemExactly) {
  Problem p;
  p.reset(2, 0);
  p.H(0, 0) = 1.0;
  p.H(1, 1) = 2.0;
  p.g << -3.0, 4.0, Eigen::Matrix<double, kMaxN - 2, 1>::Zero();
  p.lb(0) = -1.0;
  p.ub(0) = 1.0;
  p.lb(1) = -1.0;
  p.ub(1) = 1.0;
  Solver solver;
  Result r;
  ASSERT_EQ(solver.solve(p, r), QpStatus::kOptimal);
  EXPECT_DOUBLE_EQ(r.x(0), 1.0);
  EXPECT_DOUBLE_EQ(r.x(1), -1.0);
  EXPECT_NEAR(r.lambda_upper(0), 2.0, 1e-12);  // 1*1 - 3 + lambda = 0
  EXPECT_NEAR(r.lambda_lower(1), 2.0, 1e-12);  // 2*(-1) + 4 - lambda = 0
}

TEST(QpSolver, DuplicateConstraintsAndZeroWidthBox) {
  Problem p;
  p.reset(3, 4);
  p.H.topLeftCorner(3, 3).setIdentity();
  p.g.head(3) << -1.0, -1.0, -1.0;
  for (int k = 0; k < 4; ++k) {
    p.A.row(k).head(3) << 1.0, 1.0, 1.0;
    p.b(k) = 1.0;
  }
  p.A.row(3) *= 3.0;
  p.b(3) *= 3.0;
  p.lb(2) = p.ub(2) = 0.25;
  Solver solver;
  Result r;
  ASSERT_EQ(solver.solve(p, r), QpStatus::kOptimal);
  EXPECT_NEAR(r.x(0), 0.375, 1e-12);
  EXPECT_NEAR(r.x(1), 0.375, 1e-12);
  EXPECT_NEAR(r.x(2), 0.25, 1e-15);
  EXPECT_LE(check_kkt(p, r).max(), 1e-12);
}

TEST(QpSolver, RankDeficientLeastSquaresSatisfiesUnregularisedKkt) {
  // min (x0 + x1 - 2)^2 with a zero direction: any x0 + x1 = 2 is optimal, bounded box.
  Problem p;
  p.reset(2, 0);
  Eigen::Matrix<double, 1, 2> C;
  C << 1.0, 1.0;
  Eigen::Matrix<double, 1, 1> d;
  d << 2.0;
  p.set_least_squares(C, d);
  p.lb.head(2).setConstant(-5.0);
  p.ub.head(2).setConstant(5.0);
  Solver solver;
  Result r;
  ASSERT_EQ(solver.solve(p, r), QpStatus::kOptimal);
  EXPECT_GT(r.proximal_rounds, 0);
  EXPECT_NEAR(r.x(0) + r.x(1), 2.0, 1e-9);
  EXPECT_LE(check_kkt(p, r).max(), 1e-10);
  // H = 0: a linear program in a box.
  p.H.setZero();
  p.g.head(2) << 1.0, -2.0;
  ASSERT_EQ(solver.solve(p, r), QpStatus::kOptimal);
  EXPECT_NEAR(r.x(0), -5.0, 1e-9);
  EXPECT_NEAR(r.x(1), 5.0, 1e-9);
  EXPECT_LE(check_kkt(p, r).max(), 1e-9);
}

TEST(QpSolver, ContradictoryConstraintsAreInfeasible) {
  Solver solver;
  Result r;
  Problem p;
  // x0 + x1 <= 1 and x0 + x1 >= 2.
  p.reset(2, 2);
  p.H.topLeftCorner(2, 2).setIdentity();
  p.A.row(0).head(2) << 1.0, 1.0;
  p.b(0) = 1.0;
  p.A.row(1).head(2) << -1.0, -1.0;
  p.b(1) = -2.0;
  EXPECT_EQ(solver.solve(p, r), QpStatus::kInfeasible);
  // A general inequality against the box: x0 >= 3 with x0 <= 1.
  p.reset(2, 1);
  p.H.topLeftCorner(2, 2).setIdentity();
  p.ub(0) = 1.0;
  p.A.row(0).head(2) << -1.0, 0.0;
  p.b(0) = -3.0;
  EXPECT_EQ(solver.solve(p, r), QpStatus::kInfeasible);
  // Three half-planes with empty intersection (no two of them contradict alone).
  p.reset(2, 3);
  p.H.topLeftCorner(2, 2).setIdentity();
  p.A.row(0).head(2) << -1.0, 0.0;  // x >= 0
  p.b(0) = 0.0;
  p.A.row(1).head(2) << 0.0, -1.0;  // y >= 0
  p.b(1) = 0.0;
  p.A.row(2).head(2) << 1.0, 1.0;  // x + y <= -1
  p.b(2) = -1.0;
  EXPECT_EQ(solver.solve(p, r), QpStatus::kInfeasible);
  // 0 x <= -1.
  p.reset(1, 1);
  p.H(0, 0) = 1.0;
  p.b(0) = -1.0;
  EXPECT_EQ(solver.solve(p, r), QpStatus::kInfeasible);
  // Semidefinite H does not change the verdict.
  p.reset(2, 2);
  p.A.row(0).head(2) << 1.0, 1.0;
  p.b(0) = 1.0;
  p.A.row(1).head(2) << -1.0, -1.0;
  p.b(1) = -2.0;
  p.lb.head(2).setConstant(-1.0);
  p.ub.head(2).setConstant(1.0);
  EXPECT_EQ(solver.solve(p, r), QpStatus::kInfeasible);
}

TEST(QpSolver, RandomInfeasibleProblemsAreNeverOptimal) {
  Generator gen(7);
  Solver solver;
  Problem p;
  Result r;
  for (int t = 0; t < 2000; ++t) {
    random_feasible(gen, p);
    if (p.m + 2 > kMaxM) p.m = kMaxM - 2;
    // Append a pair a x <= beta and -a x <= -beta - gap: contradictory.
    const int k = p.m;
    p.m += 2;
    for (int c = 0; c < p.n; ++c) p.A(k, c) = gen.normal();
    p.b(k) = gen.normal();
    p.A.row(k + 1) = -p.A.row(k);
    p.b(k + 1) = -p.b(k) - gen.uniform(1e-3, 1.0);
    if (p.A.row(k).head(p.n).norm() < 1e-3) continue;
    ASSERT_EQ(solver.solve(p, r), QpStatus::kInfeasible) << "problem " << t;
  }
}

TEST(QpSolver, InvalidInput) {
  Solver solver;
  Result r;
  Problem p;
  p.reset(2, 1);
  p.H.topLeftCorner(2, 2).setIdentity();
  Problem bad = p;
  bad.g(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  bad = p;
  bad.H(1, 1) = kInf;
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  bad = p;
  bad.A(0, 1) = -kInf;
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  bad = p;
  bad.lb(0) = 1.0;
  bad.ub(0) = 0.0;
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  bad = p;
  bad.ub(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  bad = p;
  bad.H(0, 0) = -1.0;  // not convex
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  bad = p;
  bad.n = kMaxN + 1;
  EXPECT_EQ(solver.solve(bad, r), QpStatus::kInvalidInput);
  EXPECT_EQ(solver.solve(p, r), QpStatus::kOptimal);
}

TEST(QpSolver, WarmStartGivesSameAnswerInFewerIterations) {
  Generator gen(99);
  Solver solver;
  Problem p;
  Result cold;
  Result warm;
  int fewer = 0;
  int compared = 0;
  for (int t = 0; t < 2000; ++t) {
    random_feasible(gen, p);
    ASSERT_EQ(solver.solve(p, cold), QpStatus::kOptimal);
    if (cold.active_count == 0 || cold.proximal_rounds > 0) continue;
    // Same problem from its own active set: one KKT solve.
    warm = cold;
    ASSERT_EQ(solver.solve_warm(p, warm), QpStatus::kOptimal);
    EXPECT_LT((warm.x.head(p.n) - cold.x.head(p.n)).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_EQ(warm.iterations, 1);
    // A slightly changed gradient (the next control tick): same answer as a cold solve.
    for (int i = 0; i < p.n; ++i) p.g(i) += 1e-3 * gen.normal();
    Result fresh;
    ASSERT_EQ(solver.solve(p, fresh), QpStatus::kOptimal);
    ASSERT_EQ(solver.solve_warm(p, warm), QpStatus::kOptimal);
    EXPECT_LT((warm.x.head(p.n) - fresh.x.head(p.n)).lpNorm<Eigen::Infinity>(), 1e-8);
    EXPECT_LE(check_kkt(p, warm).max(), kKktTolerance);
    ++compared;
    fewer += warm.iterations < fresh.iterations ? 1 : 0;
    EXPECT_LE(warm.iterations, fresh.iterations + 1);
  }
  std::printf("[qp] warm start: fewer iterations in %d of %d perturbed problems\n", fewer, compared);
  EXPECT_GT(fewer, compared * 9 / 10);
}

TEST(QpSolver, SolveAllocatesNothing) {
  Generator gen(5);
  Solver solver;
  Problem p;
  Result r;
  for (int t = 0; t < 200; ++t) {
    random_feasible(gen, p);
    long count = 0;
    {
      testing::AllocationGuard guard;
      solver.solve(p, r);
      solver.solve_warm(p, r);
      count = guard.count();
    }
    ASSERT_EQ(count, 0) << "problem " << t;
  }
}

}  // namespace
}  // namespace helix
