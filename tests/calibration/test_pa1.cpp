// The PA1 pipeline against the seed's tables in 2.1.3, on the fixture data sets.
#include "helix/calibration/pa1.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace helix::calibration {
namespace {

const std::string kDir = std::string(HELIX_FIXTURES_DIR) + "/pa1";

struct DebugRow {
  const char* set;
  double rms_c, em_post, optical_post;  // the seed's table, mm, 4 decimals
};

// Seed 2.1.3, "Debug datasets (a-g)": RMS of C, RMS of EM dmpl, RMS of Opt dmpl.
constexpr DebugRow kDebugTable[] = {
    {"a", 0.0052, 0.0014, 0.0040}, {"b", 0.4919, 0.0024, 0.0035}, {"c", 0.4273, 0.0016, 0.0008},
    {"d", 0.0131, 0.0016, 0.0032}, {"e", 1.7313, 0.0058, 0.0023}, {"f", 1.9566, 0.0110, 0.0006},
    {"g", 2.0596, 0.0070, 0.0032},
};

// The table prints 4 decimals: a value that rounds to it is within 5e-5 (plus double round-off).
constexpr double kFourDecimals = 5e-5 + 1e-12;

TEST(Pa1, DebugSetsReproduceSeedTable) {
  for (const DebugRow& row : kDebugTable) {
    const std::string name = std::string("pa1-debug-") + row.set;
    const Pa1Inputs in = read_pa1_inputs(kDir, name);
    const Pa1Result r = run_pa1(in, name + "-output1.txt");
    const std::string ref_path = kDir + "/" + name + "-output1.txt";
    const Pa1Comparison c = compare_output1(r.output, read_output1(ref_path), ref_path);
    std::printf("%s  RMS C %.6f (seed %.4f)  EM %.6f (seed %.4f)  Opt %.6f (seed %.4f)\n", row.set, c.rms_c,
                row.rms_c, c.em_post_rms, row.em_post, c.optical_post_rms, row.optical_post);
    EXPECT_NEAR(c.rms_c, row.rms_c, kFourDecimals) << row.set;
    EXPECT_NEAR(c.em_post_rms, row.em_post, kFourDecimals) << row.set;
    EXPECT_NEAR(c.optical_post_rms, row.optical_post, kFourDecimals) << row.set;
  }
}

struct UnknownRow {
  const char* set;
  Vec3 em_post, optical_post, first_c;  // seed table, 2 decimals
};

TEST(Pa1, UnknownSetsReproduceSeedTable) {
  const UnknownRow rows[] = {
      {"h", {181.05, 182.96, 199.87}, {393.53, 400.35, 194.06}, {209.35, 209.69, 211.01}},
      {"i", {201.39, 207.12, 196.52}, {405.90, 407.60, 209.66}, {211.03, 209.43, 208.25}},
      {"j", {207.74, 205.29, 188.11}, {396.35, 402.93, 190.79}, {209.38, 209.93, 209.55}},
      {"k", {198.40, 201.69, 205.08}, {391.34, 397.05, 196.42}, {209.76, 208.20, 210.64}},
  };
  for (const UnknownRow& row : rows) {
    const std::string name = std::string("pa1-unknown-") + row.set;
    const Pa1Result r = run_pa1(read_pa1_inputs(kDir, name), name + "-output1.txt");
    const Vec3 c1 = r.output.C_expected.front().col(0);
    std::printf("%s  EM (%.4f, %.4f, %.4f)  Opt (%.4f, %.4f, %.4f)  C1 (%.4f, %.4f, %.4f)\n", row.set,
                r.em.b_post.x(), r.em.b_post.y(), r.em.b_post.z(), r.optical.b_post.x(), r.optical.b_post.y(),
                r.optical.b_post.z(), c1.x(), c1.y(), c1.z());
    // The table prints 2 decimals: 0.01 mm is the tolerance, twice the rounding.
    EXPECT_LT((r.em.b_post - row.em_post).cwiseAbs().maxCoeff(), 0.01) << row.set;
    EXPECT_LT((r.optical.b_post - row.optical_post).cwiseAbs().maxCoeff(), 0.01) << row.set;
    EXPECT_LT((c1 - row.first_c).cwiseAbs().maxCoeff(), 0.01) << row.set;
  }
}

TEST(Pa1, AllRegistrationMethodsGiveTheSameOutput) {
  const Pa1Inputs in = read_pa1_inputs(kDir, "pa1-debug-f");
  const Pa1Result svd = run_pa1(in, "x", RegistrationMethod::kSvd);
  for (RegistrationMethod m : {RegistrationMethod::kQuaternion, RegistrationMethod::kEigen}) {
    const Pa1Result other = run_pa1(in, "x", m);
    EXPECT_LT((svd.em.b_post - other.em.b_post).norm(), 1e-8);
    EXPECT_LT((svd.optical.b_post - other.optical.b_post).norm(), 1e-8);
    const Pa1Comparison c = compare_output1(svd.output, other.output);
    EXPECT_LT(c.max_c, 1e-8);
  }
}

TEST(Pa1, PivotResidualsAreSmallOnNoiseFreeSet) {
  const Pa1Result r = run_pa1(read_pa1_inputs(kDir, "pa1-debug-a"), "x");
  EXPECT_LT(r.em.rms_residual, 0.05);
  EXPECT_LT(r.optical.rms_residual, 0.05);
}

}  // namespace
}  // namespace helix::calibration
