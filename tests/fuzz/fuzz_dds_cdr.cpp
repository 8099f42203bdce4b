// libFuzzer harness: a DDS sample from raw CDR bytes through exactly what a received sample
// goes through: Cyclone's validation (dds_stream_normalize, as on receipt), deserialisation
// into the idlc type (dds_stream_read_sample), then hppm's wire conversion
// (hppm::dds::fromWire, idl/src/convert.cpp) with the default Limits. Byte 0 picks the topic
// type (bits 0-2), the byte order (bit 3) and XCDR1/XCDR2 (bit 4); the rest is the payload
// (after the 4-byte encapsulation header, which Cyclone strips). Properties: never a crash or
// leak; a sample fromWire accepts converts back (toWire) and, written by Cyclone, is accepted
// again.
//
// HPPM_FUZZ_WRITE_SEEDS=DIR: also writes one valid sample per type to DIR (the seed corpus in
// tests/fuzz/corpus/fuzz_dds_cdr was made so).
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "dds/ddsi/ddsi_cdrstream.h"
#include "fuzz_check.hpp"
#include "hppm/dds/convert.hpp"

namespace {

using namespace hppm;
using namespace hppm::dds;

// Cyclone's sertype for a descriptor, filled from the idlc topic descriptor as
// ddsi_sertype_default_init does (that function is not exported); only the fields the stream
// functions read are set.
struct SerType {
  ddsi_sertype_default st{};
  std::vector<ddsi_sertype_default_desc_key_t> keys;
  explicit SerType(const dds_topic_descriptor_t& d) {
    st.encoding_format = CDR_ENC_FORMAT_PLAIN;
    st.write_encoding_version = CDR_ENC_VERSION_1;
    st.type.size = d.m_size;
    st.type.align = d.m_align;
    st.type.flagset = d.m_flagset;
    for (std::uint32_t i = 0; i < d.m_nkeys; ++i)
      keys.push_back({d.m_keys[i].m_offset, d.m_keys[i].m_idx});
    st.type.keys.nkeys = d.m_nkeys;
    st.type.keys.keys = keys.data();
    st.type.ops.nops = d.m_nops;
    st.type.ops.ops = const_cast<std::uint32_t*>(d.m_ops);
  }
};

// The payload at the very end of readable memory, a PROT_NONE page right behind it: libddsc
// is not instrumented, so a read past the payload would go unseen by ASan; here it faults.
class GuardedBuffer {
 public:
  explicit GuardedBuffer(const std::vector<unsigned char>& bytes) {
    const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    span_ = ((bytes.size() + page - 1) / page + 1) * page;
    base_ = static_cast<unsigned char*>(
        ::mmap(nullptr, span_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    FUZZ_CHECK(base_ != MAP_FAILED);
    FUZZ_CHECK(::mprotect(base_ + span_ - page, page, PROT_NONE) == 0);
    data_ = base_ + span_ - page - bytes.size();
    std::memcpy(data_, bytes.data(), bytes.size());
  }
  ~GuardedBuffer() { ::munmap(base_, span_); }
  GuardedBuffer(const GuardedBuffer&) = delete;
  GuardedBuffer& operator=(const GuardedBuffer&) = delete;
  unsigned char* data() const { return data_; }

 private:
  unsigned char* base_ = nullptr;
  unsigned char* data_ = nullptr;
  std::size_t span_ = 0;
};

// Decodes `bytes` as a W; calls `use(sample)` when Cyclone accepts it. @return accepted.
template <typename W, typename F>
bool decode(const SerType& type, const std::vector<unsigned char>& bytes, bool bswap,
            std::uint32_t xcdr, F&& use) {
  std::uint32_t actual = 0;
  if (bytes.empty() || bytes.size() > (1u << 24)) return false;
  const GuardedBuffer payload(bytes);
  if (!dds_stream_normalize(payload.data(), static_cast<std::uint32_t>(bytes.size()), bswap, xcdr,
                            &type.st, false, &actual)) {
    return false;
  }
  dds_istream_t is;
  dds_istream_init(&is, actual, payload.data(), xcdr);
  // The sample with a guard band behind it: libddsc is not instrumented, so ASan cannot see
  // its writes; a write past the sample (e.g. a bounded string longer than its array) is
  // caught by the guard instead of corrupting memory silently.
  constexpr std::size_t kGuard = 256;
  std::vector<unsigned char> storage(sizeof(W) + kGuard, 0);
  std::memset(storage.data() + sizeof(W), 0xA5, kGuard);
  W& sample = *reinterpret_cast<W*>(storage.data());
  dds_stream_read_sample(&is, &sample, &type.st);
  dds_istream_fini(&is);
  for (std::size_t i = 0; i < kGuard; ++i) FUZZ_CHECK(storage[sizeof(W) + i] == 0xA5);
  use(sample);
  dds_stream_free_sample(&sample, type.st.type.ops.ops);
  return true;
}

// Serialises a wire sample as Cyclone writes it (native byte order).
template <typename W>
std::vector<unsigned char> encode(const SerType& type, const W& sample, std::uint32_t xcdr) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, xcdr);
  FUZZ_CHECK(dds_stream_write_sample(&os, &sample, &type.st));
  std::vector<unsigned char> out(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return out;
}

template <typename W, typename M>
void fuzzOne(const dds_topic_descriptor_t& desc, const std::uint8_t* data, std::size_t size,
             bool bswap, std::uint32_t xcdr) {
  static const SerType type(desc);
  const Limits limits;
  const std::vector<unsigned char> payload(data, data + size);
  decode<W>(type, payload, bswap, xcdr, [&](const W& sample) {
    M msg;
    if (!fromWire(sample, limits, msg)) return;
    WireHolder<W> holder;
    FUZZ_CHECK(toWire(msg, holder).isOk());
    const auto bytes = encode(type, holder.sample, xcdr);
    const bool again = decode<W>(type, bytes, false, xcdr, [&](const W& s2) {
      M msg2;
      FUZZ_CHECK(fromWire(s2, limits, msg2).isOk());
    });
    FUZZ_CHECK(again);
  });
}

template <typename W, typename M>
void writeSeed(const std::string& dir, const std::string& name, std::uint8_t selector,
               const dds_topic_descriptor_t& desc, const M& msg) {
  static const SerType type(desc);
  WireHolder<W> holder;
  FUZZ_CHECK(toWire(msg, holder).isOk());
  for (std::uint32_t xcdr : {CDR_ENC_VERSION_1, CDR_ENC_VERSION_2}) {
    const auto bytes = encode(type, holder.sample, xcdr);
    // The seed must get through the whole receive path, or it would seed nothing.
    const bool accepted = decode<W>(type, bytes, false, xcdr, [&](const W& sample) {
      M back;
      FUZZ_CHECK(fromWire(sample, Limits{}, back).isOk());
    });
    FUZZ_CHECK(accepted);
    std::ofstream out(dir + "/" + name + "-xcdr" + std::to_string(xcdr), std::ios::binary);
    const std::uint8_t head = selector | (xcdr == CDR_ENC_VERSION_2 ? 16 : 0);
    out.write(reinterpret_cast<const char*>(&head), 1);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }
}

void writeSeeds(const std::string& dir) {
  common::Map map;
  map.name = "seed/map-1";
  map.bounds = {{0.0, 0.0}, {10.0, 10.0}};
  map.robot_radius = 0.1;
  map.circles = {{2.0, 2.0, 1.0}, {7.0, 5.0, 0.5}};
  MapUploadMsg up;
  up.seq = 7;
  up.map = map;
  writeSeed<hppm_idl_MapUpload>(dir, "map_upload", 0, hppm_idl_MapUpload_desc, up);
  MapUploadAckMsg ack;
  ack.seq = 7;
  ack.map_id = map.name;
  ack.version = 3;
  ack.status = common::Status(common::StatusCode::InvalidMap, "circles[1].r: must be > 0");
  writeSeed<hppm_idl_MapUploadAck>(dir, "map_ack", 1, hppm_idl_MapUploadAck_desc, ack);
  MapEntryMsg entry;
  entry.version = 2;
  entry.map = map;
  writeSeed<hppm_idl_MapEntry>(dir, "map_entry", 2, hppm_idl_MapEntry_desc, entry);
  PlanRequestMsg req;
  req.seq = 9;
  req.map_id = map.name;
  req.request.start = {0.5, 0.5};
  req.request.goal = {9.5, 9.5};
  req.request.options.deadline_ms = 500;
  writeSeed<hppm_idl_PlanRequest>(dir, "plan_request", 3, hppm_idl_PlanRequest_desc, req);
  PlanReplyMsg reply;
  reply.seq = 9;
  reply.map_id = map.name;
  reply.map_version = 2;
  reply.result.status = common::StatusCode::Ok;
  reply.result.path = {{0.5, 0.5}, {5.0, 8.0}, {9.5, 9.5}};
  reply.result.length = 12.0;
  writeSeed<hppm_idl_PlanReply>(dir, "plan_reply", 4, hppm_idl_PlanReply_desc, reply);
  ServerStatusMsg st;
  st.server_id = "hppmd-seed";
  st.version = "0.1.0";
  st.workers = 2;
  st.queue_capacity = 64;
  writeSeed<hppm_idl_ServerStatus>(dir, "server_status", 5, hppm_idl_ServerStatus_desc, st);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("HPPM_FUZZ_WRITE_SEEDS")) writeSeeds(dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool bswap = (data[0] & 8) != 0;
  // XCDR2 only with HPPM_FUZZ_CDR_XCDR2=1: Debian's libddsc 0.10.2 reads past the end of
  // some XCDR2 PlanRequest payloads that dds_stream_normalize accepted (tests/fuzz/findings/);
  // a third-party bug the default runs must not keep rediscovering. hppm writes XCDR1.
  static const bool xcdr2 = std::getenv("HPPM_FUZZ_CDR_XCDR2") != nullptr;
  const std::uint32_t xcdr = xcdr2 && (data[0] & 16) != 0 ? CDR_ENC_VERSION_2 : CDR_ENC_VERSION_1;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] & 7) {
    case 0:
      fuzzOne<hppm_idl_MapUpload, MapUploadMsg>(hppm_idl_MapUpload_desc, p, n, bswap, xcdr);
      break;
    case 1:
      fuzzOne<hppm_idl_MapUploadAck, MapUploadAckMsg>(hppm_idl_MapUploadAck_desc, p, n, bswap,
                                                      xcdr);
      break;
    case 2:
      fuzzOne<hppm_idl_MapEntry, MapEntryMsg>(hppm_idl_MapEntry_desc, p, n, bswap, xcdr);
      break;
    case 3:
      fuzzOne<hppm_idl_PlanRequest, PlanRequestMsg>(hppm_idl_PlanRequest_desc, p, n, bswap, xcdr);
      break;
    case 4:
      fuzzOne<hppm_idl_PlanReply, PlanReplyMsg>(hppm_idl_PlanReply_desc, p, n, bswap, xcdr);
      break;
    case 5:
      fuzzOne<hppm_idl_ServerStatus, ServerStatusMsg>(hppm_idl_ServerStatus_desc, p, n, bswap,
                                                      xcdr);
      break;
    default:
      break;
  }
  return 0;
}
