// The PA1 data files (see ../shared/fixtures/README.md): comma-separated, units mm, a header
// line of counts followed by the file's name, then one point a line.
//
//   calbody      N_D, N_A, N_C, NAME             d_1..d_ND, a_1..a_NA, c_1..c_NC
//   calreadings  N_D, N_A, N_C, N_frames, NAME   per frame: D (N_D), A (N_A), C (N_C)
//   empivot      N_G, N_frames, NAME             per frame: G (N_G)
//   optpivot     N_D, N_H, N_frames, NAME        per frame: D (N_D), H (N_H)
//   output1      N_C, N_frames, NAME             EM post, optical post, per frame: C (N_C)
//
// Readers throw InputError(file, line, field, what was expected) on a missing file, a short or
// long header, a count that is not a positive integer, a line without exactly 3 numbers, a
// truncated file, or data after the last frame.
#pragma once

#include <string>
#include <vector>

#include "helix/calibration/registration.hpp"

namespace helix::calibration {

struct CalBody {
  std::string name;
  Points d, a, c;  // EM markers, optical markers, calibration points, in calibration-object coordinates
};

struct CalReadings {
  std::string name;
  std::vector<Points> D, A, C;   // per frame
  std::vector<int> frame_lines;  // line of each frame's first point (for messages)
};

struct EmPivotReadings {
  std::string name;
  std::vector<Points> G;
  std::vector<int> frame_lines;
};

struct OptPivotReadings {
  std::string name;
  std::vector<Points> D, H;
  std::vector<int> frame_lines;
};

struct Output1 {
  std::string name;
  Vec3 em_post = Vec3::Zero();       // EM pivot post, EM tracker coordinates
  Vec3 optical_post = Vec3::Zero();  // optical pivot post, EM tracker coordinates
  std::vector<Points> C_expected;    // per frame, N_C points
};

CalBody read_calbody(const std::string& path);
CalReadings read_calreadings(const std::string& path);
EmPivotReadings read_empivot(const std::string& path);
OptPivotReadings read_optpivot(const std::string& path);
Output1 read_output1(const std::string& path);

// The text of an output1 file, laid out as the fixtures are ("%8.2f,%9.2f,%9.2f"). Throws
// InputError when the frames have different point counts or a value is not finite.
std::string format_output1(const Output1& output);

// Writes format_output1 to path through a temporary file in the same directory and a rename,
// so a reader never sees a partial file and a failure leaves no file behind.
void write_output1(const std::string& path, const Output1& output);

}  // namespace helix::calibration
