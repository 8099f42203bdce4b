#include "hppm/dds/raw.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace hppm::dds {

using common::Status;
using common::StatusCode;

void OwnedEntity::reset() noexcept {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

Status EndpointEntities::adoptTopic(Entity topic, const std::string& what) {
  topic_ = OwnedEntity(topic);
  if (!topic_.valid()) return raw::error(what.c_str(), topic);
  return {};
}

Status EndpointEntities::createReader(Entity participant, const dds_qos* qos) {
  endpoint_ = OwnedEntity(dds_create_reader(participant, topic_.get(), qos, nullptr));
  if (!endpoint_.valid()) return raw::error("dds_create_reader", endpoint_.get());
  read_condition_ = OwnedEntity(dds_create_readcondition(endpoint_.get(), DDS_ANY_STATE));
  if (!read_condition_.valid())
    return raw::error("dds_create_readcondition", read_condition_.get());
  return {};
}

Status EndpointEntities::createWriter(Entity participant, const dds_qos* qos) {
  endpoint_ = OwnedEntity(dds_create_writer(participant, topic_.get(), qos, nullptr));
  if (!endpoint_.valid()) return raw::error("dds_create_writer", endpoint_.get());
  return {};
}

namespace raw {

Status error(const char* what, std::int32_t rc) {
  return {StatusCode::Internal, std::string(what) + ": " + dds_strretcode(rc)};
}

void take(Entity reader, std::size_t max_samples,
          const std::function<void(const void* sample, const SampleInfo& info)>& each) {
  if (reader <= 0) return;
  constexpr std::size_t kBatch = 16;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  std::size_t taken = 0;
  while (taken < max_samples) {
    const std::size_t want = std::min(kBatch, max_samples - taken);
    samples[0] = nullptr;  // ask for a loan
    const dds_return_t n = dds_take(reader, samples, infos, want, static_cast<uint32_t>(want));
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      SampleInfo info;
      info.valid_data = infos[i].valid_data;
      info.instance_alive = infos[i].instance_state == DDS_IST_ALIVE;
      info.publication_handle = infos[i].publication_handle;
      info.source_timestamp_ns = infos[i].source_timestamp;
      each(samples[i], info);
    }
    dds_return_loan(reader, samples, n);
    taken += static_cast<std::size_t>(n);
    if (static_cast<std::size_t>(n) < want) break;
  }
}

Status write(Entity writer, const void* sample) {
  const dds_return_t rc = dds_write(writer, sample);
  if (rc == DDS_RETCODE_TIMEOUT) {
    return {StatusCode::Timeout, "dds_write: blocked longer than max_blocking_time"};
  }
  if (rc < 0) return error("dds_write", rc);
  return {};
}

Status unregisterInstance(Entity writer, const void* sample) {
  const dds_return_t rc = dds_unregister_instance(writer, sample);
  if (rc < 0) return error("dds_unregister_instance", rc);
  return {};
}

Status dispose(Entity writer, const void* sample) {
  const dds_return_t rc = dds_dispose(writer, sample);
  if (rc < 0) return error("dds_dispose", rc);
  return {};
}

std::uint32_t matchedWriters(Entity reader) {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader, &st) < 0) return 0;
  return st.current_count;
}

std::uint32_t matchedReaders(Entity writer) {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer, &st) < 0) return 0;
  return st.current_count;
}

ClientId guid(Entity entity) {
  dds_guid_t g{};
  ClientId id{};
  if (dds_get_guid(entity, &g) == DDS_RETCODE_OK) {
    static_assert(sizeof(g.v) == sizeof(ClientId));
    std::memcpy(id.data(), g.v, id.size());
  }
  return id;
}

namespace {

// Copies what we use out of a discovery record and frees it (qos, names, the record).
MatchedEndpoint takeEndpoint(dds_builtintopic_endpoint_t* ep, std::uint64_t handle) {
  MatchedEndpoint out;
  out.handle = handle;
  static_assert(sizeof(ep->participant_key.v) == sizeof(ClientId));
  std::memcpy(out.participant.data(), ep->participant_key.v, out.participant.size());
  void* value = nullptr;
  std::size_t size = 0;
  if (ep->qos != nullptr && dds_qget_userdata(ep->qos, &value, &size) && value != nullptr) {
    const auto* bytes = static_cast<const std::uint8_t*>(value);
    out.user_data.assign(bytes, bytes + size);
    dds_free(value);
  }
  dds_builtintopic_free_endpoint(ep);
  return out;
}

template <typename List, typename Get>
std::vector<MatchedEndpoint> matched(Entity entity, List list, Get get) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = list(entity, handles.data(), handles.size());
    if (n < 0) return {};
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      break;
    }
    handles.resize(static_cast<std::size_t>(n) + 16);  // more matched since: ask again
  }
  std::vector<MatchedEndpoint> out;
  for (const auto h : handles) {
    dds_builtintopic_endpoint_t* ep = get(entity, h);
    if (ep == nullptr) continue;  // unmatched meanwhile
    out.push_back(takeEndpoint(ep, h));
  }
  return out;
}

}  // namespace

std::vector<MatchedEndpoint> matchedWriterEndpoints(Entity reader) {
  return matched(reader, dds_get_matched_publications, dds_get_matched_publication_data);
}

std::vector<MatchedEndpoint> matchedReaderEndpoints(Entity writer) {
  return matched(writer, dds_get_matched_subscriptions, dds_get_matched_subscription_data);
}

std::optional<MatchedEndpoint> matchedWriterEndpoint(Entity reader,
                                                     std::uint64_t publication_handle) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication_handle);
  if (ep == nullptr) return std::nullopt;
  return takeEndpoint(ep, publication_handle);
}

}  // namespace raw
}  // namespace hppm::dds
