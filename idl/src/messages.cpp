#include "hppm/dds/messages.hpp"

#include <random>

#include "hppm/dds/entities.hpp"

namespace hppm::dds {

std::string toHex(const ClientId& id) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(id.size() * 2);
  for (std::uint8_t b : id) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 0xF]);
  }
  return out;
}

std::size_t ClientIdHash::operator()(const ClientId& id) const noexcept {
  // FNV-1a over the 16 bytes: GUIDs share prefixes, so mix every byte.
  std::uint64_t h = 1469598103934665603ULL;
  for (std::uint8_t b : id) {
    h ^= b;
    h *= 1099511628211ULL;
  }
  return static_cast<std::size_t>(h);
}

ClientId randomId() {
  std::random_device rd;
  ClientId id{};
  for (std::size_t i = 0; i < id.size(); i += 4) {
    const unsigned v = rd();
    for (std::size_t k = 0; k < 4; ++k) id[i + k] = static_cast<std::uint8_t>(v >> (8 * k));
  }
  return id;
}

}  // namespace hppm::dds
