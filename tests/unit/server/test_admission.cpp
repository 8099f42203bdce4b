// admit(): every intake refusal and the job an accepted request becomes, without a server.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "hppm/server/admission.hpp"

namespace hppm::server {
namespace {

using common::StatusCode;
using Clock = std::chrono::steady_clock;

// A map with one circle of radius 0.1 at the centre of the unit square.
common::Map discMap(const std::string& name) {
  common::Map m;
  m.name = name;
  m.bounds = {{0, 0}, {1, 1}};
  m.circles = {{0.5, 0.5, 0.1}};
  return m;
}

struct Fixture {
  ServerConfig config;
  MapRegistry maps{2, 10, 1000};
  CorePlannerBackend core;
  Fixture() {
    config.planner.deadline_ms = 300.0;
    config.planner.max_steps = 123;
    config.planner.obstacle_repulsion = 0.25;
    config.planner.wall_repulsion = 0.5;
    config.planner.initial_step = 0.01;
    config.limits.max_deadline_ms = 1000.0;
    EXPECT_TRUE(maps.add(discMap("disc")));     // v1
    EXPECT_TRUE(maps.add(discMap("disc"), 7));  // v7, the newest
  }
};

ReceivedRequest request(const std::string& map_id, std::uint32_t version = 0) {
  ReceivedRequest r;
  r.id.client.fill(0x5a);
  r.id.seq = 42;
  r.map_id = map_id;
  r.map_version = version;
  r.request.start = {0.1, 0.1};
  r.request.goal = {0.9, 0.9};
  r.request.options.strategy = common::Strategy::Paper;
  r.received = Clock::time_point(std::chrono::seconds(1000));
  return r;
}

TEST(Admission, AcceptedJobCarriesTheRequestItsMapAndOneDeadline) {
  Fixture f;
  const ReceivedRequest in = request("disc");
  const common::Result<PlanJob> job = admit(in, f.config, f.maps, f.core);
  ASSERT_TRUE(job) << job.status().toString();
  const PlanJob& j = job.value();
  EXPECT_EQ(j.id, in.id);
  EXPECT_EQ(j.map_id, "disc");
  EXPECT_EQ(j.map_version, 7u);  // 0 asks for the newest
  ASSERT_NE(j.map, nullptr);
  EXPECT_EQ(j.map.get(), f.maps.find("disc", 7).value().map.get());
  EXPECT_EQ(j.request.start, in.request.start);
  EXPECT_EQ(j.request.goal, in.request.goal);
  EXPECT_EQ(j.request.options.strategy, common::Strategy::Paper);
  EXPECT_EQ(j.received, in.received);
  // The deadline counts from receipt, with the server's default budget.
  EXPECT_EQ(j.request.options.deadline_ms, 300.0);
  EXPECT_EQ(j.deadline, in.received + std::chrono::milliseconds(300));
  // An explicit older version held is planned on.
  const auto v1 = admit(request("disc", 1), f.config, f.maps, f.core);
  ASSERT_TRUE(v1);
  EXPECT_EQ(v1.value().map_version, 1u);
}

TEST(Admission, UnknownMapAndVersionMismatch) {
  Fixture f;
  const auto unknown = admit(request("nope"), f.config, f.maps, f.core);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.status().code(), StatusCode::UnknownMap);
  const auto version = admit(request("disc", 3), f.config, f.maps, f.core);
  ASSERT_FALSE(version);
  EXPECT_EQ(version.status().code(), StatusCode::MapVersionMismatch);
  EXPECT_NE(version.status().message().find("held: 1, 7"), std::string::npos)
      << version.status().message();
}

TEST(Admission, ServerDefaultsFillOnlyTheFieldsLeftZeroAndTheDeadlineIsCapped) {
  Fixture f;
  const common::PlannerOptions zero = completeOptions({}, f.config);
  EXPECT_EQ(zero.deadline_ms, 300.0);
  EXPECT_EQ(zero.max_steps, 123u);
  EXPECT_EQ(zero.obstacle_repulsion, 0.25);
  EXPECT_EQ(zero.wall_repulsion, 0.5);
  EXPECT_EQ(zero.initial_step, 0.01);

  common::PlannerOptions own;
  own.strategy = common::Strategy::Direct;
  own.deadline_ms = 50.0;
  own.max_steps = 9;
  own.obstacle_repulsion = 1.5;
  own.wall_repulsion = 2.5;
  own.initial_step = 0.2;
  const common::PlannerOptions kept = completeOptions(own, f.config);
  EXPECT_EQ(kept.strategy, common::Strategy::Direct);
  EXPECT_EQ(kept.deadline_ms, 50.0);
  EXPECT_EQ(kept.max_steps, 9u);
  EXPECT_EQ(kept.obstacle_repulsion, 1.5);
  EXPECT_EQ(kept.wall_repulsion, 2.5);
  EXPECT_EQ(kept.initial_step, 0.2);

  ReceivedRequest greedy = request("disc");
  greedy.request.options.deadline_ms = 1e9;
  const auto job = admit(greedy, f.config, f.maps, f.core);
  ASSERT_TRUE(job);
  EXPECT_EQ(job.value().request.options.deadline_ms, 1000.0);
  EXPECT_EQ(job.value().deadline, greedy.received + std::chrono::seconds(1));
}

TEST(Admission, RequestsTheMapRefusesAreRefusedWithTheirCode) {
  Fixture f;
  auto code = [&](ReceivedRequest r) { return admit(r, f.config, f.maps, f.core).status().code(); };
  ReceivedRequest start_in = request("disc");
  start_in.request.start = {0.52, 0.5};
  EXPECT_EQ(code(start_in), StatusCode::StartNotFree);
  ReceivedRequest goal_out = request("disc");
  goal_out.request.goal = {1.5, 0.5};
  EXPECT_EQ(code(goal_out), StatusCode::GoalNotFree);
  ReceivedRequest nan = request("disc");
  nan.request.start.x = std::nan("");
  EXPECT_EQ(code(nan), StatusCode::InvalidRequest);
  ReceivedRequest option = request("disc");
  option.request.options.initial_step = 0.7;
  const auto refused = admit(option, f.config, f.maps, f.core);
  EXPECT_EQ(refused.status().code(), StatusCode::InvalidOption);
  EXPECT_NE(refused.status().message().find("initial_step"), std::string::npos);
}

TEST(Admission, IdsTheBackendServesWithoutAMapSkipTheRegistryAndTheMapChecks) {
  Fixture f;
  FaultInjectingBackend faults(std::make_unique<CorePlannerBackend>());
  ReceivedRequest in = request("fault-timeout");
  in.request.start = {5.0, 5.0};  // outside any map: not checked without one
  const auto job = admit(in, f.config, f.maps, faults);
  ASSERT_TRUE(job) << job.status().toString();
  EXPECT_EQ(job.value().map, nullptr);
  EXPECT_EQ(job.value().map_version, 0u);
  EXPECT_EQ(job.value().map_id, "fault-timeout");
  EXPECT_EQ(job.value().request.options.max_steps, 123u);  // defaults still apply
  // Other ids still go through the registry.
  EXPECT_EQ(admit(request("nope"), f.config, f.maps, faults).status().code(),
            StatusCode::UnknownMap);
  EXPECT_TRUE(admit(request("disc"), f.config, f.maps, faults));
}

TEST(Admission, IsPure) {
  Fixture f;
  const ReceivedRequest in = request("disc");
  const auto a = admit(in, f.config, f.maps, f.core);
  const auto b = admit(in, f.config, f.maps, f.core);
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_EQ(a.value().deadline, b.value().deadline);
  EXPECT_EQ(a.value().map.get(), b.value().map.get());
  EXPECT_EQ(f.maps.size(), 1u);
  EXPECT_EQ(f.maps.find("disc").value().version, 7u);
}

}  // namespace
}  // namespace hppm::server
