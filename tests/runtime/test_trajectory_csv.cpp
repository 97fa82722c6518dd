// The trajectory file of `helixctl run-trajectory`: the three layouts, comments, and every kind
// of bad input named by file, line and column.
#include "config/trajectory_csv.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "helix/input_error.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/generator_limits.hpp"
#include "temp_file.hpp"

namespace helix::config {
namespace {

struct Failure {
  int line = 0;
  std::string field;
  std::string message;
};

Failure failure(const std::string& text, int expected_joints = 0) {
  testing::TempFile file("trajectory.csv");
  file.write(text);
  try {
    read_trajectory_csv(file.path(), expected_joints);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.path());
    return {e.line(), e.field(), e.what()};
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

TrajectoryCsv read(const std::string& text, int expected_joints = 0) {
  testing::TempFile file("trajectory.csv");
  file.write(text);
  return read_trajectory_csv(file.path(), expected_joints);
}

TEST(TrajectoryCsv, TimedWithVelocitiesAndAccelerations) {
  const TrajectoryCsv t = read(
      "# two joints\n"
      "t,q1,q2,dq1,dq2,ddq1,ddq2\n"
      "\n"
      "0.5, 0.1, -0.2, 0.01, 0.02, 1e-3, -2e-3   # first\n"
      "1.25,0.3,-0.4,0,0,0,0\r\n");
  EXPECT_EQ(t.joint_count, 2);
  EXPECT_TRUE(t.timed);
  EXPECT_TRUE(t.has_velocities);
  EXPECT_TRUE(t.has_accelerations);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 4);
  EXPECT_EQ(t.rows[0].t_s, 0.5);
  EXPECT_EQ(t.rows[0].q, (std::vector<double>{0.1, -0.2}));
  EXPECT_EQ(t.rows[0].dq, (std::vector<double>{0.01, 0.02}));
  EXPECT_EQ(t.rows[0].ddq, (std::vector<double>{1e-3, -2e-3}));
  EXPECT_EQ(t.rows[1].line, 5);
  EXPECT_EQ(t.rows[1].t_s, 1.25);
}

TEST(TrajectoryCsv, UntimedPositionsOnly) {
  const TrajectoryCsv t = read("q1,q2,q3\n1,2,3\n4,5,6\n", 3);
  EXPECT_FALSE(t.timed);
  EXPECT_FALSE(t.has_velocities);
  EXPECT_FALSE(t.has_accelerations);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1].q, (std::vector<double>{4, 5, 6}));
  EXPECT_TRUE(t.rows[1].dq.empty());
}

TEST(TrajectoryCsv, AtMost256Rows) {
  std::string text = "t,q1\n";
  for (int k = 1; k <= 256; ++k) text += std::to_string(k) + ",0\n";
  EXPECT_EQ(read(text).rows.size(), 256u);
  text += "300,0\n";
  const Failure f = failure(text);
  EXPECT_EQ(f.line, 258);
  EXPECT_NE(f.message.find("256"), std::string::npos) << f.message;
}

TEST(TrajectoryCsv, BadInputNamesLineAndColumn) {
  struct Case {
    std::string text;
    int expected_joints;
    int line;
    std::string field;
  };
  const Case cases[] = {
      {"t,q1,q2\n0.1,0.2,x\n", 0, 2, "q2"},                      // not a number
      {"t,q1,q2\n0.1,0.2,0.3abc\n", 0, 2, "q2"},                 // trailing text
      {"t,q1,q2\n0.1,,0.3\n", 0, 2, "q1"},                       // empty cell
      {"t,q1,q2\n0.1,nan,0.3\n", 0, 2, "q1"},                    // non-finite
      {"t,q1,q2\n0.1,0.2,inf\n", 0, 2, "q2"},                    // non-finite
      {"t,q1,q2\n0.1,0.2,1e999\n", 0, 2, "q2"},                  // out of range
      {"t,q1,q2\n0.1,0.2\n", 0, 2, "q2"},                        // too few cells
      {"t,q1,q2\n0.1,0.2,0.3,0.4\n", 0, 2, "row"},               // too many
      {"t,q1,q2\n# c\n0.5,0,0\n0.5,1,1\n", 0, 4, "t"},           // time not increasing
      {"t,q1,q2\n0.5,0,0\n0.4,1,1\n", 0, 3, "t"},                // time going back
      {"t,q1,q2\n-0.1,0,0\n", 0, 2, "t"},                        // negative time
      {"t,q1,q3\n0.1,0,0\n", 0, 1, "q3"},                        // a joint skipped
      {"t,x1\n0.1,0\n", 0, 1, "x1"},                             // no q1
      {"t,q1,q2,dq1\n0.1,0,0,0\n", 0, 1, "dq2"},                 // velocities for one joint
      {"t,q1,q2,ddq1,ddq2\n0.1,0,0,0,0\n", 0, 1, "ddq1"},        // accelerations without velocities
      {"t,q1,q2,dq1,dq2,extra\n0.1,0,0,0,0,0\n", 0, 1, "extra"}, // unknown column
      {"t,q1,q2\n0.1,0,0\n", 7, 1, "q2"},                        // not the arm's joint count
      {"# only a comment\n\n", 0, 2, "t"},                       // no header
      {"t,q1\n# nothing\n", 0, 2, "row"},                        // no waypoint
      {"t,q1,q2\n0.1,0,0\n0.2,0.1,0.1", 0, 3, "row"},             // still being written
      {"\xEF\xBB\xBFt,q1\n0.1,0\n", 0, 1, ""},                      // a byte order mark
  };
  for (const Case& c : cases) {
    const Failure f = failure(c.text, c.expected_joints);
    EXPECT_EQ(f.line, c.line) << c.text << f.message;
    EXPECT_EQ(f.field, c.field) << c.text << f.message;
  }
}

TEST(TrajectoryCsv, MessagesSayWhatIsThere) {
  // A file cut mid-row (its writer not done): 0.15 must not run as 0.1.
  EXPECT_NE(failure("t,q1\n0.1,0.15\n0.2,0.1").message.find("the last line has no newline"), std::string::npos);
  // The mark is invisible: the message must name it, not print 'q1' against 'q1'.
  EXPECT_NE(failure("\xEF\xBB\xBFq1\n0.1\n").message.find("UTF-8 byte order mark"), std::string::npos);
  // A 3 MB cell is quoted in part.
  const Failure long_cell = failure("q1\n" + std::string(3'000'000, '7') + "x\n");
  EXPECT_NE(long_cell.message.find("(3000001 characters)"), std::string::npos);
  EXPECT_LT(long_cell.message.size(), 300u);
  // Numbers below the smallest normal double are numbers (rounded as every other reader does).
  const TrajectoryCsv tiny = read("q1,q2\n1e-310,4.9e-324\n");
  EXPECT_EQ(tiny.rows[0].q[0], 1e-310);
  EXPECT_EQ(tiny.rows[0].q[1], 4.9e-324);
}

// From the file to a planned, checked trajectory on the Panda: a refusal's segment names the
// file's line.
TEST(TrajectoryCsv, ToWaypointsPlannedAndChecked) {
  const std::string file = std::string(HELIX_SOURCE_DIR) + "/config/panda-fci.yaml";
  const ArmModel<7> model = make_arm_model<7>(load_robot_model(file));
  const OtgLimits<7> limits = generator_limits(model, file);
  OtgState<7> start;
  start.q << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  auto tr = std::make_unique<JointTrajectory<7>>();
  const std::string untimed =
      "q1,q2,q3,q4,q5,q6,q7\n"
      "0.1,-0.7,0,-2.3,0,1.6,0.8\n"
      "0.2,-0.6,0.1,-2.2,0,1.7,0.8\n"
      "0.3,-0.5,0.1,-2.0,0.1,1.8,0.9\n";
  to_waypoints(read(untimed, 7), *tr);
  ASSERT_EQ(tr->size(), 3);
  ASSERT_TRUE(tr->plan(start, limits, model.q_min_rad, model.q_max_rad).ok());
  EXPECT_TRUE(tr->check(limits, model.q_min_rad, model.q_max_rad, 0.001).ok());
  EXPECT_NEAR(tr->at(tr->duration()).q(3), -2.0, 1e-9);

  // Timed, quintic; the third row asks joint 4 for 1 rad in 0.1 s.
  const TrajectoryCsv timed = read(
      "t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7,ddq1,ddq2,ddq3,ddq4,ddq5,ddq6,ddq7\n"
      "1.0,0,-0.785,0,-2.356,0,1.571,0.785,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n"
      "# a comment between rows\n"
      "2.0,0.1,-0.785,0,-2.2,0,1.571,0.785,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n"
      "2.1,0.1,-0.785,0,-1.2,0,1.571,0.785,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n",
      7);
  to_waypoints(timed, *tr);
  ASSERT_TRUE(tr->plan(start, limits, model.q_min_rad, model.q_max_rad).ok());
  EXPECT_EQ(tr->interpolation(), TrajectoryInterpolation::kQuintic);
  const TrajectoryResult r = tr->check(limits, model.q_min_rad, model.q_max_rad, 0.001);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.segment, 2);
  EXPECT_EQ(r.joint, 3);
  EXPECT_EQ(timed.rows[static_cast<size_t>(r.segment)].line, 5);

  JointTrajectory<6> six;
  EXPECT_THROW(to_waypoints(timed, six), InputError);
}

TEST(TrajectoryCsv, MissingFile) {
  EXPECT_THROW(read_trajectory_csv("/nonexistent/trajectory.csv"), InputError);
}

}  // namespace
}  // namespace helix::config
