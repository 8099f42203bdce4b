#pragma once
/// @file entities.hpp
/// RAII wrappers over the Cyclone DDS C API (participant, typed readers and writers, guard
/// condition, waitset). This header does not include dds/dds.h: entities are plain int32
/// handles and messages are the plain structs of messages.hpp.
///
/// Typical server loop:
///
///   auto participant = Participant::create(domain_id);          // Result<Participant>
///   auto requests = Reader<PlanRequestMsg>::create(*participant, {limits});
///   auto replies  = Writer<PlanReplyMsg>::create(*participant);
///   auto stop     = GuardCondition::create(*participant);
///   auto ws       = WaitSet::create(*participant);
///   ws->attach(*requests, 1); ws->attach(*stop, 2);
///   while (...) {
///     for (auto token : ws->wait(std::chrono::milliseconds(100))) ...
///     for (auto& in : requests->take()) {
///       if (!in.status) reply with in.status (in.msg has client_id/seq) ...
///     }
///   }
///
/// Every message type belongs to exactly one topic (qos.hpp), so Reader<PlanRequestMsg> reads
/// hppm/plan_request with that topic's QoS. Each reader/writer creates its own topic entity
/// (needed for per-reader content filters).
///
/// Thread-safety: all operations may be called from any thread (Cyclone's API is thread-safe);
/// take() on one reader from several threads is safe but splits the samples between them.
/// Objects are move-only (OwnedEntity / EndpointEntities members); destroying one deletes its DDS
/// entities (a participant deletes everything it contains, so destroy readers/writers first or
/// together). No function throws except on std::bad_alloc.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "hppm/common/status.hpp"
#include "hppm/dds/messages.hpp"
#include "hppm/dds/qos.hpp"
#include "hppm/dds/raw.hpp"

namespace hppm::dds {

/// A domain participant. Honours CYCLONEDDS_URI (the loopback profile in tests).
class Participant {
 public:
  /// Creates a participant on `domain_id`. @return Internal naming the DDS error on failure.
  static common::Result<Participant> create(std::uint32_t domain_id);

  Entity handle() const noexcept { return handle_.get(); }
  std::uint32_t domainId() const noexcept { return domain_id_; }

 private:
  Participant(Entity handle, std::uint32_t domain_id) : handle_(handle), domain_id_(domain_id) {}
  OwnedEntity handle_;
  std::uint32_t domain_id_ = 0;
};

/// Options of a Reader.
struct ReaderOptions {
  Limits limits;  ///< applied on receipt (RequestTooLarge)
  /// Content filter: deliver only samples whose client_id equals this. Only for the
  /// client-addressed topics (PlanReplyMsg, MapUploadAckMsg); ignored for the others.
  std::optional<ClientId> only_client;
  /// Also return instance-state changes (no data): Received::valid_data false, the key
  /// fields filled, Received::instance_alive false once the instance has no live writer
  /// (its writer's liveliness expired, it was deleted, or it disposed the instance). Used
  /// on the status topic to see one server of several go away.
  bool instance_states = false;
};

/// One received sample after conversion.
template <typename M>
struct Received {
  /// The message. When status is not Ok, the key fields (client_id, seq; map_id when it
  /// was readable) are still filled so the receiver can answer with `status`.
  M msg;
  /// Ok, or why the sample was rejected on receipt: InvalidRequest / InvalidMap /
  /// InvalidOption / RequestTooLarge, the message naming the field.
  common::Status status;
  /// Instance handle of the writer that wrote it: changes when the peer process restarts.
  std::uint64_t publication_handle = 0;
  /// False for an instance-state notification (ReaderOptions::instance_states): only the
  /// key fields of msg are meaningful.
  bool valid_data = true;
  /// Whether the sample's instance has a live writer (DDS instance state ALIVE) when it was
  /// taken. A data sample not taken before its writer went carries the change too, so a
  /// reader watching for lost writers checks this on every sample, not only on notifications.
  bool instance_alive = true;
};

/// A typed reader. M is one of MapUploadMsg, MapUploadAckMsg, MapEntryMsg, PlanRequestMsg,
/// PlanReplyMsg, ServerStatusMsg.
template <typename M>
class Reader {
 public:
  /// Creates the topic entity, the reader (QoS from topicQos()) and a read condition.
  /// @return Internal naming the DDS error on failure.
  static common::Result<Reader> create(const Participant& participant, ReaderOptions options = {});

  /// Takes up to `max_samples` samples (loaned, returned before this returns), converts and
  /// validates each. Instance-state notifications (dispose/unregister, no data) are consumed
  /// and not returned. Never blocks.
  std::vector<Received<M>> take(std::size_t max_samples = 32);

  /// The GUID of the participant that holds the matched writer `publication_handle`
  /// (Received::publication_handle), from discovery; nullopt when it is not matched (any
  /// more). Lets a client tell which peer process wrote a sample.
  std::optional<ClientId> writerParticipant(std::uint64_t publication_handle) const;

  /// The participants (GUIDs) of every matched writer.
  std::vector<ClientId> matchedWriterParticipants() const;

  /// Writers currently matched (subscription-matched current count).
  std::uint32_t matchedWriters() const;
  /// Writers currently alive by their liveliness QoS (drops ~1 lease after a kill -9).
  std::uint32_t aliveWriters() const;

  Entity handle() const noexcept { return entities_.endpoint(); }
  /// A read condition that is triggered while any sample is in the reader (attach to a WaitSet).
  Entity readCondition() const noexcept { return entities_.readCondition(); }

 private:
  Reader() = default;
  EndpointEntities entities_;  // the content filter's argument lives with the topic
  Limits limits_;
  bool instance_states_ = false;
};

/// A typed writer (QoS from topicQos()). For request/reply topics every write is followed
/// by an unregister of the instance, so instance tables stay bounded.
template <typename M>
class Writer {
 public:
  /// @return Internal naming the DDS error on failure.
  static common::Result<Writer> create(const Participant& participant);

  /// Converts and writes. @return Ok; InvalidRequest / RequestTooLarge when the message
  /// does not fit the wire type (names the field); Timeout when the write blocked longer than
  /// the topic's max_blocking_ms; Internal for other DDS errors.
  common::Status write(const M& msg);

  /// Disposes and unregisters the instance `msg`'s key names (only its key fields are
  /// used): readers learn it is gone, a late joiner no longer receives it, and the writer's
  /// instance table drops it. @return Internal naming the DDS error on failure.
  common::Status dispose(const M& msg);

  /// The writer's GUID as 16 bytes (used as the client id of a client's request writer).
  ClientId guid() const;
  /// Readers currently matched (publication-matched current count).
  std::uint32_t matchedReaders() const;
  /// The participants (GUIDs) of every matched reader.
  std::vector<ClientId> matchedReaderParticipants() const;

  Entity handle() const noexcept { return entities_.endpoint(); }

 private:
  Writer() = default;
  EndpointEntities entities_;
  /// Request/reply topics: a write and its unregister are one step per writer, so the
  /// instance's KEEP_LAST history never holds more than one sample and cannot prune an
  /// unacknowledged one, however many threads write to one client (qos.hpp).
  std::unique_ptr<std::mutex> write_mutex_ = std::make_unique<std::mutex>();
};

/// A condition the application triggers (to wake a WaitSet, e.g. on shutdown).
class GuardCondition {
 public:
  static common::Result<GuardCondition> create(const Participant& participant);

  /// Sets the condition (wakes waiters). Thread-safe.
  void trigger() noexcept;
  /// Clears the condition; @return whether it was set.
  bool reset() noexcept;
  Entity handle() const noexcept { return handle_.get(); }

 private:
  explicit GuardCondition(Entity handle) : handle_(handle) {}
  OwnedEntity handle_;
};

/// A waitset over read conditions and guard conditions; each attachment carries a token
/// that wait() reports when it is triggered.
class WaitSet {
 public:
  static common::Result<WaitSet> create(const Participant& participant);

  /// Attaches a condition or entity handle with a token. @return Internal on DDS error.
  common::Status attach(Entity condition, std::intptr_t token);
  template <typename M>
  common::Status attach(const Reader<M>& reader, std::intptr_t token) {
    return attach(reader.readCondition(), token);
  }
  common::Status attach(const GuardCondition& guard, std::intptr_t token) {
    return attach(guard.handle(), token);
  }
  common::Status detach(Entity condition);

  /// Blocks until something attached is triggered or `timeout` passes.
  /// @return the tokens of the triggered attachments (empty on timeout or error).
  std::vector<std::intptr_t> wait(std::chrono::nanoseconds timeout);

  Entity handle() const noexcept { return handle_.get(); }

 private:
  explicit WaitSet(Entity handle) : handle_(handle) {}
  OwnedEntity handle_;
};

/// 16 random bytes (std::random_device), e.g. a server instance id.
ClientId randomId();

}  // namespace hppm::dds
