// Processes a test starts: a command run to its end with its output, or a child (helixd)
// that runs beside the test, its stdout and stderr in a log file, stopped with SIGTERM (then
// SIGKILL after 10 s) when the object goes. Every wait is bounded.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace helix::testing {

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal, or could not start
  std::string output;  // stdout and stderr
};

inline CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string read_text_file(const std::string& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_file) : log_file_(log_file) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ChildProcess() { stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return false;
    }
    return true;
  }

  // True if the child ended by itself within `timeout`; its status is then exit_code().
  bool wait_for_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  // Its exit status if it ends within `timeout`, nullopt while it still runs.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    if (!wait_for_exit(timeout)) return std::nullopt;
    return exit_code_;
  }

  // True once the log holds `text` within `timeout`; false if the child ends first or it
  // does not appear (start-up under a sanitizer or on a loaded machine takes seconds, so tests
  // wait for a line instead of sleeping a fixed time).
  bool wait_for_log(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (log().find(text) == std::string::npos) {
      if (!running() || std::chrono::steady_clock::now() > deadline) return log().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

  void signal(int number) const {
    if (pid_ > 0) kill(pid_, number);
  }

  // SIGKILL, as a crash would end it.
  void kill_hard() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    exit_code_ = -1;
  }

  // Exit status after SIGTERM (or of its own end), -1 if it had to be killed.
  int stop() {
    if (pid_ <= 0) return exit_code_;
    kill(pid_, SIGTERM);
    if (wait_for_exit(std::chrono::seconds(10))) return exit_code_;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    exit_code_ = -1;
    return exit_code_;
  }

  int exit_code() const { return exit_code_; }
  std::string log() const { return read_text_file(log_file_); }

 private:
  std::string log_file_;
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

}  // namespace helix::testing
