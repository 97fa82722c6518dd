// The closed-form IK solvers (planners/ik_analytic_*.hpp) and the family detection.
//
// Round trips: seeded random configurations inside the limits, half of them within 0.05 rad of
// a set where the closed form degenerates; FK of each is the target, the free joint (q7) is the
// true one. Every returned branch must reproduce the target by the PoE reference FK
// (fk_space_poe, not the factored FK the solvers verify with) to 1e-10, and the true q must be
// among the branches to 1e-9, or, where the problem amplifies the target's own round-off past
// that (within about 1e-5 rad of a singular set), to 1e-14 / sigma_min of the Jacobian of the
// joints solved for. HELIX_IK_ANALYTIC_COUNT sets the count for every arm (default 1,000,000
// for the Panda, 300,000 for each UR, 100,000 for the FR3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

#include "allocation_counter.hpp"
#include "helix/model/robot_model_loader.hpp"
#include <Eigen/SVD>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/planners/arm_family.hpp"
#include "helix/planners/ik_analytic.hpp"
#include "helix/planners/ik_best.hpp"

namespace helix {
namespace {

constexpr double kPi = std::numbers::pi;

template <int N>
ArmModel<N> load(const std::string& path, const std::string& tool = "") {
  return make_arm_model<N>(config::load_robot_model(path), tool);
}

const ArmModel<7>& panda() {
  static const ArmModel<7> m = load<7>(HELIX_SOURCE_DIR "/config/panda.yaml");
  return m;
}
const ArmModel<7>& fr3() {
  static const ArmModel<7> m = load<7>(HELIX_SOURCE_DIR "/tests/planners/data/fr3.yaml");
  return m;
}
const ArmModel<6>& ur5e() {
  static const ArmModel<6> m = load<6>(HELIX_SOURCE_DIR "/tests/planners/data/ur5e.yaml");
  return m;
}
const ArmModel<6>& ur10e() {
  static const ArmModel<6> m = load<6>(HELIX_SOURCE_DIR "/tests/planners/data/ur10e.yaml");
  return m;
}

long count_from_env(long fallback) {
  const char* s = std::getenv("HELIX_IK_ANALYTIC_COUNT");
  return s != nullptr ? std::atol(s) : fallback;
}

template <int N>
double max_wrapped_difference(const JointVector<N>& a, const JointVector<N>& b) {
  double d = 0.0;
  for (int i = 0; i < N; ++i) d = std::max(d, std::abs(subproblem::wrap_angle(a(i) - b(i))));
  return d;
}

template <int N>
JointVector<N> uniform_inside(const ArmModel<N>& m, std::mt19937_64& rng) {
  JointVector<N> q;
  for (int i = 0; i < N; ++i) q(i) = std::uniform_real_distribution<double>(m.q_min_rad(i), m.q_max_rad(i))(rng);
  return q;
}

// A joint value near a singular value: uniform within 0.05 rad of it, inside the limits
// (whole turns allowed). False when no part of that neighbourhood is inside the limits.
template <int N>
bool near_value(const ArmModel<N>& m, int joint, double value, std::mt19937_64& rng, double& out) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    double x = value + std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
    for (int k = -2; k <= 2; ++k) {
      const double y = x + 2.0 * kPi * k;
      if (y >= m.q_min_rad(joint) && y <= m.q_max_rad(joint)) {
        out = y;
        return true;
      }
    }
  }
  return false;
}

struct SingularSet {
  const char* name;
  int joint;
  double value;
};

// The sets with some value within 0.05 rad inside the joint's limits (whole turns allowed).
template <int N>
std::vector<SingularSet> inside_limits(const ArmModel<N>& m, const std::vector<SingularSet>& sets) {
  std::vector<SingularSet> out;
  for (const SingularSet& s : sets) {
    bool any = false;
    for (int k = -2; k <= 2; ++k) {
      const double y = s.value + 2.0 * kPi * k;
      any = any || (y + 0.05 >= m.q_min_rad(s.joint) && y - 0.05 <= m.q_max_rad(s.joint));
    }
    if (any) out.push_back(s);
    std::printf("%s: %s q%d = %.6f\n", any ? "sampled" : "outside the limits", s.name, s.joint + 1, s.value);
  }
  return out;
}

// The q4 values where |W - S| (shoulder to wrist point, a function of q4 alone) is extremal:
// elbow folded and stretched. Found here by scanning that distance, independently of the solver.
std::vector<double> elbow_extremes(const ArmModel<7>& m) {
  const ArmFamilyReport r = detect_arm_family(m);
  auto distance = [&](double q4) {
    const Mat4 E = exp6(Twist(m.S_space.col(3) * q4));
    return (E.topLeftCorner<3, 3>() * r.panda.wrist + E.topRightCorner<3, 1>() - r.panda.shoulder).norm();
  };
  std::vector<double> out;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x0 = -kPi + 2.0 * kPi * (i - 1) / n, x1 = -kPi + 2.0 * kPi * i / n, x2 = -kPi + 2.0 * kPi * (i + 1) / n;
    const double f0 = distance(x0), f1 = distance(x1), f2 = distance(x2);
    if ((f1 > f0 && f1 >= f2) || (f1 < f0 && f1 <= f2)) out.push_back(x1);
  }
  return out;
}

// The q4 where axis 5 passes through the shoulder point (the frame of a and m degenerates).
std::vector<double> axis5_through_shoulder(const ArmModel<7>& m) {
  const ArmFamilyReport r = detect_arm_family(m);
  std::vector<double> out;
  const int n = 20000;
  auto distance = [&](double q4) {
    const Mat4 E = exp6(Twist(m.S_space.col(3) * q4));
    const Vec3 w5 = E.topLeftCorner<3, 3>() * Vec3(m.S_space.col(4).head<3>());
    const Vec3 W = E.topLeftCorner<3, 3>() * r.panda.wrist + E.topRightCorner<3, 1>();
    return (r.panda.shoulder - W).cross(w5).norm();
  };
  for (int i = 0; i < n; ++i) {
    const double x1 = -kPi + 2.0 * kPi * i / n;
    const double d = distance(x1);
    if (d < distance(x1 - 2.0 * kPi / n) && d <= distance(x1 + 2.0 * kPi / n) && d < 1e-3) out.push_back(x1);
  }
  return out;
}

std::vector<SingularSet> panda_singular_sets(const ArmModel<7>& m) {
  std::vector<SingularSet> sets = {{"q2 = 0 (axes 1 and 3 aligned)", 1, 0.0},
                                   {"q6 = 0", 5, 0.0},
                                   {"q6 = pi", 5, kPi},
                                   {"q5 = pi/2 (axis 6 in the arm plane)", 4, kPi / 2},
                                   {"q5 = -pi/2", 4, -kPi / 2}};
  for (double q4 : elbow_extremes(m)) sets.push_back({"elbow stretched or folded", 3, q4});
  for (double q4 : axis5_through_shoulder(m)) sets.push_back({"axis 5 through the shoulder", 3, q4});
  return inside_limits(m, sets);
}

// What a target computed by FK carries in round-off, in the units of the twist: about 45 ulp.
constexpr double kTargetRoundOff = 1e-14;

struct RoundTripStats {
  long beyond_1e9 = 0;     // true q farther than 1e-9 from every branch, within the conditioning bound
  double worst_scaled = 0.0;  // max of distance * sigma_min over those
  long samples = 0;
  long near_singular = 0;
  long true_q_missing = 0;
  long returned_branches = 0;
  long bad_pose = 0;
  double worst_true_q = 0.0;
  double worst_pose = 0.0;
};

template <int N>
std::string format_q(const JointVector<N>& q) {
  std::string out;
  char buf[32];
  for (int i = 0; i < N; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.17g", i == 0 ? "" : " ", q(i));
    out += buf;
  }
  return out;
}

template <int N, typename Solve>
void round_trip_one(const ArmModel<N>& m, const JointVector<N>& q, Solve&& solve, RoundTripStats& s) {
  const Mat4 T = fk_space_poe(m, q);
  AnalyticBranchSet<N> set;
  solve(T, q, set);
  double nearest = std::numeric_limits<double>::infinity();
  for (const AnalyticBranch<N>& b : set.branch) {
    if (b.status != BranchStatus::kOk && b.status != BranchStatus::kOutsideLimits) continue;
    ++s.returned_branches;
    double p = 0.0, r = 0.0;
    pose_errors(fk_space_poe(m, b.q), T, p, r);
    s.worst_pose = std::max({s.worst_pose, p, r});
    if (!(p <= 1e-10 && r <= 1e-10)) ++s.bad_pose;
    nearest = std::min(nearest, max_wrapped_difference<N>(b.q, q));
  }
  ++s.samples;
  s.worst_true_q = std::max(s.worst_true_q, nearest);
  if (nearest <= 1e-9) return;
  // Beyond 1e-9 only where the problem itself amplifies the target's round-off: then the
  // bound is kTargetRoundOff / sigma_min of the Jacobian of the joints solved for.
  ++s.beyond_1e9;
  const Jacobian<N> J = jacobian_space(m, q);
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J.template leftCols<6>());
  const double sigma_min = svd.singularValues()(5);
  s.worst_scaled = std::max(s.worst_scaled, nearest * sigma_min);
  if (!(nearest <= kTargetRoundOff / sigma_min)) {
    ++s.true_q_missing;
    if (std::getenv("HELIX_IK_ANALYTIC_VERBOSE") != nullptr) {
      std::printf("true q missing (%.3g, sigma_min %.3g): %s\n", nearest, sigma_min, format_q(q).c_str());
    }
  }
}

void print(const char* what, const RoundTripStats& s) {
  std::printf("%s: %ld configurations (%ld near a singular set), %ld branches returned, worst pose error %.2e, "
              "worst distance of the true q to a branch %.2e, beyond 1e-9 %ld (worst distance x sigma_min %.2e), "
              "true q missing %ld, bad poses %ld\n",
              what, s.samples, s.near_singular, s.returned_branches, s.worst_pose, s.worst_true_q, s.beyond_1e9,
              s.worst_scaled, s.true_q_missing, s.bad_pose);
}

template <int N, typename Solve>
RoundTripStats round_trips(const ArmModel<N>& m, const std::vector<SingularSet>& sets, long count, std::uint64_t seed,
                           Solve&& solve) {
  std::mt19937_64 rng(seed);
  RoundTripStats s;
  for (long k = 0; k < count; ++k) {
    JointVector<N> q = uniform_inside(m, rng);
    if (k % 2 == 1 && !sets.empty()) {
      const SingularSet& set = sets[static_cast<size_t>(k / 2) % sets.size()];
      double x = 0.0;
      if (near_value(m, set.joint, set.value, rng, x)) {
        q(set.joint) = x;
        ++s.near_singular;
      }
    }
    round_trip_one(m, q, solve, s);
  }
  return s;
}

// --- family detection ---------------------------------------------------------------------

TEST(ArmFamily, PandaFr3AndUrModelsAreRecognisedByTheirAxes) {
  EXPECT_EQ(detect_arm_family(panda()).family, ArmFamily::kPandaLike);
  EXPECT_EQ(detect_arm_family(load<7>(HELIX_SOURCE_DIR "/config/panda-fci.yaml")).family, ArmFamily::kPandaLike);
  EXPECT_EQ(detect_arm_family(fr3()).family, ArmFamily::kPandaLike);
  EXPECT_EQ(detect_arm_family(load<7>(HELIX_SOURCE_DIR "/config/panda.yaml", "cylinder")).family, ArmFamily::kPandaLike);
  EXPECT_EQ(detect_arm_family(ur5e()).family, ArmFamily::kUrLike);
  EXPECT_EQ(detect_arm_family(ur10e()).family, ArmFamily::kUrLike);
  EXPECT_NEAR(detect_arm_family(panda()).panda.shoulder.z(), 0.333, 1e-12);
  EXPECT_NEAR(detect_arm_family(panda()).panda.wrist.z(), 1.033, 1e-12);
}

// A model whose screw axes are moved: the family must follow the axes, not the name.
template <int N>
ArmModel<N> with_axis_moved(ArmModel<N> m, int joint, const Vec3& shift) {
  const Vec3 w = m.S_space.col(joint).template head<3>();
  m.S_space.col(joint).template tail<3>() += -w.cross(shift);
  derive_model_constants(m);
  return m;
}

template <int N>
ArmModel<N> with_axis_turned(ArmModel<N> m, int joint, const Vec3& about, double angle) {
  const Mat3 R = exp3(about.normalized() * angle);
  const Vec3 w = m.S_space.col(joint).template head<3>();
  const Vec3 r = w.cross(Vec3(m.S_space.col(joint).template tail<3>()));
  const Vec3 w2 = R * w;
  m.S_space.col(joint).template head<3>() = w2;
  m.S_space.col(joint).template tail<3>() = -w2.cross(r);
  derive_model_constants(m);
  return m;
}

TEST(ArmFamily, OffsetsAndTiltsBeyondTheToleranceMakeAnArmGeneric) {
  // Axis 3 moved 1e-6 m off the shoulder point; 1e-11 m stays within the 1e-9 tolerance.
  EXPECT_EQ(detect_arm_family(with_axis_moved(panda(), 2, Vec3(1e-6, 0, 0))).family, ArmFamily::kGeneric);
  EXPECT_EQ(detect_arm_family(with_axis_moved(panda(), 2, Vec3(1e-11, 0, 0))).family, ArmFamily::kPandaLike);
  // Axes 5 and 6 no longer intersecting.
  EXPECT_EQ(detect_arm_family(with_axis_moved(panda(), 5, Vec3(1e-6, 0, 0))).family, ArmFamily::kGeneric);
  // Axis 2 no longer perpendicular to axis 1.
  EXPECT_EQ(detect_arm_family(with_axis_turned(panda(), 1, Vec3(1, 0, 0), 1e-6)).family, ArmFamily::kGeneric);
  // Other link lengths, same structure: still panda-like.
  EXPECT_EQ(detect_arm_family(with_axis_moved(panda(), 3, Vec3(0.02, 0, 0.1))).family, ArmFamily::kPandaLike);
  // UR: axis 3 tilted out of parallel, or axis 6 moved off axis 5.
  EXPECT_EQ(detect_arm_family(with_axis_turned(ur5e(), 2, Vec3(1, 0, 0), 1e-6)).family, ArmFamily::kGeneric);
  EXPECT_EQ(detect_arm_family(with_axis_moved(ur5e(), 5, Vec3(1e-6, 0, 0))).family, ArmFamily::kGeneric);
  EXPECT_EQ(detect_arm_family(with_axis_moved(ur10e(), 2, Vec3(0.05, 0, 0.01))).family, ArmFamily::kUrLike);
  EXPECT_FALSE(detect_arm_family(with_axis_moved(panda(), 2, Vec3(1e-6, 0, 0))).detail.empty());
}

// --- panda-like --------------------------------------------------------------------------

TEST(IkAnalyticPanda, RandomAndNearSingularConfigurationsRoundTrip) {
  const ArmModel<7>& m = panda();
  const IkAnalytic<7> ik(m);
  ASSERT_TRUE(ik.available());
  const JointVector<7> q_mid = 0.5 * (m.q_min_rad + m.q_max_rad);
  const RoundTripStats s = round_trips(m, panda_singular_sets(m), count_from_env(1000000), 20260101,
                                       [&](const Mat4& T, const JointVector<7>& q, AnalyticBranchSet<7>& out) {
                                         ik.solve(T, q(6), q_mid, out);
                                       });
  print("panda", s);
  EXPECT_EQ(s.true_q_missing, 0);
  EXPECT_EQ(s.bad_pose, 0);
  EXPECT_GT(s.near_singular, s.samples / 2 - 10);
}

TEST(IkAnalyticPanda, Fr3LimitsAndToolOffsets) {
  // FR3 (q6 up to 4.52 rad: values past pi must come back shifted by a turn) with its hand, and
  // the Panda with random tool offsets from the flange.
  const ArmModel<7> fr3_hand = load<7>(HELIX_SOURCE_DIR "/tests/planners/data/fr3.yaml", "hand");
  const IkAnalytic<7> ik_fr3(fr3_hand);
  ASSERT_TRUE(ik_fr3.available());
  const JointVector<7> mid = 0.5 * (fr3_hand.q_min_rad + fr3_hand.q_max_rad);
  const RoundTripStats s = round_trips(fr3_hand, panda_singular_sets(fr3_hand), count_from_env(100000), 7,
                                       [&](const Mat4& T, const JointVector<7>& q, AnalyticBranchSet<7>& out) {
                                         ik_fr3.solve(T, q(6), mid, out);
                                       });
  print("fr3 hand", s);
  EXPECT_EQ(s.true_q_missing, 0);
  EXPECT_EQ(s.bad_pose, 0);

  std::mt19937_64 rng(99);
  for (int t = 0; t < 20; ++t) {
    ArmModel<7> m = panda();
    const Vec3 offset(std::uniform_real_distribution<double>(-0.2, 0.2)(rng),
                      std::uniform_real_distribution<double>(-0.2, 0.2)(rng),
                      std::uniform_real_distribution<double>(0.0, 0.3)(rng));
    const Vec3 axis = Vec3::Random().normalized();
    m.M_home = compose(m.M_home, make_transform(exp3(axis * std::uniform_real_distribution<double>(-3, 3)(rng)), offset));
    derive_model_constants(m);
    const IkAnalytic<7> ik(m);
    ASSERT_TRUE(ik.available());
    const JointVector<7> q_mid = 0.5 * (m.q_min_rad + m.q_max_rad);
    const RoundTripStats st = round_trips(m, {}, 2000, 1000 + t, [&](const Mat4& T, const JointVector<7>& q, AnalyticBranchSet<7>& out) {
      ik.solve(T, q(6), q_mid, out);
    });
    EXPECT_EQ(st.true_q_missing, 0) << "tool offset " << offset.transpose();
    EXPECT_EQ(st.bad_pose, 0);
  }
}

TEST(IkAnalyticPanda, TargetsOutOfReachAreUnreachableNeverAWrongQ) {
  const ArmModel<7>& m = panda();
  const IkAnalytic<7> ik(m);
  const JointVector<7> q_mid = 0.5 * (m.q_min_rad + m.q_max_rad);
  std::mt19937_64 rng(5);
  int unreachable_far = 0, far_targets = 0;
  long verified = 0, returned = 0;
  for (int k = 0; k < 20000; ++k) {
    // Random rigid targets in a 3 m box: most are out of reach; whatever comes back must hold.
    const Vec3 p(std::uniform_real_distribution<double>(-1.5, 1.5)(rng), std::uniform_real_distribution<double>(-1.5, 1.5)(rng),
                 std::uniform_real_distribution<double>(-1.0, 2.0)(rng));
    const Mat4 T = make_transform(exp3(Vec3::Random() * 3.0), p);
    const double q7 = std::uniform_real_distribution<double>(m.q_min_rad(6), m.q_max_rad(6))(rng);
    AnalyticBranchSet<7> set;
    ik.solve(T, q7, q_mid, set);
    for (const auto& b : set.branch) {
      if (b.status != BranchStatus::kOk && b.status != BranchStatus::kOutsideLimits) continue;
      ++returned;
      double pe = 0.0, re = 0.0;
      pose_errors(fk_space_poe(m, b.q), T, pe, re);
      if (pe <= 1e-10 && re <= 1e-10) ++verified;
    }
    if (p.norm() > 1.3) {  // beyond any reach of the Panda (0.333 + 0.316 + 0.384 + 0.088 + 0.107 + offsets < 1.3)
      ++far_targets;
      unreachable_far += set.count(BranchStatus::kUnreachable) == 8 ? 1 : 0;
      const AnalyticSolution<7> a = ik.nearest(T, q_mid);
      EXPECT_FALSE(a.found);
      EXPECT_FALSE(a.reachable);
    }
  }
  EXPECT_EQ(verified, returned);
  EXPECT_GT(returned, 100);
  EXPECT_GT(far_targets, 1000);
  EXPECT_EQ(unreachable_far, far_targets);
}

TEST(IkAnalyticPanda, NearestSolutionToTheSeedInsideTheLimits) {
  const ArmModel<7>& m = panda();
  const IkAnalytic<7> ik(m);
  std::mt19937_64 rng(11);
  int found = 0, farther = 0;
  double worst_excess = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const JointVector<7> q = uniform_inside(m, rng);
    const Mat4 T = fk(m, q);
    // Seeded at the solution itself: the search returns it.
    const AnalyticSolution<7> same = ik.nearest(T, q);
    ASSERT_TRUE(same.found);
    EXPECT_LE(max_wrapped_difference<7>(same.q, q), 1e-9);
    // Seeded near it: the answer is inside the limits, reproduces the pose and is no farther
    // from the seed than the true q (which is one candidate of the search).
    JointVector<7> seed = q;
    for (int i = 0; i < 7; ++i) seed(i) += std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
    const AnalyticSolution<7> a = ik.nearest(T, seed);
    if (!a.found) continue;
    ++found;
    EXPECT_TRUE(within_limits(m, a.q));
    double pe = 0.0, re = 0.0;
    pose_errors(fk_space_poe(m, a.q), T, pe, re);
    EXPECT_LE(pe, 1e-10);
    EXPECT_LE(re, 1e-10);
    const double excess = (a.q - seed).norm() - (q - seed).norm();
    worst_excess = std::max(worst_excess, excess);
    farther += excess > 1e-3 ? 1 : 0;
    if (excess > 1e-6 && std::getenv("HELIX_IK_ANALYTIC_VERBOSE") != nullptr) {
      std::printf("excess %.3g: q %s\n  seed %s\n  got %s (branch %d, true branch %d)\n", excess, format_q(q).c_str(),
                  format_q(seed).c_str(), format_q(a.q).c_str(), a.branch, ik.branch_of(q));
    }
  }
  std::printf("nearest: found %d of 2000 near-seeded; %d farther from the seed than the true q (worst by %.3g rad)\n",
              found, farther, worst_excess);
  EXPECT_GE(found, 1990);
  EXPECT_LE(farther, 120);  // a sampled search: a narrow feasible q7 interval can be missed (measured 97)
}

TEST(IkAnalyticPanda, SameBranchAsTheSeedFollowsAContinuousPath) {
  const ArmModel<7>& m = panda();
  const IkAnalytic<7> ik(m);
  AnalyticSearchOptions same;
  same.same_branch_as_seed = true;
  JointVector<7> a, b;
  a << 0.3, -0.5, 0.2, -2.0, 0.4, 1.8, 0.4;
  b << -0.4, -0.9, -0.3, -1.2, -0.6, 2.4, -0.5;  // q2 keeps its sign: no singular set crossed
  const int branch = ik.branch_of(a);
  ASSERT_GE(branch, 0);
  JointVector<7> q = a;
  double worst_jump = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const JointVector<7> path = a + (b - a) * (k / 200.0);
    const AnalyticSolution<7> s = ik.nearest(fk(m, path), q, same);
    ASSERT_TRUE(s.found) << k;
    EXPECT_EQ(s.branch, branch) << k;
    worst_jump = std::max(worst_jump, (s.q - q).cwiseAbs().maxCoeff());
    q = s.q;
  }
  EXPECT_LE(worst_jump, 0.1);
}

TEST(IkAnalyticPanda, NoAllocation) {
  const ArmModel<7>& m = panda();
  const IkAnalytic<7> ik(m);
  JointVector<7> q;
  q << 0.3, -0.5, 0.2, -2.0, 0.4, 1.8, 0.4;
  const Mat4 T = fk(m, q);
  AnalyticBranchSet<7> set;
  testing::AllocationGuard guard;
  ik.solve(T, q(6), q, set);
  const AnalyticSolution<7> s = ik.nearest(T, JointVector<7>::Zero());
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(s.found);
}

// --- ur-like -----------------------------------------------------------------------------

std::vector<SingularSet> ur_singular_sets() {
  return inside_limits(ur5e(), {{"q5 = 0 (wrist)", 4, 0.0}, {"q5 = pi (wrist)", 4, kPi},
                                {"q3 = 0 (elbow stretched)", 2, 0.0}, {"q3 = pi (elbow folded)", 2, kPi}});
}

void ur_round_trips(const ArmModel<6>& m, const char* name) {
  const IkAnalytic<6> ik(m);
  ASSERT_TRUE(ik.available());
  const RoundTripStats s = round_trips(m, ur_singular_sets(), count_from_env(300000), 4242,
                                       [&](const Mat4& T, const JointVector<6>& q, AnalyticBranchSet<6>& out) {
                                         ik.solve(T, 0.0, JointVector<6>::Zero(), out);
                                         (void)q;
                                       });
  print(name, s);
  EXPECT_EQ(s.true_q_missing, 0);
  EXPECT_EQ(s.bad_pose, 0);
}

TEST(IkAnalyticUr, Ur5eRoundTrips) { ur_round_trips(ur5e(), "ur5e"); }
TEST(IkAnalyticUr, Ur10eRoundTrips) { ur_round_trips(ur10e(), "ur10e"); }

TEST(IkAnalyticUr, OutOfReachIsUnreachableAndNearestIsTheSeedsOwn) {
  const ArmModel<6>& m = ur5e();
  const IkAnalytic<6> ik(m);
  AnalyticBranchSet<6> set;
  ik.solve(make_transform(Mat3::Identity(), Vec3(1.5, 0.2, 0.3)), 0.0, JointVector<6>::Zero(), set);
  EXPECT_EQ(set.count(BranchStatus::kUnreachable), 8);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 2000; ++k) {
    const JointVector<6> q = uniform_inside(m, rng);
    const AnalyticSolution<6> s = ik.nearest(fk(m, q), q);
    ASSERT_TRUE(s.found);
    EXPECT_LE((s.q - q).cwiseAbs().maxCoeff(), 1e-9);  // the same turn of every joint, too
  }
  testing::AllocationGuard guard;
  ik.nearest(fk(m, JointVector<6>(JointVector<6>::Constant(0.3))), JointVector<6>::Zero());
  EXPECT_EQ(guard.count(), 0);
}

// --- best on top of it -------------------------------------------------------------------

TEST(IkBestAnalytic, StartsFromTheClosedFormOnAKnownFamilyAndIteratesOtherwise) {
  const ArmModel<7>& m = panda();
  IkBest<7> best(m);
  IkBestOptions iterative_only;
  iterative_only.use_analytic = false;
  IkBest<7> iterative(m, iterative_only);
  const ArmModel<7> generic = with_axis_moved(panda(), 2, Vec3(1e-4, 0, 0));
  IkBest<7> best_generic(generic);
  std::mt19937_64 rng(17);
  const JointVector<7> q_mid = 0.5 * (m.q_min_rad + m.q_max_rad);
  int converged_at_init = 0, generic_converged = 0;
  for (int k = 0; k < 300; ++k) {
    const JointVector<7> q = uniform_inside(m, rng);
    const Mat4 T = fk(m, q);
    const IkStatus at_init = best.init(T, q_mid);
    converged_at_init += at_init == IkStatus::kConverged ? 1 : 0;
    const IkResult<7> r = best.solve(T, q_mid);
    ASSERT_EQ(r.status, IkStatus::kConverged);
    EXPECT_LE(r.position_error_m, 1e-12);
    EXPECT_LE(r.orientation_error_rad, 1e-12);
    EXPECT_TRUE(within_limits(m, r.q));
    generic_converged += best_generic.solve(fk(generic, q), q_mid).status == IkStatus::kConverged ? 1 : 0;
    EXPECT_EQ(iterative.init(T, q_mid), IkStatus::kRunning);
  }
  EXPECT_EQ(converged_at_init, 300);
  EXPECT_GT(generic_converged, 280);  // the iterative path still works there
  // UR: out of reach is answered at once.
  IkBest<6> ur_best(ur5e());
  EXPECT_EQ(ur_best.init(make_transform(Mat3::Identity(), Vec3(1.5, 0.2, 0.3)), JointVector<6>::Zero()),
            IkStatus::kUnreachable);
  // helixd builds a solver per move_pose request, in the loop: construction allocates nothing.
  testing::AllocationGuard guard;
  IkBest<7> built_in_the_loop(m);
  EXPECT_EQ(built_in_the_loop.init(fk(m, q_mid), JointVector<7>::Zero()), IkStatus::kConverged);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
}  // namespace helix
