#pragma once
/// @file cdr_builder.hpp
/// A hand-written XCDR1 little-endian encoder for the golden tests: it knows nothing of IDL
/// or Cyclone, only the CDR rules (OMG DDS-XTypes 1.3, 7.4.1 "PLAIN_CDR"), so the tests can
/// spell out each ROS 2 message field by field from its .msg definition:
/// - a 4-byte encapsulation header 00 01 00 00 (CDR_LE, options 0), then the body;
/// - every primitive aligned to its size (at most 8) counted from the start of the body;
/// - string: uint32 length including the terminating NUL, the bytes, the NUL;
/// - sequence: uint32 element count, then the elements; fixed arrays: the elements only;
/// - structs: their members in order, no padding of their own.
/// Multi-byte values are written byte by byte, least significant first.

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

namespace hppm::test {

class CdrBuilder {
 public:
  CdrBuilder() : bytes_{0x00, 0x01, 0x00, 0x00} {}

  CdrBuilder& i8(std::int8_t v) {
    bytes_.push_back(static_cast<std::uint8_t>(v));
    return *this;
  }
  CdrBuilder& u32(std::uint32_t v) { return le(v, 4); }
  CdrBuilder& i32(std::int32_t v) { return le(static_cast<std::uint32_t>(v), 4); }
  CdrBuilder& u64(std::uint64_t v) { return le(v, 8); }
  CdrBuilder& i64(std::int64_t v) { return le(static_cast<std::uint64_t>(v), 8); }
  CdrBuilder& f32(float v) { return le(std::bit_cast<std::uint32_t>(v), 4); }
  CdrBuilder& f64(double v) { return le(std::bit_cast<std::uint64_t>(v), 8); }
  CdrBuilder& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }

  /// Zero bytes up to a multiple of `n` of the body length (trailing padding).
  CdrBuilder& padBodyTo(std::size_t n) {
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
    return *this;
  }
  /// Sets the encapsulation options' low two bits: the count of trailing padding bytes
  /// (XTypes 1.3, 7.6.3.1.2), as Cyclone writes it.
  CdrBuilder& paddingInOptions(std::uint8_t count) {
    bytes_[3] = count;
    return *this;
  }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::size_t bodySize() const { return bytes_.size() - 4; }

 private:
  CdrBuilder& le(std::uint64_t v, std::size_t size) {
    while ((bytes_.size() - 4) % size != 0) bytes_.push_back(0);
    for (std::size_t i = 0; i < size; ++i)
      bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }

  std::vector<std::uint8_t> bytes_;
};

}  // namespace hppm::test
