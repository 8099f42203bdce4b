#include "hppm/ros2/endpoints.hpp"

#include <dds/dds.h>

#include "wire.hpp"

namespace hppm::ros2 {

using common::Status;
using common::StatusCode;

namespace {

// How long a RELIABLE write may block on a full history before it fails with Timeout.
constexpr dds_duration_t kMaxBlocking = DDS_SECS(1);

using dds::raw::error;

struct Qos {
  dds_qos_t* q = dds_create_qos();
  Qos() = default;
  ~Qos() { dds_delete_qos(q); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
};

// The DDS QoS of a ROS 2 endpoint, as rmw_cyclonedds's create_readwrite_qos() builds it
// from an rmw_qos_profile_t (rmw_node.cpp), plus XCDR1 pinned and the USER_DATA text.
void fillQos(const EndpointSpec& spec, bool writer, dds_qos_t* q) {
  const EndpointQos& e = spec.qos;
  if (e.depth <= 0) {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, e.depth);
  }
  dds_qset_reliability(q, e.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       kMaxBlocking);
  if (e.transient_local) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    // Cyclone keeps historical data by the durability service history: the same as the
    // endpoint's history, as rmw_cyclonedds does.
    dds_qset_durability_service(q, 0, e.depth <= 0 ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                                e.depth <= 0 ? DDS_LENGTH_UNLIMITED : e.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  }
  // rmw_cyclonedds disables autodispose; our types are keyless, so it changes nothing on the
  // wire, but keeps the two QoS sets alike.
  if (writer) dds_qset_writer_data_lifecycle(q, false);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  if (!spec.user_data.empty()) {
    dds_qset_userdata(q, spec.user_data.data(), spec.user_data.size());
  }
}

// Creates `spec`'s topic with M's type into `entities`.
template <typename M>
Status openTopic(const dds::Participant& participant, const EndpointSpec& spec,
                 dds::EndpointEntities& entities) {
  return entities.adoptTopic(
      dds_create_topic(participant.handle(), detail::WireTraits<M>::descriptor(),
                       spec.topic.c_str(), nullptr, nullptr),
      "dds_create_topic \"" + spec.topic + "\"");
}

}  // namespace

std::array<std::uint8_t, 16> participantGuid(const dds::Participant& participant) {
  return dds::raw::guid(participant.handle());
}

// ---- Reader -------------------------------------------------------------------------------

template <typename M>
common::Result<Reader<M>> Reader<M>::create(const dds::Participant& participant,
                                            const EndpointSpec& spec) {
  Reader r;
  Qos qos;
  fillQos(spec, false, qos.q);
  if (Status s = openTopic<M>(participant, spec, r.entities_); !s) return s;
  if (Status s = r.entities_.createReader(participant.handle(), qos.q); !s) return s;
  return r;
}

template <typename M>
std::vector<Received<M>> Reader<M>::take(std::size_t max_samples) {
  using W = typename detail::WireTraits<M>::Wire;
  std::vector<Received<M>> out;
  dds::raw::take(entities_.endpoint(), max_samples,
                 [&](const void* sample, const dds::raw::SampleInfo& info) {
                   if (!info.valid_data) return;  // instance-state notification: consumed
                   Received<M> rec;
                   detail::fromWire(*static_cast<const W*>(sample), rec.msg);
                   rec.publication_handle = info.publication_handle;
                   rec.source_timestamp_ns = info.source_timestamp_ns;
                   out.push_back(std::move(rec));
                 });
  return out;
}

template <typename M>
std::uint32_t Reader<M>::matchedWriters() const {
  return dds::raw::matchedWriters(entities_.endpoint());
}

template <typename M>
std::optional<std::string> Reader<M>::matchedWriterUserData(
    std::uint64_t publication_handle) const {
  auto ep = dds::raw::matchedWriterEndpoint(entities_.endpoint(), publication_handle);
  if (!ep) return std::nullopt;
  return std::string(ep->user_data.begin(), ep->user_data.end());
}

// ---- Writer -------------------------------------------------------------------------------

template <typename M>
common::Result<Writer<M>> Writer<M>::create(const dds::Participant& participant,
                                            const EndpointSpec& spec) {
  Writer w;
  Qos qos;
  fillQos(spec, true, qos.q);
  if (Status s = openTopic<M>(participant, spec, w.entities_); !s) return s;
  if (Status s = w.entities_.createWriter(participant.handle(), qos.q); !s) return s;
  return w;
}

template <typename M>
Status Writer<M>::write(const M& msg) {
  detail::WireHolder<typename detail::WireTraits<M>::Wire> wire;
  if (Status s = detail::toWire(msg, wire); !s) return s;
  return dds::raw::write(entities_.endpoint(), &wire.sample);
}

template <typename M>
std::uint32_t Writer<M>::matchedReaders() const {
  return dds::raw::matchedReaders(entities_.endpoint());
}

template <typename M>
std::vector<std::string> Writer<M>::matchedReaderUserData() const {
  std::vector<std::string> out;
  for (const auto& ep : dds::raw::matchedReaderEndpoints(entities_.endpoint())) {
    out.emplace_back(ep.user_data.begin(), ep.user_data.end());
  }
  return out;
}

template <typename M>
std::uint64_t Writer<M>::instanceHandle() const {
  dds_instance_handle_t ih = 0;
  if (dds_get_instance_handle(entities_.endpoint(), &ih) < 0) return 0;
  return ih;
}

// ---- explicit instantiations --------------------------------------------------------------

template class Reader<OccupancyGrid>;
template class Reader<PoseStamped>;
template class Reader<PoseWithCovarianceStamped>;
template class Reader<Path>;
template class Reader<GetPlanRequest>;
template class Reader<GetPlanResponse>;
template class Writer<OccupancyGrid>;
template class Writer<PoseStamped>;
template class Writer<PoseWithCovarianceStamped>;
template class Writer<Path>;
template class Writer<GetPlanRequest>;
template class Writer<GetPlanResponse>;

}  // namespace hppm::ros2
