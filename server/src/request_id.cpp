#include "hppm/server/request_id.hpp"

namespace hppm::server {

std::string clientIdHex(const ClientId& id) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * id.size());
  for (auto b : id) {
    out.push_back(kHex[b >> 4]);
    out.push_back(kHex[b & 0xf]);
  }
  return out;
}

std::string RequestId::toString() const {
  return clientIdHex(client) + ":" + std::to_string(seq);
}

std::size_t ClientIdHash::operator()(const ClientId& id) const noexcept {
  // FNV-1a over the bytes: ids are GUIDs, already well mixed; this only has to be cheap.
  std::uint64_t h = 1469598103934665603ull;
  for (auto b : id) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return static_cast<std::size_t>(h);
}

}  // namespace hppm::server
