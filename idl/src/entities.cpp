#include "hppm/dds/entities.hpp"

#include <dds/dds.h>

#include <cstring>
#include <string>

#include "hppm/dds/convert.hpp"
#include "qos_impl.hpp"

namespace hppm::dds {

using common::Status;
using common::StatusCode;

namespace {

using raw::error;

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

}  // namespace

// ---- Participant --------------------------------------------------------------------------

common::Result<Participant> Participant::create(std::uint32_t domain_id) {
  const dds_entity_t p = dds_create_participant(domain_id, nullptr, nullptr);
  if (p < 0) return error("dds_create_participant", p);
  return Participant(p, domain_id);
}

// ---- Reader -------------------------------------------------------------------------------

template <typename M>
common::Result<Reader<M>> Reader<M>::create(const Participant& participant, ReaderOptions options) {
  using T = Traits<M>;
  Reader r;
  r.limits_ = options.limits;
  r.instance_states_ = options.instance_states;
  if (Status s =
          r.entities_.adoptTopic(createTopic(participant, T::kKind, T::desc()), "dds_create_topic");
      !s) {
    return s;
  }
  if constexpr (T::kClientAddressed) {
    if (options.only_client) {
      auto only = std::make_shared<ClientId>(*options.only_client);
      r.entities_.keepWithTopic(only);
      const dds_return_t rc = dds_set_topic_filter_and_arg(
          r.entities_.topic(), &clientFilter<typename T::Wire>, only.get());
      if (rc < 0) return error("dds_set_topic_filter_and_arg", rc);
    }
  }
  detail::QosPtr qos;
  detail::fillReaderQos(T::kKind, qos.qos);
  if (Status s = r.entities_.createReader(participant.handle(), qos.qos); !s) return s;
  return r;
}

template <typename M>
std::vector<Received<M>> Reader<M>::take(std::size_t max_samples) {
  using W = typename Traits<M>::Wire;
  std::vector<Received<M>> out;
  raw::take(entities_.endpoint(), max_samples,
            [&](const void* sample, const raw::SampleInfo& info) {
              if (!info.valid_data && !instance_states_) return;  // notification: consumed
              Received<M> rec;
              rec.status = fromWire(*static_cast<const W*>(sample), limits_, rec.msg);
              rec.publication_handle = info.publication_handle;
              rec.valid_data = info.valid_data;
              rec.instance_alive = info.instance_alive;
              out.push_back(std::move(rec));
            });
  return out;
}

template <typename M>
std::optional<ClientId> Reader<M>::writerParticipant(std::uint64_t publication_handle) const {
  auto ep = raw::matchedWriterEndpoint(entities_.endpoint(), publication_handle);
  if (!ep) return std::nullopt;
  return ep->participant;
}

template <typename M>
std::vector<ClientId> Reader<M>::matchedWriterParticipants() const {
  std::vector<ClientId> out;
  for (const auto& ep : raw::matchedWriterEndpoints(entities_.endpoint()))
    out.push_back(ep.participant);
  return out;
}

template <typename M>
std::uint32_t Reader<M>::matchedWriters() const {
  return raw::matchedWriters(entities_.endpoint());
}

template <typename M>
std::uint32_t Reader<M>::aliveWriters() const {
  dds_liveliness_changed_status_t st{};
  if (dds_get_liveliness_changed_status(entities_.endpoint(), &st) < 0) return 0;
  return st.alive_count;
}

// ---- Writer -------------------------------------------------------------------------------

template <typename M>
common::Result<Writer<M>> Writer<M>::create(const Participant& participant) {
  using T = Traits<M>;
  Writer w;
  if (Status s =
          w.entities_.adoptTopic(createTopic(participant, T::kKind, T::desc()), "dds_create_topic");
      !s) {
    return s;
  }
  detail::QosPtr qos;
  detail::fillWriterQos(T::kKind, qos.qos);
  if (Status s = w.entities_.createWriter(participant.handle(), qos.qos); !s) return s;
  return w;
}

template <typename M>
Status Writer<M>::write(const M& msg) {
  using T = Traits<M>;
  WireHolder<typename T::Wire> wire;
  if (Status s = toWire(msg, wire); !s) return s;
  if (!topicQos(T::kKind).unregister_after_write) {
    return raw::write(entities_.endpoint(), &wire.sample);
  }
  // Request/reply topics (one instance per client): unregister right after the write, which
  // drops the instance's history index, so the KEEP_LAST writer never prunes an
  // unacknowledged sample (the next write starts a new index). Under the writer's mutex, so
  // that no other thread's write lands in between (qos.hpp). Data already written stays in
  // the writer history until acknowledged.
  std::lock_guard<std::mutex> lock(*write_mutex_);
  if (Status s = raw::write(entities_.endpoint(), &wire.sample); !s) return s;
  return raw::unregisterInstance(entities_.endpoint(), &wire.sample);
}

template <typename M>
Status Writer<M>::dispose(const M& msg) {
  WireHolder<typename Traits<M>::Wire> wire;
  if (Status s = toWire(msg, wire); !s) return s;
  if (Status s = raw::dispose(entities_.endpoint(), &wire.sample); !s) return s;
  return raw::unregisterInstance(entities_.endpoint(), &wire.sample);
}

template <typename M>
ClientId Writer<M>::guid() const {
  return raw::guid(entities_.endpoint());
}

template <typename M>
std::uint32_t Writer<M>::matchedReaders() const {
  return raw::matchedReaders(entities_.endpoint());
}

template <typename M>
std::vector<ClientId> Writer<M>::matchedReaderParticipants() const {
  std::vector<ClientId> out;
  for (const auto& ep : raw::matchedReaderEndpoints(entities_.endpoint()))
    out.push_back(ep.participant);
  return out;
}

// ---- GuardCondition / WaitSet ------------------------------------------------------------

common::Result<GuardCondition> GuardCondition::create(const Participant& participant) {
  const dds_entity_t g = dds_create_guardcondition(participant.handle());
  if (g < 0) return error("dds_create_guardcondition", g);
  return GuardCondition(g);
}

void GuardCondition::trigger() noexcept {
  dds_set_guardcondition(handle_.get(), true);
}

bool GuardCondition::reset() noexcept {
  bool was = false;
  dds_take_guardcondition(handle_.get(), &was);
  return was;
}

common::Result<WaitSet> WaitSet::create(const Participant& participant) {
  const dds_entity_t ws = dds_create_waitset(participant.handle());
  if (ws < 0) return error("dds_create_waitset", ws);
  return WaitSet(ws);
}

Status WaitSet::attach(Entity condition, std::intptr_t token) {
  const dds_return_t rc = dds_waitset_attach(handle_.get(), condition, token);
  if (rc < 0) return error("dds_waitset_attach", rc);
  return {};
}

Status WaitSet::detach(Entity condition) {
  const dds_return_t rc = dds_waitset_detach(handle_.get(), condition);
  if (rc < 0) return error("dds_waitset_detach", rc);
  return {};
}

std::vector<std::intptr_t> WaitSet::wait(std::chrono::nanoseconds timeout) {
  constexpr std::size_t kMax = 16;
  dds_attach_t xs[kMax];
  const dds_return_t n = dds_waitset_wait(handle_.get(), xs, kMax, timeout.count());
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
