// The per-tick logs when the disk does not cooperate: a write that fails (a file size limit, a
// full tmpfs, /dev/full) faults the logging, is counted and reported, the file keeps only whole
// rows, helixd exits non-zero; the --sim-time log is atomic (all or nothing, never over a
// symbolic link); the steady-clock log rotates by size; a SIGKILL leaves a whole last row.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "helix/input_error.hpp"
#include "script/async_csv_log.hpp"
#include "script/csv_log.hpp"
#include "script/rotating_log_file.hpp"
#include "temp_file.hpp"

namespace helix::runtime {
namespace {

namespace fs = std::filesystem;
const std::string kSource = HELIX_SOURCE_DIR;
const std::string kBin = HELIX_BIN_DIR;
const std::string kDemo = kSource + "/config/demo-script.yaml";

const helix::testing::TempDir& scratch() {
  static const helix::testing::TempDir dir("helix-log-file-test");
  return dir;
}
std::string temp_path(const std::string& name) { return scratch().file(name); }

std::string read_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t lines_in(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

TickRecord record_for(uint64_t tick) {
  TickRecord r;
  r.tick = tick;
  r.time_s = static_cast<double>(tick) * 1e-3;
  r.joint_count = 7;
  for (size_t i = 0; i < 7; ++i) r.q[i] = r.q_cmd[i] = 0.001 * static_cast<double>(tick) + static_cast<double>(i);
  return r;
}

// Every line of the text is a whole row: ends in a newline and has the header's field count.
void expect_whole_rows(const std::string& text) {
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "the last line is cut: ..." << text.substr(text.size() - std::min<size_t>(80, text.size()));
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  for (int n = 2; std::getline(lines, line); ++n) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << "line " << n << ": " << line;
  }
}

// Runs a shell command line; its exit status (-1 when it did not exit).
int run_shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// ---- RotatingLogFile ------------------------------------------------------------------------

TEST(RotatingLogFile, DevFullFailsAtTheHeaderAndNamesTheFile) {
  try {
    RotatingLogFile file("/dev/full", "a,b\n", 0);
    ADD_FAILURE() << "/dev/full took the header";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write the log file: No space left on device"),
              std::string::npos)
        << e.what();
  }
}

TEST(RotatingLogFile, RotatesBySizeKeepingOnePreviousFile) {
  const std::string path = temp_path("rotate.csv");
  const std::string header = "tick,value\n";
  RotatingLogFile file(path, header, 1000);
  for (int block = 0; block < 100; ++block) {
    std::string rows;
    for (int i = 0; i < 5; ++i) rows += std::to_string(block * 5 + i) + ",xxxxxxxxxxxxxxxx\n";
    ASSERT_TRUE(file.write_rows(rows.data(), rows.size(), 5));
  }
  EXPECT_EQ(file.rows_written(), 500u);
  EXPECT_GT(file.rotations(), 10u);
  const std::string current = read_file(path);
  const std::string previous = read_file(file.rotated_path());
  for (const std::string* text : {&current, &previous}) {
    EXPECT_EQ(text->rfind(header, 0), 0u);
    EXPECT_LE(text->size(), 1000u);
    expect_whole_rows(*text);
  }
  // The previous file ends where the current one starts, and the current one ends at row 499.
  const std::string last_previous = previous.substr(previous.rfind('\n', previous.size() - 2) + 1);
  const int next = std::stoi(last_previous) + 1;
  EXPECT_EQ(current.find(std::to_string(next) + ","), header.size());
  EXPECT_NE(current.find("\n499,"), std::string::npos);
  EXPECT_FALSE(fs::exists(path + ".2"));
}

// helixd --log names the file to write, never a file a link points at: truncating through a
// link would destroy whatever it names (another log, a user's data), and a dangling link would
// create its target wherever it points.
TEST(RotatingLogFile, RefusesASymbolicLinkAndLeavesItsTargetAlone) {
  const std::string target = temp_path("rotating-target.csv");
  const std::string link = temp_path("rotating-link.csv");
  std::ofstream(target) << "kept\n";
  fs::create_symlink(target, link);
  try {
    RotatingLogFile file(link, "tick\n", 0);
    ADD_FAILURE() << "opened a symbolic link";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(link + ": is a symbolic link; not replaced"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(target), "kept\n");

  const std::string missing = temp_path("rotating-missing.csv");
  const std::string dangling = temp_path("rotating-dangling.csv");
  fs::create_symlink(missing, dangling);
  EXPECT_THROW(RotatingLogFile(dangling, "tick\n", 0), InputError);
  EXPECT_FALSE(fs::exists(missing)) << "a dangling link created its target";
}

// A real full disk: a 64 KiB tmpfs, only where the test may mount one (root); elsewhere the
// file size limit tests below cover the same failed writes.
class FullTmpfs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
    dir_ = temp_path("tmpfs");
    fs::create_directories(dir_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV | MS_NOEXEC, "size=64k") != 0) {
      GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
    }
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  std::string dir_;
  bool mounted_ = false;
};

TEST_F(FullTmpfs, AFullDiskFaultsTheLogWithWholeRowsCounted) {
  const std::string path = dir_ + "/full.csv";
  std::string fault;
  uint64_t written = 0, lost = 0;
  {
    AsyncCsvLog log(path, 7, 0);
    log.set_on_fault([&](const std::string& what) { fault = what; });
    log.start();
    for (uint64_t t = 0; t < 3000; ++t) {
      log.on_tick(record_for(t));
      if (t % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));  // let it drain
    }
    log.stop();
    EXPECT_TRUE(log.faulted());
    EXPECT_NE(log.fault_description().find("No space left on device"), std::string::npos) << log.fault_description();
    written = log.written_records();
    lost = log.write_lost();
    EXPECT_EQ(written + lost + log.queue_dropped(), 3000u);
    EXPECT_EQ(log.dropped_records(), lost + log.queue_dropped());
  }
  EXPECT_NE(fault.find("cannot write " + path + ": No space left on device after"), std::string::npos) << fault;
  EXPECT_GT(lost, 0u);
  const std::string text = read_file(path);
  expect_whole_rows(text);
  EXPECT_EQ(lines_in(text), written + 1);  // every row it counted as written is in the file
}

TEST_F(FullTmpfs, ASimTimeLogThatDoesNotFitLeavesNoFile) {
  const std::string path = dir_ + "/sim.csv";
  CsvLog log(path, 7);
  for (uint64_t t = 0; t < 3000; ++t) log.on_tick(record_for(t));
  try {
    log.commit();
    ADD_FAILURE() << "a 3000-row log fit a 64 KiB tmpfs";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device (3000 rows; the file is not written)"),
              std::string::npos)
        << e.what();
  }
  for (const auto& entry : fs::directory_iterator(dir_)) ADD_FAILURE() << "left behind: " << entry.path();
}

// ---- CsvLog (--sim-time): all or nothing ---------------------------------------------------

TEST(CsvLog, NothingAppearsBeforeCommitAndAFailedRunKeepsTheOldFile) {
  const std::string path = temp_path("atomic.csv");
  std::ofstream(path) << "the previous log\n";
  ::chmod(path.c_str(), 0600);
  {
    CsvLog log(path, 7);
    for (uint64_t t = 0; t < 100; ++t) log.on_tick(record_for(t));
    EXPECT_EQ(read_file(path), "the previous log\n");
  }  // destroyed without commit: a run that failed
  EXPECT_EQ(read_file(path), "the previous log\n");
  {
    CsvLog log(path, 7);
    for (uint64_t t = 0; t < 100; ++t) log.on_tick(record_for(t));
    log.commit();
  }
  const std::string text = read_file(path);
  EXPECT_EQ(lines_in(text), 101u);
  expect_whole_rows(text);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);  // the replaced file's permissions are kept
  for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find("atomic.csv.tmp"), std::string::npos) << entry.path();
  }
}

TEST(CsvLog, RefusesASymbolicLinkOrADirectory) {
  const std::string target = temp_path("target.csv");
  const std::string link = temp_path("link.csv");
  std::ofstream(target) << "kept\n";
  fs::create_symlink(target, link);
  EXPECT_THROW(CsvLog(link, 7), InputError);
  EXPECT_THROW(CsvLog(scratch().path(), 7), InputError);
  EXPECT_EQ(read_file(target), "kept\n");
  EXPECT_TRUE(fs::is_symlink(link));
}

// ---- helixd ---------------------------------------------------------------------------------

// helixd in a shell with a file size limit: writes beyond it fail with EFBIG (SIGXFSZ is
// ignored by helixd), the same path as a full disk, without root and without touching a disk.
// dash's ulimit -f counts 512-byte blocks.
std::string limited(const std::string& blocks, const std::string& helixd_args, const std::string& out) {
  return "sh -c 'ulimit -f " + blocks + "; exec " + kBin + "/helixd " + helixd_args + "' > " + out + " 2>&1";
}

TEST(HelixdLog, SimTimeLogThatCannotBeWrittenExitsNonZeroAndLeavesNoFile) {
  const std::string log = temp_path("limited-sim.csv");
  const std::string out = temp_path("limited-sim.out");
  // 64 blocks = 32 KiB; the demo's 20000 rows are about 3.5 MB.
  const int status = run_shell(limited("64", "--sim-time --script " + kDemo + " --ticks 20000 --log " + log, out));
  const std::string text = read_file(out);
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("helixd: log " + log + ": cannot write the log: File too large (20000 rows; the file is not written)"),
            std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(log));
  for (const auto& entry : fs::directory_iterator(scratch().path())) {
    EXPECT_EQ(entry.path().filename().string().find("limited-sim.csv.tmp"), std::string::npos) << entry.path();
  }
}

// `helixd_run --log LINK`, LINK a symbolic link to a file: exit 2 naming the link, the file kept.
void expect_log_over_a_link_refused(const std::string& tag, const std::string& helixd_run) {
  const std::string target = temp_path(tag + "-target.csv");
  const std::string link = temp_path(tag + "-link.csv");
  std::ofstream(target) << "kept\n";
  fs::create_symlink(target, link);
  const std::string out = temp_path(tag + "-link.out");
  const int status = run_shell(helixd_run + " --log " + link + " > " + out + " 2>&1");
  EXPECT_EQ(status, 2) << read_file(out);
  EXPECT_NE(read_file(out).find(link + ": is a symbolic link; not replaced"), std::string::npos) << read_file(out);
  EXPECT_EQ(read_file(target), "kept\n");
}

TEST(HelixdLog, SimTimeLogOverASymbolicLinkIsRefused) {
  expect_log_over_a_link_refused("sim", kBin + "/helixd --sim-time --script " + kDemo + " --ticks 10");
}

// A steady-clock helixd of its own (own DDS domain and prefix, so it meets no other test's
// daemon), run for `seconds` and then sent `signal`.
std::string steady_config(int domain) {
  std::string text = read_file(kSource + "/config/helixd.yaml");
  text.replace(text.find("robot_model: panda.yaml"), 23, "robot_model: " + kSource + "/config/panda.yaml");
  text.replace(text.find("domain_id: 0"), 12, "domain_id: " + std::to_string(domain));
  text.replace(text.find("topic_prefix: helix"), 19, "topic_prefix: t" + std::to_string(domain) + "log");
  const std::string file = temp_path("helixd-" + std::to_string(domain) + ".yaml");
  std::ofstream(file) << text;
  return file;
}

TEST(HelixdLog, SteadyClockWriteFailureIsCountedPrintedAndExitsNonZero) {
  const std::string log = temp_path("limited-steady.csv");
  const std::string out = temp_path("limited-steady.out");
  // 128 blocks = 64 KiB: about 300 rows, reached within the first second at 1 kHz.
  const std::string command =
      "timeout --preserve-status -s INT 3 " + limited("128", "--config " + steady_config(172) + " --log " + log, out);
  const int status = run_shell(command);
  const std::string text = read_file(out);
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("helixd: log cannot write " + log + ": File too large after "), std::string::npos) << text;
  EXPECT_NE(text.find("rows not written"), std::string::npos) << text;
  EXPECT_NE(text.find("(the log is incomplete)"), std::string::npos) << text;
  const std::string rows = read_file(log);
  expect_whole_rows(rows);
  EXPECT_LE(rows.size(), 64u * 1024u);
  // The count it printed is the count in the file.
  const size_t at = text.find(": File too large after ");
  ASSERT_NE(at, std::string::npos);
  const size_t printed = std::stoul(text.substr(at + 23));
  EXPECT_EQ(lines_in(rows), printed + 1) << text;
}

TEST(HelixdLog, SteadyClockLogOverASymbolicLinkIsRefused) {
  expect_log_over_a_link_refused("steady", "timeout 60 " + kBin + "/helixd --config " + steady_config(174));
}

TEST(HelixdLog, SteadyClockLogRotatesAndEndsInAWholeRowAfterSigkill) {
  const std::string log = temp_path("kill.csv");
  const std::string out = temp_path("kill.out");
  // 0.02 MB (about 100 rows a file): rotates several times a second at 1 kHz. Killed 1.5 s
  // after the loop starts, as a crash would end it.
  helix::testing::ChildProcess helixd({kBin + "/helixd", "--config", steady_config(173), "--log", log, "--log-max-mb", "0.02"},
                               out);
  ASSERT_TRUE(helixd.wait_for_log("helixd: running", std::chrono::seconds(60))) << helixd.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  helixd.kill_hard();
  for (const std::string& file : {log, log + ".1"}) {
    const std::string rows = read_file(file);
    EXPECT_EQ(rows.rfind("tick,time_s,state,request,q1,", 0), 0u) << file;
    expect_whole_rows(rows);
    EXPECT_LE(rows.size(), static_cast<size_t>(0.02 * 1024 * 1024)) << file;
  }
}

}  // namespace
}  // namespace helix::runtime
