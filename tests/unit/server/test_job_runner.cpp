#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hppm/common/path_validator.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/server/job_runner.hpp"
#include "hppm/server/rate_limiter.hpp"
#include "test_backends.hpp"

namespace hppm::server {
namespace {

using common::PlanResult;
using common::StatusCode;
using testing::ScriptedBackend;

PlanJob job(const std::string& map_id = "m") {
  PlanJob j;
  j.id.client.fill(0xab);
  j.id.seq = 77;
  j.map_id = map_id;
  j.request.start = {0.1, 0.2};
  j.request.goal = {0.9, 0.8};
  return j;
}

PlanResult okResult(const PlanJob& j, common::Polyline path) {
  PlanResult r;
  r.status = StatusCode::Ok;
  r.path = std::move(path);
  r.length = common::polylineLength(r.path);
  (void)j;
  return r;
}

TEST(CheckOutput, AcceptsAValidOkResultAndAnyKnownFailure) {
  const auto j = job();
  EXPECT_TRUE(
      checkOutput(okResult(j, {j.request.start, {0.5, 0.5}, j.request.goal}), j.request, 10));
  PlanResult failed;
  failed.status = StatusCode::NoPath;
  EXPECT_TRUE(checkOutput(failed, j.request, 10));
}

TEST(CheckOutput, RejectsBrokenOkResults) {
  const auto j = job();
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  auto code = [&](const PlanResult& r, std::uint32_t max = 10) {
    return checkOutput(r, j.request, max).code();
  };
  EXPECT_EQ(code(okResult(j, {j.request.start})), StatusCode::InvalidPath);
  EXPECT_EQ(code(okResult(j, {{0, 0}, j.request.goal})), StatusCode::InvalidPath);
  EXPECT_EQ(code(okResult(j, {j.request.start, {0, 0}})), StatusCode::InvalidPath);
  auto with_nan = okResult(j, {j.request.start, {nan, 0.5}, j.request.goal});
  with_nan.length = 1.0;
  EXPECT_EQ(code(with_nan), StatusCode::InvalidPath);
  auto wrong_length = okResult(j, {j.request.start, j.request.goal});
  wrong_length.length *= 1.5;
  EXPECT_EQ(code(wrong_length), StatusCode::InvalidPath);
  auto inf_length = okResult(j, {j.request.start, j.request.goal});
  inf_length.length = std::numeric_limits<double>::infinity();
  EXPECT_EQ(code(inf_length), StatusCode::InvalidPath);
  EXPECT_EQ(code(okResult(j, {j.request.start, {0.5, 0.5}, j.request.goal}), 2),
            StatusCode::RequestTooLarge);
  PlanResult unknown;
  unknown.status = static_cast<StatusCode>(555);
  EXPECT_EQ(code(unknown), StatusCode::Internal);
}

struct LogCapture {
  std::ostringstream out;
  std::shared_ptr<spdlog::logger> logger = std::make_shared<spdlog::logger>(
      "capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  RateLimitedLog errors{logger, 1000.0, 1000.0};
};

TEST(RunJob, CatchAllMapsExceptionsToInternalWithTheRequestIdLogged) {
  LogCapture log;
  common::InlineExecutor exec;
  ScriptedBackend throws([](const PlanJob&, const common::StopCondition&) -> PlanResult {
    throw std::runtime_error("boom");
  });
  const auto j = job();
  auto r = runJob(throws, j, {}, exec, 100, &log.errors);
  EXPECT_EQ(r.status, StatusCode::Internal);
  EXPECT_NE(r.message.find("boom"), std::string::npos);
  EXPECT_TRUE(r.path.empty());
  EXPECT_NE(log.out.str().find(j.id.toString()), std::string::npos) << log.out.str();

  ScriptedBackend throws_int(
      [](const PlanJob&, const common::StopCondition&) -> PlanResult { throw 7; });
  EXPECT_EQ(runJob(throws_int, j, {}, exec, 100, nullptr).status, StatusCode::Internal);

  ScriptedBackend throws_alloc(
      [](const PlanJob&, const common::StopCondition&) -> PlanResult { throw std::bad_alloc(); });
  EXPECT_EQ(runJob(throws_alloc, j, {}, exec, 100, nullptr).status, StatusCode::Internal);
}

TEST(RunJob, OutputCheckReplacesABadResult) {
  LogCapture log;
  common::InlineExecutor exec;
  const auto j = job();
  ScriptedBackend bad([](const PlanJob& jb, const common::StopCondition&) {
    PlanResult wrong;
    wrong.status = StatusCode::Ok;
    wrong.path = {{0, 0}, jb.request.goal};  // wrong start
    wrong.length = common::polylineLength(wrong.path);
    return wrong;
  });
  auto r = runJob(bad, j, {}, exec, 100, &log.errors);
  EXPECT_EQ(r.status, StatusCode::InvalidPath);
  EXPECT_TRUE(r.path.empty());
  EXPECT_NE(log.out.str().find("output check failed"), std::string::npos);
  // A failure that carries a path is sent without it.
  ScriptedBackend failing_with_path([](const PlanJob& jb, const common::StopCondition&) {
    PlanResult step_limit;
    step_limit.status = StatusCode::StepLimit;
    step_limit.path = {jb.request.start, jb.request.goal};
    step_limit.length = 1.0;
    return step_limit;
  });
  auto f = runJob(failing_with_path, j, {}, exec, 100, nullptr);
  EXPECT_EQ(f.status, StatusCode::StepLimit);
  EXPECT_TRUE(f.path.empty());
  EXPECT_EQ(f.length, 0.0);
}

TEST(FaultBackend, ParsesEveryStatusByNumberAndName) {
  for (auto code : common::kAllStatusCodes) {
    StatusCode by_number{}, by_name{};
    EXPECT_TRUE(parseStatusCode(std::to_string(static_cast<unsigned>(code)), by_number));
    EXPECT_EQ(by_number, code);
    EXPECT_TRUE(parseStatusCode(common::statusName(code), by_name));
    EXPECT_EQ(by_name, code);
  }
  StatusCode c{};
  EXPECT_FALSE(parseStatusCode("555", c));
  EXPECT_FALSE(parseStatusCode("", c));
  EXPECT_FALSE(parseStatusCode("12x", c));
}

TEST(FaultBackend, InjectsEveryCodeAndDelegatesOtherIds) {
  int delegated = 0;
  FaultInjectingBackend fb(
      std::make_unique<ScriptedBackend>([&](const PlanJob&, const common::StopCondition&) {
        ++delegated;
        PlanResult r;
        r.status = StatusCode::NoPath;
        return r;
      }));
  common::InlineExecutor exec;
  EXPECT_TRUE(fb.servesWithoutMap("fault-200"));
  EXPECT_FALSE(fb.servesWithoutMap("paper-200"));
  for (auto code : common::kAllStatusCodes) {
    const auto j = job("fault-" + std::to_string(static_cast<unsigned>(code)));
    const auto r = runJob(fb, j, {}, exec, 1000, nullptr);
    EXPECT_EQ(r.status, code) << j.map_id << ": " << r.message;
    if (code == StatusCode::Ok) {
      EXPECT_EQ(r.path, (common::Polyline{j.request.start, j.request.goal}));
    }
  }
  EXPECT_EQ(runJob(fb, job("fault-throw"), {}, exec, 1000, nullptr).status, StatusCode::Internal);
  EXPECT_EQ(runJob(fb, job("fault-bad-path"), {}, exec, 1000, nullptr).status,
            StatusCode::InvalidPath);
  EXPECT_EQ(runJob(fb, job("fault-huge-path"), {}, exec, 1000, nullptr).status,
            StatusCode::RequestTooLarge);
  EXPECT_EQ(runJob(fb, job("fault-what"), {}, exec, 1000, nullptr).status,
            StatusCode::InvalidRequest);
  EXPECT_EQ(runJob(fb, job("fault-sleep-x"), {}, exec, 1000, nullptr).status,
            StatusCode::InvalidRequest);
  // The sleep fault polls the stop condition.
  common::CancelToken token;
  token.cancel();
  const common::StopCondition cancelled(common::StopCondition::Clock::now() + std::chrono::hours(1),
                                        token);
  EXPECT_EQ(runJob(fb, job("fault-sleep-60000"), cancelled, exec, 1000, nullptr).status,
            StatusCode::Cancelled);
  const auto expired = common::StopCondition::after(std::chrono::nanoseconds(0));
  EXPECT_EQ(runJob(fb, job("fault-sleep-60000"), expired, exec, 1000, nullptr).status,
            StatusCode::Timeout);
  EXPECT_EQ(runJob(fb, job("fault-sleep-1"), {}, exec, 1000, nullptr).status, StatusCode::Ok);

  EXPECT_EQ(runJob(fb, job("some-map"), {}, exec, 1000, nullptr).status, StatusCode::NoPath);
  EXPECT_EQ(delegated, 1);
}

TEST(CheckOutput, LeavesCollisionsToTheBackend) {
  // The output check is about form; plan() (the core backend) runs the one collision check.
  common::Map m;
  m.name = "wall";
  m.bounds = {{0, 0}, {1, 1}};
  m.circles = {{0.5, 0.5, 0.2}};
  auto prepared = common::PreparedMap::build(m);
  ASSERT_TRUE(prepared) << prepared.status().toString();
  PlanJob j = job("wall");
  j.map = prepared.value();
  const auto straight = okResult(j, {j.request.start, j.request.goal});  // through the circle
  EXPECT_TRUE(checkOutput(straight, j.request, 10));
  CorePlannerBackend core;
  common::InlineExecutor exec;
  const auto r = runJob(core, j, {}, exec, 100000, nullptr);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_TRUE(common::validatePath(*j.map, r.path, j.request.start, j.request.goal));
}

TEST(CoreBackend, PlansOnAPreparedMap) {
  common::Map m;
  m.name = "one";
  m.bounds = {{0, 0}, {1, 1}};
  m.circles = {{0.5, 0.5, 0.1}};
  auto prepared = common::PreparedMap::build(m);
  ASSERT_TRUE(prepared) << prepared.status().toString();
  PlanJob j = job("one");
  j.map = prepared.value();
  j.request.options.deadline_ms = 10000;
  CorePlannerBackend core;
  common::InlineExecutor exec;
  const auto r = runJob(core, j, common::StopCondition::after(std::chrono::seconds(10)), exec,
                        100000, nullptr);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_EQ(r.path.front(), j.request.start);
  EXPECT_EQ(r.path.back(), j.request.goal);
  // Without a map the core backend refuses instead of crashing.
  PlanJob no_map = job("none");
  EXPECT_EQ(runJob(core, no_map, {}, exec, 100, nullptr).status, StatusCode::Internal);
}

}  // namespace
}  // namespace hppm::server
