// `hppm status`: asks hppmd for its status; exits 0 once a server answers.
#include <cstdio>
#include <iostream>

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
         "configuration) and prints its status.\n"
         "  --json       one JSON object instead of text\n"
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
  const client::ServerInfo& s = status.value();
  if (json) {
    std::cout << "{\"server_id\":" << jsonString(s.server_id)
              << ",\"version\":" << jsonString(s.version) << ",\"uptime_s\":" << s.uptime_s
              << ",\"maps_held\":" << s.maps_held << ",\"workers\":" << s.workers
              << ",\"queue_depth\":" << s.queue_depth << ",\"queue_capacity\":" << s.queue_capacity
              << ",\"requests_served\":" << s.requests_served
              << ",\"requests_failed\":" << s.requests_failed
              << ",\"requests_rejected\":" << s.requests_rejected
              << ",\"samples_dropped\":" << s.samples_dropped
              << ",\"latency_p50_ms\":" << s.latency_p50_ms
              << ",\"latency_p90_ms\":" << s.latency_p90_ms
              << ",\"latency_p99_ms\":" << s.latency_p99_ms
              << ",\"shutting_down\":" << (s.shutting_down ? "true" : "false") << "}\n";
  } else {
    std::cout << "server " << common::escapeNonPrintable(s.server_id) << " (hppmd "
              << common::escapeNonPrintable(s.version) << ") on domain "
              << global.domain.value_or(0) << (s.shutting_down ? ", shutting down" : "") << "\n"
              << "  uptime " << s.uptime_s << " s, " << s.maps_held << " maps, " << s.workers
              << " workers, queue " << s.queue_depth << "/" << s.queue_capacity << "\n"
              << "  requests: " << s.requests_served << " served, " << s.requests_failed
              << " failed, " << s.requests_rejected << " rejected; " << s.samples_dropped
              << " malformed samples dropped\n"
              << "  latency p50 " << s.latency_p50_ms << " ms, p90 " << s.latency_p90_ms
              << " ms, p99 " << s.latency_p99_ms << " ms\n";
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
