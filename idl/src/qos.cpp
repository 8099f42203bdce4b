#include "hppm/dds/qos.hpp"

#include "qos_impl.hpp"

namespace hppm::dds {

std::string_view topicName(TopicKind kind) noexcept {
  switch (kind) {
    case TopicKind::MapUpload:
      return "hppm/map_upload";
    case TopicKind::MapRegistry:
      return "hppm/map_registry";
    case TopicKind::MapAck:
      return "hppm/map_ack";
    case TopicKind::PlanRequest:
      return "hppm/plan_request";
    case TopicKind::PlanReply:
      return "hppm/plan_reply";
    case TopicKind::ServerStatus:
      return "hppm/server_status";
  }
  return "hppm/unknown";
}

TopicQos topicQos(TopicKind kind) noexcept {
  TopicQos q;
  switch (kind) {
    case TopicKind::MapUpload:
      q.durability = Durability::TransientLocal;
      q.depth = 1;
      break;
    case TopicKind::MapRegistry:
      q.durability = Durability::TransientLocal;
      q.depth = 1;
      q.reader_depth = 64;
      q.liveliness_lease_ms = 1000;
      break;
    case TopicKind::MapAck:
      q.depth = 8;
      q.reader_keep_all = true;
      q.liveliness_lease_ms = 1000;
      q.unregister_after_write = true;
      break;
    case TopicKind::PlanRequest:
      q.keep_all = true;
      q.unregister_after_write = true;
      break;
    case TopicKind::PlanReply:
      q.depth = 8;
      q.reader_keep_all = true;
      q.liveliness_lease_ms = 1000;
      q.unregister_after_write = true;
      break;
    case TopicKind::ServerStatus:
      q.durability = Durability::TransientLocal;
      q.depth = 1;
      q.liveliness_lease_ms = 1000;
      break;
  }
  return q;
}

namespace detail {

namespace {
void fillCommon(const TopicQos& q, dds_qos_t* qos) {
  dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(q.max_blocking_ms));
  dds_qset_durability(qos, q.durability == Durability::TransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  if (q.keep_all) {
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  }
}
}  // namespace

void fillReaderQos(TopicKind kind, dds_qos_t* qos) {
  TopicQos q = topicQos(kind);
  if (q.reader_keep_all) q.keep_all = true;
  if (!q.keep_all && q.reader_depth > q.depth) q.depth = q.reader_depth;
  fillCommon(q, qos);
}

void fillWriterQos(TopicKind kind, dds_qos_t* qos) {
  const TopicQos q = topicQos(kind);
  fillCommon(q, qos);
  if (q.liveliness_lease_ms > 0) {
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(q.liveliness_lease_ms));
  }
  if (q.durability == Durability::TransientLocal) {
    // Late joiners get the last sample per instance (durability_service history).
    dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, q.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
}

}  // namespace detail
}  // namespace hppm::dds
