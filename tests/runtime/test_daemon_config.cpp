#include "config/daemon_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>

#include "helix/input_error.hpp"
#include "daemon_config_text.hpp"
#include "temp_file.hpp"

namespace helix::config {
namespace {

const std::string kSource = HELIX_SOURCE_DIR;

std::string write_config(const std::string& name, const std::string& text) {
  static const helix::testing::TempDir dir("helix-daemon-config-test");
  return dir.write(name, text);
}

using helix::testing::line_of;
using helix::testing::with_line;

std::string shipped_text() { return helix::testing::shipped_daemon_config_text(); }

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
  EXPECT_EQ(c.max_loop_gap_s, 0.1);
  EXPECT_EQ(c.dds.topic_prefix, "helix");
  EXPECT_TRUE(std::filesystem::path(c.robot_model_file).is_absolute());
}

TEST(DaemonConfig, FciModelHasAccelerationLimits) {
  // An external backend needs no simulated_arm section; the (unused) start pose is then mid-range.
  std::string text = with_line("robot_model", "robot_model: " + kSource + "/config/panda-fci.yaml");
  text = with_line("backend", "backend: external", text);
  text = with_line("simulated_arm", "", text);
  text = with_line("lag_time_constant_s", "", text);
  text = with_line("initial_q_deg", "", text);
  const DaemonConfig c = load_daemon_config(write_config("fci.yaml", text));
  ASSERT_TRUE(c.robot.has_acceleration_limits);
  EXPECT_EQ(c.backend, BackendKind::kExternal);
  EXPECT_EQ(c.robot.joints[1].a_max_rad_s2, 7.5);
  EXPECT_EQ(c.robot.joints[0].v_max_rad_s, 2.175);
  EXPECT_EQ(c.robot.joints[6].v_max_rad_s, 2.61);
  EXPECT_EQ(c.robot.joints[3].q_min_rad, -3.0718);
  EXPECT_EQ(c.robot.joints[5].q_max_rad, 3.7525);
  EXPECT_NEAR(c.sim_initial_q_rad[3], 0.5 * (-3.0718 - 0.0698), 1e-15);
}

TEST(DaemonConfig, UnknownKeyNamesItsLine) {
  const std::string text = with_line("status_rate_hz", "status_rate_hz: 50\nratehz: 500");
  const InputError e = load_error("unknown.yaml", text);
  EXPECT_EQ(e.line(), line_of(text, "ratehz"));
  EXPECT_EQ(e.field(), "ratehz");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(DaemonConfig, BadValuesNameLineAndKey) {
  struct Case {
    const char* name;
    const char* key;          // the line replaced
    std::string replacement;  // its new text
    const char* field;
    const char* problem;
  };
  const Case cases[] = {
      {"rate.yaml", "rate_hz", "rate_hz: -5", "rate_hz", "positive"},
      {"rate_text.yaml", "rate_hz", "rate_hz: fast", "rate_hz", "number"},
      {"backend.yaml", "backend", "backend: hardware", "backend", "simulated or external"},
      {"fraction.yaml", "velocity_fraction", "velocity_fraction: 1.5", "limits.velocity_fraction", "(0, 1]"},
      {"margin.yaml", "position_margin_deg", "position_margin_deg: 200", "limits.position_margin_deg", "no room"},
      {"initial.yaml", "initial_q_deg", "initial_q_deg: [0, 0, 0]", "simulated_arm.initial_q_deg", "expected 7 numbers"},
      {"initial_range.yaml", "initial_q_deg", "initial_q_deg: [0, 0, 0, 0, 0, 90, 0]", "simulated_arm.initial_q_deg[3]",
       "outside the position limits"},
      {"tool.yaml", "tool", "tool: gripper", "tool", "no tool named 'gripper'"},
      {"overruns.yaml", "max_consecutive_overruns", "max_consecutive_overruns: 0", "watchdog.max_consecutive_overruns",
       "positive integer"},
      {"gap.yaml", "max_loop_gap_s", "max_loop_gap_s: 0", "watchdog.max_loop_gap_s", "must be positive"},
      {"nested.yaml", "settle_timeout_s", "settle_timeout_s: 2\n  settle_time_s: 1", "motion.settle_time_s", "unknown key"},
      {"domain.yaml", "domain_id", "domain_id: 300", "dds.domain_id", "0..232"},
      {"status.yaml", "status_rate_hz", "status_rate_hz: 5000", "status_rate_hz", "cannot exceed rate_hz"},
      {"spin.yaml", "spin_margin_us", "spin_margin_us: 600", "spin_margin_us", "must be in 0..500 us"},
      {"spin_negative.yaml", "spin_margin_us", "spin_margin_us: -1", "spin_margin_us", "must be in 0..500 us"},
      {"spin_text.yaml", "spin_margin_us", "spin_margin_us: soon", "spin_margin_us", "number"},
      {"model.yaml", "robot_model", "robot_model: no_such_robot.yaml", "robot_model", "no such file"},
  };
  for (const Case& c : cases) {
    const std::string text = with_line(c.key, c.replacement);
    const InputError e = load_error(c.name, text);
    const std::string last_key = std::string(c.field).substr(std::string(c.field).rfind('.') + 1);
    const std::string bare_key = last_key.substr(0, last_key.find('['));
    EXPECT_EQ(e.line(), line_of(text, bare_key)) << c.name << ": " << e.what();
    EXPECT_EQ(e.field(), c.field) << c.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.problem), std::string::npos) << c.name << ": " << e.what();
  }
}

// A file cut short anywhere before its last setting is refused, naming the first key it lacks;
// it never starts on defaults.
TEST(DaemonConfig, TruncatedFileIsRefusedAtEveryLine) {
  const std::string text = shipped_text();
  // Every cut at a line end from the first setting to before topic_prefix, the last one.
  const size_t last = text.find("\n", text.find("topic_prefix:"));
  int cuts = 0;
  for (size_t end = text.find('\n', text.find("rate_hz:")); end < last; end = text.find('\n', end + 1)) {
    const std::string cut = text.substr(0, end + 1);
    const std::string file = write_config("truncated.yaml", cut);
    try {
      load_daemon_config(file);
      ADD_FAILURE() << "loaded a file cut after " << cut.size() << " bytes:\n" << cut;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("may have been cut short"), std::string::npos) << e.what();
    }
    ++cuts;
  }
  EXPECT_GT(cuts, 30);
  const InputError e = load_error("no_motion.yaml", with_line("ik_max_iterations", ""));
  EXPECT_EQ(e.field(), "motion.ik_max_iterations");
  EXPECT_NE(std::string(e.what()).find("cut short"), std::string::npos) << e.what();
}

TEST(DaemonConfig, DuplicateKeyNamesBothLines) {
  const std::string text = with_line("velocity_fraction", "velocity_fraction: 1.0\n  acceleration_fraction: 0.5");
  const InputError e = load_error("duplicate.yaml", text);
  // The shipped acceleration_fraction comes after the inserted one.
  const int first = line_of(text, "acceleration_fraction");
  EXPECT_EQ(e.field(), "limits.acceleration_fraction");
  EXPECT_EQ(e.line(), first + 2) << e.what();
  EXPECT_NE(std::string(e.what()).find("duplicate key (first given at line " + std::to_string(first) + ")"),
            std::string::npos)
      << e.what();
}

// The watchdog's tracking_error_limit_rad is a setting like the others: required, given once.
TEST(DaemonConfig, TrackingErrorLimitIsRequiredAndGivenOnce) {
  const InputError missing = load_error("no_tracking.yaml", with_line("tracking_error_limit_rad", ""));
  EXPECT_EQ(missing.field(), "watchdog.tracking_error_limit_rad") << missing.what();
  EXPECT_NE(std::string(missing.what()).find("cut short"), std::string::npos) << missing.what();

  const std::string text =
      with_line("tracking_error_limit_rad", "tracking_error_limit_rad: 0.2\n  tracking_error_limit_rad: 0.1");
  const int first = line_of(text, "tracking_error_limit_rad");
  const InputError twice = load_error("tracking_twice.yaml", text);
  EXPECT_EQ(twice.field(), "watchdog.tracking_error_limit_rad");
  EXPECT_EQ(twice.line(), first + 1) << twice.what();
  EXPECT_NE(std::string(twice.what()).find("duplicate key (first given at line " + std::to_string(first) + ")"),
            std::string::npos)
      << twice.what();

  const InputError zero = load_error("tracking_zero.yaml", with_line("tracking_error_limit_rad", "tracking_error_limit_rad: 0"));
  EXPECT_EQ(zero.field(), "watchdog.tracking_error_limit_rad") << zero.what();
}

TEST(DaemonConfig, SyntaxErrorNamesTheLine) {
  const std::string text = with_line("velocity_fraction", "velocity_fraction: [1");
  const InputError e = load_error("syntax.yaml", text);
  EXPECT_GE(e.line(), line_of(text, "velocity_fraction"));
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
}

TEST(DaemonConfig, MissingFileIsRefused) {
  EXPECT_THROW(load_daemon_config("/nonexistent/helixd.yaml"), InputError);
}

}  // namespace
}  // namespace helix::config
