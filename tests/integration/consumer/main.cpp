// Uses the installed hppm::client: builds a map, validates it with hppm::common, creates a
// client and checks that connecting without a server reports Timeout. Exit 0 on success.
#include <chrono>
#include <cstdio>

#include "hppm/client/client.hpp"
#include "hppm/common/map.hpp"

int main() {
  hppm::common::Map map;
  map.name = "consumer";
  map.bounds = {{0.0, 0.0}, {1.0, 1.0}};
  map.circles = {{0.5, 0.5, 0.1}};
  if (!hppm::common::validateMap(map)) {
    std::puts("map validation failed");
    return 1;
  }
  hppm::client::ClientOptions options;
  options.domain_id = 199;  // no server runs here
  auto client = hppm::client::Client::create(options);
  if (!client) {
    std::printf("client: %s\n", client.status().toString().c_str());
    return 1;
  }
  const auto s = client.value().connect(std::chrono::milliseconds(200));
  std::printf("connect: %s\n", s.toString().c_str());
  return s.code() == hppm::common::StatusCode::Timeout ? 0 : 1;
}
