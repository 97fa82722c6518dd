#include "config/daemon_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "helix/input_error.hpp"
#include "temp_file.hpp"

namespace helix::config {
namespace {

const std::string kSource = HELIX_SOURCE_DIR;

std::string write_config(const std::string& name, const std::string& text) {
  static const helix::testing::TempDir dir("helix-daemon-config-test");
  return dir.write(name, text);
}

// A minimal valid file; `extra` lines are appended.
std::string config_text(const std::string& extra) {
  return "rate_hz: 1000\nrobot_model: " + kSource + "/config/panda.yaml\n" + extra;
}

// Loads and returns the error (fails the test when the file loads).
InputError load_error(const std::string& name, const std::string& text) {
  const std::string file = write_config(name, text);
  try {
    load_daemon_config(file);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    return e;
  }
  ADD_FAILURE() << name << " loaded";
  return InputError("", 0, "", "");
}

TEST(DaemonConfig, ShippedFileLoads) {
  const DaemonConfig c = load_daemon_config(kSource + "/config/helixd.yaml");
  EXPECT_EQ(c.rate_hz, 1000.0);
  EXPECT_EQ(c.period_ns(), 1'000'000);
  EXPECT_EQ(c.spin_margin_ns(), 50'000);
  EXPECT_EQ(c.joint_count(), 7);
  EXPECT_EQ(c.tool, "cylinder");
  EXPECT_EQ(c.backend, BackendKind::kSimulated);
  EXPECT_NEAR(c.position_margin_rad, std::numbers::pi / 180.0, 1e-15);
  ASSERT_EQ(c.sim_initial_q_rad.size(), 7u);
  EXPECT_NEAR(c.sim_initial_q_rad[3], -std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(c.max_consecutive_overruns, 10);
  EXPECT_EQ(c.dds.topic_prefix, "helix");
  EXPECT_TRUE(std::filesystem::path(c.robot_model_file).is_absolute());
}

TEST(DaemonConfig, FciModelHasAccelerationLimits) {
  const DaemonConfig c = load_daemon_config(write_config("fci.yaml", "robot_model: " + kSource + "/config/panda-fci.yaml\n"));
  ASSERT_TRUE(c.robot.has_acceleration_limits);
  EXPECT_EQ(c.robot.joints[1].a_max_rad_s2, 7.5);
  EXPECT_EQ(c.robot.joints[0].v_max_rad_s, 2.175);
  EXPECT_EQ(c.robot.joints[6].v_max_rad_s, 2.61);
  EXPECT_EQ(c.robot.joints[3].q_min_rad, -3.0718);
  EXPECT_EQ(c.robot.joints[5].q_max_rad, 3.7525);
  // No initial pose given: mid-range.
  EXPECT_NEAR(c.sim_initial_q_rad[3], 0.5 * (-3.0718 - 0.0698), 1e-15);
}

TEST(DaemonConfig, UnknownKeyNamesItsLine) {
  const InputError e = load_error("unknown.yaml", config_text("status_rate_hz: 50\nratehz: 500\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "ratehz");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(DaemonConfig, BadValuesNameLineAndKey) {
  struct Case {
    const char* name;
    std::string text;
    int line;
    const char* field;
    const char* problem;
  };
  const Case cases[] = {
      {"rate.yaml", "rate_hz: -5\nrobot_model: " + kSource + "/config/panda.yaml\n", 1, "rate_hz", "positive"},
      {"rate_text.yaml", "rate_hz: fast\nrobot_model: " + kSource + "/config/panda.yaml\n", 1, "rate_hz", "number"},
      {"backend.yaml", config_text("backend: hardware\n"), 3, "backend", "simulated or external"},
      {"fraction.yaml", config_text("limits:\n  velocity_fraction: 1.5\n"), 4, "limits.velocity_fraction", "(0, 1]"},
      {"margin.yaml", config_text("limits:\n  position_margin_deg: 200\n"), 4, "limits.position_margin_deg", "no room"},
      {"initial.yaml", config_text("simulated_arm:\n  initial_q_deg: [0, 0, 0]\n"), 4, "simulated_arm.initial_q_deg", "expected 7 numbers"},
      {"initial_range.yaml", config_text("simulated_arm:\n  initial_q_deg: [0, 0, 0, 0, 0, 90, 0]\n"), 4,
       "simulated_arm.initial_q_deg[3]", "outside the position limits"},
      {"tool.yaml", config_text("tool: gripper\n"), 3, "tool", "no tool named 'gripper'"},
      {"overruns.yaml", config_text("watchdog:\n  max_consecutive_overruns: 0\n"), 4, "watchdog.max_consecutive_overruns", "positive integer"},
      {"nested.yaml", config_text("motion:\n  settle_time_s: 1\n"), 4, "motion.settle_time_s", "unknown key"},
      {"domain.yaml", config_text("dds:\n  domain_id: 300\n"), 4, "dds.domain_id", "0..232"},
      {"status.yaml", config_text("status_rate_hz: 5000\n"), 3, "status_rate_hz", "cannot exceed rate_hz"},
      {"spin.yaml", config_text("spin_margin_us: 600\n"), 3, "spin_margin_us", "must be in 0..500 us"},
      {"spin_negative.yaml", config_text("spin_margin_us: -1\n"), 3, "spin_margin_us", "must be in 0..500 us"},
      {"spin_text.yaml", config_text("spin_margin_us: soon\n"), 3, "spin_margin_us", "number"},
      {"model.yaml", "robot_model: no_such_robot.yaml\n", 1, "robot_model", "no such file"},
      {"nomodel.yaml", "rate_hz: 1000\n", 1, "robot_model", "missing key"},
  };
  for (const Case& c : cases) {
    const InputError e = load_error(c.name, c.text);
    EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
    EXPECT_EQ(e.field(), c.field) << c.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.problem), std::string::npos) << c.name << ": " << e.what();
  }
}

TEST(DaemonConfig, SyntaxErrorNamesTheLine) {
  const InputError e = load_error("syntax.yaml", config_text("limits:\n  velocity_fraction: [1\n"));
  EXPECT_GE(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
}

TEST(DaemonConfig, MissingFileIsRefused) {
  EXPECT_THROW(load_daemon_config("/nonexistent/helixd.yaml"), InputError);
}

}  // namespace
}  // namespace helix::config
