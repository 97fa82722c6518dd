#include "trace_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "helix/input_error.hpp"
#include "helix/io/input_file.hpp"

namespace helix::cli {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
    out.push_back(cell);
  }
  return out;
}

}  // namespace

Trace read_trace_csv(const std::string& file) {
  io::require_readable_file(file, "--trace");
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open trace file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, 1, "", "empty trace file");
  const std::vector<std::string> header = split(line);
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    throw InputError(file, 1, name, "missing column in the trace header");
  };
  Trace trace;
  while (trace.joint_count < static_cast<int>(header.size()) &&
         std::find(header.begin(), header.end(), "q" + std::to_string(trace.joint_count + 1)) != header.end()) {
    ++trace.joint_count;
  }
  if (trace.joint_count == 0) throw InputError(file, 1, "q1", "missing column in the trace header");
  std::vector<int> q_col;
  for (int i = 0; i < trace.joint_count; ++i) q_col.push_back(column("q" + std::to_string(i + 1)));
  const int c_iteration = column("iteration");
  const int c_tip[3] = {column("tip_x"), column("tip_y"), column("tip_z")};
  const int c_axis[3] = {column("axis_x"), column("axis_y"), column("axis_z")};
  const int c_distance = column("distance_to_goal");
  const int c_change = column("axis_change");
  std::vector<int> wall_col;
  for (int k = 1;; ++k) {
    const auto it = std::find(header.begin(), header.end(), "wall" + std::to_string(k) + "_distance");
    if (it == header.end()) break;
    wall_col.push_back(static_cast<int>(it - header.begin()));
  }

  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw InputError(file, number, "", "expected " + std::to_string(header.size()) + " columns, got " +
                                             std::to_string(cells.size()));
    }
    auto value = [&](int c) {
      const std::string& text = cells[static_cast<size_t>(c)];
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      // nan/inf are allowed: a wall distance can be undefined, a controller can diverge.
      if (text.empty() || *end != '\0') {
        throw InputError(file, number, header[static_cast<size_t>(c)], "not a number: '" + text + "'");
      }
      return v;
    };
    TraceRow row;
    row.iteration = static_cast<int>(value(c_iteration));
    for (int c : q_col) row.q.push_back(value(c));
    row.tip = Vec3(value(c_tip[0]), value(c_tip[1]), value(c_tip[2]));
    row.axis = Vec3(value(c_axis[0]), value(c_axis[1]), value(c_axis[2]));
    row.distance_to_goal = value(c_distance);
    row.axis_change = value(c_change);
    for (int c : wall_col) row.wall_distance.push_back(value(c));
    for (double q : row.q) {
      if (!std::isfinite(q)) throw InputError(file, number, "q", "joint values must be finite");
    }
    trace.rows.push_back(std::move(row));
  }
  if (trace.rows.empty()) throw InputError(file, 2, "", "the trace has no iterations");
  return trace;
}

}  // namespace helix::cli
