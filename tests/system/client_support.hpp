#pragma once
/// @file client_support.hpp
/// What the client-driven system tests share: the sample maps and queries, the planner
/// options both sides use, the in-process reference (what `hppm plan --local` computes),
/// a client on a test's domain, and sizes from the environment. Header-only; link
/// hppm::client and hppm::common.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "eventually.hpp"
#include "hppm/client/client.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/planner.hpp"

namespace hppm::test {

/// The sample maps' folder, with a trailing slash.
inline const std::string kSampleMaps = std::string(HPPM_TEST_DATA_DIR) + "/maps/";

/// A size from the environment variable `name`, else `fallback`.
inline std::size_t envOr(const char* name, std::size_t fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? std::strtoull(v, nullptr, 10) : fallback;
}

/// The sample map `name` (e.g. "paper-200-s1"); a test failure and an empty map if it does
/// not load.
inline common::Map loadMap(const std::string& name) {
  auto m = common::loadMapFile(kSampleMaps + name + ".map.json");
  if (!m) {
    ADD_FAILURE() << m.status().toString();
    return {};
  }
  return m.value();
}

/// The sample queries of map `name`.
inline std::vector<common::Query> loadQueries(const std::string& name) {
  auto q = common::loadQueriesFile(kSampleMaps + name + ".queries.json");
  if (!q) {
    ADD_FAILURE() << q.status().toString();
    return {};
  }
  return q.value().queries;
}

/// The options both the servers and the local reference plan with.
inline common::PlannerOptions fixedOptions() {
  common::PlannerOptions o;
  o.deadline_ms = 20000.0;
  return o;
}

/// The in-process core on the same queries: what `hppm plan --local` computes.
inline std::vector<common::PlanResult> planLocally(const common::Map& map,
                                                   const std::vector<common::Query>& queries) {
  auto prepared = common::PreparedMap::build(map);
  EXPECT_TRUE(prepared.isOk()) << prepared.status().toString();
  std::vector<common::PlanResult> out;
  if (!prepared) return out;
  common::InlineExecutor inline_exec;
  for (const auto& q : queries) {
    const auto options = fixedOptions();
    const common::StopCondition stop(
        common::StopCondition::deadlineAfter(std::chrono::steady_clock::now(), options.deadline_ms),
        {});
    out.push_back(common::plan(*prepared.value(), {q.start, q.goal, options}, stop, inline_exec));
  }
  return out;
}

/// A client on `domain` (options `o` otherwise), with `timeout` as its default request
/// timeout. Aborts the test binary when the client cannot be created (no DDS).
inline client::Client makeClient(std::uint32_t domain, client::ClientOptions o = {},
                                 std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  o.domain_id = domain;
  o.default_timeout = timeout;
  auto c = client::Client::create(std::move(o));
  if (!c) {
    ADD_FAILURE() << c.status().toString();
    std::abort();
  }
  return std::move(c).value();
}

}  // namespace hppm::test
