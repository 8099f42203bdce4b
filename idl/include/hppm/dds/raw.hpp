#pragma once
/// @file raw.hpp
/// The untyped Cyclone DDS operations every typed endpoint shares: hppm's own readers and
/// writers (entities.hpp) and the ROS 2 ones (hppm/ros2/endpoints.hpp). Each typed class
/// adds only its wire conversion and QoS. Like entities.hpp, this header does not include
/// dds/dds.h.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hppm/common/status.hpp"
#include "hppm/dds/messages.hpp"

struct dds_qos;  // dds_qos_t of dds/dds.h

namespace hppm::dds {

/// A DDS entity handle (dds_entity_t).
using Entity = std::int32_t;

/// Owns one DDS entity: deletes it (dds_delete, which deletes its children too) when
/// destroyed or reset. Move-only. Members of a class are destroyed in reverse order, so
/// declare a topic before its reader and a reader before its read condition.
class OwnedEntity {
 public:
  OwnedEntity() = default;
  explicit OwnedEntity(Entity handle) noexcept : handle_(handle) {}
  OwnedEntity(OwnedEntity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  OwnedEntity& operator=(OwnedEntity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  OwnedEntity(const OwnedEntity&) = delete;
  OwnedEntity& operator=(const OwnedEntity&) = delete;
  ~OwnedEntity() { reset(); }

  /// Deletes the entity (if any) and holds none.
  void reset() noexcept;
  Entity get() const noexcept { return handle_; }
  /// Whether a create call succeeded (a negative handle is a DDS error code).
  bool valid() const noexcept { return handle_ > 0; }

 private:
  Entity handle_ = 0;
};

/// The entities of one typed reader or writer, deleted child first: the read condition (readers
/// only), the reader or writer, its topic, and last what the topic's callbacks point to (a
/// content filter's argument, called on Cyclone's receive thread). A move assignment deletes
/// the old entities in that order before taking the other's, so the typed endpoint classes
/// hold one of these and keep the default move operations.
class EndpointEntities {
 public:
  EndpointEntities() = default;
  EndpointEntities(EndpointEntities&&) noexcept = default;
  EndpointEntities& operator=(EndpointEntities&& other) noexcept {
    if (this != &other) {
      reset();
      topic_context_ = std::move(other.topic_context_);
      topic_ = std::move(other.topic_);
      endpoint_ = std::move(other.endpoint_);
      read_condition_ = std::move(other.read_condition_);
    }
    return *this;
  }
  ~EndpointEntities() = default;  // members are destroyed in the order reset() uses

  /// Deletes everything, child first.
  void reset() noexcept {
    read_condition_.reset();
    endpoint_.reset();
    topic_.reset();
    topic_context_.reset();
  }

  /// Takes `topic` (what a dds_create_topic call returned). @return Internal naming `what`
  /// when it is an error code.
  common::Status adoptTopic(Entity topic, const std::string& what);
  /// Keeps `context` alive until after the topic is deleted (set it before giving the topic
  /// a callback that points to it).
  void keepWithTopic(std::shared_ptr<const void> context) { topic_context_ = std::move(context); }
  /// Creates the reader on the adopted topic and a read condition on any sample state.
  common::Status createReader(Entity participant, const dds_qos* qos);
  /// Creates the writer on the adopted topic.
  common::Status createWriter(Entity participant, const dds_qos* qos);

  Entity topic() const noexcept { return topic_.get(); }
  /// The reader or writer.
  Entity endpoint() const noexcept { return endpoint_.get(); }
  Entity readCondition() const noexcept { return read_condition_.get(); }

 private:
  std::shared_ptr<const void> topic_context_;  // destroyed last
  OwnedEntity topic_;
  OwnedEntity endpoint_;
  OwnedEntity read_condition_;  // destroyed first
};

namespace raw {

/// Internal, naming the DDS call and its return code's text.
common::Status error(const char* what, std::int32_t rc);

/// What dds_sample_info_t says of one taken sample.
struct SampleInfo {
  bool valid_data = true;      ///< false: an instance-state notification (key only)
  bool instance_alive = true;  ///< the instance has a live writer
  std::uint64_t publication_handle = 0;
  std::int64_t source_timestamp_ns = 0;
};

/// Takes up to `max_samples` samples (loaned in batches, each loan returned before the next
/// batch) and calls `each` for every one, notifications included. Never blocks.
void take(Entity reader, std::size_t max_samples,
          const std::function<void(const void* sample, const SampleInfo& info)>& each);

/// dds_write. @return Timeout when it blocked longer than the QoS's max_blocking_time,
/// Internal for other DDS errors.
common::Status write(Entity writer, const void* sample);
/// dds_unregister_instance / dds_dispose of the instance `sample`'s key names.
common::Status unregisterInstance(Entity writer, const void* sample);
common::Status dispose(Entity writer, const void* sample);

/// Subscription- / publication-matched current counts (0 on error).
std::uint32_t matchedWriters(Entity reader);
std::uint32_t matchedReaders(Entity writer);

/// The GUID (16 bytes) of an entity; zeros on error.
ClientId guid(Entity entity);

/// What discovery says of one matched remote endpoint.
struct MatchedEndpoint {
  std::uint64_t handle = 0;  ///< its instance handle (a reader's publication_handle)
  ClientId participant{};    ///< the GUID of the participant that holds it
  std::vector<std::uint8_t> user_data;
};
/// The matched writers of `reader` / readers of `writer`.
std::vector<MatchedEndpoint> matchedWriterEndpoints(Entity reader);
std::vector<MatchedEndpoint> matchedReaderEndpoints(Entity writer);
/// One matched writer of `reader` by its publication handle; nullopt when not matched.
std::optional<MatchedEndpoint> matchedWriterEndpoint(Entity reader,
                                                     std::uint64_t publication_handle);

}  // namespace raw
}  // namespace hppm::dds
