// The exit statuses every helix tool shares (helix, helixd, helixctl) and CLI11's command-line
// errors mapped onto them, so that "bad input" is 2 whichever tool and whichever mistake:
//
//   0 done, 1 refused or failed, 2 bad input, 3 no daemon answered (helixctl)
//
// CLI11's own exit codes (105 for a conversion error, 106 for a failed check, 109 for an
// unexpected argument, ...) never reach the shell.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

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

// Edit distance (insertions, deletions, substitutions; an adjacent swap counts 2).
inline size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// When the command line names, where a subcommand is expected, a word that is none: "unknown
// subcommand 'fkk' of 'helix kin' (did you mean 'fk'?)", or the list of them when none is
// close; "" otherwise. CLI11 alone says "A subcommand is required" or "The following arguments
// were not expected", naming neither the word nor what was meant.
inline std::string unknown_subcommand(CLI::App& app, int argc, char** argv, const std::string& tool) {
  CLI::App* current = &app;
  std::string path = tool;
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token == "--") return "";
    if (token.size() > 1 && token[0] == '-') {
      if (token.find('=') != std::string::npos) continue;
      const CLI::Option* option = current->get_option_no_throw(token);
      if (option != nullptr && option->get_items_expected_min() > 0) i += option->get_items_expected_min();
      continue;
    }
    const std::vector<CLI::App*> subcommands = current->get_subcommands([](CLI::App*) { return true; });
    if (subcommands.empty()) return "";  // a leaf's own argument
    CLI::App* next = nullptr;
    std::string nearest, names;
    size_t best = 3;  // at most two edits away counts as a typo
    for (CLI::App* sub : subcommands) {
      if (sub->check_name(token)) next = sub;
      const size_t d = edit_distance(token, sub->get_name());
      if (d < best && d < token.size()) {
        best = d;
        nearest = sub->get_name();
      }
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (next == nullptr) {
      const std::string shown = token.size() > 80 ? token.substr(0, 80) + "..." : token;
      return "unknown subcommand '" + shown + "' of '" + path + "'" +
             (nearest.empty() ? " (one of: " + names + ")" : " (did you mean '" + nearest + "'?)");
    }
    current = next;
    path += " " + token;
  }
  return "";
}

// exit_status_of for the error app.parse(argc, argv) threw, with a misspelt subcommand named
// (unknown_subcommand) instead of CLI11's message.
inline int parse_error_status(CLI::App& app, const CLI::ParseError& e, int argc, char** argv, const std::string& tool) {
  const bool misplaced_word =
      dynamic_cast<const CLI::RequiredError*>(&e) != nullptr || dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr;
  if (misplaced_word) {
    if (const std::string typo = unknown_subcommand(app, argc, argv, tool); !typo.empty()) {
      std::cerr << tool << ": " << typo << " (see " << tool << " --help)\n";
      return kExitBadInput;
    }
  }
  return exit_status_of(app, e, tool);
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
    return parse_error_status(app, e, argc, argv, tool);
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
