#include "config/trajectory_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "helix/input_error.hpp"
#include "helix/quoted_token.hpp"
#include "helix/io/input_file.hpp"

namespace helix::config {
namespace {

std::string_view trim(std::string_view s) {
  constexpr std::string_view kSpace = " \t\r";
  const size_t begin = s.find_first_not_of(kSpace);
  if (begin == std::string_view::npos) return {};
  return s.substr(begin, s.find_last_not_of(kSpace) - begin + 1);
}

// The line without its comment, trimmed.
std::string_view content(std::string_view line) { return trim(line.substr(0, line.find('#'))); }

std::vector<std::string_view> cells(std::string_view line) {
  std::vector<std::string_view> out;
  size_t begin = 0;
  while (true) {
    const size_t end = line.find(',', begin);
    out.push_back(trim(line.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin)));
    if (end == std::string_view::npos) return out;
    begin = end + 1;
  }
}

struct Layout {
  bool timed = false;
  int joints = 0;
  int blocks = 1;  // q, then dq, then ddq
  std::vector<std::string> names;
};

// The header t?,q1..qN[,dq1..dqN][,ddq1..ddqN]: every name checked in place, so a typo or a
// column out of order names itself.
Layout parse_header(const std::string& file, int line, std::string_view text, int expected_joints) {
  const std::vector<std::string_view> names = cells(text);
  Layout layout;
  size_t k = 0;
  if (names[0] == "t") {
    layout.timed = true;
    k = 1;
  }
  const auto joints_named = [&](const std::string& prefix, size_t from) {
    int n = 0;
    while (from + static_cast<size_t>(n) < names.size() &&
           names[from + static_cast<size_t>(n)] == prefix + std::to_string(n + 1)) {
      ++n;
    }
    return n;
  };
  layout.joints = joints_named("q", k);
  if (layout.joints == 0) {
    const std::string got = k < names.size() ? std::string(names[k].substr(0, kQuotedTokenMaxChars)) : std::string();
    throw InputError(file, line, got.empty() ? "q1" : got,
                     "expected the header t,q1..qN[,dq1..dqN][,ddq1..ddqN] ('t' optional); column " +
                         std::to_string(k + 1) + " should be 'q1'");
  }
  if (expected_joints > 0 && layout.joints != expected_joints) {
    throw InputError(file, line, "q" + std::to_string(layout.joints),
                     "the header has " + std::to_string(layout.joints) + " joints; the arm has " +
                         std::to_string(expected_joints));
  }
  k += static_cast<size_t>(layout.joints);
  for (const char* prefix : {"dq", "ddq"}) {
    if (k == names.size()) break;
    const int n = joints_named(prefix, k);
    if (n != layout.joints) {
      const std::string expected = std::string(prefix) + std::to_string(n + 1);
      const std::string got = k + static_cast<size_t>(n) < names.size()
                                  ? std::string(names[k + static_cast<size_t>(n)].substr(0, kQuotedTokenMaxChars))
                                  : std::string();
      throw InputError(file, line, got.empty() ? expected : got,
                       "expected column '" + expected + "' here (" + std::to_string(layout.joints) +
                           " joints: q, then dq, then ddq)");
    }
    k += static_cast<size_t>(n);
    ++layout.blocks;
  }
  if (k != names.size()) {
    throw InputError(file, line, std::string(names[k].substr(0, kQuotedTokenMaxChars)),
                     "unexpected column (expected t,q1..qN[,dq1..dqN][,ddq1..ddqN])");
  }
  for (std::string_view name : names) layout.names.emplace_back(name);
  return layout;
}

double parse_cell(const std::string& file, int line, const std::string& column, std::string_view cell) {
  const std::string text(cell);
  char* end = nullptr;
  const double value = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty()) throw InputError(file, line, column, "empty cell: expected a number");
  // Overflow reads as inf and is refused; an underflow (1e-310) is a number as the model's
  // readers take it, rounded to the nearest double.
  if (*end != '\0' || !std::isfinite(value)) {
    throw InputError(file, line, column, "expected a finite number, got " + quoted_token(text));
  }
  return value;
}

}  // namespace

TrajectoryCsv read_trajectory_csv(const std::string& file, int expected_joints) {
  const std::string text = io::read_text_file(file, kMaxTrajectoryFileBytes, "a trajectory file");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) {
    throw InputError(file, 1, "", "starts with a UTF-8 byte order mark (invisible in most editors): save it without one");
  }
  TrajectoryCsv out;
  out.file = file;
  Layout layout;
  bool have_header = false;
  int line = 0;
  int previous_line = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t eol = text.find('\n', pos);
    const std::string_view raw(text.data() + pos, (eol == std::string::npos ? text.size() : eol) - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    ++line;
    const std::string_view body = content(raw);
    if (body.empty()) continue;
    if (eol == std::string::npos) {
      // A file still being written ends mid-row: 0.15 would be read as 0.1.
      throw InputError(file, line, "row", "the last line has no newline (is the file still being written?): end it with one");
    }
    if (!have_header) {
      layout = parse_header(file, line, body, expected_joints);
      have_header = true;
      out.joint_count = layout.joints;
      out.timed = layout.timed;
      out.has_velocities = layout.blocks >= 2;
      out.has_accelerations = layout.blocks >= 3;
      continue;
    }
    const std::vector<std::string_view> values = cells(body);
    if (values.size() != layout.names.size()) {
      const std::string column = values.size() < layout.names.size() ? layout.names[values.size()] : "row";
      throw InputError(file, line, column,
                       "expected " + std::to_string(layout.names.size()) + " values, got " +
                           std::to_string(values.size()));
    }
    if (static_cast<int>(out.rows.size()) >= kMaxTrajectoryRows) {
      throw InputError(file, line, "row",
                       "more than " + std::to_string(kMaxTrajectoryRows) + " waypoints (the most a trajectory holds)");
    }
    TrajectoryCsvRow row;
    row.line = line;
    size_t k = 0;
    if (layout.timed) {
      row.t_s = parse_cell(file, line, "t", values[k++]);
      if (out.rows.empty() ? row.t_s < 0.0 : !(row.t_s > out.rows.back().t_s)) {
        throw InputError(file, line, "t",
                         out.rows.empty() ? "negative time " + std::string(values[0])
                                          : "time " + std::string(values[0]) + " not after the previous waypoint's (line " +
                                                std::to_string(previous_line) + ")");
      }
    }
    for (std::vector<double>* block : {&row.q, &row.dq, &row.ddq}) {
      if (block == &row.dq && layout.blocks < 2) break;
      if (block == &row.ddq && layout.blocks < 3) break;
      for (int i = 0; i < layout.joints; ++i, ++k) block->push_back(parse_cell(file, line, layout.names[k], values[k]));
    }
    previous_line = line;
    out.rows.push_back(std::move(row));
  }
  if (!have_header) throw InputError(file, line, "t", "no header: expected t,q1..qN[,dq1..dqN][,ddq1..ddqN]");
  if (out.rows.empty()) throw InputError(file, line, "row", "no waypoint after the header");
  return out;
}

void to_payload(const TrajectoryCsv& csv, runtime::TrajectoryPayload& out) {
  if (csv.joint_count < 1 || csv.joint_count > runtime::kMaxJoints) {
    throw InputError(csv.file, 1, "q" + std::to_string(csv.joint_count),
                     std::to_string(csv.joint_count) + " joints: helix drives 1 to " +
                         std::to_string(runtime::kMaxJoints));
  }
  if (csv.rows.size() > static_cast<size_t>(runtime::kMaxTrajectoryPoints)) {
    throw InputError(csv.file, csv.rows[runtime::kMaxTrajectoryPoints].line, "row",
                     "more than " + std::to_string(runtime::kMaxTrajectoryPoints) + " waypoints");
  }
  out.point_count = static_cast<uint16_t>(csv.rows.size());
  out.joint_count = static_cast<uint8_t>(csv.joint_count);
  out.has_times = csv.timed;
  out.has_velocities = csv.has_velocities;
  out.has_accelerations = csv.has_accelerations;
  for (size_t k = 0; k < csv.rows.size(); ++k) {
    const TrajectoryCsvRow& row = csv.rows[k];
    out.time_from_start_s[k] = row.t_s;
    for (int i = 0; i < csv.joint_count; ++i) {
      const size_t j = static_cast<size_t>(i);
      out.q[k][j] = row.q[j];
      out.dq[k][j] = csv.has_velocities ? row.dq[j] : 0.0;
      out.ddq[k][j] = csv.has_accelerations ? row.ddq[j] : 0.0;
    }
  }
}

}  // namespace helix::config
