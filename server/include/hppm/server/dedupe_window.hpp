#pragma once
/// @file dedupe_window.hpp
/// Remembers recently seen (client id, seq) pairs so a request delivered twice (a client's
/// retry, a reconnect replaying a TRANSIENT_LOCAL writer) is answered once.
///
/// Memory is bounded twice: at most `window` sequence numbers per client (the oldest seen is
/// forgotten first) and at most `max_clients` clients (least recently active forgotten first).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <list>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include "hppm/server/request_id.hpp"

namespace hppm::server {

/// Thread-safe.
class DedupeWindow {
 public:
  DedupeWindow(std::size_t window, std::size_t max_clients);

  /// Records `id`. @return true when it is new (answer it), false when seen before.
  [[nodiscard]] bool firstTime(const RequestId& id);

  std::size_t clientsTracked() const;

 private:
  struct PerClient {
    std::unordered_set<std::uint64_t> seqs;
    std::deque<std::uint64_t> order;  // insertion order, to evict the oldest
    std::list<ClientId>::iterator lru;
  };

  const std::size_t window_;
  const std::size_t max_clients_;
  mutable std::mutex mutex_;
  std::list<ClientId> lru_;  // front = most recently active
  std::unordered_map<ClientId, PerClient, ClientIdHash> clients_;
};

}  // namespace hppm::server
