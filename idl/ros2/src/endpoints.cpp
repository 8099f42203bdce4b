#include "hppm/ros2/endpoints.hpp"

#include <dds/dds.h>

#include <cstring>
#include <utility>

#include "wire.hpp"

namespace hppm::ros2 {

using common::Status;
using common::StatusCode;

namespace {

// How long a RELIABLE write may block on a full history before it fails with Timeout.
constexpr dds_duration_t kMaxBlocking = DDS_SECS(1);

Status ddsError(const char* what, dds_return_t rc) {
  return {StatusCode::Internal, std::string(what) + ": " + dds_strretcode(rc)};
}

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

std::string userDataOf(const dds_qos_t* qos) {
  void* value = nullptr;
  std::size_t size = 0;
  if (!qos || !dds_qget_userdata(qos, &value, &size) || !value) return {};
  std::string s(static_cast<const char*>(value), size);
  dds_free(value);
  return s;
}

void freeEndpoint(dds_builtintopic_endpoint_t* ep) {
  if (!ep) return;
  dds_delete_qos(ep->qos);
  dds_free(ep->topic_name);
  dds_free(ep->type_name);
  dds_free(ep);
}

void deleteEntity(Entity& e) noexcept {
  if (e > 0) dds_delete(e);
  e = 0;
}

}  // namespace

std::array<std::uint8_t, 16> participantGuid(const dds::Participant& participant) {
  std::array<std::uint8_t, 16> out{};
  dds_guid_t g{};
  if (dds_get_guid(participant.handle(), &g) == DDS_RETCODE_OK) {
    static_assert(sizeof(g.v) == 16);
    std::memcpy(out.data(), g.v, out.size());
  }
  return out;
}

// ---- Reader -------------------------------------------------------------------------------

template <typename M>
common::Result<Reader<M>> Reader<M>::create(const dds::Participant& participant,
                                            const EndpointSpec& spec) {
  Reader r;
  Qos qos;
  fillQos(spec, false, qos.q);
  r.topic_ = dds_create_topic(participant.handle(), detail::WireTraits<M>::descriptor(),
                              spec.topic.c_str(), nullptr, nullptr);
  if (r.topic_ < 0) return ddsError(("dds_create_topic \"" + spec.topic + "\"").c_str(), r.topic_);
  r.reader_ = dds_create_reader(participant.handle(), r.topic_, qos.q, nullptr);
  if (r.reader_ < 0) return ddsError("dds_create_reader", r.reader_);
  r.read_condition_ = dds_create_readcondition(r.reader_, DDS_ANY_STATE);
  if (r.read_condition_ < 0) return ddsError("dds_create_readcondition", r.read_condition_);
  return r;
}

template <typename M>
Reader<M>::Reader(Reader&& other) noexcept
    : topic_(std::exchange(other.topic_, 0)),
      reader_(std::exchange(other.reader_, 0)),
      read_condition_(std::exchange(other.read_condition_, 0)) {}

template <typename M>
Reader<M>& Reader<M>::operator=(Reader&& other) noexcept {
  if (this != &other) {
    release();
    topic_ = std::exchange(other.topic_, 0);
    reader_ = std::exchange(other.reader_, 0);
    read_condition_ = std::exchange(other.read_condition_, 0);
  }
  return *this;
}

template <typename M>
void Reader<M>::release() noexcept {
  read_condition_ = 0;  // deleted with its reader
  deleteEntity(reader_);
  deleteEntity(topic_);
}

template <typename M>
Reader<M>::~Reader() {
  release();
}

template <typename M>
std::vector<Received<M>> Reader<M>::take(std::size_t max_samples) {
  using W = typename detail::WireTraits<M>::Wire;
  std::vector<Received<M>> out;
  if (reader_ <= 0 || max_samples == 0) return out;
  constexpr std::size_t kBatch = 8;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  while (out.size() < max_samples) {
    const std::size_t want = std::min(kBatch, max_samples - out.size());
    samples[0] = nullptr;  // loan
    const dds_return_t n = dds_take(reader_, samples, infos, want, static_cast<uint32_t>(want));
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      Received<M> rec;
      detail::fromWire(*static_cast<const W*>(samples[i]), rec.msg);
      rec.publication_handle = infos[i].publication_handle;
      rec.source_timestamp_ns = infos[i].source_timestamp;
      out.push_back(std::move(rec));
    }
    dds_return_loan(reader_, samples, n);
    if (static_cast<std::size_t>(n) < want) break;
  }
  return out;
}

template <typename M>
std::uint32_t Reader<M>::matchedWriters() const {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader_, &st) < 0) return 0;
  return st.current_count;
}

template <typename M>
std::optional<std::string> Reader<M>::matchedWriterUserData(
    std::uint64_t publication_handle) const {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, publication_handle);
  if (!ep) return std::nullopt;
  std::string s = userDataOf(ep->qos);
  freeEndpoint(ep);
  return s;
}

// ---- Writer -------------------------------------------------------------------------------

template <typename M>
common::Result<Writer<M>> Writer<M>::create(const dds::Participant& participant,
                                            const EndpointSpec& spec) {
  Writer w;
  Qos qos;
  fillQos(spec, true, qos.q);
  w.topic_ = dds_create_topic(participant.handle(), detail::WireTraits<M>::descriptor(),
                              spec.topic.c_str(), nullptr, nullptr);
  if (w.topic_ < 0) return ddsError(("dds_create_topic \"" + spec.topic + "\"").c_str(), w.topic_);
  w.writer_ = dds_create_writer(participant.handle(), w.topic_, qos.q, nullptr);
  if (w.writer_ < 0) return ddsError("dds_create_writer", w.writer_);
  return w;
}

template <typename M>
Writer<M>::Writer(Writer&& other) noexcept
    : topic_(std::exchange(other.topic_, 0)), writer_(std::exchange(other.writer_, 0)) {}

template <typename M>
Writer<M>& Writer<M>::operator=(Writer&& other) noexcept {
  if (this != &other) {
    release();
    topic_ = std::exchange(other.topic_, 0);
    writer_ = std::exchange(other.writer_, 0);
  }
  return *this;
}

template <typename M>
void Writer<M>::release() noexcept {
  deleteEntity(writer_);
  deleteEntity(topic_);
}

template <typename M>
Writer<M>::~Writer() {
  release();
}

template <typename M>
Status Writer<M>::write(const M& msg) {
  detail::WireHolder<typename detail::WireTraits<M>::Wire> wire;
  if (Status s = detail::toWire(msg, wire); !s) return s;
  const dds_return_t rc = dds_write(writer_, &wire.sample);
  if (rc == DDS_RETCODE_TIMEOUT) {
    return {StatusCode::Timeout, "dds_write: blocked longer than max_blocking_time"};
  }
  if (rc < 0) return ddsError("dds_write", rc);
  return {};
}

template <typename M>
std::uint32_t Writer<M>::matchedReaders() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
  return st.current_count;
}

template <typename M>
std::vector<std::string> Writer<M>::matchedReaderUserData() const {
  std::vector<std::string> out;
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = dds_get_matched_subscriptions(writer_, handles.data(), handles.size());
    if (n < 0) return out;
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      break;
    }
    handles.resize(static_cast<std::size_t>(n) + 16);  // more matched since: ask again
  }
  for (const auto h : handles) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer_, h);
    if (!ep) continue;  // unmatched meanwhile
    out.push_back(userDataOf(ep->qos));
    freeEndpoint(ep);
  }
  return out;
}

template <typename M>
std::uint64_t Writer<M>::instanceHandle() const {
  dds_instance_handle_t ih = 0;
  if (dds_get_instance_handle(writer_, &ih) < 0) return 0;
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
