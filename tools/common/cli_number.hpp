// The check on every number a helix tool reads from its command line: the whole argument must
// be one finite number. CLI11 alone reads '' as 0 (an empty argument once moved the arm) and
// accepts nan and inf, which pass every CLI::Range (nan compares false both ways).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

#include "helix/quoted_token.hpp"

namespace helix::cli {

inline const CLI::Validator kFiniteNumber(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || end == text.c_str() || *end != '\0') return quoted_token(text) + " is not a number";
      if (!std::isfinite(value)) return quoted_token(text) + " is not a finite number";
      return "";
    },
    "NUMBER");

}  // namespace helix::cli
