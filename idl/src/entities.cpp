#include "hppm/dds/entities.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

#include "hppm/dds/convert.hpp"
#include "qos_impl.hpp"

namespace hppm::dds {

using common::Status;
using common::StatusCode;

namespace {

Status ddsError(const char* what, dds_return_t rc) {
  return {StatusCode::Internal, std::string(what) + ": " + dds_strretcode(rc)};
}

// Per message type: its wire struct, descriptor, topic and whether it is client-addressed.
template <typename M>
struct Traits;

template <>
struct Traits<MapUploadMsg> {
  using Wire = hppm_idl_MapUpload;
  static const dds_topic_descriptor_t* desc() { return &hppm_idl_MapUpload_desc; }
  static constexpr TopicKind kKind = TopicKind::MapUpload;
  static constexpr bool kClientAddressed = false;
};
template <>
struct Traits<MapUploadAckMsg> {
  using Wire = hppm_idl_MapUploadAck;
  static const dds_topic_descriptor_t* desc() { return &hppm_idl_MapUploadAck_desc; }
  static constexpr TopicKind kKind = TopicKind::MapAck;
  static constexpr bool kClientAddressed = true;
};
template <>
struct Traits<MapEntryMsg> {
  using Wire = hppm_idl_MapEntry;
  static const dds_topic_descriptor_t* desc() { return &hppm_idl_MapEntry_desc; }
  static constexpr TopicKind kKind = TopicKind::MapRegistry;
  static constexpr bool kClientAddressed = false;
};
template <>
struct Traits<PlanRequestMsg> {
  using Wire = hppm_idl_PlanRequest;
  static const dds_topic_descriptor_t* desc() { return &hppm_idl_PlanRequest_desc; }
  static constexpr TopicKind kKind = TopicKind::PlanRequest;
  static constexpr bool kClientAddressed = false;
};
template <>
struct Traits<PlanReplyMsg> {
  using Wire = hppm_idl_PlanReply;
  static const dds_topic_descriptor_t* desc() { return &hppm_idl_PlanReply_desc; }
  static constexpr TopicKind kKind = TopicKind::PlanReply;
  static constexpr bool kClientAddressed = true;
};
template <>
struct Traits<ServerStatusMsg> {
  using Wire = hppm_idl_ServerStatus;
  static const dds_topic_descriptor_t* desc() { return &hppm_idl_ServerStatus_desc; }
  static constexpr TopicKind kKind = TopicKind::ServerStatus;
  static constexpr bool kClientAddressed = false;
};

// Content filter for client-addressed topics: client_id is the first member of both
// hppm_idl_PlanReply and hppm_idl_MapUploadAck. Runs on Cyclone's threads: must not throw.
template <typename W>
bool clientFilter(const void* sample, void* arg) noexcept {
  const auto* w = static_cast<const W*>(sample);
  const auto* id = static_cast<const ClientId*>(arg);
  return std::memcmp(w->client_id, id->data(), id->size()) == 0;
}

dds_entity_t createTopic(const Participant& p, TopicKind kind, const dds_topic_descriptor_t* desc) {
  const std::string name(topicName(kind));
  detail::QosPtr qos;
  detail::fillReaderQos(kind, qos.qos);
  return dds_create_topic(p.handle(), desc, name.c_str(), qos.qos, nullptr);
}

void deleteEntity(Entity& e) noexcept {
  if (e > 0) dds_delete(e);
  e = 0;
}

}  // namespace

// ---- Participant --------------------------------------------------------------------------

common::Result<Participant> Participant::create(std::uint32_t domain_id) {
  const dds_entity_t p = dds_create_participant(domain_id, nullptr, nullptr);
  if (p < 0) return ddsError("dds_create_participant", p);
  return Participant(p, domain_id);
}

Participant::Participant(Participant&& other) noexcept
    : handle_(std::exchange(other.handle_, 0)), domain_id_(other.domain_id_) {}

Participant& Participant::operator=(Participant&& other) noexcept {
  if (this != &other) {
    deleteEntity(handle_);
    handle_ = std::exchange(other.handle_, 0);
    domain_id_ = other.domain_id_;
  }
  return *this;
}

Participant::~Participant() {
  deleteEntity(handle_);
}

// ---- Reader -------------------------------------------------------------------------------

template <typename M>
common::Result<Reader<M>> Reader<M>::create(const Participant& participant, ReaderOptions options) {
  using T = Traits<M>;
  Reader r;
  r.limits_ = options.limits;
  r.instance_states_ = options.instance_states;
  r.topic_ = createTopic(participant, T::kKind, T::desc());
  if (r.topic_ < 0) return ddsError("dds_create_topic", r.topic_);
  if constexpr (T::kClientAddressed) {
    if (options.only_client) {
      r.filter_client_ = std::make_unique<ClientId>(*options.only_client);
      const dds_return_t rc = dds_set_topic_filter_and_arg(
          r.topic_, &clientFilter<typename T::Wire>, r.filter_client_.get());
      if (rc < 0) return ddsError("dds_set_topic_filter_and_arg", rc);
    }
  }
  detail::QosPtr qos;
  detail::fillReaderQos(T::kKind, qos.qos);
  r.reader_ = dds_create_reader(participant.handle(), r.topic_, qos.qos, nullptr);
  if (r.reader_ < 0) return ddsError("dds_create_reader", r.reader_);
  r.read_condition_ = dds_create_readcondition(r.reader_, DDS_ANY_STATE);
  if (r.read_condition_ < 0) return ddsError("dds_create_readcondition", r.read_condition_);
  return r;
}

template <typename M>
Reader<M>::Reader(Reader&& other) noexcept
    : topic_(std::exchange(other.topic_, 0)),
      reader_(std::exchange(other.reader_, 0)),
      read_condition_(std::exchange(other.read_condition_, 0)),
      limits_(other.limits_),
      instance_states_(other.instance_states_),
      filter_client_(std::move(other.filter_client_)) {}

template <typename M>
Reader<M>& Reader<M>::operator=(Reader&& other) noexcept {
  if (this != &other) {
    release();
    topic_ = std::exchange(other.topic_, 0);
    reader_ = std::exchange(other.reader_, 0);
    read_condition_ = std::exchange(other.read_condition_, 0);
    limits_ = other.limits_;
    instance_states_ = other.instance_states_;
    filter_client_ = std::move(other.filter_client_);
  }
  return *this;
}

template <typename M>
void Reader<M>::release() noexcept {
  // The reader deletes its read condition; the topic goes after its reader.
  read_condition_ = 0;
  deleteEntity(reader_);
  deleteEntity(topic_);
}

template <typename M>
Reader<M>::~Reader() {
  release();
}

template <typename M>
std::vector<Received<M>> Reader<M>::take(std::size_t max_samples) {
  using W = typename Traits<M>::Wire;
  std::vector<Received<M>> out;
  if (reader_ <= 0 || max_samples == 0) return out;
  constexpr std::size_t kBatch = 16;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  while (out.size() < max_samples) {
    const std::size_t want = std::min(kBatch, max_samples - out.size());
    samples[0] = nullptr;  // ask for a loan
    const dds_return_t n = dds_take(reader_, samples, infos, want, static_cast<uint32_t>(want));
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data && !instance_states_) continue;  // notification: consumed
      Received<M> rec;
      rec.status = fromWire(*static_cast<const W*>(samples[i]), limits_, rec.msg);
      rec.publication_handle = infos[i].publication_handle;
      rec.valid_data = infos[i].valid_data;
      rec.instance_alive = infos[i].instance_state == DDS_IST_ALIVE;
      out.push_back(std::move(rec));
    }
    dds_return_loan(reader_, samples, n);
    if (static_cast<std::size_t>(n) < want) break;
  }
  return out;
}

template <typename M>
std::optional<ClientId> Reader<M>::writerParticipant(std::uint64_t publication_handle) const {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, publication_handle);
  if (ep == nullptr) return std::nullopt;
  ClientId id{};
  static_assert(sizeof(ep->participant_key.v) == 16);
  std::memcpy(id.data(), ep->participant_key.v, id.size());
  dds_builtintopic_free_endpoint(ep);
  return id;
}

template <typename M>
std::vector<ClientId> Reader<M>::matchedWriterParticipants() const {
  std::vector<ClientId> out;
  dds_instance_handle_t handles[64];
  const dds_return_t n = dds_get_matched_publications(reader_, handles, 64);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 64); ++i) {
    if (auto p = writerParticipant(handles[i])) out.push_back(*p);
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
std::uint32_t Reader<M>::aliveWriters() const {
  dds_liveliness_changed_status_t st{};
  if (dds_get_liveliness_changed_status(reader_, &st) < 0) return 0;
  return st.alive_count;
}

// ---- Writer -------------------------------------------------------------------------------

template <typename M>
common::Result<Writer<M>> Writer<M>::create(const Participant& participant) {
  using T = Traits<M>;
  Writer w;
  w.topic_ = createTopic(participant, T::kKind, T::desc());
  if (w.topic_ < 0) return ddsError("dds_create_topic", w.topic_);
  detail::QosPtr qos;
  detail::fillWriterQos(T::kKind, qos.qos);
  w.writer_ = dds_create_writer(participant.handle(), w.topic_, qos.qos, nullptr);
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
  using T = Traits<M>;
  WireHolder<typename T::Wire> wire;
  if (Status s = toWire(msg, wire); !s) return s;
  dds_return_t rc = dds_write(writer_, &wire.sample);
  if (rc == DDS_RETCODE_TIMEOUT) {
    return {StatusCode::Timeout, "dds_write: blocked longer than max_blocking_time"};
  }
  if (rc < 0) return ddsError("dds_write", rc);
  if (topicQos(T::kKind).unregister_after_write) {
    // One instance per request/reply: drop it from the instance tables now. Data already
    // written stays in the writer history until acknowledged.
    rc = dds_unregister_instance(writer_, &wire.sample);
    if (rc < 0) return ddsError("dds_unregister_instance", rc);
  }
  return {};
}

template <typename M>
Status Writer<M>::dispose(const M& msg) {
  WireHolder<typename Traits<M>::Wire> wire;
  if (Status s = toWire(msg, wire); !s) return s;
  dds_return_t rc = dds_dispose(writer_, &wire.sample);
  if (rc < 0) return ddsError("dds_dispose", rc);
  rc = dds_unregister_instance(writer_, &wire.sample);
  if (rc < 0) return ddsError("dds_unregister_instance", rc);
  return {};
}

template <typename M>
ClientId Writer<M>::guid() const {
  dds_guid_t g{};
  ClientId id{};
  if (dds_get_guid(writer_, &g) == DDS_RETCODE_OK) {
    static_assert(sizeof(g.v) == 16);
    std::memcpy(id.data(), g.v, id.size());
  }
  return id;
}

template <typename M>
std::uint32_t Writer<M>::matchedReaders() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
  return st.current_count;
}

template <typename M>
std::vector<ClientId> Writer<M>::matchedReaderParticipants() const {
  std::vector<ClientId> out;
  dds_instance_handle_t handles[64];
  const dds_return_t n = dds_get_matched_subscriptions(writer_, handles, 64);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 64); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer_, handles[i]);
    if (ep == nullptr) continue;
    ClientId id{};
    std::memcpy(id.data(), ep->participant_key.v, id.size());
    dds_builtintopic_free_endpoint(ep);
    out.push_back(id);
  }
  return out;
}

// ---- GuardCondition / WaitSet ------------------------------------------------------------

common::Result<GuardCondition> GuardCondition::create(const Participant& participant) {
  const dds_entity_t g = dds_create_guardcondition(participant.handle());
  if (g < 0) return ddsError("dds_create_guardcondition", g);
  return GuardCondition(g);
}

GuardCondition::GuardCondition(GuardCondition&& other) noexcept
    : handle_(std::exchange(other.handle_, 0)) {}

GuardCondition& GuardCondition::operator=(GuardCondition&& other) noexcept {
  if (this != &other) {
    deleteEntity(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

GuardCondition::~GuardCondition() {
  deleteEntity(handle_);
}

void GuardCondition::trigger() noexcept {
  dds_set_guardcondition(handle_, true);
}

bool GuardCondition::reset() noexcept {
  bool was = false;
  dds_take_guardcondition(handle_, &was);
  return was;
}

common::Result<WaitSet> WaitSet::create(const Participant& participant) {
  const dds_entity_t ws = dds_create_waitset(participant.handle());
  if (ws < 0) return ddsError("dds_create_waitset", ws);
  return WaitSet(ws);
}

WaitSet::WaitSet(WaitSet&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}

WaitSet& WaitSet::operator=(WaitSet&& other) noexcept {
  if (this != &other) {
    deleteEntity(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

WaitSet::~WaitSet() {
  deleteEntity(handle_);
}

Status WaitSet::attach(Entity condition, std::intptr_t token) {
  const dds_return_t rc = dds_waitset_attach(handle_, condition, token);
  if (rc < 0) return ddsError("dds_waitset_attach", rc);
  return {};
}

Status WaitSet::detach(Entity condition) {
  const dds_return_t rc = dds_waitset_detach(handle_, condition);
  if (rc < 0) return ddsError("dds_waitset_detach", rc);
  return {};
}

std::vector<std::intptr_t> WaitSet::wait(std::chrono::nanoseconds timeout) {
  constexpr std::size_t kMax = 16;
  dds_attach_t xs[kMax];
  const dds_return_t n = dds_waitset_wait(handle_, xs, kMax, timeout.count());
  std::vector<std::intptr_t> out;
  for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < kMax; ++i) {
    out.push_back(static_cast<std::intptr_t>(xs[i]));
  }
  return out;
}

// ---- explicit instantiations --------------------------------------------------------------

template class Reader<MapUploadMsg>;
template class Reader<MapUploadAckMsg>;
template class Reader<MapEntryMsg>;
template class Reader<PlanRequestMsg>;
template class Reader<PlanReplyMsg>;
template class Reader<ServerStatusMsg>;
template class Writer<MapUploadMsg>;
template class Writer<MapUploadAckMsg>;
template class Writer<MapEntryMsg>;
template class Writer<PlanRequestMsg>;
template class Writer<PlanReplyMsg>;
template class Writer<ServerStatusMsg>;

}  // namespace hppm::dds
