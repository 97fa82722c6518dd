// The exit statuses every helix tool shares (helix, helixd, helixctl) and CLI11's command-line
// errors mapped onto them, so that "bad input" is 2 whichever tool and whichever mistake:
//
//   0 done, 1 refused or failed, 2 bad input, 3 no daemon answered (helixctl)
//
// CLI11's own exit codes (105 for a conversion error, 106 for a failed check, 109 for an
// unexpected argument, ...) never reach the shell.
#pragma once

#include <CLI/CLI.hpp>

#include <cstring>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "helix/input_error.hpp"

namespace helix::cli {

inline constexpr int kExitDone = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNoDaemon = 3;

// The status for an error CLI11 raised while parsing. --help and --version print their text to
// stdout and give 0. CLI::RuntimeError(code), which a subcommand's callback may throw to end
// with a status, keeps a code of the table (any other is 1). Every other parse error (unknown
// option, missing or malformed value, failed check, missing subcommand) prints one line
// "TOOL: MESSAGE (see TOOL --help)" to stderr and gives 2.
inline int exit_status_of(const CLI::App& app, const CLI::ParseError& e, const std::string& tool) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
    return app.exit(e);  // prints the help or version text
  }
  if (dynamic_cast<const CLI::RuntimeError*>(&e) != nullptr) {
    const int code = e.get_exit_code();
    return code >= kExitDone && code <= kExitNoDaemon ? code : kExitFailed;
  }
  std::cerr << tool << ": " << e.what() << " (see " << tool << " --help)\n";
  return kExitBadInput;
}

// An empty argument is a mistake of quoting, never a value: CLI11 would read '' as 0 for a
// number. Returns the 1-based position of the first empty argument, 0 when there is none.
inline int first_empty_argument(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i] == nullptr || argv[i][0] == '\0') return i;
  }
  return 0;
}

// Parses the command line. nullopt: it is good, go on; otherwise the status to exit with (as
// exit_status_of; an empty argument is bad input too). Subcommand callbacks run inside and may
// throw anything: use run_command_line to map those as well.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& tool) {
  if (const int empty = first_empty_argument(argc, argv); empty != 0) {
    std::cerr << tool << ": argument " << empty << " is empty (see " << tool << " --help)\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return exit_status_of(app, e, tool);
  }
  return std::nullopt;
}

// The whole run of a tool: parse (subcommand callbacks run inside), then body() when parsing
// succeeded, its return value the exit status. Exceptions end the run with the table's status:
// CLI11 errors as exit_status_of; helix::InputError is 2 ("TOOL: FILE:LINE: 'field': problem");
// any other std::exception is 1 ("TOOL: error: ...").
template <typename Body>
int run_command_line(CLI::App& app, int argc, char** argv, const std::string& tool, Body&& body) {
  try {
    if (const std::optional<int> status = parse_command_line(app, argc, argv, tool)) return *status;
    return body();
  } catch (const CLI::ParseError& e) {
    return exit_status_of(app, e, tool);
  } catch (const InputError& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace helix::cli
