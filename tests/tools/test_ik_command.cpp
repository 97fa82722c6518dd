// `helix ik --batch` end to end: runs the built binary on stdin lines and checks each output line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_file.hpp"

namespace {

const std::string kHelix = HELIX_BIN_DIR "/helix";

struct IkRun {
  int exit_code = -1;
  std::vector<std::string> lines;
  std::string stderr_text;
};

IkRun run_ik(const std::string& args, const std::string& input) {
  const helix::testing::TempDir dir("helix-ik-test");
  const std::string in_file = dir.write("ik_in.txt", input);
  const std::string out_file = dir.file("ik_out.txt");
  const std::string err_file = dir.file("ik_err.txt");
  const int status =
      std::system((kHelix + " ik " + args + " <" + in_file + " >" + out_file + " 2>" + err_file).c_str());
  IkRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream out(out_file);
  for (std::string line; std::getline(out, line);) run.lines.push_back(line);
  std::stringstream err;
  err << std::ifstream(err_file).rdbuf();
  run.stderr_text = err.str();
  return run;
}

std::vector<std::string> fields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

// fk of q = [0.01 0.02 0.03 -0.1 0.05 0.06 0.07] (the seed's case 2), flange, 17 digits.
const char* kReachable =
    "-0.019759109321570267 0.99799525988495641 -0.060125193105526671 0.13388764809678941 "
    "0.99980192558555037 0.019866733524798924 0.0011926837300906285 0.0097160482091419101 "
    "0.002384783898726932 -0.060089717474899725 -0.99819013151781022 0.9263354231763119 0 0 0 1\n";

TEST(IkCommand, SolvesEachLineAndReportsStatus) {
  const std::string input = std::string("# a comment line\n") + kReachable +
                            "1 0 0 3  0 1 0 0  0 0 1 0  0 0 0 1\n"  // 3 m away: unreachable
                            "2 0 0 0.3  0 1 0 0  0 0 1 0.5  0 0 0 1\n";  // not a rigid transform
  const IkRun run = run_ik("--batch --method best", input);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 3u);
  const std::vector<std::string> ok = fields(run.lines[0]);
  ASSERT_EQ(ok.size(), 5u + 7u);
  EXPECT_EQ(ok[0], "ok");
  EXPECT_EQ(ok[1], "converged");
  EXPECT_LT(std::stod(ok[3]), 1e-5);
  EXPECT_LT(std::stod(ok[4]), 1e-5);
  const std::vector<std::string> far = fields(run.lines[1]);
  EXPECT_EQ(far[0], "fail");
  EXPECT_EQ(far[1], "max_iterations");
  const std::vector<std::string> bad = fields(run.lines[2]);
  EXPECT_EQ(bad[0], "fail");
  EXPECT_EQ(bad[1], "invalid_input");
}

TEST(IkCommand, NewtonFromGivenSeedLeavesLimits) {
  const IkRun run = run_ik("--batch --method newton --seed 0 1 0 -0.5 0 0 0", kReachable);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 1u);
  const std::vector<std::string> f = fields(run.lines[0]);
  EXPECT_EQ(f[0], "fail");
  EXPECT_EQ(f[1], "joint_limit");
}

TEST(IkCommand, BadLineIsNamedAndExitIsNonZero) {
  // A bad line among good ones: every good line is answered, the bad one in its place.
  const std::string input = std::string(kReachable) + "1 2 3 oops\n" + kReachable;
  const IkRun run = run_ik("--batch", input);
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_EQ(run.lines.size(), 3u) << run.stderr_text;
  EXPECT_EQ(fields(run.lines[0])[0], "ok");
  EXPECT_EQ(run.lines[1], "fail bad_input");
  EXPECT_EQ(run.lines[2], run.lines[0]);
  EXPECT_NE(run.stderr_text.find("<stdin>:2: 'T': not a finite number: 'oops'"), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("1 of 3 lines were bad input"), std::string::npos) << run.stderr_text;
  const IkRun short_line = run_ik("--batch", "1 0 0 0\n");
  EXPECT_NE(short_line.exit_code, 0);
  EXPECT_NE(short_line.stderr_text.find("<stdin>:1"), std::string::npos) << short_line.stderr_text;
  EXPECT_NE(short_line.stderr_text.find("expected 16 numbers"), std::string::npos) << short_line.stderr_text;
}

// One target on the command line gets the answer line --batch gives it; neither is a mistake
// that says what to give.
TEST(IkCommand, OneTargetOnTheCommandLineIsAnsweredAsABatchLine) {
  std::string target = kReachable;
  target.pop_back();  // the newline
  const IkRun one = run_ik(target, "");
  const IkRun batch = run_ik("--batch", kReachable);
  ASSERT_EQ(one.exit_code, 0) << one.stderr_text;
  ASSERT_EQ(one.lines.size(), 1u);
  EXPECT_EQ(one.lines, batch.lines);
  EXPECT_EQ(fields(one.lines[0])[0], "ok");
  const IkRun none = run_ik("", "");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.stderr_text.find("'T': expected 16 numbers (T row-major), got 0; or --batch"), std::string::npos)
      << none.stderr_text;
  const IkRun both = run_ik("--batch " + target, kReachable);
  EXPECT_EQ(both.exit_code, 2);
}

}  // namespace
