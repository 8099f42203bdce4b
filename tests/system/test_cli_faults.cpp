// The `hppm` CLI never hangs (issue 11): a batch against a server that is stopped (SIGTERM)
// or killed (SIGKILL) mid-batch ends promptly with every query reported and exit 6; SIGINT to
// the CLI prints what is complete, reports the rest cancelled and exits 130; results stream in
// query order while the batch runs. DDS domain ids 81-89 (harden's range).
//
// Time bounds below are hang detectors, not speed assertions: each is many times the expected
// value (a liveliness lease is 1 s) and far below the old behaviour (minutes).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hppm/common/map_io.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kMaps = std::string(HPPM_TEST_DATA_DIR) + "/maps/";
constexpr auto kHangBound = 30s;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

// `hppm` as a child process, stdout and stderr to files, signals on demand.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args, const std::string& tag) {
    const std::string base =
        std::string(HPPM_SYSTEST_LOG_DIR) + "/cli-" + tag + "-" + std::to_string(::getpid());
    out_path_ = base + ".out";
    err_path_ = base + ".err";
    std::vector<std::string> argv_s = {HPPM_CLI_PATH};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    if (posix_spawn(&pid_, HPPM_CLI_PATH, &fa, &attr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
  }
  ~CliProcess() {
    if (pid_ > 0 && status_ == kStillRunning) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }
  // Waits up to `timeout`; @return the exit code, 1000 + signal, or kStillRunning.
  int wait(std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (status_ == kStillRunning) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : kKilledBySignalBase + WTERMSIG(st);
        break;
      }
      if (Clock::now() >= until) break;
      std::this_thread::sleep_for(5ms);
    }
    return status_;
  }
  // Waits until stdout holds at least `n` lines while the CLI still runs. @return whether.
  bool waitForLines(std::size_t n, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      if (lines(out()).size() >= n) return wait(0ms) == kStillRunning;
      if (wait(0ms) != kStillRunning) return false;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  std::string out() const { return readFile(out_path_); }
  std::string err() const { return readFile(err_path_); }

 private:
  pid_t pid_ = -1;
  int status_ = kStillRunning;
  std::string out_path_;
  std::string err_path_;
};

// A batch of `n` queries on paper-2000-s1 (its 21 queries repeated), written next to the logs.
std::string batchFile(std::size_t n, const std::string& tag) {
  auto set = common::loadQueriesFile(kMaps + "paper-2000-s1.queries.json");
  EXPECT_TRUE(set) << set.status().message();
  std::string json = "{\"format\": \"hppm-queries/1\", \"map\": \"paper-2000-s1\", \"queries\": [";
  for (std::size_t i = 0; i < n; ++i) {
    const auto& q = set.value().queries[i % set.value().queries.size()];
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s{\"start\": [%.17g, %.17g], \"goal\": [%.17g, %.17g]}",
                  i == 0 ? "" : ", ", q.start.x, q.start.y, q.goal.x, q.goal.y);
    json += buf;
  }
  json += "]}";
  const std::string path = std::string(HPPM_SYSTEST_LOG_DIR) + "/batch-" + tag + "-" +
                           std::to_string(::getpid()) + ".queries.json";
  std::ofstream(path) << json;
  return path;
}

// map-v1 JSON lines: "ok", or "failed" with the message starting with the precise code's
// name (e.g. "shutting_down: ...") for codes map-v1 has no word for.
bool hasCode(const std::string& line, const std::string& code) {
  auto r = common::parsePathResult(line);
  if (!r) return false;
  if (code == "ok") return r.value().status == common::StatusCode::Ok;
  return r.value().message.rfind(code + ":", 0) == 0 && r.value().message.size() > code.size() + 2;
}

std::size_t countStatus(const std::vector<std::string>& json_lines, const std::string& code) {
  std::size_t k = 0;
  for (const auto& l : json_lines) k += hasCode(l, code) ? 1 : 0;
  return k;
}

// One worker, so that a long batch is still running when the fault comes.
ServerOptions oneWorker(std::uint32_t domain) {
  return {.domain = domain, .args = {"--workers", "1"}};
}

std::vector<std::string> planArgs(std::uint32_t domain, const std::string& queries) {
  return {
      "--domain", std::to_string(domain), "plan", "--map", "paper-2000-s1", "--queries", queries,
      "--json"};
}

// Checks the batch output: one JSON line per query, each ok or `code` with a reason.
void expectEveryQueryReported(const CliProcess& cli, std::size_t n, const std::string& code) {
  const auto out = lines(cli.out());
  ASSERT_EQ(out.size(), n) << cli.err();
  const std::size_t faulted = countStatus(out, code);
  const std::size_t ok = countStatus(out, "ok");
  EXPECT_GT(faulted, 0u) << cli.err();
  EXPECT_GE(ok, 5u) << cli.err();  // the lines seen before the fault
  EXPECT_EQ(ok + faulted, n) << cli.out();
  // In query order: the complete prefix first (streamed), then the rest.
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(hasCode(out[i], "ok")) << out[i];
}

// Domain 81: SIGTERM to hppmd mid-batch.
TEST(CliFaults, ServerStoppedMidBatchEndsPromptlyWithEveryQueryReported) {
  ServerProcess server(oneWorker(81));
  ASSERT_TRUE(server.start()) << server.error();
  const std::size_t n = 400;
  CliProcess cli(planArgs(81, batchFile(n, "sigterm")), "sigterm");
  ASSERT_TRUE(cli.started());
  // Results stream: the first lines are out while the batch still runs.
  ASSERT_TRUE(cli.waitForLines(5, 60s)) << cli.err();
  EXPECT_EQ(server.stop(), 0) << server.log();
  const auto t0 = Clock::now();
  EXPECT_EQ(cli.wait(kHangBound), 6) << cli.err();
  EXPECT_LT(Clock::now() - t0, kHangBound);
  expectEveryQueryReported(cli, n, "shutting_down");
  EXPECT_NE(cli.err().find("mid-batch"), std::string::npos) << cli.err();
}

// Domain 82: kill -9 of hppmd mid-batch: detected through liveliness (1 s lease).
TEST(CliFaults, ServerKilledMidBatchIsDetectedAndEveryQueryReported) {
  ServerProcess server(oneWorker(82));
  ASSERT_TRUE(server.start()) << server.error();
  const std::size_t n = 400;
  CliProcess cli(planArgs(82, batchFile(n, "kill")), "kill");
  ASSERT_TRUE(cli.started());
  ASSERT_TRUE(cli.waitForLines(5, 60s)) << cli.err();
  server.signal(SIGKILL);
  EXPECT_EQ(server.wait(10s), kKilledBySignalBase + SIGKILL);
  const auto t0 = Clock::now();
  EXPECT_EQ(cli.wait(kHangBound), 6) << cli.err();
  EXPECT_LT(Clock::now() - t0, kHangBound);
  expectEveryQueryReported(cli, n, "shutting_down");
}

// Domain 83: SIGINT to the CLI mid-batch: complete results printed, the rest cancelled, 130.
TEST(CliFaults, SigintPrintsCompleteResultsAndCancelsTheRest) {
  ServerProcess server(oneWorker(83));
  ASSERT_TRUE(server.start()) << server.error();
  const std::size_t n = 400;
  CliProcess cli(planArgs(83, batchFile(n, "sigint")), "sigint");
  ASSERT_TRUE(cli.started());
  ASSERT_TRUE(cli.waitForLines(5, 60s)) << cli.err();
  cli.signal(SIGINT);
  EXPECT_EQ(cli.wait(kHangBound), 130) << cli.err();
  expectEveryQueryReported(cli, n, "cancelled");
  EXPECT_NE(cli.err().find("cancelled"), std::string::npos) << cli.err();
  EXPECT_EQ(server.stop(), 0) << server.log();
}

// Domain 84 (no server there): a request fails after --timeout, and a map file given without
// --local gets a one-line hint.
TEST(CliFaults, NoServerFailsAfterTimeoutWithMapFileHint) {
  CliProcess cli({"--domain", "84", "plan", "--map", kMaps + "paper-200-s1.map.json", "--start",
                  "0,0", "--goal", "1,1", "--timeout", "0.5"},
                 "hint");
  ASSERT_TRUE(cli.started());
  EXPECT_EQ(cli.wait(kHangBound), 5) << cli.err();
  const std::string err = cli.err();
  EXPECT_NE(err.find("hint: "), std::string::npos) << err;
  EXPECT_NE(err.find("--local"), std::string::npos) << err;
}

// No server needed: SIGTERM to `hppm plan --local` mid-batch prints the complete results and
// reports the queries still running cancelled (exit 143).
TEST(CliFaults, LocalBatchInterruptedBySigterm) {
  const std::size_t n = 2000;
  CliProcess cli({"plan", "--local", "--map", kMaps + "paper-2000-s1.map.json", "--queries",
                  batchFile(n, "local"), "--json", "--threads", "1"},
                 "local");
  ASSERT_TRUE(cli.started());
  ASSERT_TRUE(cli.waitForLines(5, 60s)) << cli.err();
  cli.signal(SIGTERM);
  EXPECT_EQ(cli.wait(kHangBound), 143) << cli.err();
  expectEveryQueryReported(cli, n, "cancelled");
}

}  // namespace
}  // namespace hppm::test
