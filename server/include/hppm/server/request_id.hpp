#pragma once
/// @file request_id.hpp
/// The identity of one request on the wire: the client's 16-byte id plus its sequence
/// number. Printed on every log line about the request.

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace hppm::server {

/// A client's 16-byte id (the GUID of its request writer).
using ClientId = std::array<std::uint8_t, 16>;

/// Lower-case hex of the 16 bytes (32 characters).
std::string clientIdHex(const ClientId& id);

/// (client id, seq): unique per request of one client.
struct RequestId {
  ClientId client{};
  std::uint64_t seq = 0;

  friend bool operator==(const RequestId&, const RequestId&) = default;
  /// "<client hex>:<seq>", e.g. "0f1e...a9:17".
  std::string toString() const;
};

/// Hash of a ClientId (for unordered containers).
struct ClientIdHash {
  std::size_t operator()(const ClientId& id) const noexcept;
};

}  // namespace hppm::server
