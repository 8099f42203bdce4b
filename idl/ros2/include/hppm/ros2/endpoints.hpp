#pragma once
/// @file endpoints.hpp
/// Typed DDS readers and writers for ROS 2 topics and service frames (Cyclone DDS C API
/// behind RAII, like hppm::dds but with the topic name and QoS given per endpoint: ROS
/// topics are named by configuration, and their QoS is whatever the ROS side uses).
///
///   auto map = Reader<OccupancyGrid>::create(participant, {"rt/map", kMapQos});
///   for (auto& in : map.value().take()) use(in.msg);
///
/// Wire rules every endpoint follows (../shared/notes/cyclonedds.md, "ROS 2 wire
/// compatibility"; rmw_cyclonedds_cpp/src/rmw_node.cpp and serdata.cpp):
/// - the DDS type names are ROS's ("nav_msgs::msg::dds_::Path_"); the GetPlan request and
///   reply frames (header + payload) are registered under "nav_msgs::srv::dds_::
///   GetPlan_Request_" / "..._Response_";
/// - XCDR1 only (DATA_REPRESENTATION QoS), keyless, @final;
/// - no XTypes type information is sent (the types are generated with idlc -t), so Cyclone
///   matches endpoints by topic and type name only. Humble's rmw_cyclonedds provides no type
///   information at all; newer ones derive it from the ROS introspection data, for service
///   types without the 16-byte header (dyntype.cpp, create_req_dds_dynamic_type), so a type
///   information of our frames could never be assignable to theirs;
/// - KEEP_LAST / KEEP_ALL history, reliability and durability as in EndpointQos; a
///   TRANSIENT_LOCAL writer keeps `depth` samples for late joiners (the durability service
///   history rmw_cyclonedds sets too).
///
/// Thread-safety: as hppm::dds (any thread; take() from several threads splits samples).
/// Objects are move-only; destroying one deletes its DDS entities. Destroy them before the
/// participant. No function throws except on std::bad_alloc.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hppm/common/status.hpp"
#include "hppm/dds/entities.hpp"
#include "hppm/ros2/messages.hpp"

namespace hppm::ros2 {

using dds::Entity;

/// The QoS of one endpoint, in rmw_qos_profile_t terms (rmw_cyclonedds's
/// create_readwrite_qos maps these onto DDS one to one).
struct EndpointQos {
  bool reliable = true;          ///< RELIABLE, else BEST_EFFORT
  bool transient_local = false;  ///< TRANSIENT_LOCAL, else VOLATILE
  std::int32_t depth = 10;       ///< KEEP_LAST depth, >= 1; 0 = KEEP_ALL
};

/// What one endpoint is.
struct EndpointSpec {
  std::string topic;      ///< DDS topic name, e.g. "rt/map" (names.hpp)
  EndpointQos qos;        ///< its QoS
  std::string user_data;  ///< USER_DATA QoS text (service pairing); empty = none
};

/// One received sample.
template <typename M>
struct Received {
  M msg;
  /// Instance handle of the writer that wrote it (dds_sample_info_t::publication_handle).
  std::uint64_t publication_handle = 0;
  std::int64_t source_timestamp_ns = 0;  ///< the writer's clock at write time
};

/// A typed reader. M is one of OccupancyGrid, PoseStamped, PoseWithCovarianceStamped, Path,
/// GetPlanRequest, GetPlanResponse.
template <typename M>
class Reader {
 public:
  /// Creates the topic, the reader and a read condition.
  /// @return Internal naming the DDS call that failed (e.g. the topic exists with another
  /// type).
  static common::Result<Reader> create(const dds::Participant& participant,
                                       const EndpointSpec& spec);

  /// Takes up to `max_samples` samples and converts them (loans are returned before this
  /// returns). Instance-state notifications are consumed and not returned. Never blocks.
  std::vector<Received<M>> take(std::size_t max_samples = 16);

  /// Writers currently matched.
  std::uint32_t matchedWriters() const;
  /// The USER_DATA text of a matched writer, by publication handle; nullopt when no such
  /// writer is matched (any more); "" when it has none.
  std::optional<std::string> matchedWriterUserData(std::uint64_t publication_handle) const;

  Entity handle() const noexcept { return entities_.endpoint(); }
  /// Triggered while any sample is in the reader (attach to a dds::WaitSet).
  Entity readCondition() const noexcept { return entities_.readCondition(); }

 private:
  Reader() = default;
  dds::EndpointEntities entities_;
};

/// A typed writer. M as for Reader.
template <typename M>
class Writer {
 public:
  /// @return Internal naming the DDS call that failed.
  static common::Result<Writer> create(const dds::Participant& participant,
                                       const EndpointSpec& spec);

  /// Converts and writes. @return Ok; InvalidRequest when a string holds a NUL byte;
  /// Timeout when a RELIABLE write blocked longer than 1 s; Internal for other DDS errors.
  common::Status write(const M& msg);

  /// Readers currently matched.
  std::uint32_t matchedReaders() const;
  /// The USER_DATA texts of every matched reader ("" for a reader without).
  std::vector<std::string> matchedReaderUserData() const;
  /// This writer's instance handle: what rmw_cyclonedds puts into a request header's guid
  /// (`pubiid`) and what peers see as publication_handle.
  std::uint64_t instanceHandle() const;

  Entity handle() const noexcept { return entities_.endpoint(); }

 private:
  Writer() = default;
  dds::EndpointEntities entities_;
};

/// The participant's GUID (16 bytes), e.g. for makeServiceId().
std::array<std::uint8_t, 16> participantGuid(const dds::Participant& participant);

}  // namespace hppm::ros2
