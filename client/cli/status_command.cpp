// `hppm status`: the status of every hppmd on the domain; exits 0 once a server answers.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "exit_codes.hpp"
#include "hppm/common/text.hpp"
#include "remote_support.hpp"

namespace hppm::cli {
namespace {

void printStatusHelp(std::ostream& out) {
  out << "Usage: hppm [--domain N] status [--json] [--timeout S]\n"
         "\n"
         "Waits for an hppmd server on the DDS domain (CYCLONEDDS_URI selects the DDS\n"
         "configuration) and prints the status of every server on the domain: id, version,\n"
         "load (queued + running jobs per worker), requests and the maps it holds. Once one\n"
         "server answers, it waits until every server seen takes requests and no new one\n"
         "has appeared for 0.5 s (at most 3 s).\n"
         "  --json       one JSON object: the first ready server's fields (by id; as before) and\n"
         "               \"servers\": one object per server, with its maps\n"
         "  --timeout S  seconds to wait for a server (default 10)\n"
         "\n"
         "Exit status: 0 a server answered; 2 usage error; 5 no server answered in time;\n"
         "9 internal error.\n";
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

using Clock = std::chrono::steady_clock;

// Every server the client sees: once the first is available, until each alive one takes
// requests (matched both ways) and none has joined for kSettle, at most kMaxSettle, never
// past `deadline`. Servers found by one discovery round appear within milliseconds of each
// other; a server that is alive but not (yet) matched is printed as not ready.
std::vector<client::ServerInfo> allServers(const client::Client& c, Clock::time_point deadline) {
  constexpr auto kSettle = std::chrono::milliseconds(500);
  constexpr auto kMaxSettle = std::chrono::milliseconds(3000);
  const auto end = std::min(deadline, Clock::now() + kMaxSettle);
  auto servers = c.servers();
  auto changed = Clock::now();
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    auto now = c.servers();
    if (now.size() != servers.size()) changed = Clock::now();
    servers = std::move(now);
    bool all_ready = true;
    for (const auto& x : servers) all_ready = all_ready && (x.ready || !x.alive);
    if (all_ready && Clock::now() - changed >= kSettle) break;
  }
  return servers;
}

double load(const client::ServerInfo& s) {
  return (static_cast<double>(s.queue_depth) + s.in_flight) / std::max<std::uint32_t>(1, s.workers);
}

std::string jsonFields(const client::ServerInfo& s) {
  std::ostringstream o;
  o << "\"server_id\":" << jsonString(s.server_id) << ",\"version\":" << jsonString(s.version)
    << ",\"uptime_s\":" << s.uptime_s << ",\"maps_held\":" << s.maps_held
    << ",\"workers\":" << s.workers << ",\"queue_depth\":" << s.queue_depth
    << ",\"queue_capacity\":" << s.queue_capacity << ",\"requests_served\":" << s.requests_served
    << ",\"requests_failed\":" << s.requests_failed
    << ",\"requests_rejected\":" << s.requests_rejected
    << ",\"samples_dropped\":" << s.samples_dropped << ",\"latency_p50_ms\":" << s.latency_p50_ms
    << ",\"latency_p90_ms\":" << s.latency_p90_ms << ",\"latency_p99_ms\":" << s.latency_p99_ms
    << ",\"shutting_down\":" << (s.shutting_down ? "true" : "false");
  return o.str();
}

std::string jsonServer(const client::ServerInfo& s) {
  std::ostringstream o;
  o << "{" << jsonFields(s) << ",\"alive\":" << (s.alive ? "true" : "false")
    << ",\"ready\":" << (s.ready ? "true" : "false") << ",\"in_flight\":" << s.in_flight
    << ",\"load\":" << load(s) << ",\"maps_listed_all\":" << (s.maps_listed_all ? "true" : "false")
    << ",\"maps\":[";
  for (std::size_t i = 0; i < s.maps.size(); ++i) {
    char digest[17];
    std::snprintf(digest, sizeof digest, "%016llx",
                  static_cast<unsigned long long>(s.maps[i].digest));
    o << (i ? "," : "") << "{\"id\":" << jsonString(s.maps[i].id)
      << ",\"version\":" << s.maps[i].version << ",\"digest\":\"" << digest << "\"}";
  }
  o << "]}";
  return o.str();
}

void printServer(std::ostream& out, const client::ServerInfo& s) {
  constexpr std::size_t kMapsShown = 20;
  out << "server " << common::escapeNonPrintable(s.server_id) << " (hppmd "
      << common::escapeNonPrintable(s.version) << ")"
      << (!s.alive          ? ", lost"
          : s.shutting_down ? ", shutting down"
          : s.ready         ? ", ready"
                            : ", not ready")
      << "\n"
      << "  load " << load(s) << ": " << s.in_flight << " running, queue " << s.queue_depth << "/"
      << s.queue_capacity << ", " << s.workers << " workers; uptime " << s.uptime_s << " s\n"
      << "  requests: " << s.requests_served << " served, " << s.requests_failed << " failed, "
      << s.requests_rejected << " rejected; " << s.samples_dropped << " malformed samples dropped\n"
      << "  latency p50 " << s.latency_p50_ms << " ms, p90 " << s.latency_p90_ms << " ms, p99 "
      << s.latency_p99_ms << " ms\n"
      << "  " << s.maps_held << " maps:";
  for (std::size_t i = 0; i < s.maps.size() && i < kMapsShown; ++i) {
    out << (i ? ", " : " ") << common::escapeNonPrintable(s.maps[i].id) << " v"
        << s.maps[i].version;
  }
  if (s.maps_held > std::min(s.maps.size(), kMapsShown)) {
    out << (s.maps.empty() ? " " : ", ") << "... ("
        << s.maps_held - std::min(s.maps.size(), kMapsShown) << " more)";
  }
  out << "\n";
}

int runStatus(const GlobalOptions& global, const std::vector<std::string>& argv) {
  bool json = false;
  std::optional<double> timeout_s;
  try {
    ArgReader in(argv);
    std::optional<std::string> v;
    while (in.next()) {
      if (in.is("--help") || in.is("-h")) {
        printStatusHelp(std::cout);
        return kExitOk;
      } else if (in.is("--json")) {
        json = true;
      } else if ((v = in.value("--timeout"))) {
        timeout_s = parseDouble(*v, "--timeout");
        if (*timeout_s <= 0) throw UsageError("--timeout: must be > 0 seconds");
      } else {
        in.unknown();
      }
    }
  } catch (const UsageError& e) {
    std::cerr << "hppm status: error: " << e.what() << "\n(see hppm status --help)\n";
    return kExitUsage;
  }
  const auto timeout = remoteTimeout(timeout_s);
  int code = kExitOk;
  auto client = connectToServer(global, timeout, "hppm status", std::cerr, code);
  if (!client) return code;
  auto status = client->serverStatus(timeout);
  if (!status) {
    std::cerr << "hppm status: error: " << status.status().message() << "\n";
    return kExitUnavailable;
  }
  const auto servers = allServers(*client, Clock::now() + timeout);
  // The top-level fields: the first ready server by id (servers() is sorted), so the output
  // does not depend on whose status arrived first; the one that answered if none is ready.
  const client::ServerInfo* first = &status.value();
  for (const auto& x : servers) {
    if (x.ready) {
      first = &x;
      break;
    }
  }
  const client::ServerInfo& s = *first;
  if (json) {
    std::cout << "{" << jsonFields(s) << ",\"servers\":[";
    for (std::size_t i = 0; i < servers.size(); ++i) {
      std::cout << (i ? "," : "") << jsonServer(servers[i]);
    }
    std::cout << "]}\n";
  } else {
    std::size_t ready = 0;
    for (const auto& x : servers) ready += x.ready ? 1 : 0;
    std::cout << servers.size() << (servers.size() == 1 ? " server" : " servers") << " on domain "
              << global.domain.value_or(0) << " (" << ready << " ready)\n";
    for (const auto& x : servers) printServer(std::cout, x);
  }
  return kExitOk;
}

}  // namespace

const Command& statusCommand() {
  static const Command command{"status", "wait for an hppmd server and print its status",
                               &runStatus, &printStatusHelp};
  return command;
}

}  // namespace hppm::cli
