#pragma once
/// @file client_writer.hpp
/// Writes the messages addressed to one client (plan replies, upload acks) only once the
/// server's writer has matched a reader in that client's participant.
///
/// Discovery announces a client's endpoints one by one: the server can match the client's
/// request writer, take a request and answer it before it has matched the client's reply
/// reader. The reply topics are VOLATILE, so a reply written then is never delivered and the
/// client waits for it until its deadline. Such a message is held instead and written by
/// flush() (the server's main loop) as soon as the match is there, or after `hold_for` in
/// any case (a client that left never matches again). At most `max_held` messages are held;
/// beyond that they are written at once, as before.
///
/// Thread-safe: write() is called from worker threads and the intake thread, flush() from
/// the main loop.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <set>
#include <utility>

#include "hppm/common/status.hpp"
#include "hppm/dds/entities.hpp"

namespace hppm::server {

template <typename M>
class ClientAddressedWriter {
 public:
  using Clock = std::chrono::steady_clock;
  /// Called for a write that failed: the message and the status.
  using OnFailure = std::function<void(const M&, const common::Status&)>;

  /// `on_hold` is called (outside the lock) whenever a message is held, e.g. to wake the
  /// loop that flushes.
  ClientAddressedWriter(dds::Writer<M>& writer, std::chrono::milliseconds hold_for,
                        std::size_t max_held, std::function<void()> on_hold)
      : writer_(writer), hold_for_(hold_for), max_held_(max_held), on_hold_(std::move(on_hold)) {}

  /// Writes `msg` (addressed to msg.client_id) when its client's reader is matched or the
  /// hold is full; holds it otherwise. @return the write's status; Ok when held.
  common::Status write(M msg) {
    bool held = false;
    {
      std::lock_guard lock(mutex_);
      const auto now = Clock::now();
      if (!matched(msg.client_id, now) && held_.size() < max_held_) {
        held_.push_back({std::move(msg), now + hold_for_});
        held = true;
      }
    }
    if (!held) return writer_.write(msg);
    if (on_hold_) on_hold_();
    return {};
  }

  /// Writes every held message whose client's reader is matched now, or whose hold has
  /// expired. @return how many were written after their hold expired without a match.
  std::size_t flush(const OnFailure& failed) {
    std::deque<Held> due;
    std::size_t expired = 0;
    {
      std::lock_guard lock(mutex_);
      if (held_.empty()) return 0;
      const auto now = Clock::now();
      refresh(now);
      for (auto it = held_.begin(); it != held_.end();) {
        const bool ready = known(it->msg.client_id);
        if (ready || now >= it->until) {
          expired += ready ? 0 : 1;
          due.push_back(std::move(*it));
          it = held_.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (const Held& h : due) {
      if (const common::Status st = writer_.write(h.msg); !st) failed(h.msg, st);
    }
    return expired;
  }

  /// Whether messages are held (the main loop then flushes every few milliseconds).
  bool holding() const {
    std::lock_guard lock(mutex_);
    return !held_.empty();
  }

 private:
  // The first 12 bytes of a GUID name its participant (the client id is the GUID of the
  // client's request writer; discovery gives each matched reader's participant GUID).
  using Prefix = std::array<std::uint8_t, 12>;
  static Prefix prefixOf(const dds::ClientId& guid) {
    Prefix p;
    std::memcpy(p.data(), guid.data(), p.size());
    return p;
  }
  struct Held {
    M msg;
    Clock::time_point until;
  };

  // Under mutex_. Discovery is asked again at most every kRefreshPeriod: a departed client's
  // burst of replies costs one query, not one per reply.
  bool matched(const dds::ClientId& client, Clock::time_point now) {
    if (known(client)) return true;
    refresh(now);
    return known(client);
  }
  bool known(const dds::ClientId& client) const {
    return participants_.count(prefixOf(client)) != 0;
  }
  void refresh(Clock::time_point now) {
    if (now - refreshed_ < kRefreshPeriod) return;
    refreshed_ = now;
    participants_.clear();
    for (const auto& p : writer_.matchedReaderParticipants()) participants_.insert(prefixOf(p));
  }

  static constexpr auto kRefreshPeriod = std::chrono::milliseconds(2);

  dds::Writer<M>& writer_;
  const std::chrono::milliseconds hold_for_;
  const std::size_t max_held_;
  const std::function<void()> on_hold_;
  mutable std::mutex mutex_;
  std::deque<Held> held_;
  std::set<Prefix> participants_;  // of the readers matched at the last refresh
  Clock::time_point refreshed_{};
};

}  // namespace hppm::server
