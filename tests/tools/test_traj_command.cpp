// `helix traj` end to end: runs the built binary and checks what it prints and writes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_file.hpp"

namespace {

const std::string kHelix = HELIX_BIN_DIR "/helix";
const std::string kFci = HELIX_SOURCE_DIR "/config/panda-fci.yaml";

struct TrajRun {
  int exit_code = -1;
  std::vector<std::string> lines;
  std::string stderr_text;
};

TrajRun run_traj(const std::string& args, const std::string& input = "") {
  const helix::testing::TempDir dir("helix-traj-test");
  const std::string in_file = dir.write("in.txt", input);
  const std::string out_file = dir.file("out.txt");
  const std::string err_file = dir.file("err.txt");
  const int status = std::system((kHelix + " traj " + args + " <" + in_file + " >" + out_file + " 2>" + err_file).c_str());
  TrajRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream out(out_file);
  for (std::string line; std::getline(out, line);) run.lines.push_back(line);
  std::stringstream err;
  err << std::ifstream(err_file).rdbuf();
  run.stderr_text = err.str();
  return run;
}

std::vector<std::string> split(const std::string& line, char sep = ' ') {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, sep);) {
    if (!f.empty()) out.push_back(f);
  }
  return out;
}

// libfranka's margins on the Panda's published limits (include/franka/rate_limiting.h).
TEST(TrajCommand, LimitsAreFrankasAfterLibfrankasMargins) {
  const TrajRun run = run_traj("--model " + kFci + " --limits");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 3u);
  const double v[7] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  const double a[7] = {15, 7.5, 10, 12.5, 15, 20, 20};
  const double j[7] = {7500, 3750, 5000, 6250, 7500, 10000, 10000};
  const std::vector<std::string> lv = split(run.lines[0]), la = split(run.lines[1]), lj = split(run.lines[2]);
  ASSERT_EQ(lv.size(), 8u);
  ASSERT_EQ(la.size(), 8u);
  ASSERT_EQ(lj.size(), 8u);
  EXPECT_EQ(lv[0], "v_max");
  EXPECT_EQ(la[0], "a_max");
  EXPECT_EQ(lj[0], "j_max");
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(std::stod(la[static_cast<size_t>(i + 1)]), a[i] - 1e-3, 1e-12);
    EXPECT_NEAR(std::stod(lj[static_cast<size_t>(i + 1)]), j[i] - 1e-3, 1e-9);
    EXPECT_NEAR(std::stod(lv[static_cast<size_t>(i + 1)]), v[i] - 1e-3 - 3 * 1e-3 * (a[i] - 1e-3), 1e-12);
  }
}

TEST(TrajCommand, BatchPrintsOneAnswerPerLine) {
  const std::string rest7 = "0 0 0 0 0 0 0  0 0 0 0 0 0 0 ";
  const std::string start = "0 0 0 -1.5 0 1.5 0  ";
  const std::string input = "# q0 dq0 ddq0 qT\n" + start + rest7 + "0.5 0.2 -0.3 -1 0.1 2 0.4\n" + start + rest7 +
                            "0.5 0.2 -0.3 -1 0.1 2 0.4\n" + start + rest7 + "3.5 0 0 -1.5 0 1.5 0\n";
  const TrajRun run = run_traj("--model " + kFci + " --batch", input);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 3u);
  const std::vector<std::string> ok = split(run.lines[0]);
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[0], "ok");
  EXPECT_GT(std::stod(ok[1]), 0.1);
  EXPECT_EQ(run.lines[1], run.lines[0]);
  EXPECT_EQ(run.lines[2], "fail target_outside_range");  // A1 stops at 2.8973
}

// A bad line is answered in its place and the lines after it still are; a start outside the
// range is refused as --from refuses it.
TEST(TrajCommand, BatchAnswersEveryLineAroundABadOne) {
  const std::string rest7 = "0 0 0 0 0 0 0  0 0 0 0 0 0 0 ";
  const std::string good = "0 0 0 -1.5 0 1.5 0  " + rest7 + "0.5 0.2 -0.3 -1 0.1 2 0.4\n";
  const std::string outside = "9 0 0 -1.5 0 1.5 0  " + rest7 + "0.5 0.2 -0.3 -1 0.1 2 0.4\n";
  const TrajRun run = run_traj("--model " + kFci + " --batch", good + "0 0 0\n" + outside + good);
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_EQ(run.lines.size(), 4u) << run.stderr_text;
  EXPECT_EQ(split(run.lines[0])[0], "ok");
  EXPECT_EQ(run.lines[1], "fail bad_input");
  EXPECT_EQ(run.lines[2], "fail bad_input");
  EXPECT_EQ(run.lines[3], run.lines[0]);
  EXPECT_NE(run.stderr_text.find("<stdin>:2: 'q0 dq0 ddq0 qT': expected 28 numbers, got 3"), std::string::npos)
      << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("<stdin>:3: 'q0': joint 1 at 9 rad is outside [-2.8973, 2.8973]"), std::string::npos)
      << run.stderr_text;
  const TrajRun from = run_traj("--model " + kFci + " --from 9 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4", "");
  EXPECT_EQ(from.exit_code, 2);
  EXPECT_NE(from.stderr_text.find("joint 1 at 9 rad is outside [-2.8973, 2.8973]"), std::string::npos) << from.stderr_text;
}

TEST(TrajCommand, MotionCsvStartsAtTheStartEndsAtTheTargetAndPassesTheChecks) {
  const helix::testing::TempDir dir("helix-traj-csv");
  const std::string csv = dir.file("move.csv");
  const TrajRun run = run_traj("--model " + kFci + " --from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4 --csv " + csv +
                           " --check");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
  const std::vector<std::string> summary = split(run.lines[0]);
  ASSERT_EQ(summary.size(), 8u);
  EXPECT_EQ(summary[0], "duration_s");
  const double duration = std::stod(summary[1]);
  const long ticks = std::stol(summary[3]);
  EXPECT_EQ(ticks, static_cast<long>(std::ceil(duration / 1e-3 - 1e-9)));
  EXPECT_EQ(run.lines[1].rfind("check velocity 0 acceleration 0 jerk 0 start 0 end 0 ", 0), 0u) << run.lines[1];

  std::ifstream in(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(split(line, ','));
  ASSERT_EQ(rows.size(), static_cast<size_t>(ticks + 2));  // header, t = 0 ... ticks * dt
  ASSERT_EQ(rows[0].size(), 22u);
  EXPECT_EQ(rows[0][0], "t");
  EXPECT_EQ(rows[0][1], "q1");
  EXPECT_EQ(rows[0][8], "dq1");
  EXPECT_EQ(rows[0][21], "ddq7");
  const double from[7] = {0, 0, 0, -1.5, 0, 1.5, 0};
  const double to[7] = {0.5, 0.2, -0.3, -1, 0.1, 2, 0.4};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(std::stod(rows[1][static_cast<size_t>(1 + i)]), from[i]);
    EXPECT_EQ(std::stod(rows.back()[static_cast<size_t>(1 + i)]), to[i]);  // the last row exactly at the target
    EXPECT_EQ(std::stod(rows.back()[static_cast<size_t>(8 + i)]), 0.0);
    EXPECT_EQ(std::stod(rows.back()[static_cast<size_t>(15 + i)]), 0.0);
  }
  EXPECT_NEAR(std::stod(rows[2][0]), 1e-3, 1e-15);
}

TEST(TrajCommand, AMovingStartFailsTheStartCondition) {
  const TrajRun run = run_traj("--model " + kFci + " --from 0 0 0 -1.5 0 1.5 0 --from-vel 0.5 0 0 0 0 0 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4 --check");
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
  EXPECT_EQ(run.lines[1].rfind("check velocity 0 acceleration 0 jerk 0 start 1 end 0 ", 0), 0u) << run.lines[1];
}

TEST(TrajCommand, DegreesOnTheCommandLine) {
  const TrajRun rad = run_traj("--model " + kFci + " --from 0 0 0 -1.5 0 1.5 0 --to 0.5 0 0 -1.5 0 1.5 0");
  const double k = 180.0 / 3.14159265358979323846;
  char deg[256];
  std::snprintf(deg, sizeof deg, "--from 0 0 0 %.17g 0 %.17g 0 --to %.17g 0 0 %.17g 0 %.17g 0 --deg", -1.5 * k, 1.5 * k,
                0.5 * k, -1.5 * k, 1.5 * k);
  const TrajRun degrees = run_traj("--model " + kFci + " " + deg);
  ASSERT_EQ(rad.exit_code, 0) << rad.stderr_text;
  ASSERT_EQ(degrees.exit_code, 0) << degrees.stderr_text;
  EXPECT_NEAR(std::stod(split(rad.lines[0])[1]), std::stod(split(degrees.lines[0])[1]), 1e-12);
}

TEST(TrajCommand, BadInputIsOneLineAndExitTwo) {
  struct Case {
    std::string args, phrase;
  };
  const std::vector<Case> cases = {
      {"--from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2", "--to"},
      {"--from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 9", "joint 7 at 9 rad is outside"},
      {"--from 0 0 0 -1.5 0 1.5 0", "a motion needs both --from and --to"},
      {"--from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4 --to-vel 0 0 0 0 0 0 9", "above its limit"},
      {"--limits --batch", "exactly one of"},
      {"--from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 nan", "--to"},
      {"--from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4 --speed-scale 1e-300", "[0.001, 1]"},
      {"--from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4 --speed-scale 0", "[0.001, 1]"},
  };
  for (const Case& c : cases) {
    const TrajRun run = run_traj("--model " + kFci + " " + c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args << ": " << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(c.phrase), std::string::npos) << c.args << ": " << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1) << run.stderr_text;
  }
}

TEST(TrajCommand, AMotionLeavingTheRangeIsRefused) {
  // A1 at 2.8 rad moving at 2 rad/s toward its limit 2.8973: it cannot stop in time.
  const TrajRun run = run_traj("--model " + kFci + " --from 2.8 0 0 -1.5 0 1.5 0 --from-vel 2 0 0 0 0 0 0 --to 2.85 0 0 -1.5 0 1.5 0");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("refused: position_limit_exceeded"), std::string::npos) << run.stderr_text;
}

}  // namespace

namespace {

// --csv is written like every other output: never over a symbolic link or the model it was
// computed from, and a replaced file keeps its permissions.
TEST(TrajCommand, CsvNeverReplacesASymbolicLinkOrTheModelAndKeepsTheMode) {
  const helix::testing::TempDir dir("helix-traj-out");
  const std::string motion = " --from 0 0 0 -1.5 0 1.5 0 --to 0.5 0 0 -1.5 0 1.5 0 --csv ";
  const std::string target = dir.write("target.csv", "kept\n");
  const std::string link = dir.file("link.csv");
  std::filesystem::create_symlink(target, link);
  const TrajRun through_link = run_traj("--model " + kFci + motion + link);
  EXPECT_EQ(through_link.exit_code, 2) << through_link.stderr_text;
  EXPECT_NE(through_link.stderr_text.find("is a symbolic link"), std::string::npos) << through_link.stderr_text;
  std::stringstream kept;
  kept << std::ifstream(target).rdbuf();
  EXPECT_EQ(kept.str(), "kept\n");

  const std::string model = dir.file("model.yaml");
  std::filesystem::copy_file(kFci, model);
  const TrajRun over_model = run_traj("--model " + model + motion + model);
  EXPECT_EQ(over_model.exit_code, 2) << over_model.stderr_text;
  EXPECT_NE(over_model.stderr_text.find("is the input file"), std::string::npos) << over_model.stderr_text;
  EXPECT_EQ(std::filesystem::file_size(model), std::filesystem::file_size(kFci));

  const std::string private_csv = dir.write("private.csv", "old\n");
  ASSERT_EQ(::chmod(private_csv.c_str(), 0600), 0);
  const TrajRun replaced = run_traj("--model " + kFci + motion + private_csv);
  ASSERT_EQ(replaced.exit_code, 0) << replaced.stderr_text;
  struct stat st {};
  ASSERT_EQ(::stat(private_csv.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_GT(std::filesystem::file_size(private_csv), 100u);
}

}  // namespace
