#include "helix/calibration/pa1_files.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "helix/calibration/text_lines.hpp"
#include "helix/io/atomic_file.hpp"

namespace helix::calibration {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += n + ", ";
  return out + "NAME";
}

// Reads the header "count_1, ..., count_n, NAME" and returns the counts.
std::vector<int> read_header(TextLines& lines, const std::vector<std::string>& count_names,
                             std::string& name) {
  const std::string expected = "a header '" + join(count_names) + "'";
  const std::vector<std::string> fields = split_fields(lines.next("header", expected), ',');
  if (fields.size() != count_names.size() + 1) {
    lines.here("header").fail("expected " + std::to_string(count_names.size() + 1) +
                              " comma-separated fields '" + join(count_names) + "', got " +
                              std::to_string(fields.size()));
  }
  std::vector<int> counts;
  for (size_t i = 0; i < count_names.size(); ++i) {
    const std::string& f = fields[i];
    size_t used = 0;
    long value = 0;
    try {
      value = std::stol(f, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (f.empty() || used != f.size() || value <= 0 || value > 1000000) {
      lines.here(count_names[i]).fail("expected a positive integer count, got '" + f + "'");
    }
    counts.push_back(static_cast<int>(value));
  }
  name = fields.back();
  if (name.empty()) lines.here("NAME").fail("expected the file name as the last header field, got nothing");
  return counts;
}

Vec3 read_point(TextLines& lines, const std::string& field) {
  const std::vector<std::string> fields =
      split_fields(lines.next(field, "a line 'x, y, z' of " + field), ',');
  const ErrorContext where = lines.here(field);
  if (fields.size() != 3)
    where.fail("expected 3 comma-separated numbers 'x, y, z', got " + std::to_string(fields.size()) +
               " fields");
  return {parse_number(fields[0], where), parse_number(fields[1], where), parse_number(fields[2], where)};
}

Points read_points(TextLines& lines, int count, const std::string& field) {
  Points P(3, count);
  for (int i = 0; i < count; ++i)
    P.col(i) = read_point(lines, field + " point " + std::to_string(i + 1) + " of " + std::to_string(count));
  return P;
}

std::string frame_field(const char* set, int frame, int frames) {
  return std::string(set) + " (frame " + std::to_string(frame + 1) + " of " + std::to_string(frames) + ")";
}

void expect_end(TextLines& lines, const std::string& promised) {
  if (lines.next_non_blank()) {
    lines.here("").fail("unexpected data after the last line the header promised (" + promised + ")");
  }
}

// A point set that each frame of a file repeats: its name in messages, its point count (from the
// header) and where its frames go.
struct FrameSet {
  const char* name;
  int count;
  std::vector<Points>* frames;
};

// Reads the `frames` frames the header promised, each the sets' points in the order given, then
// the end of the file. `frame_lines`, when given, gets the line of each frame's first point.
void read_frames(TextLines& lines, int frames, std::initializer_list<FrameSet> sets,
                 std::vector<int>* frame_lines) {
  for (int k = 0; k < frames; ++k) {
    if (frame_lines != nullptr) frame_lines->push_back(lines.line() + 1);
    for (const FrameSet& set : sets)
      set.frames->push_back(read_points(lines, set.count, frame_field(set.name, k, frames)));
  }
  expect_end(lines, std::to_string(frames) + " frames");
}

void append_point(std::string& out, const Vec3& p) {
  char buffer[96];
  // Round-to-zero values print as 0.00, not -0.00, like the fixtures.
  auto clean = [](double v) { return std::abs(v) < 0.005 ? 0.0 : v; };
  std::snprintf(buffer, sizeof buffer, "%8.2f,%9.2f,%9.2f\n", clean(p.x()), clean(p.y()), clean(p.z()));
  out += buffer;
}

}  // namespace

CalBody read_calbody(const std::string& path) {
  TextLines lines(path);
  CalBody out;
  const std::vector<int> n = read_header(lines, {"N_D", "N_A", "N_C"}, out.name);
  out.d = read_points(lines, n[0], "d");
  out.a = read_points(lines, n[1], "a");
  out.c = read_points(lines, n[2], "c");
  expect_end(lines, std::to_string(n[0] + n[1] + n[2]) + " points");
  return out;
}

CalReadings read_calreadings(const std::string& path) {
  TextLines lines(path);
  CalReadings out;
  const std::vector<int> n = read_header(lines, {"N_D", "N_A", "N_C", "N_frames"}, out.name);
  read_frames(lines, n[3], {{"D", n[0], &out.D}, {"A", n[1], &out.A}, {"C", n[2], &out.C}}, &out.frame_lines);
  return out;
}

EmPivotReadings read_empivot(const std::string& path) {
  TextLines lines(path);
  EmPivotReadings out;
  const std::vector<int> n = read_header(lines, {"N_G", "N_frames"}, out.name);
  read_frames(lines, n[1], {{"G", n[0], &out.G}}, &out.frame_lines);
  return out;
}

OptPivotReadings read_optpivot(const std::string& path) {
  TextLines lines(path);
  OptPivotReadings out;
  const std::vector<int> n = read_header(lines, {"N_D", "N_H", "N_frames"}, out.name);
  read_frames(lines, n[2], {{"D", n[0], &out.D}, {"H", n[1], &out.H}}, &out.frame_lines);
  return out;
}

Output1 read_output1(const std::string& path) {
  TextLines lines(path);
  Output1 out;
  const std::vector<int> n = read_header(lines, {"N_C", "N_frames"}, out.name);
  out.em_post = read_point(lines, "EM pivot post");
  out.optical_post = read_point(lines, "optical pivot post");
  read_frames(lines, n[1], {{"C_expected", n[0], &out.C_expected}}, nullptr);
  return out;
}

std::string format_output1(const Output1& output) {
  const ErrorContext where{output.name, 0, "output1"};
  if (output.C_expected.empty()) where.fail("no frames to write");
  const Eigen::Index n_c = output.C_expected.front().cols();
  if (n_c == 0) where.fail("no C_expected points to write");
  for (const Points& frame : output.C_expected) {
    if (frame.cols() != n_c) where.fail("frames have different numbers of C_expected points");
    if (!frame.allFinite()) where.fail("a C_expected value is not finite");
  }
  if (!output.em_post.allFinite() || !output.optical_post.allFinite())
    where.fail("a pivot post is not finite");
  std::string out =
      std::to_string(n_c) + ", " + std::to_string(output.C_expected.size()) + ", " + output.name + "\n";
  append_point(out, output.em_post);
  append_point(out, output.optical_post);
  for (const Points& frame : output.C_expected) {
    for (Eigen::Index i = 0; i < n_c; ++i) append_point(out, frame.col(i));
  }
  return out;
}

void write_output1(const std::string& path, const Output1& output) {
  io::write_file_atomically(path, format_output1(output));
}

}  // namespace helix::calibration
