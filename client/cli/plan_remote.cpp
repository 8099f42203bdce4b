// `hppm plan` without --local: the same queries and options, planned by hppmd through
// hppm::client. Output and exit codes are those of --local (ResultPrinter); the paths are
// identical to --local's for the same map and inputs (the core is deterministic).
//
// Never hangs: a window of requests is in flight, each with a timeout of its own deadline
// times the queue depth it can meet plus --timeout; results are printed as they complete, in
// query order; a lost server (liveliness expired, restarted, or answering shutting_down)
// stops the batch within about the server's 1 s liveliness lease, and every query without a
// result is reported shutting_down with the reason (exit 6); SIGINT/SIGTERM prints what is
// complete and reports the rest cancelled (exit 128 + signal).
#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include "exit_codes.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/text.hpp"
#include "interrupt.hpp"
#include "plan_support.hpp"
#include "remote_support.hpp"

namespace hppm::cli {
namespace {

using namespace hppm::common;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Replies, pushed by the client's receive thread, taken by the batch loop. Shared with the
// callbacks so that late completions (e.g. from the client's destructor) stay safe.
struct Inbox {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::pair<std::size_t, PlanResult>> done;
};

// A map file given as the id: the user most likely meant --local.
bool looksLikeMapFile(const std::string& map) {
  std::error_code ec;
  return map.ends_with(".json") || isGridFile(map) || std::filesystem::is_regular_file(map, ec);
}

// How long the client waits for one reply after sending it: the request may wait behind
// `ahead` other requests of this batch on `workers` workers, each up to its deadline.
std::chrono::milliseconds replyTimeout(const PlanArgs& args, std::chrono::milliseconds margin,
                                       std::size_t window, std::uint32_t workers) {
  if (args.options.deadline_ms <= 0) return margin + 600s;  // no deadline: bounded anyway
  const std::size_t rounds =
      1 + (window + std::max<std::uint32_t>(workers, 1) - 1) / std::max<std::uint32_t>(workers, 1);
  return margin + std::chrono::milliseconds(static_cast<long long>(
                      args.options.deadline_ms * static_cast<double>(rounds) + 0.5));
}

}  // namespace

int runRemotePlan(const GlobalOptions& global, const PlanArgs& args) {
  std::vector<Query> queries;
  if (!args.queries_file.empty()) {
    Result<QuerySet> set = loadQueriesFile(args.queries_file);
    if (!set) {
      std::cerr << "hppm plan: error: " << set.status().message() << "\n";
      return kExitBadInput;
    }
    if (!set.value().map.empty() && set.value().map != args.map) {
      std::cerr << "hppm plan: warning: " << args.queries_file << " is for map '" << set.value().map
                << "', planning on '" << args.map << "'\n";
    }
    queries = std::move(set.value().queries);
  } else {
    queries.push_back({*args.start, *args.goal});
  }
  if (looksLikeMapFile(args.map)) {
    std::cerr << "hppm plan: hint: '" << escapeNonPrintable(args.map)
              << "' looks like a map file: add --local to plan on it in this process, or "
                 "upload it (hppm maps upload FILE) and plan on its map id\n";
  }

  // --timeout S bounds the wait for a server and is the margin of every reply's wait.
  const auto connect_timeout = remoteTimeout(args.timeout_s);
  int code = kExitOk;
  auto client = connectToServer(global, connect_timeout, "hppm plan", std::cerr, code);
  if (!client) return code;

  // The map (for the summary line and the SVG) comes from the server's registry.
  Map map;
  map.name = args.map;
  if (!args.json || !args.svg_file.empty()) {
    auto held = client->getMap(args.map, connect_timeout);
    if (!held) {
      std::cerr << "hppm plan: error: " << held.status().message() << "\n";
      return held.status().code() == StatusCode::UnknownMap ? kExitBadInput : kExitUnavailable;
    }
    map = std::move(held).value();
  }

  // A window of requests in flight (at most half the server's queue, so a batch never fills
  // the queue by itself), answered in any order, printed in query order. A Busy answer (the
  // queue is full because of other clients) is retried after a short pause.
  std::size_t window = 16;
  std::uint32_t workers = 1;
  if (auto st = client->serverStatus(connect_timeout); st && st.value().queue_capacity > 0) {
    window = std::clamp<std::size_t>(st.value().queue_capacity / 2, 1, 64);
    workers = st.value().workers;
  }
  const auto reply_timeout = replyTimeout(args, connect_timeout, window, workers);

  InterruptGuard interrupt;
  auto inbox = std::make_shared<Inbox>();
  ResultPrinter printer(map, queries, args, std::cout);
  auto submit = [&](std::size_t i) {
    client->planAsync({args.map, 0, queries[i].start, queries[i].goal, args.options}, reply_timeout,
                      [inbox, i](PlanResult r) {
                        std::lock_guard lock(inbox->mutex);
                        inbox->done.emplace_back(i, std::move(r));
                        inbox->changed.notify_one();
                      });
  };

  const std::size_t n = queries.size();
  std::vector<int> busy_retries(n, 0);
  std::vector<std::pair<Clock::time_point, std::size_t>> retry_at;  // Busy, to resend
  std::size_t next = 0;
  std::size_t in_flight = 0;  // submitted, no reply taken yet
  bool lost = false;
  std::string lost_reason;
  bool disconnected = false;
  Clock::time_point disconnected_since{};
  int signal = 0;
  // After the server is seen gone, replies already on their way still count for this long
  // (the client fails every sent request at once when it notices the loss).
  constexpr auto kLostGrace = 500ms;

  while (printer.printed() < n) {
    const auto now = Clock::now();
    if (!lost) {
      for (auto it = retry_at.begin(); it != retry_at.end();) {
        if (it->first <= now) {
          submit(it->second);
          ++in_flight;
          it = retry_at.erase(it);
        } else {
          ++it;
        }
      }
      while (next < n && in_flight + retry_at.size() < window) {
        submit(next++);
        ++in_flight;
      }
    }
    std::vector<std::pair<std::size_t, PlanResult>> taken;
    {
      std::unique_lock lock(inbox->mutex);
      inbox->changed.wait_for(lock, 50ms, [&] { return !inbox->done.empty(); });
      taken.swap(inbox->done);
    }
    for (auto& [i, r] : taken) {
      --in_flight;
      if (r.status == StatusCode::Busy && !lost && busy_retries[i] < 50) {
        retry_at.emplace_back(Clock::now() + std::chrono::milliseconds(20 + 10 * busy_retries[i]),
                              i);
        ++busy_retries[i];
        continue;
      }
      // The server stopping (it answers shutting_down) or lost (the client's verdict, also
      // shutting_down), or a request that never found a server: the batch cannot go on.
      if (!lost && (r.status == StatusCode::ShuttingDown ||
                    (r.status == StatusCode::Timeout && !client->connected()))) {
        lost = true;
        lost_reason = r.message;
      }
      printer.add(i, std::move(r));
    }
    if ((signal = InterruptGuard::received()) != 0) break;
    if (!client->connected()) {
      if (!disconnected) {
        disconnected = true;
        disconnected_since = Clock::now();
      }
      if (!lost) {
        lost = true;
        lost_reason = "server lost (liveliness expired)";
      }
    } else {
      disconnected = false;
    }
    if (lost &&
        (in_flight == 0 || (disconnected && Clock::now() - disconnected_since > kLostGrace))) {
      break;
    }
  }

  std::size_t missing = 0;
  for (std::size_t i = 0; i < n; ++i) missing += printer.has(i) ? 0 : 1;
  int reported = 0;
  if (signal != 0) {
    reported = printer.finish(StatusCode::Cancelled,
                              std::string("cancelled: hppm received ") +
                                  (signal == SIGINT ? "SIGINT" : "SIGTERM") + " before the reply",
                              std::cerr);
  } else {
    reported = printer.finish(StatusCode::ShuttingDown,
                              "not planned: the server was lost mid-batch (" + lost_reason + ")",
                              std::cerr);
  }
  if (signal != 0 && missing > 0) {
    std::cerr << "hppm plan: interrupted: " << missing << " of " << n << " queries cancelled\n";
    return interruptedExitCode(signal);
  }
  if (lost && reported != kExitOk) {
    std::cerr << "hppm plan: error: the server was lost mid-batch: "
              << escapeNonPrintable(lost_reason) << " (" << missing << " of " << n
              << " queries without a reply)\n";
    return kExitServerLost;
  }
  return reported;
}

}  // namespace hppm::cli
