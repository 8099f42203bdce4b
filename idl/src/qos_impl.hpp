#pragma once
// Private: builds Cyclone QoS objects from the TopicQos table (qos.hpp).

#include <dds/dds.h>

#include "hppm/dds/qos.hpp"

namespace hppm::dds::detail {

/// A dds_qos_t owned by value; deleted on scope exit.
struct QosPtr {
  dds_qos_t* qos = nullptr;
  QosPtr() : qos(dds_create_qos()) {}
  ~QosPtr() { dds_delete_qos(qos); }
  QosPtr(const QosPtr&) = delete;
  QosPtr& operator=(const QosPtr&) = delete;
};

/// Fills the reader QoS of a topic.
void fillReaderQos(TopicKind kind, dds_qos_t* qos);
/// Fills the writer QoS of a topic (adds liveliness and data lifecycle).
void fillWriterQos(TopicKind kind, dds_qos_t* qos);

}  // namespace hppm::dds::detail
