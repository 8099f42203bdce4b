#pragma once
/// @file server_process.hpp
/// System-test fixture: runs the real `hppmd` as a child process (posix_spawn), waits until
/// it is ready, stops it with SIGTERM and reports its exit status. Header-only; used by the
/// server-driven and the client-driven system tests.
///
///   hppm::test::ServerProcess server({.domain = 101, .args = {"--workers", "1"}});
///   ASSERT_TRUE(server.start()) << server.error();   // waits for "hppmd ready"
///   ... talk to it on domain 101 ...
///   EXPECT_EQ(server.stop(), 0) << server.log();     // SIGTERM, exit status
///
/// The child gets `--domain N` (and `--maps DIR` unless `maps` is empty, `--config FILE`
/// when `config` is set) before `args`; its environment is ours plus
/// CYCLONEDDS_URI=file://HPPM_LOOPBACK_PROFILE, so it never leaves loopback. stdout and
/// stderr go to `<HPPM_SYSTEST_LOG_DIR>/hppmd-<domain>-<n>.log` (kept for post-mortems;
/// log() returns it). The destructor SIGKILLs a child that is still running.
///
/// Domain ids: every test (every ctest process) uses its own. Reserved ranges:
/// tests/unit/dds 41-49; server-driven system tests 100-139; client-driven 140-199.
///
/// Compile definitions (set by hppm_add_system_test in tests/system/CMakeLists.txt):
/// HPPMD_PATH, HPPM_LOOPBACK_PROFILE, HPPM_SYSTEST_LOG_DIR, HPPM_TEST_DATA_DIR, HPPM_SOURCE_DIR.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"

namespace hppm::test {

/// How to start one hppmd.
struct ServerOptions {
  std::uint32_t domain = 0;            ///< DDS domain id (required, unique per test)
  std::vector<std::string> args = {};  ///< extra flags after --domain/--maps/--config
  std::string config = {};             ///< --config FILE; empty = built-in defaults
  /// --maps DIR; the sample maps by default; empty = no map preloaded.
  std::string maps = std::string(HPPM_TEST_DATA_DIR) + "/maps";
  std::chrono::milliseconds ready_timeout{30000};
  /// CYCLONEDDS_URI for the child; empty = file://HPPM_LOOPBACK_PROFILE. A value must still
  /// be a loopback-only profile (e.g. the loopback profile plus a security fragment).
  std::string dds_uri = {};
  std::vector<std::string> env = {};  ///< extra "NAME=value" entries of the child's environment
};

/// Writes `text` to `<HPPM_SYSTEST_LOG_DIR>/<name>` (kept next to the logs for post-mortems;
/// each test names its own files). @return the path.
inline std::string writeLogDirFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(HPPM_SYSTEST_LOG_DIR) + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Every DDS participant of a test binary that includes this header stays on loopback, also
/// when the binary is run by hand without ctest's environment: CYCLONEDDS_URI is forced to the
/// loopback profile before main() runs.
inline const bool kLoopbackProfileForced =
    ::setenv("CYCLONEDDS_URI", "file://" HPPM_LOOPBACK_PROFILE, 1) == 0;

// stop() and wait() return the child's exit code, kKilledBySignalBase + signal or
// kStillRunning (child_process.hpp).

/// One hppmd child process. Not copyable. start() again after an exit starts a new child.
class ServerProcess {
 public:
  explicit ServerProcess(ServerOptions options) : options_(std::move(options)) {}
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  /// Spawns hppmd and waits for its readiness line. @return false (see error()) when the
  /// spawn failed, the child exited, or it was not ready within ready_timeout.
  bool start() {
    static std::atomic<int> counter{0};
    log_path_ = std::string(HPPM_SYSTEST_LOG_DIR) + "/hppmd-" + std::to_string(options_.domain) +
                "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".log";
    std::vector<std::string> argv = {HPPMD_PATH, "--domain", std::to_string(options_.domain)};
    if (!options_.config.empty()) argv.insert(argv.end(), {"--config", options_.config});
    if (!options_.maps.empty()) argv.insert(argv.end(), {"--maps", options_.maps});
    argv.insert(argv.end(), options_.args.begin(), options_.args.end());

    std::vector<std::string> env_s;
    for (char** e = environ; e && *e; ++e) {
      if (std::strncmp(*e, "CYCLONEDDS_URI=", 15) != 0) env_s.emplace_back(*e);
    }
    env_s.push_back(options_.dds_uri.empty()
                        ? std::string("CYCLONEDDS_URI=file://") + HPPM_LOOPBACK_PROFILE
                        : "CYCLONEDDS_URI=" + options_.dds_uri);
    env_s.insert(env_s.end(), options_.env.begin(), options_.env.end());
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);

    child_.emplace(argv, envp.data(), log_path_, log_path_);
    if (!child_->started()) {
      error_ = child_->error();
      return false;
    }
    const auto until = std::chrono::steady_clock::now() + options_.ready_timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (log().find("hppmd ready") != std::string::npos) return true;
      if (!child_->running()) {
        error_ = "hppmd exited during start-up (status " + std::to_string(child_->wait({})) +
                 "); log:\n" + log();
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    error_ = "hppmd not ready within " + std::to_string(options_.ready_timeout.count()) +
             " ms; log:\n" + log();
    return false;
  }

  /// Sends `sig` (SIGTERM by default) and waits up to `timeout` for the exit.
  /// @return the exit code, kKilledBySignalBase + signal, or kStillRunning.
  int stop(std::chrono::milliseconds timeout = std::chrono::milliseconds(30000),
           int sig = SIGTERM) {
    if (!child_ || !child_->started()) return kStillRunning;
    child_->signal(sig);
    return child_->wait(timeout);
  }

  /// Sends a signal without waiting (e.g. SIGKILL to simulate a crash).
  void signal(int sig) {
    if (child_) child_->signal(sig);
  }

  /// Waits up to `timeout` for the child to exit. @return as stop().
  int wait(std::chrono::milliseconds timeout) {
    if (!child_ || !child_->started()) return kStillRunning;
    return child_->wait(timeout);
  }

  /// Whether the child is still running.
  bool running() { return child_ && child_->started() && child_->running(); }

  /// The child's stdout+stderr so far.
  std::string log() const { return readAll(log_path_); }
  const std::string& logPath() const { return log_path_; }
  const std::string& error() const { return error_; }
  pid_t pid() const { return child_ ? child_->pid() : -1; }
  std::uint32_t domain() const { return options_.domain; }

 private:
  ServerOptions options_;
  std::optional<ChildProcess> child_;  // the destructor SIGKILLs one still running
  std::string log_path_;
  std::string error_;
};

}  // namespace hppm::test
