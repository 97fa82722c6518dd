#include "helix/calibration/text_lines.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "helix/io/input_file.hpp"

namespace helix::calibration {
namespace {

std::string trim(const std::string& s) {
  constexpr const char* kSpace = " \t\r\n";
  const size_t begin = s.find_first_not_of(kSpace);
  if (begin == std::string::npos) return {};
  return s.substr(begin, s.find_last_not_of(kSpace) - begin + 1);
}

}  // namespace

TextLines::TextLines(std::string path) : path_(std::move(path)) {
  // A directory opens as a stream and then fails on the first read: say so up front.
  io::require_readable_file(path_);
  in_.open(path_);
  if (!in_) throw InputError(path_, 0, "", std::string("cannot open: ") + std::strerror(errno));
}

const std::string& TextLines::next(const std::string& field, const std::string& expected) {
  if (!std::getline(in_, text_)) {
    throw InputError(path_, line_ + 1, field, "file ends early: expected " + expected);
  }
  ++line_;
  if (!text_.empty() && text_.back() == '\r') text_.pop_back();
  return text_;
}

bool TextLines::next_non_blank() {
  while (std::getline(in_, text_)) {
    ++line_;
    if (!trim(text_).empty()) return true;
  }
  return false;
}

std::vector<std::string> split_fields(const std::string& line, char separator) {
  std::vector<std::string> fields;
  if (separator == ' ') {
    size_t pos = 0;
    while (true) {
      const size_t begin = line.find_first_not_of(" \t\r", pos);
      if (begin == std::string::npos) break;
      const size_t end = line.find_first_of(" \t\r", begin);
      fields.push_back(line.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
      if (end == std::string::npos) break;
      pos = end;
    }
    return fields;
  }
  size_t begin = 0;
  while (true) {
    const size_t end = line.find(separator, begin);
    fields.push_back(trim(line.substr(begin, end == std::string::npos ? std::string::npos : end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return fields;
}

double parse_number(const std::string& field, const ErrorContext& where) {
  const std::string text = trim(field);
  char* end = nullptr;
  errno = 0;
  const double value = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    where.fail("expected a finite number, got '" + text + "'");
  }
  return value;
}

std::vector<NumberRow> read_number_rows(const std::string& path, size_t count, const std::string& field,
                                        const std::string& layout) {
  TextLines lines(path);
  std::vector<NumberRow> rows;
  while (lines.next_non_blank()) {
    std::string text = lines.text();
    const size_t hash = text.find('#');
    if (hash != std::string::npos) text.erase(hash);
    for (char& ch : text) ch = ch == ',' ? ' ' : ch;
    const std::vector<std::string> fields = split_fields(text, ' ');
    if (fields.empty()) continue;
    const ErrorContext here = lines.here(field);
    if (fields.size() != count) {
      here.fail("expected " + std::to_string(count) + " numbers '" + layout + "', got " +
                std::to_string(fields.size()));
    }
    NumberRow row{lines.line(), {}};
    for (const std::string& f : fields) row.values.push_back(parse_number(f, here));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) {
    throw InputError(path, lines.line() + 1, field,
                     "file ends early: expected at least one line '" + layout + "'");
  }
  return rows;
}

}  // namespace helix::calibration
