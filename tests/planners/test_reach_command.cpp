// Runs the built `helix reach` (HELIX_BIN_DIR) on the seed's forward reach and checks its trace
// CSV: the exact header the plots read, and a last row within 3 mm of the goal.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_file.hpp"

namespace {

std::string helix_bin() { return std::string(HELIX_BIN_DIR) + "/helix"; }

int run(const std::string& args) {
  const std::string command = helix_bin() + " " + args + " > /dev/null 2>&1";
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

TEST(ReachCommand, ForwardReachWithWallWritesTheTrace) {
  const helix::testing::TempDir dir("helix-reach-test");
  const std::string csv = dir.file("forward.csv");
  ASSERT_EQ(run("reach --goal 0.75 0 0.3 --keep-axis --wall 0 0 1 0 0 0.29 --trace " + csv), 0);
  std::ifstream in(csv);
  ASSERT_TRUE(in.good());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "iteration,q1,q2,q3,q4,q5,q6,q7,tip_x,tip_y,tip_z,axis_x,axis_y,axis_z,distance_to_goal,axis_change,"
            "wall1_distance");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(split(line));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows.front()[0], "0");
  const auto& last = rows.back();
  ASSERT_EQ(last.size(), 17u);
  EXPECT_EQ(std::stoi(last[0]), static_cast<int>(rows.size()) - 1);
  const double dx = std::stod(last[8]) - 0.75;
  const double dy = std::stod(last[9]) - 0.0;
  const double dz = std::stod(last[10]) - 0.3;
  EXPECT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), 0.003);
  EXPECT_LE(std::stod(last[14]), 0.003);
  for (const auto& row : rows) EXPECT_GE(std::stod(row[16]), 0.0);
  // Only the renamed file is left, no temporary.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(ReachCommand, ExitStatusIsNonZeroWhenNotConverged) {
  EXPECT_NE(run("reach --goal -0.4 0.3 0.6 --max-iterations 1"), 0);
  EXPECT_NE(run("reach --goal 3 0 0.3"), 0);  // out of reach
  EXPECT_NE(run("reach --goal 0.75 0 0.3 --wall 0 0 -1 0 0 0.29"), 0);  // start on the wrong side
  EXPECT_EQ(run("reach --goal 0.75 0 0.3"), 0);
}

}  // namespace
