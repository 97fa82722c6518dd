#include "cli_common.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <istream>
#include <numbers>
#include <sstream>

#include "config/data_files.hpp"
#include "helix/model/model_source.hpp"
#include "helix/quoted_token.hpp"

namespace helix::cli {

void add_model_options(CLI::App& app, ModelOptions& options) {
  options.file = config::data_file("config/panda.yaml", HELIX_DEFAULT_CONFIG);
  app.add_option("--model,--config", options.file, "robot model: helix's YAML model or a URDF (--config: older name)")
      ->capture_default_str();
  app.add_option("--base", options.base_link, "URDF: the chain's base link (default: the URDF's root link)");
  app.add_option("--tip", options.tip_link, "URDF: the chain's tip link (its frame is the flange)");
  app.add_option("--tool", options.tool,
                 "tool from the model (default: the file's default_tool; URDF: the tip link, or a link fixed to it)");
}

RobotDescription load_model(const ModelOptions& options) {
  return config::load_model({options.file, options.base_link, options.tip_link});
}

void for_each_batch_line(std::istream& in, size_t expected_count, const std::string& what,
                         const std::function<void(int, const std::vector<double>&)>& fn) {
  std::string line;
  int number = 0;
  int bad_lines = 0;
  int first_bad = 0;
  std::vector<double> values;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    try {
      std::istringstream fields(line);
      std::string token;
      values.clear();
      while (fields >> token) {
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
          throw InputError("<stdin>", number, what, "not a finite number: " + quoted_token(token));
        }
        values.push_back(v);
      }
      if (values.empty()) continue;
      if (values.size() != expected_count) {
        throw InputError("<stdin>", number, what,
                         "expected " + std::to_string(expected_count) + " numbers, got " +
                             std::to_string(values.size()));
      }
      fn(number, values);
    } catch (const InputError& e) {
      // Answered in place, so the answers stay one per record and none after it is lost.
      std::fflush(stdout);
      std::fprintf(stderr, "helix: %s\n", e.what());
      std::printf("fail bad_input\n");
      std::fflush(stdout);
      if (bad_lines++ == 0) first_bad = number;
    }
  }
  if (bad_lines > 0) {
    throw InputError("<stdin>", first_bad, what,
                     std::to_string(bad_lines) + " of " + std::to_string(number) +
                         " lines were bad input (answered 'fail bad_input'; the first is this line)");
  }
}

std::string format_number(double value) {
  char buffer[32];
  // The shortest digits that read back as this double: 2.151503, not 2.1515029999999999.
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value == 0.0 ? 0.0 : value);  // no "-0"
  if (error != std::errc()) return "nan";  // not reached: 32 characters hold any double
  return std::string(buffer, end);
}

std::string format_ratio(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

std::string join_numbers(const double* values, size_t count) {
  std::string out;
  for (size_t i = 0; i < count; ++i) {
    if (i) out += ' ';
    out += format_number(values[i]);
  }
  return out;
}

std::vector<double> joint_values(const std::vector<double>& given, size_t joint_count, bool degrees,
                                 const std::string& what) {
  if (given.size() != joint_count) {
    throw InputError("<command line>", 0, what,
                     "expected " + std::to_string(joint_count) + " joint values, got " +
                         std::to_string(given.size()));
  }
  std::vector<double> q = given;
  for (double& v : q) {
    if (!std::isfinite(v)) throw InputError("<command line>", 0, what, "joint values must be finite");
    if (degrees) v *= std::numbers::pi / 180.0;
  }
  return q;
}

}  // namespace helix::cli
