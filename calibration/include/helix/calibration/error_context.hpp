// Where a calibration input came from, so an InputError can point at it.
#pragma once

#include <string>

#include "helix/input_error.hpp"

namespace helix::calibration {

struct ErrorContext {
  std::string file;              // empty: "<input>"
  int line = 0;                  // 1-based; 0 when unknown
  std::string field = "points";  // what the numbers are, e.g. "frame 3 D"

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(file, line, field, problem); }
};

}  // namespace helix::calibration
