// helixd.yaml's ros2: block: the shipped defaults, and every bad value named by file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "config/daemon_config.hpp"
#include "helix/input_error.hpp"
#include "temp_file.hpp"

namespace helix::config {
namespace {

const std::string kSource = HELIX_SOURCE_DIR;

std::string write_config(const std::string& name, const std::string& text) {
  static const helix::testing::TempDir dir("helix-ros2-config-test");
  return dir.write(name, text);
}

std::string config_text(const std::string& extra) {
  return "rate_hz: 1000\nrobot_model: " + kSource + "/config/panda.yaml\n" + extra;
}

TEST(Ros2Config, ShippedFileTurnsItOnAtTwoHundredFiftyHertz) {
  const DaemonConfig c = load_daemon_config(kSource + "/config/helixd.yaml");
  EXPECT_TRUE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.joint_prefix, "");
  EXPECT_EQ(c.ros2.controller_name, "joint_trajectory_controller");
  EXPECT_EQ(c.ros2.joint_states_rate_hz, 250.0);
  EXPECT_EQ(c.robot.ros_joint_names.front(), "panda_joint1");
}

TEST(Ros2Config, BlockIsReadKeyByKey) {
  const DaemonConfig c = load_daemon_config(write_config(
      "ros2.yaml", config_text("ros2:\n  enabled: false\n  joint_prefix: left_\n  controller_name: arm_controller\n"
                               "  joint_states_rate_hz: 100\n")));
  EXPECT_FALSE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.joint_prefix, "left_");
  EXPECT_EQ(c.ros2.controller_name, "arm_controller");
  EXPECT_EQ(c.ros2.joint_states_rate_hz, 100.0);
}

TEST(Ros2Config, BadValuesNameLineAndKey) {
  struct Case {
    const char* name;
    std::string text;
    int line;
    const char* field;
    const char* problem;
  };
  const Case cases[] = {
      {"unknown.yaml", config_text("ros2:\n  enabled: true\n  joint_rate_hz: 100\n"), 5, "ros2.joint_rate_hz", "unknown key"},
      {"enabled.yaml", config_text("ros2:\n  enabled: maybe\n"), 4, "ros2.enabled", "true or false"},
      {"prefix.yaml", config_text("ros2:\n  joint_prefix: left-\n"), 4, "ros2.joint_prefix", "only letters, digits and '_'"},
      {"prefix_digit.yaml", config_text("ros2:\n  joint_prefix: 2_\n"), 4, "ros2.joint_prefix", "not start with a digit"},
      {"controller.yaml", config_text("ros2:\n  controller_name: ''\n"), 4, "ros2.controller_name", "must be a ROS name"},
      {"controller_slash.yaml", config_text("ros2:\n  controller_name: a/b\n"), 4, "ros2.controller_name", "must be a ROS name"},
      {"rate.yaml", config_text("ros2:\n  joint_states_rate_hz: 0\n"), 4, "ros2.joint_states_rate_hz", "must be positive"},
      {"rate_high.yaml", config_text("ros2:\n  joint_states_rate_hz: 2000\n"), 4, "ros2.joint_states_rate_hz",
       "cannot exceed rate_hz"},
      {"rate_text.yaml", config_text("ros2:\n  joint_states_rate_hz: fast\n"), 4, "ros2.joint_states_rate_hz", "number"},
  };
  for (const Case& c : cases) {
    const std::string file = write_config(c.name, c.text);
    try {
      load_daemon_config(file);
      ADD_FAILURE() << c.name << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file) << c.name;
      EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
      EXPECT_EQ(e.field(), c.field) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.problem), std::string::npos) << c.name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace helix::config
