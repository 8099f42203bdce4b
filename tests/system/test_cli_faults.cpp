// The `hppm` CLI never hangs (issue 11): a batch against a server that is stopped (SIGTERM)
// or killed (SIGKILL) mid-batch ends promptly with every query reported and exit 6; SIGINT to
// the CLI prints what is complete, reports the rest cancelled and exits 130; results stream in
// query order while the batch runs. DDS domain ids 81-89 (harden's range).
//
// Time bounds below are hang detectors, not speed assertions: each is many times the expected
// value (a liveliness lease is 1 s) and far below the old behaviour (minutes).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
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

// `hppm` as a child process, stdout and stderr to files next to the logs.
class CliProcess {
 public:
  CliProcess(const std::vector<std::string>& args, const std::string& tag)
      : out_path_(logBase(tag) + ".out"),
        err_path_(logBase(tag) + ".err"),
        child_(withCli(args), environ, out_path_, err_path_) {}
  bool started() const { return child_.started(); }
  void signal(int sig) const { child_.signal(sig); }
  int wait(std::chrono::milliseconds timeout) { return child_.wait(timeout); }
  // Waits until stdout holds at least `n` lines while the CLI still runs. @return whether.
  bool waitForLines(std::size_t n, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      if (lines(out()).size() >= n) return child_.running();
      if (!child_.running()) return false;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  std::string out() const { return readAll(out_path_); }
  std::string err() const { return readAll(err_path_); }

 private:
  static std::string logBase(const std::string& tag) {
    return std::string(HPPM_SYSTEST_LOG_DIR) + "/cli-" + tag + "-" + std::to_string(::getpid());
  }
  static std::vector<std::string> withCli(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {HPPM_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::string out_path_;
  std::string err_path_;
  ChildProcess child_;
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
  return writeLogDirFile("batch-" + tag + ".queries.json", json);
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
