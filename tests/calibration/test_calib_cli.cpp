// `helix calib` end to end: the built binary on fixture data and on malformed copies of it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kHelix = std::string(HELIX_BIN_DIR) + "/helix";
const std::string kPa1 = std::string(HELIX_FIXTURES_DIR) + "/pa1";
const std::string kHandEye = std::string(HELIX_FIXTURES_DIR) + "/handeye";

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int status;
  std::string out, err;
};

class CalibCli : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "data");
    fs::create_directories(dir_ / "out");
  }

  CliRun run(const std::string& args) const {
    const std::string cmd = "cd '" + (dir_ / "out").string() + "' && '" + kHelix + "' " + args + " >'" +
                            (dir_ / "stdout").string() + "' 2>'" + (dir_ / "stderr").string() + "'";
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }

  // Copies data set `name` from the fixtures into the scratch data directory (never into the project).
  void copy_set(const std::string& name) const {
    for (const char* kind : {"calbody", "calreadings", "empivot", "optpivot"}) {
      const std::string file = name + "-" + kind + ".txt";
      fs::copy_file(fs::path(kPa1) / file, dir_ / "data" / file);
    }
  }

  size_t files_in(const fs::path& p) const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(p), fs::directory_iterator{}));
  }

  const helix::testing::TempDir scratch_{"helix-calib-cli"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(CalibCli, Pa1WritesOutputInFixtureFormatAndCompares) {
  const CliRun r = run("calib pa1 --data '" + kPa1 + "' --name pa1-debug-a");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path out = dir_ / "out" / "pa1-debug-a-output1.txt";
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(files_in(dir_ / "out"), 1u);
  const std::string text = slurp(out);
  const std::string reference = slurp(fs::path(kPa1) / "pa1-debug-a-output1.txt");
  EXPECT_EQ(text.substr(0, text.find('\n')), "27, 8, pa1-debug-a-output1.txt");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), std::count(reference.begin(), reference.end(), '\n'));
  EXPECT_NE(r.out.find("RMS of C (mm)          0.0052"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS of EM post (mm)    0.0014"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS of optical post    0.0040"), std::string::npos) << r.out;
}

TEST_F(CalibCli, Pa1HonoursOut) {
  const CliRun r =
      run("calib pa1 --data '" + kPa1 + "' --name pa1-unknown-h --out '" + (dir_ / "h.txt").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "h.txt").substr(0, 18), "27, 8, h.txt\n  181");
  EXPECT_EQ(r.out.find("compared with"), std::string::npos);  // no reference for the unknown sets
}

TEST_F(CalibCli, MalformedInputLeavesNoFile) {
  copy_set("pa1-debug-b");
  // Truncate calreadings after line 100 (frame 3's D block): the reader must stop at line 101.
  const fs::path readings = dir_ / "data" / "pa1-debug-b-calreadings.txt";
  std::istringstream all(slurp(readings));
  std::string line, kept;
  for (int i = 0; i < 100 && std::getline(all, line); ++i) kept += line + "\n";
  std::ofstream(readings) << kept;
  const std::string out = (dir_ / "out" / "result.txt").string();
  const CliRun r =
      run("calib pa1 --data '" + (dir_ / "data").string() + "' --name pa1-debug-b --out '" + out + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("pa1-debug-b-calreadings.txt:101: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("file ends early: expected a line 'x, y, z'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(files_in(dir_ / "out"), 0u);  // no temporary file either
}

TEST_F(CalibCli, NonNumberInPivotFileLeavesNoFile) {
  copy_set("pa1-debug-c");
  const fs::path em = dir_ / "data" / "pa1-debug-c-empivot.txt";
  std::string text = slurp(em);
  const size_t line5 = [&] {
    size_t pos = 0;
    for (int i = 0; i < 4; ++i) pos = text.find('\n', pos) + 1;
    return pos;
  }();
  text.replace(line5, text.find('\n', line5) - line5, "  12.00,   abc,   3.00");
  std::ofstream(em) << text;
  const CliRun r = run("calib pa1 --data '" + (dir_ / "data").string() + "' --name pa1-debug-c");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(
      r.err.find(
          "pa1-debug-c-empivot.txt:5: 'G (frame 1 of 12) point 4 of 6': expected a finite number, got 'abc'"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(files_in(dir_ / "out"), 0u);
}

TEST_F(CalibCli, Pa1RefusesToOverwriteTheReference) {
  copy_set("pa1-debug-a");
  const fs::path ref = dir_ / "data" / "pa1-debug-a-output1.txt";
  std::ofstream(ref) << "reference";
  const CliRun r = run("calib pa1 --data '" + (dir_ / "data").string() + "' --name pa1-debug-a --out '" +
                       ref.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("refusing to overwrite it"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(ref), "reference");
}

TEST_F(CalibCli, Pa1OutNeverReplacesAnInputFile) {
  copy_set("pa1-debug-a");
  const fs::path input = dir_ / "data" / "pa1-debug-a-calreadings.txt";
  const std::string before = slurp(input);
  const CliRun r = run("calib pa1 --data '" + (dir_ / "data").string() + "' --name pa1-debug-a --out '" +
                       input.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is the input file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(input), before);
  // The same file under another name (a hard link) is the same input.
  fs::create_hard_link(input, dir_ / "out" / "alias.txt");
  const CliRun alias = run("calib pa1 --data '" + (dir_ / "data").string() + "' --name pa1-debug-a --out alias.txt");
  EXPECT_EQ(alias.status, 2) << alias.err;
  EXPECT_EQ(slurp(input), before);
}

TEST_F(CalibCli, Pa1OutNeverReplacesASymbolicLink) {
  const fs::path target = dir_ / "target.txt";
  std::ofstream(target) << "kept";
  fs::create_symlink(target, dir_ / "out" / "link.txt");
  const CliRun r = run("calib pa1 --data '" + kPa1 + "' --name pa1-debug-a --out link.txt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("link.txt: is a symbolic link; not replaced"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "out" / "link.txt"));
  EXPECT_EQ(slurp(target), "kept");
}

TEST_F(CalibCli, Pa1OutKeepsTheModeOfTheFileItReplaces) {
  const fs::path out = dir_ / "out" / "private.txt";
  std::ofstream(out) << "old";
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write);  // 0600
  const CliRun r = run("calib pa1 --data '" + kPa1 + "' --name pa1-debug-a --out private.txt");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(out), "old");
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
}

// Coordinates of 1e155: an all-zero rotation (svd) or NaN (eigen) had been printed with exit 0.
TEST_F(CalibCli, RegisterOnHugeCoordinatesPrintsARigidFrameOrRefuses) {
  std::ofstream(dir_ / "from.txt") << "0 0 0\n1e155 0 0\n0 1e155 0\n0 0 1e155\n";
  std::ofstream(dir_ / "to.txt") << "0 0 0\n0 1e155 0\n-1e155 0 0\n0 0 1e155\n";  // 90 deg about z
  for (const char* method : {"svd", "quaternion", "eigen"}) {
    const CliRun r = run("calib register --from '" + (dir_ / "from.txt").string() + "' --to '" +
                         (dir_ / "to.txt").string() + "' --method " + method);
    ASSERT_EQ(r.status, 0) << method << ": " << r.err;
    // R = Rz(90 deg); the translation is 0 to the data's precision (1e155 x 1e-16).
    std::istringstream rows(r.out);
    const double rotation[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
    for (const auto& expected : rotation) {
      double v[4];
      for (double& x : v) ASSERT_TRUE(rows >> x) << method << "\n" << r.out;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[c], expected[c], 1e-9) << method << "\n" << r.out;
      EXPECT_LT(std::abs(v[3]), 1e140) << method << "\n" << r.out;
    }
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  }
  // The sums of the means overflow: refused, nothing printed.
  std::ofstream(dir_ / "max.txt") << "1.7e308 1.7e308 1.7e308\n1.7e308 1e308 1.7e308\n1e308 1.7e308 1.7e308\n"
                                     "1.7e308 1.7e308 1e308\n";
  const CliRun r = run("calib register --from '" + (dir_ / "max.txt").string() + "' --to '" +
                       (dir_ / "max.txt").string() + "' --method eigen");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("coordinates too large to compute with"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(CalibCli, HandEyePrintsXThenResiduals) {
  const CliRun r = run("calib handeye --robot '" + kHandEye + "/robot_poses.txt' --camera '" + kHandEye +
                       "/camera_poses.txt'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  for (int row = 0; row < 4; ++row) {
    ASSERT_TRUE(std::getline(lines, line));
    std::istringstream numbers(line);
    double v[4];
    for (double& x : v) ASSERT_TRUE(numbers >> x) << line;
    if (row == 0) {
      EXPECT_NEAR(v[3], 0.1355, 5e-5);
    }
    if (row == 3) {
      EXPECT_EQ(line, "0.000000000 0.000000000 0.000000000 1.000000000");
    }
  }
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line.rfind("rotation residual RMS", 0), 0u) << line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line.rfind("translation residual RMS", 0), 0u) << line;
}

TEST_F(CalibCli, RegisterAndPivotOnPlainFiles) {
  std::ofstream(dir_ / "from.txt") << "# x y z\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  std::ofstream(dir_ / "to.txt") << "10, 20, 30\n10, 21, 30\n9, 20, 30\n10 20 31\n";
  CliRun r = run("calib register --from '" + (dir_ / "from.txt").string() + "' --to '" +
                 (dir_ / "to.txt").string() + "' --method quaternion");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "0.000000000 -1.000000000 0.000000000 10.000000000") << r.out;

  std::ofstream(dir_ / "line.txt") << "0 0 0\n1 1 1\n2 2 2\n";
  r = run("calib register --from '" + (dir_ / "line.txt").string() + "' --to '" +
          (dir_ / "line.txt").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("source points are collinear"), std::string::npos) << r.err;

  std::ofstream(dir_ / "bad.txt") << "0 0 0\n1 0\n";
  r = run("calib register --from '" + (dir_ / "bad.txt").string() + "' --to '" +
          (dir_ / "line.txt").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.txt:2: 'point': expected 3 numbers 'x y z', got 2"), std::string::npos) << r.err;

  // Pivot on tool poses about post (1, 2, 3) with tip (0, 0, 0.5) in the tool frame.
  std::ofstream poses(dir_ / "poses.txt");
  poses.precision(17);
  const double q[][4] = {{1, 0, 0, 0}, {0.9, 0.3, 0, 0}, {0.9, 0, 0.3, 0}, {0.8, 0.2, 0.2, 0.3}};
  for (const auto& qq : q) {
    const double n = std::sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
    const double w = qq[0] / n, x = qq[1] / n, y = qq[2] / n, z = qq[3] / n;
    // Third column of R(q) times 0.5 is R b_tip; p = post - R b_tip.
    const double rx = 2 * (x * z + w * y), ry = 2 * (y * z - w * x), rz = w * w - x * x - y * y + z * z;
    poses << w << ' ' << x << ' ' << y << ' ' << z << ' ' << 1 - 0.5 * rx << ' ' << 2 - 0.5 * ry << ' '
          << 3 - 0.5 * rz << '\n';
  }
  poses.close();
  r = run("calib pivot --frames '" + (dir_ / "poses.txt").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("b_tip 0.000000 0.000000 0.500000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b_post 1.000000 2.000000 3.000000"), std::string::npos) << r.out;
}

}  // namespace
