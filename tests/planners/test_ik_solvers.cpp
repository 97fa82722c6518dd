// The seed's IK solvers (chapter 1 h-j, DLS) on its cases 1 and 2, and `best` on random
// reachable targets; statuses for bad input; no allocation in solve() or step().
//
// Targets: case 1 is the seed's T_sd (1.7) orthonormalised by SVD (the seed prints it to 4
// decimals, so it is not rigid to 1e-6). Case 2 is fk of the theta the seed quotes for it,
// [0.01 0.02 0.03 -0.1 0.05 0.06 0.07] (it matches (1.8) to 4e-5): with it, Newton, transpose
// and redundancy reproduce the seed's case-2 answers to the printed 4 decimals.
// Case-1 start: the seed prints [0 -pi/2 0 -pi/2 0 0]; from there Newton wanders to a far
// branch (q ~ 25 rad). Its quoted answers are reproduced (to ~2e-3) from [0 +pi/2 0 -pi/2 0 0 0],
// so we test both: the printed start for "converges to the pose", the +pi/2 one for the seed's
// numbers.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/ik_best.hpp"
#include "helix/planners/ik_dls.hpp"
#include "helix/planners/ik_newton.hpp"
#include "helix/planners/ik_redundancy.hpp"
#include "helix/planners/ik_transpose.hpp"

namespace helix {
namespace {

using Q = JointVector<7>;
constexpr double kPi = std::numbers::pi;

const ArmModel<7>& panda() {
  static const ArmModel<7> model =
      make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml"), "flange");
  return model;
}

Q make_q(double a, double b, double c, double d, double e, double f, double g) {
  Q q;
  q << a, b, c, d, e, f, g;
  return q;
}

Mat4 orthonormalised(Mat4 T) {
  const Eigen::JacobiSVD<Mat3> svd(T.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  T.topLeftCorner<3, 3>() = svd.matrixU() * svd.matrixV().transpose();
  return T;
}

Mat4 case1_target() {
  Mat4 T;
  T << 0.3862, -0.2690, -0.8823, 0.4225,  //
      0.8917, 0.3535, 0.2826, 0.3776,     //
      0.2359, -0.8959, 0.3764, -0.0874,   //
      0, 0, 0, 1;
  return orthonormalised(T);
}

Mat4 case2_seed_print() {
  Mat4 T;
  T << -0.0198, 0.9980, -0.0601, 0.1339,  //
      0.9998, 0.0199, 0.0012, 0.0097,     //
      0.0024, -0.0601, -0.9982, 0.9263,   //
      0, 0, 0, 1;
  return T;
}

const Q kCase2Theta = make_q(0.01, 0.02, 0.03, -0.1, 0.05, 0.06, 0.07);
Mat4 case2_target() { return fk(panda(), kCase2Theta); }

const Q kCase1Start = make_q(0, -kPi / 2, 0, -kPi / 2, 0, 0, 0);       // as printed
const Q kCase1StartSeed = make_q(0, kPi / 2, 0, -kPi / 2, 0, 0, 0);    // reproduces its numbers
const Q kCase2Start = make_q(0, 1, 0, -0.5, 0, 0, 0);

void expect_pose(const IkResult<7>& r, const Mat4& T_sd, double tolerance = 1e-4) {
  EXPECT_LE(r.position_error_m, tolerance);
  EXPECT_LE(r.orientation_error_rad, tolerance);
  const Mat4 T = fk(panda(), r.q);
  EXPECT_LE((T - T_sd).cwiseAbs().maxCoeff(), tolerance) << T;
}

void expect_near_q(const Q& q, const Q& expected, double tolerance) {
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(q(i), expected(i), tolerance) << "joint " << i + 1;
}

// Converged, or converged outside the limits: the pose is reached either way.
void expect_pose_status(const IkResult<7>& r) {
  EXPECT_TRUE(r.status == IkStatus::kConverged || r.status == IkStatus::kJointLimit) << to_string(r.status);
  EXPECT_EQ(r.status == IkStatus::kConverged, within_limits(panda(), r.q));
}

TEST(IkSeedTargets, Case2TargetIsFkOfItsTheta) {
  EXPECT_LE((case2_target() - case2_seed_print()).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_FALSE(is_rigid_transform(case2_seed_print()));  // why the test does not use the print
}

TEST(IkNewton, Case1FromPrintedStartReachesPose) {
  const IkResult<7> r = IkNewton<7>(panda()).solve(case1_target(), kCase1Start);
  expect_pose_status(r);
  expect_pose(r, case1_target());
}

TEST(IkNewton, Case1ReproducesSeedAnswer) {
  const IkResult<7> r = IkNewton<7>(panda()).solve(case1_target(), kCase1StartSeed);
  expect_pose(r, case1_target());
  expect_near_q(r.q, make_q(0.5642, 1.8297, -0.1648, -0.6123, 1.3935, 0.7434, 0.4404), 5e-3);
  // q2 = 1.83 rad is past the Panda's 101 degrees: the seed's answer leaves the limits too.
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
}

TEST(IkNewton, Case2LeavesJointLimitsAsTheSeedSays) {
  const IkResult<7> r = IkNewton<7>(panda()).solve(case2_target(), kCase2Start);
  expect_pose(r, case2_target());
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
  expect_near_q(r.q, make_q(-3.2855, 12.1961, 5.6213, 18.3704, 2.4528, -6.5735, 4.8143), 1e-3);
}

TEST(IkTranspose, Case1ReachesPose) {
  for (const Q& start : {kCase1Start, kCase1StartSeed}) {
    const IkResult<7> r = IkTranspose<7>(panda()).solve(case1_target(), start);
    expect_pose_status(r);
    expect_pose(r, case1_target());
  }
  const IkResult<7> r = IkTranspose<7>(panda()).solve(case1_target(), kCase1StartSeed);
  expect_near_q(r.q, make_q(0.3642, 1.8267, 0.3159, -0.6573, 0.8888, 0.8956, 0.4970), 5e-3);
}

TEST(IkTranspose, Case2StaysNearTheSmallAngles) {
  const IkResult<7> r = IkTranspose<7>(panda()).solve(case2_target(), kCase2Start);
  expect_pose(r, case2_target());
  EXPECT_EQ(r.status, IkStatus::kConverged);
  expect_near_q(r.q, make_q(0.0046, 0.0208, 0.0369, -0.0985, 0.0491, 0.0593, 0.0706), 2e-4);
}

TEST(IkRedundancy, Case1ReachesPose) {
  const IkResult<7> a = IkRedundancy<7>(panda()).solve(case1_target(), kCase1Start);
  expect_pose_status(a);
  expect_pose(a, case1_target());
  const IkResult<7> r = IkRedundancy<7>(panda()).solve(case1_target(), kCase1StartSeed);
  expect_pose(r, case1_target());
  expect_near_q(r.q, make_q(0.5631, 1.8295, -0.1622, -0.6124, 1.3906, 0.7442, 0.4405), 5e-3);
}

TEST(IkRedundancy, Case2MatchesSeedFarBranch) {
  const IkResult<7> r = IkRedundancy<7>(panda()).solve(case2_target(), kCase2Start);
  expect_pose(r, case2_target());
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
  expect_near_q(r.q, make_q(-3.3297, 12.1911, 5.6309, 18.3437, 2.4948, -6.5875, 4.8244), 1e-3);
}

TEST(IkRedundancy, NullSpaceTermRaisesVolume) {
  // The null-space motion alone must not lower V to first order: grad V . N grad V >= 0.
  const Q q = make_q(0.3, 0.5, -0.2, -1.5, 0.4, 1.2, 0.1);
  const JointVector<7> g = IkRedundancy<7>::volume_gradient(panda(), q);
  const Jacobian<7> J = jacobian_space(panda(), q);
  const Eigen::Matrix<double, 7, 6> J_pinv = pseudo_inverse<7>(J);
  const Eigen::Matrix<double, 7, 7> N = Eigen::Matrix<double, 7, 7>::Identity() - J_pinv * J;
  EXPECT_GT(g.dot(N * g), 0.0);
  EXPECT_LE((J * (N * g)).norm(), 1e-9);  // and it does not move the tool
}

TEST(IkDls, Case1ReachesPose) {
  const IkResult<7> r = IkDls<7>(panda()).solve(case1_target(), kCase1StartSeed);
  expect_pose(r, case1_target());
  expect_near_q(r.q, make_q(0.5642, 1.8297, -0.1648, -0.6123, 1.3935, 0.7434, 0.4404), 5e-3);
  // From the printed start DLS (k = 0.1) settles in a local minimum about 0.12 m from the target
  // and says so (max_iterations within the default 100; stalled once the step vanishes).
  const IkResult<7> a = IkDls<7>(panda()).solve(case1_target(), kCase1Start);
  EXPECT_EQ(a.status, IkStatus::kMaxIterations);
  IkOptions more;
  more.max_iterations = 5000;
  EXPECT_EQ(IkDls<7>(panda(), more).solve(case1_target(), kCase1Start).status, IkStatus::kStalled);
  EXPECT_GT(a.position_error_m, 0.05);
  EXPECT_TRUE(a.q.allFinite());
}

TEST(IkDls, Case2StaysNearTheSmallAngles) {
  IkDls<7> dls(panda());
  const IkResult<7> r = dls.solve(case2_target(), kCase2Start);
  expect_pose(r, case2_target());
  EXPECT_EQ(r.status, IkStatus::kConverged);
  EXPECT_GT(dls.damped_iterations(), 0);
  // The seed: [0.0195 0.0206 0.0182 -0.0989 0.0519 0.0595 0.0696] (its damping k is not given;
  // ours is 0.1).
  expect_near_q(r.q, make_q(0.0195, 0.0206, 0.0182, -0.0989, 0.0519, 0.0595, 0.0696), 1e-3);
}

TEST(IkStepwise, StepByStepEqualsSolve) {
  IkNewton<7> a(panda());
  IkNewton<7> b(panda());
  const IkResult<7> whole = a.solve(case2_target(), kCase2Start);
  ASSERT_EQ(b.init(case2_target(), kCase2Start), IkStatus::kRunning);
  int steps = 0;
  IkStatus s = IkStatus::kRunning;
  while ((s = b.step()) == IkStatus::kRunning) ++steps;
  EXPECT_EQ(s, whole.status);
  EXPECT_EQ(steps + 1, whole.iterations);
  EXPECT_EQ(b.result().q, whole.q);
  EXPECT_EQ(b.step(), whole.status);  // a finished solve stays finished
}

struct CountingSink : IkTraceSink<7> {
  std::vector<IkTraceRow<7>> rows;
  void record(const IkTraceRow<7>& row) override { rows.push_back(row); }
};

TEST(IkTrace, OneRowPerIteration) {
  CountingSink sink;
  IkDls<7> dls(panda());
  dls.set_trace(&sink);
  const IkResult<7> r = dls.solve(case2_target(), kCase2Start);
  ASSERT_EQ(static_cast<int>(sink.rows.size()), r.iterations + 1);  // plus the start
  EXPECT_EQ(sink.rows.back().q, r.q);
  EXPECT_EQ(sink.rows.front().q, kCase2Start);
  EXPECT_DOUBLE_EQ(sink.rows.back().position_error_m, r.position_error_m);
}

template <typename Solver>
void expect_invalid_inputs(Solver& solver) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Mat4 T_nan = case1_target();
  T_nan(1, 3) = nan;
  Mat4 T_inf = case1_target();
  T_inf(0, 0) = inf;
  Mat4 T_scaled = case1_target();
  T_scaled.topLeftCorner<3, 3>() *= 1.01;
  Mat4 T_row = case1_target();
  T_row(3, 0) = 0.5;
  Q q_nan = kCase2Start;
  q_nan(3) = nan;
  for (const Mat4& T : {T_nan, T_inf, T_scaled, T_row, case2_seed_print()}) {
    const IkResult<7> r = solver.solve(T, kCase2Start);
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_TRUE(r.q.allFinite());
    EXPECT_EQ(r.iterations, 0);
  }
  const IkResult<7> r = solver.solve(case1_target(), q_nan);
  EXPECT_EQ(r.status, IkStatus::kInvalidInput);
  EXPECT_TRUE(r.q.allFinite());
}

TEST(IkInvalidInput, EverySolverRejectsNanInfAndNonRigid) {
  IkNewton<7> newton(panda());
  IkTranspose<7> transpose(panda());
  IkRedundancy<7> redundancy(panda());
  IkDls<7> dls(panda());
  IkBest<7> best(panda());
  expect_invalid_inputs(newton);
  expect_invalid_inputs(transpose);
  expect_invalid_inputs(redundancy);
  expect_invalid_inputs(dls);
  expect_invalid_inputs(best);
}

std::vector<Q> random_configurations(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Q> out;
  for (int k = 0; k < count; ++k) {
    Q q;
    for (int i = 0; i < 7; ++i) {
      q(i) = std::uniform_real_distribution<double>(panda().q_min_rad(i), panda().q_max_rad(i))(rng);
    }
    out.push_back(q);
  }
  return out;
}

TEST(IkBest, RandomReachableTargetsAllSolvedInsideLimits) {
  IkBestOptions options;
  options.time_budget_us = 1e9;  // the iteration caps decide: deterministic
  IkBest<7> best(panda(), options);
  const Q q_mid = 0.5 * (panda().q_min_rad + panda().q_max_rad);
  for (const Q& q_true : random_configurations(300, 42)) {
    const Mat4 T_sd = fk(panda(), q_true);
    const IkResult<7> r = best.solve(T_sd, q_mid);
    ASSERT_EQ(r.status, IkStatus::kConverged) << q_true.transpose();
    EXPECT_TRUE(within_limits(panda(), r.q));
    EXPECT_LE(r.position_error_m, 1e-6);
    EXPECT_LE(r.orientation_error_rad, 1e-6);
    EXPECT_LE((fk(panda(), r.q) - T_sd).cwiseAbs().maxCoeff(), 2e-6);
  }
}

// Every iterate inside the limits (bounded steps, not clamping afterwards), traced.
struct LimitSink : IkTraceSink<7> {
  int outside = 0;
  int rows = 0;
  void record(const IkTraceRow<7>& row) override {
    ++rows;
    if (!within_limits(panda(), row.q)) ++outside;
  }
};

TEST(IkBest, EveryIterateInsideLimitsAndDeterministic) {
  IkBestOptions options;
  options.time_budget_us = 1e9;
  options.use_analytic = false;  // the iterative path and its bounded (QP) steps are under test
  IkBest<7> best(panda(), options);
  LimitSink sink;
  best.set_trace(&sink);
  const Q q_mid = 0.5 * (panda().q_min_rad + panda().q_max_rad);
  int qp_solves = 0;
  for (const Q& q_true : random_configurations(50, 7)) {
    const Mat4 T_sd = fk(panda(), q_true);
    const IkResult<7> first = best.solve(T_sd, q_mid);
    qp_solves += best.qp_solves();
    const IkResult<7> second = best.solve(T_sd, q_mid);
    EXPECT_EQ(first.q, second.q);
    EXPECT_EQ(first.iterations, second.iterations);
  }
  EXPECT_GT(sink.rows, 0);
  EXPECT_EQ(sink.outside, 0);
  EXPECT_GT(qp_solves, 0);  // the bounded path was exercised
}

TEST(IkBest, SeedOutsideLimitsIsMovedInside) {
  Q q_far = kCase2Start;
  q_far(1) = 3.0;  // past 101 degrees
  IkBest<7> best(panda());
  const IkResult<7> r = best.solve(case2_target(), q_far);
  EXPECT_EQ(r.status, IkStatus::kConverged);
  EXPECT_TRUE(within_limits(panda(), r.q));
}

TEST(IkBest, UnreachableTargetEndsWithinCaps) {
  Mat4 T_far = Mat4::Identity();
  T_far(0, 3) = 3.0;  // 3 m away: out of reach
  IkBestOptions options;
  options.max_iterations = 500;
  IkBest<7> best(panda(), options);
  const IkResult<7> r = best.solve(T_far, kCase2Start);
  EXPECT_EQ(r.status, IkStatus::kMaxIterations);
  EXPECT_LE(r.iterations, 500);
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_TRUE(within_limits(panda(), r.q));
}

// A target so far away that its error overflows to infinity is never reported converged
// (once it was: the unmeasured error read as 0).
TEST(IkBest, ATargetWhoseErrorOverflowsNeverConverges) {
  for (const double distance : {1e155, 1e200, 1e300}) {
    Mat4 T_far = Mat4::Identity();
    T_far(0, 3) = distance;
    IkBestOptions options;
    options.max_iterations = 200;
    IkBest<7> best(panda(), options);
    const IkResult<7> r = best.solve(T_far, kCase2Start);
    EXPECT_NE(r.status, IkStatus::kConverged) << distance;
    EXPECT_FALSE(r.position_error_m <= options.tolerance) << distance;
    EXPECT_TRUE(r.q.allFinite()) << distance;
  }
}

template <typename Solver>
void expect_no_allocation(Solver& solver, const Mat4& T_sd, const Q& start) {
  solver.solve(T_sd, start);  // warm-up: nothing lazy may allocate later
  {
    testing::AllocationGuard guard;
    solver.solve(T_sd, start);
    EXPECT_EQ(guard.count(), 0);
  }
  {
    testing::AllocationGuard guard;
    solver.init(T_sd, start);
    for (int k = 0; k < 20 && solver.step() == IkStatus::kRunning; ++k) {
    }
    EXPECT_EQ(guard.count(), 0);
  }
}

TEST(IkAllocation, SolveAndStepAllocateNothing) {
  IkNewton<7> newton(panda());
  IkTranspose<7> transpose(panda());
  IkRedundancy<7> redundancy(panda());
  IkDls<7> dls(panda());
  IkBest<7> best(panda());
  expect_no_allocation(newton, case2_target(), kCase2Start);
  expect_no_allocation(transpose, case2_target(), kCase2Start);
  expect_no_allocation(redundancy, case2_target(), kCase2Start);
  expect_no_allocation(dls, case2_target(), kCase2Start);
  expect_no_allocation(best, case1_target(), kCase1Start);
}

}  // namespace
}  // namespace helix
