#include "traj_csv.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_common.hpp"
#include "helix/input_error.hpp"
#include "helix/io/atomic_file.hpp"
#include "helix/io/input_file.hpp"

namespace helix::cli {

void write_traj_csv(const std::string& file, const std::vector<TrajRow>& rows) {
  std::ostringstream out;
  const size_t n = rows.empty() ? 0 : rows.front().q.size();
  out << "t";
  for (const char* name : {"q", "dq", "ddq"}) {
    for (size_t i = 1; i <= n; ++i) out << "," << name << i;
  }
  out << "\n";
  for (const TrajRow& r : rows) {
    out << format_number(r.t);
    for (const std::vector<double>* column : {&r.q, &r.dq, &r.ddq}) {
      for (double v : *column) out << "," << format_number(v);
    }
    out << "\n";
  }
  io::write_file_atomically(file, out.str());
}

namespace {

// Column name -> index of a CSV header line.
std::map<std::string, size_t> columns_of(const std::string& line) {
  std::map<std::string, size_t> column;
  std::stringstream header(line);
  size_t k = 0;
  for (std::string name; std::getline(header, name, ',');) column[name] = k++;
  return column;
}

}  // namespace

std::vector<LogRow> read_helixd_log(const std::string& file, int& joint_count) {
  io::require_readable_file(file, "--log");
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "--log", "cannot open");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, 1, "tick", "empty file");
  const std::map<std::string, size_t> column = columns_of(line);
  joint_count = 0;
  while (column.count("q" + std::to_string(joint_count + 1)) && column.count("qcmd" + std::to_string(joint_count + 1))) {
    ++joint_count;
  }
  if (joint_count == 0 || !column.count("time_s")) {
    throw InputError(file, 1, "header", "not a helixd log (tick,time_s,state,request,q1..,qcmd1..)");
  }
  std::vector<size_t> q_cols, cmd_cols;
  for (int i = 1; i <= joint_count; ++i) {
    q_cols.push_back(column.at("q" + std::to_string(i)));
    cmd_cols.push_back(column.at("qcmd" + std::to_string(i)));
  }
  const size_t t_col = column.at("time_s");
  std::vector<LogRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream cells(line);
    for (std::string f; std::getline(cells, f, ',');) fields.push_back(f);
    if (fields.size() != column.size()) {
      throw InputError(file, number, "row", "expected " + std::to_string(column.size()) + " values, got " +
                                                std::to_string(fields.size()));
    }
    const auto number_at = [&](size_t c) {
      char* end = nullptr;
      const double v = std::strtod(fields[c].c_str(), &end);
      if (end == fields[c].c_str() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(file, number, "row", "not a finite number: '" + fields[c] + "'");
      }
      return v;
    };
    LogRow r;
    r.t = number_at(t_col);
    for (size_t c : q_cols) r.q.push_back(number_at(c));
    for (size_t c : cmd_cols) r.qcmd.push_back(number_at(c));
    rows.push_back(std::move(r));
  }
  if (rows.size() < 2) throw InputError(file, 2, "row", "fewer than two ticks");
  return rows;
}

std::vector<TrajRow> read_traj_csv(const std::string& file, int& joint_count) {
  io::require_readable_file(file, "--csv");
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "--csv", "cannot open");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, 1, "t", "empty file");
  const std::map<std::string, size_t> column = columns_of(line);
  if (column.count("qcmd1") && column.count("time_s")) {  // a helixd log: its commanded motion
    std::vector<TrajRow> rows;
    for (const LogRow& r : read_helixd_log(file, joint_count)) {
      TrajRow row;
      row.t = r.t;
      row.q = r.qcmd;
      row.dq.assign(r.qcmd.size(), 0.0);
      row.ddq.assign(r.qcmd.size(), 0.0);
      rows.push_back(std::move(row));
    }
    return rows;
  }
  joint_count = 0;
  while (column.count("q" + std::to_string(joint_count + 1))) ++joint_count;
  const auto index = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) throw InputError(file, 1, name, "missing column");
    return it->second;
  };
  if (joint_count == 0) throw InputError(file, 1, "q1", "missing column");
  const size_t t_col = index("t");
  std::vector<size_t> cols;
  for (const char* name : {"q", "dq", "ddq"}) {
    for (int i = 1; i <= joint_count; ++i) cols.push_back(index(name + std::to_string(i)));
  }
  std::vector<TrajRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(file, number, "row", "not a finite number: '" + f + "'");
      }
      values.push_back(v);
    }
    if (values.size() != column.size()) {
      throw InputError(file, number, "row", "expected " + std::to_string(column.size()) + " values, got " +
                                                std::to_string(values.size()));
    }
    TrajRow r;
    r.t = values[t_col];
    const size_t n = static_cast<size_t>(joint_count);
    for (size_t i = 0; i < n; ++i) {
      r.q.push_back(values[cols[i]]);
      r.dq.push_back(values[cols[n + i]]);
      r.ddq.push_back(values[cols[2 * n + i]]);
    }
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw InputError(file, 2, "row", "no samples");
  return rows;
}

}  // namespace helix::cli
