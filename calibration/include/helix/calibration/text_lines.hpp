// Line-by-line reading of calibration text files with the line number kept for messages.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "helix/calibration/error_context.hpp"

namespace helix::calibration {

class TextLines {
 public:
  // Throws InputError(path) when the file cannot be opened (saying why: missing, a directory, ...).
  explicit TextLines(std::string path);

  // The next line (trailing '\r' removed); throws InputError at the line after the last one,
  // saying the file ends early and what was expected there.
  const std::string& next(const std::string& field, const std::string& expected);
  // Reads lines until a non-blank one; false at end of file. For optional trailing data.
  bool next_non_blank();

  int line() const { return line_; }
  const std::string& text() const { return text_; }
  const std::string& path() const { return path_; }
  ErrorContext here(const std::string& field) const { return {path_, line_, field}; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string text_;
  int line_ = 0;
};

// Fields separated by `separator` (any whitespace when separator is ' '), each trimmed.
std::vector<std::string> split_fields(const std::string& line, char separator);
// A finite number filling the whole field; throws InputError(where) otherwise.
double parse_number(const std::string& field, const ErrorContext& where);

struct NumberRow {
  int line;
  std::vector<double> values;
};

// Plain numeric text: numbers separated by whitespace or commas, '#' starts a comment, blank
// lines skipped; every row must hold `count` numbers (InputError(path, line, field) naming
// `layout` otherwise). An empty file is an error too.
std::vector<NumberRow> read_number_rows(const std::string& path, size_t count, const std::string& field,
                                        const std::string& layout);

}  // namespace helix::calibration
