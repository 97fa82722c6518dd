// helixd.yaml's ros2: block: the shipped defaults, and every bad value named by file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "config/daemon_config.hpp"
#include "helix/input_error.hpp"
#include "daemon_config_text.hpp"
#include "temp_file.hpp"

namespace helix::config {
namespace {

const std::string kSource = HELIX_SOURCE_DIR;

std::string write_config(const std::string& name, const std::string& text) {
  static const helix::testing::TempDir dir("helix-ros2-config-test");
  return dir.write(name, text);
}

using helix::testing::line_of;
using helix::testing::with_line;

TEST(Ros2Config, ShippedFileTurnsItOnAtTwoHundredFiftyHertz) {
  const DaemonConfig c = load_daemon_config(kSource + "/config/helixd.yaml");
  EXPECT_TRUE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.joint_prefix, "");
  EXPECT_EQ(c.ros2.controller_name, "joint_trajectory_controller");
  EXPECT_EQ(c.ros2.joint_states_rate_hz, 250.0);
  EXPECT_EQ(c.ros2.controller_state_rate_hz, 50.0);
  EXPECT_EQ(c.robot.ros_joint_names.front(), "panda_joint1");
}

TEST(Ros2Config, BlockIsReadKeyByKey) {
  std::string text = with_line("enabled", "enabled: false");
  text = with_line("joint_prefix", "joint_prefix: left_", text);
  text = with_line("controller_name", "controller_name: arm_controller", text);
  text = with_line("joint_states_rate_hz", "joint_states_rate_hz: 100", text);
  text = with_line("controller_state_rate_hz", "controller_state_rate_hz: 25", text);
  const DaemonConfig c = load_daemon_config(write_config("ros2.yaml", text));
  EXPECT_FALSE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.joint_prefix, "left_");
  EXPECT_EQ(c.ros2.controller_name, "arm_controller");
  EXPECT_EQ(c.ros2.joint_states_rate_hz, 100.0);
  EXPECT_EQ(c.ros2.controller_state_rate_hz, 25.0);
}

TEST(Ros2Config, BadValuesNameLineAndKey) {
  struct Case {
    const char* name;
    std::string text;
    int line;
    const char* field;
    const char* problem;
  };
  // Each case: the shipped file with one ros2: line replaced; the error names that line.
  const std::string unknown = with_line("enabled", "enabled: true\n  joint_rate_hz: 100");
  const Case cases[] = {
      {"unknown.yaml", unknown, line_of(unknown, "joint_rate_hz"), "ros2.joint_rate_hz", "unknown key"},
      {"enabled.yaml", with_line("enabled", "enabled: maybe"), 0, "ros2.enabled", "true or false"},
      {"prefix.yaml", with_line("joint_prefix", "joint_prefix: left-"), 0, "ros2.joint_prefix",
       "only letters, digits and '_'"},
      {"prefix_digit.yaml", with_line("joint_prefix", "joint_prefix: 2_"), 0, "ros2.joint_prefix",
       "not start with a digit"},
      {"controller.yaml", with_line("controller_name", "controller_name: ''"), 0, "ros2.controller_name",
       "must be a ROS name"},
      {"controller_slash.yaml", with_line("controller_name", "controller_name: a/b"), 0, "ros2.controller_name",
       "must be a ROS name"},
      {"rate.yaml", with_line("joint_states_rate_hz", "joint_states_rate_hz: 0"), 0, "ros2.joint_states_rate_hz",
       "must be positive"},
      {"rate_high.yaml", with_line("joint_states_rate_hz", "joint_states_rate_hz: 2000"), 0,
       "ros2.joint_states_rate_hz", "cannot exceed rate_hz"},
      {"state_rate.yaml", with_line("controller_state_rate_hz", "controller_state_rate_hz: -5"), 0,
       "ros2.controller_state_rate_hz", "must be positive"},
      {"state_rate_high.yaml", with_line("controller_state_rate_hz", "controller_state_rate_hz: 1001"), 0,
       "ros2.controller_state_rate_hz", "cannot exceed rate_hz"},
      {"rate_text.yaml", with_line("joint_states_rate_hz", "joint_states_rate_hz: fast"), 0,
       "ros2.joint_states_rate_hz", "number"},
  };
  for (const Case& c : cases) {
    const std::string file = write_config(c.name, c.text);
    try {
      load_daemon_config(file);
      ADD_FAILURE() << c.name << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file) << c.name;
      // line 0: the line of the key the case replaced (its last part, in the shipped file)
      const std::string key = std::string(c.field).substr(std::string(c.field).rfind('.') + 1);
      EXPECT_EQ(e.line(), c.line != 0 ? c.line : line_of(c.text, key)) << c.name << ": " << e.what();
      EXPECT_EQ(e.field(), c.field) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.problem), std::string::npos) << c.name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace helix::config
