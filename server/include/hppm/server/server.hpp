#pragma once
/// @file server.hpp
/// The planning service: DDS entities, the intake thread, the job scheduler on the worker
/// pool, the map registry and the periodic ServerStatus. No DDS type appears here.
///
///   auto server = Server::create(config, logger);   // DDS entities, preloaded maps
///   std::thread stopper([&] { waitForSignal(); server.value()->requestStop(); });
///   server.value()->run();                          // returns after a clean shutdown
///
/// Life cycle of one plan request (intake thread): take -> wire validation (hppm::dds) ->
/// duplicate check (answered once) -> admit() (admission.hpp: map lookup, options completed
/// and capped, validateRequest, deadline fixed) -> bounded queue (busy when full). On a
/// worker: plan with the job's deadline + cancel token, catch-all to internal, output check,
/// reply keyed by the request id. Every accepted request gets exactly one reply, also on
/// shutdown.

#include <cstdint>
#include <memory>

#include "hppm/common/status.hpp"
#include "hppm/server/config.hpp"

namespace spdlog {
class logger;
}

namespace hppm::server {

/// Counters reported in ServerStatus (a snapshot).
struct ServerCounters {
  std::uint64_t served = 0;      ///< accepted requests answered ok
  std::uint64_t failed = 0;      ///< accepted requests answered with a non-ok status
  std::uint64_t rejected = 0;    ///< requests refused at intake (invalid, unknown map, busy...)
  std::uint64_t dropped = 0;     ///< samples that failed wire validation
  std::uint64_t duplicates = 0;  ///< (client id, seq) pairs seen again and ignored
  std::uint64_t busy = 0;        ///< of `rejected`: refused because the queue was full
};

class Server {
 public:
  /// Creates the DDS participant and entities, the worker pool and the backend, and preloads
  /// the configured map directory (bad files are logged and skipped).
  /// @return Internal naming the DDS failure.
  static common::Result<std::unique_ptr<Server>> create(const ServerConfig& config,
                                                        std::shared_ptr<spdlog::logger> logger);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Serves until requestStop(), then shuts down: new requests get shutting_down, in-flight
  /// work runs until shutdown_grace_ms and is then cancelled, every accepted request is
  /// answered. Call once, from one thread (it is the intake thread).
  /// @return Ok after a clean shutdown.
  common::Status run();

  /// Asks run() to shut down. Thread-safe; async-signal-unsafe (call it from a thread).
  void requestStop() noexcept;

  ServerCounters counters() const;

 private:
  struct Impl;
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The whole daemon: parses the command line and config, sets up logging and signals,
/// runs the server. `hppmd`'s main() only calls this.
/// @return the process exit status (0 clean shutdown, 1 start-up failure, 2 bad config).
int daemonMain(int argc, char** argv);

}  // namespace hppm::server
