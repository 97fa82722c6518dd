// One exit-status table for every tool (tools/common/cli_exit.hpp): 0 done, 1 refused or
// failed, 2 bad input, 3 no daemon. Every kind of command-line mistake is 2 with one line
// naming it (CLI11's own codes, 105-114, never reach the shell); a file that cannot be read
// is named with the reason.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_file.hpp"

namespace {

const std::string kBin = HELIX_BIN_DIR;
const std::string kSource = HELIX_SOURCE_DIR;

struct ToolRun {
  int status = -1;
  std::string out, err;
};

ToolRun run(const std::string& command_line) {
  static const helix::testing::TempDir dir("helix-exit-codes");
  const std::string out = dir.file("out"), err = dir.file("err");
  const int raw = std::system((command_line + " </dev/null >" + out + " 2>" + err).c_str());
  ToolRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::stringstream o, e;
  o << std::ifstream(out).rdbuf();
  e << std::ifstream(err).rdbuf();
  r.out = o.str();
  r.err = e.str();
  return r;
}

int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(ExitCodes, EveryHelixParseErrorIsBadInputWithOneLine) {
  const struct {
    const char* args;
    const char* phrase;
  } cases[] = {
      {"", "A subcommand is required"},                                      // was 106
      {"kin", "A subcommand is required"},                                   // was 106
      {"frobnicate", "unknown subcommand 'frobnicate' of 'helix' (one of: "},   // was 109
      {"kin fkk", "unknown subcommand 'fkk' of 'helix kin' (did you mean 'fk'?)"},
      {"plot robt", "unknown subcommand 'robt' of 'helix plot' (did you mean 'robot'?)"},
      {"kinn fk", "unknown subcommand 'kinn' of 'helix' (did you mean 'kin'?)"},
      {"kin fk --no-such-option 0 0 0 0 0 0 0", "--no-such-option"},         // was 109
      {"kin fk 0 0 x 0 0 0 0", "x"},                                         // was 105
      {"reach --goal 0.5 0", "--goal"},                                      // was 114
      {"reach --goal 0.5 0 0.3 --max-iterations 0", "--max-iterations"},     // was 105
      {"calib register --from a.txt", "--to"},                               // was 106
      {"calib register --from a --to b --method icp", "--method"},           // was 105
      {"kin fk '' 0 0 0 0 0 0", "argument 3 is empty"},                      // '' had read as 0
      {"traj --limits --no-such-option", "--no-such-option"},
      {"traj --from 0 0 x 0 0 0 0 --to 0 0 0 0 0 0 0", "x"},
      {"traj --limits --rate-hz fast", "--rate-hz"},
      {"security", "A subcommand is required"},
      {"security init --operator op", "--dir"},
      {"security init --dir /nonexistent/keystore --operator op --days 0", "--days"},
      {"security check --profile /nonexistent/profile.xml", "/nonexistent/profile.xml"},
  };
  for (const auto& c : cases) {
    const ToolRun r = run(kBin + "/helix " + c.args);
    EXPECT_EQ(r.status, 2) << "helix " << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("helix: ", 0), 0u) << "helix " << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.phrase), std::string::npos) << "helix " << c.args << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << "helix " << c.args << "\n" << r.err;
  }
}

TEST(ExitCodes, HelpIsDone) {
  for (const char* args : {"--help", "kin --help", "calib pa1 --help"}) {
    const ToolRun r = run(kBin + "/helix " + args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args;
  }
}

TEST(ExitCodes, UnreadableAndDirectoryPathsAreNamed) {
  const std::string config = kSource + "/config";
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"kin fk --config " + config + " 0 0 0 0 0 0 0", "helix: " + config + ": is a directory, not a file\n"},
      {"kin fk --config /nonexistent/model.yaml 0 0 0 0 0 0 0", "helix: /nonexistent/model.yaml: no such file\n"},
      {"calib register --from " + config + " --to " + config, "helix: " + config + ": is a directory, not a file\n"},
      {"calib pivot --frames /nonexistent/poses.txt", "helix: /nonexistent/poses.txt: no such file\n"},
  };
  for (const auto& c : cases) {
    const ToolRun r = run(kBin + "/helix " + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err, c.message) << c.args;
  }
}

TEST(ExitCodes, AReachThatDoesNotConvergeIsFailedNotNoDaemon) {
  const ToolRun r = run(kBin + "/helix reach --goal 0.75 0 0.3 --max-iterations 1");
  EXPECT_EQ(r.status, 1) << r.err;
}

// The simulated driver too (its CLI11 errors had been 105-114).
TEST(ExitCodes, SimDriverParseErrorsAreBadInput) {
  if (!std::filesystem::exists(kBin + "/helix-sim-driver")) GTEST_SKIP() << "built without the daemon";
  for (const char* args : {"--no-such-option", "--joints 0", "--rate fast", "--domain ''", "--joints 7 --q0-deg 1 2", "--rate nan",
                           "--lag nan", "--duration nan"}) {
    const ToolRun r = run(kBin + "/helix-sim-driver " + args);
    EXPECT_EQ(r.status, 2) << "helix-sim-driver " << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("helix-sim-driver: ", 0), 0u) << "helix-sim-driver " << args << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << "helix-sim-driver " << args << "\n" << r.err;
  }
}

TEST(ExitCodes, HelixctlTyposNameTheNearestSubcommand) {
  if (!std::filesystem::exists(kBin + "/helixctl")) GTEST_SKIP() << "built without the daemon";
  const ToolRun r = run(kBin + "/helixctl --domain 142 --prefix nobody statuss");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err, "helixctl: unknown subcommand 'statuss' of 'helixctl' (did you mean 'status'?) (see helixctl --help)\n");
}

TEST(ExitCodes, HelixdParseErrorsAreBadInput) {
  for (const char* args : {"--no-such-option", "--sim-time", "--ticks 10", "--sim-time --script x --ticks -3",
                           "--log-max-mb -1", "--log-max-mb nan", "--log-max-mb inf", "--config ''"}) {
    const ToolRun r = run(kBin + "/helixd " + args);
    EXPECT_EQ(r.status, 2) << "helixd " << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("helixd: ", 0), 0u) << "helixd " << args << "\n" << r.err;
  }
  // nan passes every range check (it compares false both ways): it once started a daemon whose
  // log never rotated.
  const ToolRun nan_size = run(kBin + "/helixd --log-max-mb nan");
  EXPECT_NE(nan_size.err.find("'nan' is not a finite number"), std::string::npos) << nan_size.err;
  const ToolRun dir = run(kBin + "/helixd --config " + kSource + "/config --sim-time --script x --ticks 1");
  EXPECT_EQ(dir.status, 2);
  EXPECT_EQ(dir.err, "helixd: " + kSource + "/config: is a directory, not a file\n");
}

}  // namespace
