#include "system/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace dhgen {

namespace fs = std::filesystem;

std::optional<fs::path> find_on_path(const std::string& program) {
  const auto runnable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.empty()) return std::nullopt;
  if (program.find('/') != std::string::npos) {
    if (runnable(program)) return fs::absolute(program).lexically_normal();
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && runnable(fs::path(dir) / program)) return fs::path(dir) / program;
  return std::nullopt;
}

bool ProcessResult::ok() const {
  return !timed_out && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string ProcessResult::describe(const ProcessOptions& options) const {
  std::ostringstream s;
  if (timed_out)
    s << "timed out after " << options.timeout_seconds << " s";
  else if (WIFEXITED(status))
    s << "exit status " << WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    s << "killed by signal " << WTERMSIG(status);
  else
    s << "wait status " << status;
  return s.str();
}

namespace {

/// The supervisor's group, killed (compiler and everything it started, supervisor included)
/// when dhgen dies: PR_SET_PDEATHSIG sends SIGTERM to the supervisor then.
void kill_own_group(int) { ::kill(0, SIGKILL); }

/// What the child of fork() does: only async-signal-safe calls (dhgen may have other threads).
/// It leads a new process group, arranges to kill that group when `parent` dies, and runs the
/// program in it as its own child, then exits as the program did (the same status or signal).
[[noreturn]] void supervise(char* const* args, const ProcessOptions& options, const char* log,
                            const char* directory, pid_t parent) {
  ::setpgid(0, 0);
  struct sigaction on_parent_death {};
  on_parent_death.sa_handler = kill_own_group;
  ::sigaction(SIGTERM, &on_parent_death, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) kill_own_group(0);  // dhgen died before prctl took effect
  const int in = ::open(options.stdin_file.c_str(), O_RDONLY | O_CLOEXEC);
  const int out = options.log_fd >= 0
                      ? options.log_fd
                      : ::open(log, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0600);
  const bool moved = options.directory_fd >= 0 ? ::fchdir(options.directory_fd) == 0
                                               : *directory == '\0' || ::chdir(directory) == 0;
  if (in < 0 || out < 0 || !moved || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(1, 2) < 0)
    ::_exit(127);
  const pid_t program = ::fork();
  if (program == 0) {
    ::execve(args[0], args, environ);  // resets the SIGTERM handler to the default
    ::_exit(127);
  }
  int status = 0;
  while (program > 0 && ::waitpid(program, &status, 0) < 0 && errno == EINTR) {
  }
  if (program < 0 || WIFEXITED(status)) ::_exit(program < 0 ? 127 : WEXITSTATUS(status));
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  ::sigaction(WTERMSIG(status), &default_action, nullptr);
  ::kill(::getpid(), WTERMSIG(status));
  ::_exit(128 + WTERMSIG(status));
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  if (argv.empty()) throw std::invalid_argument("running a program: no program given");
  if (::access(argv[0].c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(errno));
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string log = options.log.string(), directory = options.directory.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(errno));
  if (pid == 0) supervise(args.data(), options, log.c_str(), directory.c_str(), parent);
  ::setpgid(pid, pid);  // also here, so that the group exists before a time-out kills it

  ProcessResult result;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options.timeout_seconds);
  auto pause = std::chrono::milliseconds(1);
  for (;;) {
    const pid_t done = ::waitpid(pid, &result.status, options.timeout_seconds > 0 ? WNOHANG : 0);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      throw std::runtime_error("waiting for " + argv[0] + ": " + std::strerror(errno));
    if (done == 0 && std::chrono::steady_clock::now() >= deadline) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
      }
      result.timed_out = true;
      break;
    }
    if (done == 0) {
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::milliseconds(50));
    }
  }
  ::kill(-pid, SIGKILL);  // anything the program left running in its group
  return result;
}

}  // namespace dhgen
