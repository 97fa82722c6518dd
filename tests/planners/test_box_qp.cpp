// The bounds-only QP (box_qp.hpp) on seeded random problems: the KKT conditions checked here
// independently, the same minimiser as the general QP solver, IK-shaped problems (J^T J + mu I
// of rank 6 + damping), bad input, and no allocation.
#include "helix/planners/box_qp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "allocation_counter.hpp"
#include "helix/planners/qp_solver.hpp"

namespace helix {
namespace {

constexpr int kN = 7;
using Vec = Eigen::Matrix<double, kN, 1>;
using Mat = Eigen::Matrix<double, kN, kN>;
using Jac = Eigen::Matrix<double, 6, kN>;

struct Problem {
  Mat H;
  Vec g, lb, ub;
};

// Least squares |J x - e|^2 + mu |x|^2 like a damped IK step (rank 6 + mu: mu from 1e-6 to 1e3),
// with boxes that contain 0 (IK's) or not (move_point's, around a moving joint), some infinite.
Problem random_problem(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Jac J;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < kN; ++c) J(r, c) = normal(rng);
  }
  Eigen::Matrix<double, 6, 1> e;
  for (int r = 0; r < 6; ++r) e(r) = 3.0 * normal(rng);
  const double mu = std::pow(10.0, -6.0 + 9.0 * unit(rng));
  Problem p;
  p.H = J.transpose() * J;
  p.H.diagonal().array() += mu;
  p.g = -(J.transpose() * e);
  const bool contains_zero = unit(rng) < 0.7;
  for (int i = 0; i < kN; ++i) {
    const double centre = contains_zero ? 0.0 : normal(rng);
    const double lo = centre - 2.0 * unit(rng), hi = centre + 2.0 * unit(rng);
    p.lb(i) = unit(rng) < 0.1 ? -std::numeric_limits<double>::infinity() : std::min(lo, contains_zero ? 0.0 : lo);
    p.ub(i) = unit(rng) < 0.1 ? std::numeric_limits<double>::infinity() : std::max(hi, contains_zero ? 0.0 : hi);
  }
  return p;
}

// Max violation of: bounds, and for each variable gradient = 0 (free), >= 0 (at lb), <= 0 (at ub).
double kkt_residual(const Problem& p, const Vec& x) {
  const Vec grad = p.H * x + p.g;
  const double scale = 1.0 + p.g.lpNorm<Eigen::Infinity>() + (p.H * x).lpNorm<Eigen::Infinity>();
  double worst = 0.0;
  for (int i = 0; i < kN; ++i) {
    worst = std::max({worst, p.lb(i) - x(i), x(i) - p.ub(i)});
    const bool at_lb = x(i) == p.lb(i), at_ub = x(i) == p.ub(i);
    double violation = std::abs(grad(i));
    if (at_lb) violation = std::max(0.0, -grad(i));
    if (at_ub) violation = std::max(0.0, grad(i));
    if (at_lb && at_ub) violation = 0.0;
    worst = std::max(worst, violation / scale);
  }
  return worst;
}

TEST(BoxQp, RandomProblemsSatisfyKktAndMatchTheGeneralSolver) {
  std::mt19937_64 rng(20261213);
  QpSolver<kN, 1> general;
  QpProblem<kN, 1> gp;
  QpResult<kN, 1> gr;
  double worst_kkt = 0.0, worst_difference = 0.0;
  int most_iterations = 0;
  constexpr int kProblems = 20000;
  for (int t = 0; t < kProblems; ++t) {
    const Problem p = random_problem(rng);
    const BoxQpResult<kN> r = solve_box_qp<kN>(p.H, p.g, p.lb, p.ub);
    ASSERT_EQ(r.status, BoxQpStatus::kOptimal) << "problem " << t;
    const double kkt = kkt_residual(p, r.x);
    ASSERT_LE(kkt, 1e-12) << "problem " << t;
    worst_kkt = std::max(worst_kkt, kkt);
    most_iterations = std::max(most_iterations, r.iterations);
    // Strictly convex: one minimiser, which the general solver must find too.
    gp.reset(kN, 0);
    gp.H = p.H;
    gp.g = p.g;
    gp.lb = p.lb;
    gp.ub = p.ub;
    ASSERT_EQ(general.solve(gp, gr), QpStatus::kOptimal) << "problem " << t;
    const double difference = (r.x - gr.x.head<kN>()).lpNorm<Eigen::Infinity>() / (1.0 + r.x.lpNorm<Eigen::Infinity>());
    ASSERT_LE(difference, 1e-7) << "problem " << t;
    worst_difference = std::max(worst_difference, difference);
  }
  std::printf("[box qp] %d problems: worst KKT residual %.3g, worst difference to qp_solver %.3g, most iterations %d\n",
              kProblems, worst_kkt, worst_difference, most_iterations);
}

TEST(BoxQp, AnUnconstrainedMinimumInsideTheBoxIsTakenInOneIteration) {
  Mat H = Mat::Identity() * 2.0;
  Vec g = Vec::Constant(-1.0);  // minimum at 0.5 in every coordinate
  const BoxQpResult<kN> r = solve_box_qp<kN>(H, g, Vec::Constant(-1.0), Vec::Constant(1.0));
  ASSERT_EQ(r.status, BoxQpStatus::kOptimal);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.active_count, 0);
  EXPECT_TRUE(r.x.isApprox(Vec::Constant(0.5), 1e-15));
  // The same with the box cutting it at 0.2: every variable at its upper bound, exactly.
  const BoxQpResult<kN> cut = solve_box_qp<kN>(H, g, Vec::Constant(-1.0), Vec::Constant(0.2));
  ASSERT_EQ(cut.status, BoxQpStatus::kOptimal);
  EXPECT_EQ(cut.active_count, kN);
  EXPECT_EQ(cut.x, Vec::Constant(0.2));
}

TEST(BoxQp, BadInputIsRefused) {
  const Mat H = Mat::Identity();
  const Vec g = Vec::Zero(), lb = Vec::Constant(-1.0), ub = Vec::Constant(1.0);
  Vec bad = g;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_box_qp<kN>(H, bad, lb, ub).status, BoxQpStatus::kInvalidInput);
  EXPECT_EQ(solve_box_qp<kN>(H, g, bad, ub).status, BoxQpStatus::kInvalidInput);
  EXPECT_EQ(solve_box_qp<kN>(H, g, ub, lb).status, BoxQpStatus::kInvalidInput);  // lb > ub
  Mat indefinite = H;
  indefinite(2, 2) = -1.0;
  EXPECT_EQ(solve_box_qp<kN>(indefinite, g, lb, ub).status, BoxQpStatus::kInvalidInput);
}

TEST(BoxQp, AllocatesNothing) {
  std::mt19937_64 rng(5);
  const Problem p = random_problem(rng);
  const testing::AllocationGuard guard;
  for (int t = 0; t < 100; ++t) {
    const BoxQpResult<kN> r = solve_box_qp<kN>(p.H, p.g, p.lb, p.ub);
    ASSERT_EQ(r.status, BoxQpStatus::kOptimal);
  }
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
}  // namespace helix
