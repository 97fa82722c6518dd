// The one exception type of helix: bad input found at set-up or in an offline file.
// It names the file, the line (1-based; 0 when unknown) and the field, so a user can go
// straight to the mistake. Real-time code never throws it: the loop reports statuses.
#pragma once

#include <stdexcept>
#include <string>

namespace helix {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& problem)
      : std::runtime_error(format(file, line, field, problem)),
        file_(std::move(file)),
        line_(line),
        field_(std::move(field)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& field,
                            const std::string& problem) {
    std::string out = file.empty() ? std::string("<input>") : file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
    if (!field.empty()) out += "'" + field + "': ";
    return out + problem;
  }

  std::string file_;
  int line_;
  std::string field_;
};

}  // namespace helix
