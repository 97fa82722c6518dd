// `helix model show|import` and `--model FILE.urdf --base --tip` end to end: runs the built
// binary and checks what it prints, what it writes and its exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>
#include <string>

#include "temp_file.hpp"

namespace {

const std::string kHelix = HELIX_BIN_DIR "/helix";
const std::string kUrdf = HELIX_SOURCE_DIR "/tests/urdf/";

struct HelixRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

const helix::testing::TempDir& scratch() {
  static const helix::testing::TempDir dir("helix-model-command-test");
  return dir;
}

std::string read(const std::string& file) {
  std::stringstream s;
  s << std::ifstream(file).rdbuf();
  return s.str();
}

HelixRun helix(const std::string& args, const std::string& input = "") {
  const std::string in = scratch().write("in.txt", input);
  const std::string out = scratch().file("out.txt");
  const std::string err = scratch().file("err.txt");
  const int status = std::system((kHelix + " " + args + " <" + in + " >" + out + " 2>" + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
}

const std::string kUr5e = "--model " + kUrdf + "ur5e.urdf --base base_link --tip wrist_3_link";

TEST(ModelCommand, ShowPrintsJointsLimitsScrewsHomeAndTools) {
  const HelixRun r = helix("model show " + kUr5e);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("model ur5e from " + kUrdf + "ur5e.urdf: 6 joints"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shoulder_pan_joint"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[-6.28319, 6.28319] rad"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3.14159 rad/s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("S (space screw axes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M (flange pose at home)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tool0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrist_3_link"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("camera_link"), std::string::npos) << r.out;

  EXPECT_NE(r.out.find("arm family: ur-like (axes 2, 3, 4 parallel"), std::string::npos) << r.out;

  const HelixRun gen3 = helix("model show --model " + kUrdf + "gen3.urdf --tip bracelet_link");
  ASSERT_EQ(gen3.exit_code, 0) << gen3.err;
  EXPECT_NE(gen3.out.find("continuous none (continuous)"), std::string::npos) << gen3.out;

  // The family comes from the screw axes, whatever file they come from.
  const HelixRun panda = helix("model show --model " + kUrdf + "panda.urdf --base panda_link0 --tip panda_link8");
  ASSERT_EQ(panda.exit_code, 0) << panda.err;
  EXPECT_NE(panda.out.find("arm family: panda-like (spherical shoulder"), std::string::npos) << panda.out;
  const HelixRun slider = helix("model show --model " + kUrdf + "slider_arm.urdf --base base --tip wrist");
  ASSERT_EQ(slider.exit_code, 0) << slider.err;
  EXPECT_NE(slider.out.find("arm family: generic (no closed form for 4 joints)"), std::string::npos) << slider.out;
  const HelixRun fci = helix("model show --model " HELIX_SOURCE_DIR "/config/panda-fci.yaml");
  ASSERT_EQ(fci.exit_code, 0) << fci.err;
  EXPECT_NE(fci.out.find("15 rad/s^2"), std::string::npos) << fci.out;
  EXPECT_NE(fci.out.find("7500 rad/s^3"), std::string::npos) << fci.out;
}

TEST(ModelCommand, TrajectoriesAndClosedFormIkOnAUrdfArm) {
  // URDF gives no acceleration or jerk limits: helix traj says so instead of planning without.
  const HelixRun bare = helix("traj --limits " + kUr5e);
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_NE(bare.err.find("no acceleration and jerk limits"), std::string::npos) << bare.err;

  // The imported model with both added, as a user would: the generator plans on the UR5e.
  const std::string yaml = scratch().file("ur5e-limits.yaml");
  ASSERT_EQ(helix("model import " + kUrdf + "ur5e.urdf --base base_link --tip wrist_3_link --out " + yaml).exit_code,
            0);
  std::ofstream(yaml, std::ios::app) << "joint_defaults: {acceleration_limit_rad_s2: 3, jerk_limit_rad_s3: 300}\n";
  const HelixRun limits = helix("traj --limits --model " + yaml);
  ASSERT_EQ(limits.exit_code, 0) << limits.err;
  EXPECT_NE(limits.out.find("a_max 3 3 3 3 3 3\n"), std::string::npos) << limits.out;
  EXPECT_NE(limits.out.find("j_max 300 300 300 300 300 300\n"), std::string::npos) << limits.out;
  const std::string csv = scratch().file("ur5e-motion.csv");
  const HelixRun motion =
      helix("traj --model " + yaml + " --from 0 -1 1 0 0 0 --to 0.3 -1.2 1.4 -0.2 0.1 0.5 --check --csv " + csv);
  ASSERT_EQ(motion.exit_code, 0) << motion.err << motion.out;
  EXPECT_NE(motion.out.find("check velocity 0 acceleration 0 jerk 0 start 0 end 0"), std::string::npos) << motion.out;
  const std::string prefix = scratch().file("ur5e-traj");
  const HelixRun plot = helix("plot traj --data-only --model " + yaml + " --csv " + csv + " --out " + prefix);
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const std::string json = read(prefix + ".json");
  EXPECT_NE(json.find("\"name\": \"wrist_3_joint\""), std::string::npos) << json.substr(0, 400);

  // helix ik --method analytic on the URDF itself: the target is fk of a configuration.
  const HelixRun fk = helix("kin fk --batch " + kUr5e, "0.3 -1.2 1.4 -0.2 0.1 0.5\n");
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const HelixRun ik = helix("ik --batch --method analytic " + kUr5e, fk.out);
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  EXPECT_EQ(ik.out.rfind("ok converged", 0), 0u) << ik.out;
}

TEST(ModelCommand, KinematicsOnAUrdfAndOnItsImportAgree) {
  const std::string yaml = scratch().file("ur5e.yaml");
  const HelixRun imported =
      helix("model import " + kUrdf + "ur5e.urdf --base base_link --tip wrist_3_link --out " + yaml);
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("wrote " + yaml + ": 6 joints, 3 tools"), std::string::npos) << imported.out;
  const std::string q = "0.1 -1.2 1.3 -0.4 0.5 0.6\n-2 0.3 -0.4 2.5 -1 3\n";
  for (const char* query : {"fk", "jacobian"}) {
    const HelixRun from_urdf = helix(std::string("kin ") + query + " --batch --tool tool0 " + kUr5e, q);
    const HelixRun from_yaml = helix(std::string("kin ") + query + " --batch --tool tool0 --model " + yaml, q);
    ASSERT_EQ(from_urdf.exit_code, 0) << from_urdf.err;
    ASSERT_EQ(from_yaml.exit_code, 0) << from_yaml.err;
    EXPECT_FALSE(from_urdf.out.empty());
    EXPECT_EQ(from_urdf.out, from_yaml.out) << query;  // 17 digits each: the same numbers
  }
  // --config is the older name of --model.
  EXPECT_EQ(helix("kin fk --batch --tool tool0 --config " + yaml, q).out,
            helix("kin fk --batch --tool tool0 --model " + yaml, q).out);
}

TEST(ModelCommand, ImportToStandardOutput) {
  const HelixRun r = helix("model import " + kUrdf + "slider_arm.urdf --base base --tip wrist");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("type: continuous"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("type: prismatic"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"gripper\":"), std::string::npos) << r.out;
}

TEST(ModelCommand, EveryJointCountFromOneToEight) {
  // Chains of 1 to 8 joints cut from the test arms: the UR5e's last k joints, the Panda's 7 plus
  // a made-up 8-joint arm, each through fk with the default tool.
  for (int k = 1; k <= 6; ++k) {
    static const char* kLinks[] = {"base_link",    "shoulder_link", "upper_arm_link",
                                   "forearm_link", "wrist_1_link",  "wrist_2_link"};
    const std::string args = std::string("kin fk --batch --model ") + kUrdf + "ur5e.urdf --base " +
                             kLinks[6 - k] + " --tip wrist_3_link";
    std::string q;
    for (int i = 0; i < k; ++i) q += "0.1 ";
    const HelixRun r = helix(args, q + "\n");
    ASSERT_EQ(r.exit_code, 0) << k << ": " << r.err;
    std::istringstream numbers(r.out);
    int count = 0;
    for (double v; numbers >> v;) ++count;
    EXPECT_EQ(count, 16) << k << ": " << r.out;
  }
  std::string eight = "<?xml version=\"1.0\"?>\n<robot name=\"eight\">\n  <link name=\"l0\"/>\n";
  for (int i = 1; i <= 8; ++i) {
    eight += "  <link name=\"l" + std::to_string(i) + "\"/>\n  <joint name=\"j" + std::to_string(i) +
             "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
             std::to_string(i) + "\"/><origin xyz=\"0 0.1 0.2\" rpy=\"0.3 0 0\"/><axis xyz=\"0 0 1\"/>" +
             "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"10\"/></joint>\n";
  }
  const std::string file = scratch().write("eight.urdf", eight + "</robot>\n");
  for (const auto& [tip, q] :
       {std::pair<std::string, std::string>{"l7", "0 0 0 0 0 0 0"}, {"l8", "0 0 0 0 0 0 0 0"}}) {
    const HelixRun r = helix("kin jacobian --batch --model " + file + " --tip " + tip, q + "\n");
    ASSERT_EQ(r.exit_code, 0) << tip << ": " << r.err;
    std::istringstream numbers(r.out);
    int count = 0;
    for (double v; numbers >> v;) ++count;
    EXPECT_EQ(count, 6 * (tip == "l7" ? 7 : 8)) << r.out;
  }
}

TEST(ModelCommand, BadUrdfIsRefusedWithFileLineAndElement) {
  const std::string file = scratch().write(
      "zero_axis.urdf",
      "<?xml version=\"1.0\"?>\n<robot name=\"x\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
      "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n"
      "    <axis xyz=\"0 0 0\"/>\n    <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"10\"/>\n  "
      "</joint>\n</robot>\n");
  const HelixRun r = helix("kin fk --model " + file + " --tip b 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "helix: " + file + ":8: 'joint[j]/axis': a zero axis (xyz must give a direction)\n");
  const HelixRun no_tip = helix("model show --model " + kUrdf + "ur5e.urdf");
  EXPECT_EQ(no_tip.exit_code, 2);
  EXPECT_NE(no_tip.err.find("'tip_link': name the tip link"), std::string::npos) << no_tip.err;
  const HelixRun yaml_with_tip = helix("model show --tip wrist_3_link");
  EXPECT_EQ(yaml_with_tip.exit_code, 2);
  EXPECT_NE(yaml_with_tip.err.find("is for a URDF model"), std::string::npos) << yaml_with_tip.err;
}

}  // namespace
