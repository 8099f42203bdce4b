#pragma once
/// @file qos.hpp
/// Topic names and QoS, each defined in exactly one place (this header + qos.cpp). Readers and
/// writers of hppm::dds take their QoS from here; nobody else sets QoS.
///
/// Topic: type, direction; reliability, durability, history; key and notes.
/// - hppm/map_upload: MapUpload, client -> server; RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1;
///   key map_id+client_id: a late/restarted server still sees each uploader's last upload, and
///   two uploaders of one map id are two instances (neither overwrites the other unseen).
/// - hppm/map_registry: MapEntry, server -> all; RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
///   (readers KEEP_LAST 64: one sample per server of the same (map id, version) until taken;
///   with 1, racing servers' different contents overwrote each other unseen); key
///   map_id+version (one instance per held version, disposed when evicted); liveliness 1 s.
/// - hppm/map_ack: MapUploadAck, server -> client; RELIABLE, VOLATILE, writer KEEP_LAST 8,
///   readers KEEP_ALL; key client_id; unregistered after each write; liveliness 1 s.
/// - hppm/plan_request: PlanRequest, client -> server; RELIABLE, VOLATILE, KEEP_ALL;
///   key client_id; unregistered after each write.
/// - hppm/plan_reply: PlanReply, server -> client; RELIABLE, VOLATILE, writer KEEP_LAST 8,
///   readers KEEP_ALL; key client_id; unregistered after each write; liveliness 1 s.
/// - hppm/server_status: ServerStatus, server -> all; RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1;
///   key server_id; liveliness 1 s.
///
/// Why: reply writers are KEEP_LAST, never KEEP_ALL: with a KEEP_ALL reply writer one frozen
/// client blocked replies to every client (measured, ../shared/notes/cyclonedds.md). One
/// instance per client (key client_id; seq is a plain field): Cyclone 0.10.2 never frees the
/// instance-map entry of an instance a writer has written (cyclonedds issue 1487), so one
/// instance per message leaked ~350 B per reply in hppmd (tests/soak/README.md). The writer
/// unregisters the client's instance right after each write: that drops the instance's history
/// index, so the next write starts a fresh one and KEEP_LAST never prunes a reply that is not
/// yet acknowledged (a SIGSTOPped client got all 3000 of 3000 replies after SIGCONT, and the
/// writes to another client never blocked: measured 2026-12-20). Readers are KEEP_ALL, since
/// all of one client's replies are samples of one instance until taken.
/// The server's writers offer AUTOMATIC liveliness with a 1 s lease so a client sees a killed
/// server within about a second (the matched count alone drops only after 10 s).
/// Readers request nothing stricter than the writers offer (default reader liveliness).

#include <cstdint>
#include <string_view>

namespace hppm::dds {

/// The hppm topics.
enum class TopicKind : std::uint8_t {
  MapUpload,
  MapRegistry,
  MapAck,
  PlanRequest,
  PlanReply,
  ServerStatus,
};

/// The DDS topic name, e.g. "hppm/plan_reply".
std::string_view topicName(TopicKind kind) noexcept;

enum class Durability : std::uint8_t { Volatile, TransientLocal };

/// The QoS of one topic, as plain data (the table above). Writers and readers of a topic
/// use the same values; liveliness applies to writers only.
struct TopicQos {
  bool reliable = true;
  Durability durability = Durability::Volatile;
  bool keep_all = false;   ///< KEEP_ALL history, else KEEP_LAST(depth)
  std::int32_t depth = 1;  ///< KEEP_LAST depth
  /// Readers' KEEP_LAST depth when larger than `depth` (0 = `depth`): an instance written by
  /// several writers (every server writes each (map id, version) it holds) keeps one sample
  /// per writer until it is taken, instead of the last writer's only.
  std::int32_t reader_depth = 0;
  /// Readers KEEP_ALL even when writers are KEEP_LAST (the per-client reply/ack topics).
  bool reader_keep_all = false;
  std::int64_t liveliness_lease_ms =
      0;  ///< AUTOMATIC liveliness lease on writers; 0 = default (infinite)
  bool unregister_after_write = false;  ///< request/reply topics (see above)
  std::int64_t max_blocking_ms = 1000;  ///< how long a RELIABLE write may block on a full history
};

/// The QoS for a topic.
TopicQos topicQos(TopicKind kind) noexcept;

}  // namespace hppm::dds
