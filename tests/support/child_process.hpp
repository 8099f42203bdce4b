#pragma once
/// @file child_process.hpp
/// A program run as a child process from a test (posix_spawn): argv and environment given,
/// stdin from /dev/null, stdout and stderr to files (one file for both when the paths are
/// equal), signals on demand, a bounded wait for the exit. Header-only; the hppmd fixture
/// (tests/system/server_process.hpp) and the CLI fault tests are built on it.
///
///   ChildProcess cli({"/path/to/hppm", "status"}, environ, "/tmp/x.out", "/tmp/x.err");
///   ASSERT_TRUE(cli.started()) << cli.error();
///   EXPECT_EQ(cli.wait(std::chrono::seconds(30)), 0) << readAll("/tmp/x.err");
///
/// The destructor SIGKILLs and reaps a child that is still running.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace hppm::test {

/// Exit status values of ChildProcess::wait() besides the child's own exit code.
inline constexpr int kKilledBySignalBase = 1000;  ///< 1000 + signal number
inline constexpr int kStillRunning = -1;          ///< did not exit within the timeout

/// The whole file; empty when it cannot be read.
inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The non-empty lines of `text`.
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

/// One child process. Not copyable.
class ChildProcess {
 public:
  /// Spawns argv[0] with `argv` and the environment `envp` (a null-terminated array, e.g.
  /// `environ`), stdout to `out_path` and stderr to `err_path` (truncated; the same path
  /// sends both to one file). The child starts with no signal blocked, so SIGTERM reaches it
  /// even when the test blocks signals.
  ChildProcess(const std::vector<std::string>& argv, char* const* envp, const std::string& out_path,
               const std::string& err_path) {
    std::vector<std::string> args = argv;
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err_path == out_path) {
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
    } else {
      posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
    }
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    const int rc = posix_spawn(&pid_, cargs[0], &fa, &attr, cargs.data(), envp);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) {
      pid_ = -1;
      error_ = "posix_spawn " + argv.front() + ": " + std::strerror(rc);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && status_ == kStillRunning) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }

  /// Whether the spawn succeeded (else error() says why).
  bool started() const { return pid_ > 0; }
  const std::string& error() const { return error_; }
  pid_t pid() const { return pid_; }

  /// Sends `sig` unless the child has been reaped.
  void signal(int sig) const {
    if (pid_ > 0 && status_ == kStillRunning) ::kill(pid_, sig);
  }

  /// Waits up to `timeout` for the exit. @return the exit code, kKilledBySignalBase +
  /// signal, or kStillRunning.
  int wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!reaped()) {
      if (std::chrono::steady_clock::now() >= until) return kStillRunning;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return status_;
  }

  /// Whether the child is still running.
  bool running() { return !reaped(); }

 private:
  /// Collects the exit status if the child has exited. @return whether it has.
  bool reaped() {
    if (pid_ <= 0 || status_ != kStillRunning) return true;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) != pid_) return false;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st)
                            : (WIFSIGNALED(st) ? kKilledBySignalBase + WTERMSIG(st) : -2);
    return true;
  }

  pid_t pid_ = -1;
  int status_ = kStillRunning;
  std::string error_;
};

}  // namespace hppm::test
