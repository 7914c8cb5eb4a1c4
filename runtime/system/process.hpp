// Running another program (the C++ compiler, gnuplot) without a shell: argv is passed as
// it is, so no file name or option can be read as shell syntax.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dhgen {

/// `program` as an executable file: a path when it contains '/', else the first match on
/// $PATH (/usr/local/bin:/usr/bin:/bin when PATH is unset). nullopt when there is none.
std::optional<std::filesystem::path> find_on_path(const std::string& program);

struct ProcessOptions {
  std::filesystem::path stdin_file = "/dev/null";  // standard input
  std::filesystem::path log = "/dev/null";         // standard output and error, truncated
  std::filesystem::path directory;                 // working directory; empty: this one
  /// Open descriptors used instead of `log` and `directory` when >= 0: a file or folder that is
  /// renamed or replaced after it was opened is not followed.
  int log_fd = -1, directory_fd = -1;
  double timeout_seconds = 0;  // > 0: the program's process group is killed after this long
};

struct ProcessResult {
  int status = 0;          // the wait status (waitpid)
  bool timed_out = false;  // killed after ProcessOptions::timeout_seconds
  bool ok() const;         // exited with status 0
  /// "exit status 1", "killed by signal 9", "timed out after 60 s".
  std::string describe(const ProcessOptions& options) const;
};

/// Runs argv (argv[0] a full path) in a process group of its own, so that a time-out kills
/// whatever it started too. The group is led by a small supervisor (a fork of this process)
/// that kills the whole group when this process dies, however it dies (kill -9 included:
/// PR_SET_PDEATHSIG), so no compiler outlives dhgen; the calling thread must live until this
/// returns, which it does. Throws std::runtime_error when it cannot be started; a program
/// that cannot be executed exits with status 127.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

}  // namespace dhgen
