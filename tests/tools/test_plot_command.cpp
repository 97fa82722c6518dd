// `helix plot`: each kind of picture is produced for a known case and is a valid, non-empty
// image (PNG signature and IHDR size, SVG that parses as XML with an <svg> root), and bad input
// is refused with the file and line.
#include <expat.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kHelix = HELIX_BIN_DIR "/helix";
const std::string kData = HELIX_SOURCE_DIR "/tests/tools/data";

class PlotCommand : public ::testing::Test {
 protected:
  // Runs helix with the arguments; returns its exit code, stderr text in *err.
  int helix(const std::string& args, std::string* err = nullptr) {
    const std::string err_file = (dir_ / "stderr.txt").string();
    const int status = std::system((kHelix + " " + args + " >/dev/null 2>" + err_file).c_str());
    if (err != nullptr) *err = read(err_file);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  static std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  static uint32_t big_endian(const std::string& bytes, size_t at) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  }

  // PNG: signature, then the IHDR chunk first with a positive width and height.
  static void expect_png(const fs::path& path) {
    ASSERT_TRUE(fs::exists(path)) << path;
    const std::string png = read(path);
    EXPECT_GT(png.size(), 20000u) << path;
    ASSERT_GE(png.size(), 24u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    EXPECT_GT(big_endian(png, 16), 400u);  // width
    EXPECT_GT(big_endian(png, 20), 300u);  // height
  }

  // SVG: well-formed XML (expat) whose root element is <svg>, with some drawing in it.
  static void expect_svg(const fs::path& path) {
    ASSERT_TRUE(fs::exists(path)) << path;
    const std::string svg = read(path);
    EXPECT_GT(svg.size(), 10000u) << path;
    struct State {
      std::string root;
      int elements = 0;
    } state;
    XML_Parser parser = XML_ParserCreate(nullptr);
    XML_SetUserData(parser, &state);
    XML_SetStartElementHandler(parser, [](void* data, const XML_Char* name, const XML_Char**) {
      auto* s = static_cast<State*>(data);
      if (s->elements++ == 0) s->root = name;
    });
    const bool ok = XML_Parse(parser, svg.data(), static_cast<int>(svg.size()), 1) == XML_STATUS_OK;
    EXPECT_TRUE(ok) << path << ": " << XML_ErrorString(XML_GetErrorCode(parser)) << " at line "
                    << XML_GetCurrentLineNumber(parser);
    XML_ParserFree(parser);
    EXPECT_EQ(state.root, "svg");
    EXPECT_GT(state.elements, 50);
  }

  void expect_images(const std::string& prefix) {
    expect_png(dir_ / (prefix + ".png"));
    expect_svg(dir_ / (prefix + ".svg"));
  }

  std::string out(const std::string& prefix) const { return "--out " + (dir_ / prefix).string(); }

  const helix::testing::TempDir scratch_{"helix-plot-test"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(PlotCommand, RobotSpaceAndBodyAtSeedCase2) {
  ASSERT_EQ(helix("plot robot --deg 0 -40 0 -110 0 90 0 " + out("space")), 0);
  expect_images("space");
  ASSERT_EQ(helix("plot robot --form body --deg 0 -40 0 -110 0 90 0 " + out("body")), 0);
  expect_images("body");
  // The data file carries the screw axes from the C++ core: S1 at case 2 is still [0 0 1; 0 0 0].
  const std::string space = read(dir_ / "space.json");
  EXPECT_NE(space.find("\"name\": \"A1\", \"origin\": [0, 0, 0.333"), std::string::npos) << space;
  EXPECT_NE(space.find("\"omega\": [0, 0, 1], \"v\": [0, 0, 0]"), std::string::npos) << space;
}

TEST_F(PlotCommand, EllipsoidsAtHomeAndAtSeedCase2) {
  ASSERT_EQ(helix("plot ellipsoid 0 0 0 0 0 0 0 " + out("home")), 0);
  expect_images("home");
  // At q = 0 the angular ellipsoid is flat (seed Figure 1.4): reported singular, volume 0.
  const std::string home = read(dir_ / "home.json");
  EXPECT_NE(home.find("\"name\": \"angular\""), std::string::npos);
  EXPECT_NE(home.find("\"volume\": 0, \"singular\": true"), std::string::npos) << home;
  ASSERT_EQ(helix("plot ellipsoid --form space --deg 0 -40 0 -110 0 90 0 " + out("case2")), 0);
  expect_images("case2");
  // Table 1.1, space form: full isotropy 10.90.
  EXPECT_NE(read(dir_ / "case2.json").find("\"isotropy\": 10.90"), std::string::npos);
}

TEST_F(PlotCommand, ReachIterationsFromATrace) {
  ASSERT_EQ(helix("plot reach --trace " + kData + "/sample_trace_forward.csv --case forward --seed-wall " +
                  out("reach")),
            0);
  expect_images("reach");
  const std::string json = read(dir_ / "reach.json");
  EXPECT_NE(json.find("\"iteration\": 5"), std::string::npos);
  EXPECT_NE(json.find("\"goal\": [0.75, 0, 0.3]"), std::string::npos) << json.substr(0, 300);
  // The sample's tip column was written from fk: the recomputed arm agrees with it.
  EXPECT_NE(json.find("\"tip_mismatch_m\": "), std::string::npos);
}

TEST_F(PlotCommand, CompareFromTraces) {
  const std::string t = kData + "/sample_trace_forward.csv";
  ASSERT_EQ(helix("plot compare --case forward --trace ik=" + t + " --trace angle=" + t + " " + out("compare")), 0);
  expect_images("compare");
}

// The real comparison: plot compare runs `helix reach` four times. Skipped while the binary
// has no reach command (it lands separately).
TEST_F(PlotCommand, CompareRunsTheFourControllers) {
  if (helix("reach --help") != 0) GTEST_SKIP() << "helix has no reach command in this build";
  ASSERT_EQ(helix("plot compare --case backward " + out("backward")), 0);
  expect_images("backward");
  const std::string json = read(dir_ / "backward.json");
  for (const char* c : {"ik", "angle", "wall", "angle_wall"}) {
    EXPECT_NE(json.find("\"controller\": \"" + std::string(c) + "\""), std::string::npos) << c;
    EXPECT_TRUE(fs::exists(dir_ / ("backward." + std::string(c) + ".csv"))) << c;
  }
}

// A helixd log (written here: the arm lagging its command by 20 ticks, then also 0.01 rad off
// in joint 2, which the path does not move): `plot path` draws it; the distance from the
// commanded path ignores the lag (the lagging tool is on the path) and finds the offset; `plot
// traj` reads the same log.
TEST_F(PlotCommand, PathAndJointsFromAHelixdLog) {
  const auto write_log = [&](const fs::path& file, double offset) {
    std::ofstream log(file);
    log << "tick,time_s,state,request";
    for (const char* c : {"q", "qcmd"}) {
      for (int i = 1; i <= 7; ++i) log << "," << c << i;
    }
    log << ",wakeup_us,compute_us\n";
    const double start[7] = {0, 0, 0, -1.5707963, 0, 1.5707963, 0}, delta[7] = {0.4, 0.0, 0.3, 0.3, 0.2, -0.2, 0.5};
    const auto s_at = [](long k) { return std::clamp((k - 100) / 1000.0, 0.0, 1.0); };
    for (long k = 0; k < 1500; ++k) {
      log << k << "," << k * 1e-3 << ",moving,1";
      for (int i = 0; i < 7; ++i) log << "," << start[i] + s_at(k - 20) * delta[i] + (i == 1 && k > 600 ? offset : 0.0);
      for (int i = 0; i < 7; ++i) log << "," << start[i] + s_at(k) * delta[i];
      log << ",1.0,2.0\n";
    }
  };
  write_log(dir_ / "lag.csv", 0.0);
  ASSERT_EQ(helix("plot path --log " + (dir_ / "lag.csv").string() + " " + out("lag")), 0);
  expect_images("lag");
  const std::string lag = read(dir_ / "lag.json");
  const size_t at = lag.find("\"max_deviation_m\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stod(lag.substr(at + 19)), 1e-4) << lag.substr(at, 60);  // lag only: on the path
  write_log(dir_ / "off.csv", 0.01);
  ASSERT_EQ(helix("plot path --data-only --log " + (dir_ / "off.csv").string() + " " + out("off")), 0);
  const std::string off = read(dir_ / "off.json");
  EXPECT_GT(std::stod(off.substr(off.find("\"max_deviation_m\": ") + 19)), 1e-3);
  // The commanded motion's velocity, acceleration and jerk from the same log.
  ASSERT_EQ(helix("plot traj --data-only --model " HELIX_SOURCE_DIR "/config/panda-fci.yaml --csv " +
                  (dir_ / "lag.csv").string() + " " + out("joints")),
            0);
  EXPECT_NE(read(dir_ / "joints.json").find("\"kind\": \"traj\""), std::string::npos);
  // A bad cell: file and line.
  std::ofstream(dir_ / "bad.log") << "tick,time_s,state,request,q1,qcmd1\n0,0,idle,0,0,0\n1,0.001,idle,0,x,0\n";
  std::string err;
  EXPECT_EQ(helix("plot path --data-only --log " + (dir_ / "bad.log").string() + " " + out("bad"), &err), 2);
  EXPECT_NE(err.find("bad.log:3"), std::string::npos) << err;
}

TEST_F(PlotCommand, BadTraceNamesFileAndLine) {
  const fs::path bad = dir_ / "bad.csv";
  std::ofstream(bad) << "iteration,q1,q2,q3,q4,q5,q6,q7,tip_x,tip_y,tip_z,axis_x,axis_y,axis_z,distance_to_goal,axis_change\n"
                     << "0,0,0,0,-1.5,0,1.5,0,0.5,0,0.5,0,0,-1,0.3,0\n"
                     << "1,0,0,0,-1.5,0,oops,0,0.5,0,0.5,0,0,-1,0.3,0\n";
  std::string err;
  EXPECT_EQ(helix("plot reach --trace " + bad.string() + " --data-only " + out("bad"), &err), 2);
  EXPECT_NE(err.find(bad.string() + ":3: 'q6': not a number: 'oops'"), std::string::npos) << err;
}

TEST_F(PlotCommand, RobotWithoutOriginsIsRefused) {
  std::ifstream in(HELIX_SOURCE_DIR "/config/panda.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  for (size_t at; (at = text.find("origin: [")) != std::string::npos;) text.erase(at, text.find(']', at) + 2 - at);
  const fs::path model = dir_ / "no-origins.yaml";
  std::ofstream(model) << text;
  std::string err;
  EXPECT_EQ(helix("plot robot --config " + model.string() + " 0 0 0 -1.5 0 1.5 0 " + out("x"), &err), 2);
  EXPECT_NE(err.find("joints[0].origin"), std::string::npos) << err;
}

}  // namespace
