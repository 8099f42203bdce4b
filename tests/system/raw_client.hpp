#pragma once
/// @file raw_client.hpp
/// A minimal client made directly of hppm::dds readers and writers, for the server-driven
/// system tests: it can send what the real client library never would (duplicates,
/// oversized ids, floods) and collects replies by sequence number.

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "hppm/dds/entities.hpp"
#include "server_process.hpp"  // forces the loopback profile

namespace hppm::test {

class RawClient {
 public:
  using Clock = std::chrono::steady_clock;

  /// When the reply reader is created: with the other entities, or by openReplyReader()
  /// later (a client whose reader the server has not discovered yet when it answers).
  enum class ReplyReader { Now, Later };

  /// Creates the entities on `domain`; waits until the request writer (and the reply reader,
  /// unless Later) are matched with a server (or `timeout`). Check ok() / error().
  explicit RawClient(std::uint32_t domain,
                     std::chrono::milliseconds timeout = std::chrono::milliseconds(30000),
                     ReplyReader reply_reader = ReplyReader::Now) {
    auto p = dds::Participant::create(domain);
    if (!p) {
      error_ = p.status().toString();
      return;
    }
    participant_ = std::make_unique<dds::Participant>(std::move(p).value());
    auto w = dds::Writer<dds::PlanRequestMsg>::create(*participant_);
    if (!w) {
      error_ = w.status().toString();
      return;
    }
    requests_ = std::make_unique<dds::Writer<dds::PlanRequestMsg>>(std::move(w).value());
    id_ = requests_->guid();
    if (reply_reader == ReplyReader::Now && !openReplyReader()) return;
    const auto until = Clock::now() + timeout;
    while (requests_->matchedReaders() == 0 || (replies_ && replies_->matchedWriters() == 0)) {
      if (Clock::now() >= until) {
        error_ = "no server matched within the timeout";
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ok_ = true;
  }

  /// Creates the reply reader (content-filtered to this client). @return false (error())
  /// when that failed.
  bool openReplyReader() {
    dds::ReaderOptions ro;
    ro.only_client = id_;
    auto r = dds::Reader<dds::PlanReplyMsg>::create(*participant_, ro);
    if (!r) {
      error_ = r.status().toString();
      return false;
    }
    replies_ = std::make_unique<dds::Reader<dds::PlanReplyMsg>>(std::move(r).value());
    return true;
  }

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  const dds::ClientId& id() const { return id_; }

  /// Sends a request with the next sequence number (or `seq` when non-zero).
  /// @return the sequence number used (0 when the write failed).
  std::uint64_t send(const std::string& map_id, common::Vec2 start, common::Vec2 goal,
                     common::PlannerOptions options = {}, std::uint64_t seq = 0,
                     std::uint32_t map_version = 0) {
    dds::PlanRequestMsg m;
    m.client_id = id_;
    m.seq = seq != 0 ? seq : ++next_seq_;
    m.map_id = map_id;
    m.map_version = map_version;
    m.request.start = start;
    m.request.goal = goal;
    m.request.options = options;
    if (!requests_->write(m)) return 0;
    return m.seq;
  }

  /// Collects replies until `count` distinct sequence numbers have one, or `timeout`.
  /// @return every reply received so far, by seq (a second reply to a seq is counted in
  /// duplicates()).
  const std::map<std::uint64_t, dds::PlanReplyMsg>& collect(
      std::size_t count, std::chrono::milliseconds timeout = std::chrono::milliseconds(60000)) {
    const auto until = Clock::now() + timeout;
    while (replies_by_seq_.size() < count && Clock::now() < until) {
      poll();
      if (replies_by_seq_.size() < count) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return replies_by_seq_;
  }

  /// Takes what has arrived without waiting.
  void poll() {
    if (!replies_) return;
    for (auto& in : replies_->take(256)) {
      if (!in.status) {
        ++malformed_;
        continue;
      }
      if (!replies_by_seq_.emplace(in.msg.seq, std::move(in.msg)).second) ++duplicates_;
    }
  }

  const std::map<std::uint64_t, dds::PlanReplyMsg>& replies() const { return replies_by_seq_; }
  std::size_t duplicates() const { return duplicates_; }
  std::size_t malformed() const { return malformed_; }

 private:
  bool ok_ = false;
  std::string error_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<dds::PlanRequestMsg>> requests_;
  std::unique_ptr<dds::Reader<dds::PlanReplyMsg>> replies_;
  dds::ClientId id_{};
  std::uint64_t next_seq_ = 0;
  std::map<std::uint64_t, dds::PlanReplyMsg> replies_by_seq_;
  std::size_t duplicates_ = 0;
  std::size_t malformed_ = 0;
};

}  // namespace hppm::test
