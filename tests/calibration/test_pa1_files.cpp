// PA1 readers and writer: the fixture layout round-trips, and malformed files name their line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "helix/calibration/pa1.hpp"
#include "temp_file.hpp"

namespace helix::calibration {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(HELIX_FIXTURES_DIR) + "/pa1";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using helix::testing::TempDir;

TEST(Pa1Files, FixtureOutput1RoundTripsByteForByte) {
  for (char set = 'a'; set <= 'g'; ++set) {
    const std::string path = kDir + "/pa1-debug-" + set + "-output1.txt";
    const Output1 out = read_output1(path);
    EXPECT_EQ(out.name, std::string("pa1-debug-") + set + "-output1.txt");
    EXPECT_EQ(out.C_expected.size(), 8u);
    EXPECT_EQ(out.C_expected.front().cols(), 27);
    EXPECT_EQ(format_output1(out), slurp(path)) << set;
  }
}

TEST(Pa1Files, ReadersGiveTheHeaderCounts) {
  const CalBody b = read_calbody(kDir + "/pa1-debug-a-calbody.txt");
  EXPECT_EQ(b.d.cols(), 8);
  EXPECT_EQ(b.a.cols(), 8);
  EXPECT_EQ(b.c.cols(), 27);
  EXPECT_DOUBLE_EQ(b.d(2, 1), 150.0);
  const CalReadings r = read_calreadings(kDir + "/pa1-debug-a-calreadings.txt");
  EXPECT_EQ(r.D.size(), 8u);
  EXPECT_EQ(r.frame_lines[1], 2 + 43);
  const EmPivotReadings g = read_empivot(kDir + "/pa1-debug-a-empivot.txt");
  EXPECT_EQ(g.G.size(), 12u);
  EXPECT_EQ(g.G.front().cols(), 6);
  const OptPivotReadings h = read_optpivot(kDir + "/pa1-debug-a-optpivot.txt");
  EXPECT_EQ(h.H.size(), 12u);
  EXPECT_EQ(h.H.front().cols(), 6);
  EXPECT_EQ(h.D.front().cols(), 8);
}

TEST(Pa1Files, WriterOutputReadsBack) {
  const TempDir dir("helix-pa1");
  const Pa1Result r = run_pa1(read_pa1_inputs(kDir, "pa1-unknown-h"), "pa1-unknown-h-output1.txt");
  const std::string path = (dir.path() / "pa1-unknown-h-output1.txt").string();
  write_output1(path, r.output);
  const Output1 back = read_output1(path);
  EXPECT_EQ(back.name, "pa1-unknown-h-output1.txt");
  const Pa1Comparison c = compare_output1(r.output, back);
  EXPECT_LT(c.max_c, 0.005 * std::sqrt(3.0) + 1e-9);  // written with 2 decimals
  EXPECT_LT(c.em_post_rms, 0.005 + 1e-9);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);  // no temp left
}

struct Malformed {
  const char* what;
  std::string content;
  int line;
  const char* message;
};

std::string calbody(int nd, int na, int nc) {
  std::string s =
      std::to_string(nd) + ", " + std::to_string(na) + ", " + std::to_string(nc) + ", x-calbody.txt\n";
  for (int i = 0; i < nd + na + nc; ++i) s += "    1.00,     2.00,   " + std::to_string(i) + ".00\n";
  return s;
}

TEST(Pa1Files, MalformedCalbodyNamesLineAndExpectation) {
  std::string non_number = calbody(2, 2, 2);
  non_number.replace(non_number.find("2.00,   3.00"), 4, "2.x0");
  std::string two_fields = calbody(2, 2, 2);
  two_fields.replace(two_fields.find(",   4.00"), 8, "");
  const Malformed cases[] = {
      {"truncated", calbody(2, 2, 3).substr(0, calbody(2, 2, 3).rfind("    1.00")), 8,
       "file ends early: expected a line 'x, y, z' of c point 3 of 3"},
      {"empty", "", 1, "file ends early: expected a header 'N_D, N_A, N_C, NAME'"},
      {"missing header field", "2, 2, x-calbody.txt\n", 1,
       "'header': expected 4 comma-separated fields 'N_D, N_A, N_C, NAME', got 3"},
      {"count not a number", "2, two, 2, x.txt\n", 1, "'N_A': expected a positive integer count, got 'two'"},
      {"zero count", "2, 0, 2, x.txt\n", 1, "'N_A': expected a positive integer count, got '0'"},
      {"empty name", "2, 2, 2, \n", 1, "'NAME': expected the file name"},
      {"non-number", non_number, 5, "'a point 2 of 2': expected a finite number, got '2.x0'"},
      {"two fields", two_fields, 6,
       "'c point 1 of 2': expected 3 comma-separated numbers 'x, y, z', got 2 fields"},
      {"extra lines", calbody(2, 2, 2) + "1, 2, 3\n", 8,
       "unexpected data after the last line the header promised (6 points)"},
      {"nan", "1, 1, 1, x.txt\n1, 2, 3\nnan, 1, 1\n1, 1, 1\n", 3,
       "'a point 1 of 1': expected a finite number, got 'nan'"},
  };
  const TempDir dir("helix-pa1");
  for (const Malformed& c : cases) {
    const std::string path = dir.write("calbody.txt", c.content);
    try {
      read_calbody(path);
      ADD_FAILURE() << c.what << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), c.line) << c.what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(c.line) + ": "), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.what << ": " << e.what();
    }
  }
}

TEST(Pa1Files, MalformedFramesFilesNameTheLine) {
  const TempDir dir("helix-pa1");
  // empivot promising 3 frames of 2 markers but holding 2 frames.
  const std::string em = dir.write("em.txt", "2, 3, em.txt\n1,2,3\n4,5,6\n1,2,3\n4,5,6\n");
  try {
    read_empivot(em);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(std::string(e.what()).find("expected a line 'x, y, z' of G (frame 3 of 3) point 1 of 2"),
              std::string::npos)
        << e.what();
  }
  const std::string opt = dir.write("opt.txt", "1, 1, 1, opt.txt\n1,2,3\n");
  try {
    read_optpivot(opt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("H (frame 1 of 1) point 1 of 1"), std::string::npos) << e.what();
  }
  const std::string readings = dir.write("r.txt", "1, 1, 1, 1, r.txt\n1,2,3\n1,2,3\n1,2\n");
  try {
    read_calreadings(readings);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(
        std::string(e.what()).find("'C (frame 1 of 1) point 1 of 1': expected 3 comma-separated numbers"),
        std::string::npos)
        << e.what();
  }
  const std::string out1 = dir.write("o.txt", "1, 1, o.txt\n1,2,3\n");
  try {
    read_output1(out1);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("optical pivot post"), std::string::npos) << e.what();
  }
  try {
    read_calbody((dir.path() / "missing.txt").string());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

TEST(Pa1Files, DegenerateFrameInPipelineNamesFileAndFrame) {
  const TempDir dir("helix-pa1");
  // A calreadings frame whose D markers all coincide: registration must refuse it, naming the frame.
  std::string readings = "3, 3, 1, 1, r.txt\n";
  for (int i = 0; i < 3; ++i) readings += "1,1,1\n";
  readings += "0,0,0\n1,0,0\n0,1,0\n5,5,5\n";
  const std::string path = dir.write("r.txt", readings);
  CalBody body;
  body.d = Points::Identity(3, 3);
  body.a = Points::Identity(3, 3);
  body.c = Points::Zero(3, 1);
  try {
    expected_c(body, read_calreadings(path), RegistrationMethod::kSvd, path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: 'frame 1 D': the target points all coincide"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace helix::calibration
