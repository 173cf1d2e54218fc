// Helpers shared by the test executables: a scratch folder per test, reading a file whole, and
// running a command with its output captured.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace prehend::test {

/// A fresh temporary folder named `prefix` + the running test's suite and name (+ process id and
/// a counter); removed at destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name =
        info ? std::string(info->test_suite_name()) + "_" + info->name() : std::string("suite");
    static int counter = 0;  // two folders in one test stay apart
    dir_ = std::filesystem::temp_directory_path() /
           (prefix + name + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandResult {
  int exit_code = -1;  // -1 when the command did not exit normally (a signal)
  std::string out, err;
};

/// Runs `argv` under `timeout <timeout_seconds>` (so a hang fails the test instead of stalling
/// it), with stdout and stderr captured through files in `scratch_dir` (removed afterwards).
inline CommandResult run_command(const std::vector<std::string>& argv,
                                 const std::filesystem::path& scratch_dir,
                                 int timeout_seconds = 60) {
  static int counter = 0;
  const std::string stem = "cmd" + std::to_string(getpid()) + "_" + std::to_string(counter++);
  const std::filesystem::path out = scratch_dir / (stem + ".out");
  const std::filesystem::path err = scratch_dir / (stem + ".err");
  std::vector<std::string> full = {"timeout", std::to_string(timeout_seconds)};
  full.insert(full.end(), argv.begin(), argv.end());
  std::fflush(nullptr);  // the child must not write out the parent's pending output again
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* o = std::freopen(out.c_str(), "w", stdout);
    std::FILE* e = std::freopen(err.c_str(), "w", stderr);
    if (!o || !e) _exit(127);
    std::vector<char*> cargv;
    for (std::string& a : full) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    execvp(cargv[0], cargv.data());
    _exit(127);
  }
  CommandResult result;
  int status = 0;
  if (pid > 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status))
    result.exit_code = WEXITSTATUS(status);
  result.out = slurp(out);
  result.err = slurp(err);
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return result;
}

}  // namespace prehend::test
