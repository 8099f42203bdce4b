#include "ros2_face.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cinttypes>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "hppm/ros2/endpoints.hpp"
#include "hppm/ros2/names.hpp"
#include "hppm/server/rate_limiter.hpp"
#include "map_intake.hpp"
#include "request_check.hpp"
#include "ros_path.hpp"
#include "text.hpp"

namespace hppm::server::ros2face {

using common::PlanResult;
using common::Status;
using common::StatusCode;
using Clock = std::chrono::steady_clock;

namespace {

// WaitSet tokens.
constexpr std::intptr_t kTokenMap = 1;
constexpr std::intptr_t kTokenRequests = 2;
constexpr std::intptr_t kTokenGoals = 3;
constexpr std::intptr_t kTokenStarts = 4;
constexpr std::intptr_t kTokenWake = 5;
// Idle wake-up period, and the poll period while a reply waits for its client's reader.
constexpr auto kIdlePeriod = std::chrono::milliseconds(200);
constexpr auto kMatchPoll = std::chrono::milliseconds(5);
// Samples taken per reader and loop turn.
constexpr std::size_t kTakeBatch = 16;
// Failure lines: 20 per second sustained, bursts of 50 (a misconfigured client can flood).
constexpr double kFailLogRate = 20.0;
constexpr double kFailLogBurst = 50.0;
// Replies waiting for their client's reader at most: beyond it the oldest is dropped (a
// client flooding requests whose reply reader never matches must not grow memory).
constexpr std::size_t kMaxWaitingReplies = 4096;
// The service id counter of rmw_cyclonedds's get_unique_csid (one service here).
constexpr std::uint32_t kServiceIdCounter = 1;

// Map topic: what Nav2's map_server publishes with (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1).
constexpr ros2::EndpointQos kMapQos{true, true, 1};
// Services: rmw_qos_profile_services_default is RELIABLE, VOLATILE, KEEP_LAST 10. The
// request reader keeps all (intake takes promptly; admission bounds the work); the reply
// writer keeps enough for every reply in flight to slow clients.
constexpr ros2::EndpointQos kRequestQos{true, false, 0};
constexpr ros2::EndpointQos kReplyQos{true, false, 100};
// Plan topic: TRANSIENT_LOCAL + KEEP_LAST 1, so an RViz started later still shows the last
// plan (VOLATILE readers, RViz's default, match it as well).
constexpr ros2::EndpointQos kPlanQos{true, true, 1};
// RViz's tools publish RELIABLE, VOLATILE; AMCL's pose is RELIABLE, TRANSIENT_LOCAL (a
// VOLATILE reader matches both).
constexpr ros2::EndpointQos kGoalQos{true, false, 10};
constexpr ros2::EndpointQos kStartQos{true, false, 1};

ClientId requestClient(std::uint64_t guid, std::uint64_t publication_handle) {
  // rmw's rmw_request_id_t::writer_guid: the header's guid, then the request writer's
  // instance handle (rmw_take_response_request()).
  ClientId id{};
  std::memcpy(id.data(), &guid, 8);
  std::memcpy(id.data() + 8, &publication_handle, 8);
  return id;
}

template <typename T>
std::optional<T> take(common::Result<T> r, Status& error) {
  if (!r) {
    error = r.status();
    return std::nullopt;
  }
  return std::move(r).value();
}

}  // namespace

struct Ros2Face::Impl {
  enum class Kind { Service, Goal };

  // One ROS 2 request from receipt to its answer.
  struct Request {
    Kind kind = Kind::Service;
    RequestId id;
    ros2::RequestHeader header;            // echoed in the reply
    std::uint64_t publication_handle = 0;  // the request writer (client presence)
    RosPlanQuery query;
    std::uint32_t map_version = 0;
    Clock::time_point received{};
  };
  // A reply (or a plan to publish) ready to go out.
  struct Outgoing {
    Request request;
    bool ok = false;
    ros2::Path path;  // empty for a failure
    Clock::time_point give_up{};
  };
  struct Completed {
    Request request;
    PlanResult result;
  };

  ServerConfig config;
  const Ros2Config& rc = config.ros2;
  Ros2Host& host;
  std::shared_ptr<spdlog::logger> log;
  RateLimitedLog failures;
  std::string map_topic, service_name, plan_topic, goal_topic, start_topic;

  std::optional<ros2::Reader<ros2::OccupancyGrid>> maps;
  std::optional<ros2::Reader<ros2::GetPlanRequest>> requests;
  std::optional<ros2::Writer<ros2::GetPlanResponse>> replies;
  std::optional<ros2::Writer<ros2::Path>> plans;
  std::optional<ros2::Reader<ros2::PoseStamped>> goals;
  std::optional<ros2::Reader<ros2::PoseWithCovarianceStamped>> starts;
  std::optional<dds::GuardCondition> wake;
  std::optional<dds::WaitSet> waitset;

  std::thread thread;
  std::atomic<bool> accepting{true};
  std::atomic<bool> stopping{false};
  Clock::time_point stop_deadline{};

  std::mutex mutex;  // guards completed, counts
  std::deque<Completed> completed;
  Counters counts;

  // Face thread only.
  std::vector<Outgoing> waiting;
  std::optional<ros2::PoseWithCovarianceStamped> latest_start;
  std::uint64_t goal_seq = 0;

  Impl(const ServerConfig& c, Ros2Host& h, std::shared_ptr<spdlog::logger> l)
      : config(c), host(h), log(std::move(l)), failures(log, kFailLogRate, kFailLogBurst) {}

  void count(std::uint64_t Counters::*field) {
    std::lock_guard<std::mutex> lock(mutex);
    ++(counts.*field);
  }

  std::string label(const Request& r) const {
    return r.kind == Kind::Service ? "ros2 " + service_name + " req " + r.id.toString()
                                   : "ros2 goal on " + goal_topic + " #" + std::to_string(r.id.seq);
  }

  // --- maps ------------------------------------------------------------------------------

  void takeMaps() {
    auto in = maps->take(kTakeBatch);
    if (in.empty()) return;
    // KEEP_LAST 1: normally one; of several, only the newest matters.
    const ros2::OccupancyGrid& msg = in.back().msg;
    const auto t0 = Clock::now();
    auto converted = convertOccupancyGrid(msg, rc);
    if (!converted) {
      count(&Counters::maps_refused);
      const std::string text = "ros2 map on " + map_topic + " (" + std::to_string(msg.info.width) +
                               " x " + std::to_string(msg.info.height) +
                               ") refused: " + converted.status().toString();
      failures.warn(text);
      host.recordFailure(text);
      return;
    }
    const auto stats = converted.value().stats;
    auto stored = host.storeMap(converted.value().grid);
    if (!stored) {
      count(&Counters::maps_refused);
      const std::string text =
          "ros2 map on " + map_topic + " refused by the registry: " + stored.status().toString();
      failures.warn(text);
      host.recordFailure(text);
      return;
    }
    count(&Counters::maps_stored);
    log->info(
        "ros2 map on {} stored as '{}' v{}: {} x {} cells of {} m, {} occupied, {} unknown "
        "({}), {} circles, cover tolerance {} m, robot radius {} m, {:.1f} ms",
        map_topic, rc.map_id, stored.value().version, msg.info.width, msg.info.height,
        numberText(msg.info.resolution, 6), stats.occupied_cells, stats.unknown_cells, rc.unknown,
        stats.circles, numberText(stats.tolerance), numberText(rc.robot_radius_m),
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }

  // --- requests --------------------------------------------------------------------------

  // Answers `r` with an empty path (a failure, as ROS callers read it).
  void fail(const Request& r, const Status& why, bool before_admission) {
    const std::string text = label(r) + ": " + why.toString();
    failures.info(text);
    if (before_admission) {
      host.recordRejected(text);
    } else {
      host.recordFailure(text);
    }
    Outgoing out;
    out.request = r;
    out.path.header.frame_id = rc.frame_id;
    out.path.header.stamp = rosNow();
    queueOut(std::move(out));
  }

  void queueOut(Outgoing out) {
    out.give_up = Clock::now() + std::chrono::milliseconds(rc.reply_wait_ms);
    if (out.request.kind == Kind::Goal && !out.ok) return;  // nothing to publish
    if (waiting.size() >= kMaxWaitingReplies) {
      count(&Counters::replies_dropped);
      failures.warn(label(waiting.front().request) + ": reply dropped: " +
                    std::to_string(kMaxWaitingReplies) + " replies already wait for their clients");
      waiting.erase(waiting.begin());
    }
    waiting.push_back(std::move(out));
  }

  void handle(Request r, const ros2::PoseStamped& start, const ros2::PoseStamped& goal,
              double tolerance) {
    if (!accepting.load()) {
      fail(r, {StatusCode::ShuttingDown, "server is shutting down"}, true);
      return;
    }
    auto held = host.findMap(rc.map_id, 0);
    if (!held) {
      fail(r,
           {StatusCode::UnknownMap,
            "no map received on " + map_topic + " yet (" + held.status().message() + ")"},
           true);
      return;
    }
    // A moved goal keeps half a grid cell from the obstacles (what NavFn's cell centres
    // keep; a point on an obstacle's rim cannot be planned to robustly).
    const double clearance = held.value().grid ? 0.5 * held.value().grid->grid().resolution : 0.0;
    auto q = checkPlanRequest(start, goal, tolerance, *held.value().map, rc.frame_id, clearance);
    if (!q) {
      fail(r, q.status(), true);
      return;
    }
    r.query = q.value();
    r.map_version = held.value().version;
    if (r.query.goal_moved) {
      log->info("{}: goal {} is not free; moved to {} ({} m, tolerance {} m)", label(r),
                pointText(r.query.requested_goal), pointText(r.query.goal),
                numberText(common::distance(r.query.goal, r.query.requested_goal)),
                numberText(tolerance));
    }
    common::PlanRequest pr;
    pr.start = r.query.start;
    pr.goal = r.query.goal;
    pr.options.strategy = rc.strategy;
    pr.options.deadline_ms = rc.deadline_ms;
    const Request copy = r;
    const Status st = host.submit(r.id, rc.map_id, r.map_version, pr,
                                  [this, copy](const PlanJob&, PlanResult&& res) {
                                    {
                                      std::lock_guard<std::mutex> lock(mutex);
                                      completed.push_back({copy, std::move(res)});
                                    }
                                    wake->trigger();
                                  });
    if (!st) fail(r, st, false);
  }

  void takeRequests() {
    for (auto& in : requests->take(kTakeBatch)) {
      count(&Counters::requests);
      Request r;
      r.kind = Kind::Service;
      r.header = in.msg.header;
      r.publication_handle = in.publication_handle;
      r.id = {requestClient(in.msg.header.guid, in.publication_handle),
              static_cast<std::uint64_t>(in.msg.header.seq)};
      r.received = Clock::now();
      log->debug("{}: start {} goal {} tolerance {}", label(r),
                 pointText({in.msg.start.pose.position.x, in.msg.start.pose.position.y}),
                 pointText({in.msg.goal.pose.position.x, in.msg.goal.pose.position.y}),
                 numberText(in.msg.tolerance));
      handle(std::move(r), in.msg.start, in.msg.goal, in.msg.tolerance);
    }
  }

  void takeStarts() {
    auto in = starts->take(kTakeBatch);
    if (in.empty()) return;
    latest_start = in.back().msg;
    log->info("ros2 start pose on {}: {} in '{}'", start_topic,
              pointText({latest_start->pose.position.x, latest_start->pose.position.y}),
              latest_start->header.frame_id);
  }

  void takeGoals() {
    for (auto& in : goals->take(kTakeBatch)) {
      count(&Counters::requests);
      Request r;
      r.kind = Kind::Goal;
      r.publication_handle = in.publication_handle;
      r.id = {requestClient(0, in.publication_handle), ++goal_seq};
      r.received = Clock::now();
      if (!latest_start) {
        fail(r, {StatusCode::InvalidRequest, "no start pose received on " + start_topic + " yet"},
             true);
        continue;
      }
      ros2::PoseStamped start;
      start.header = latest_start->header;
      start.pose = latest_start->pose;
      handle(std::move(r), start, in.msg, rc.goal_tolerance_m);
    }
  }

  // --- results ---------------------------------------------------------------------------

  // The published poses are what a controller follows: the subdivided path is checked on the
  // grid again (its points lie on the checked segments, up to rounding); should rounding ever
  // break it, the vertices alone go out.
  ros2::Path rosPathOf(const common::Polyline& path, const ros2::Quaternion& goal_q,
                       std::uint32_t version, const std::string& what) {
    ros2::Path p = toRosPath(path, goal_q, rc.frame_id, rosNow(), rc.path_spacing_m,
                             config.limits.max_path_points);
    auto held = host.findMap(rc.map_id, version);
    if (held && held.value().grid && rc.path_spacing_m > 0.0) {
      const double radius = held.value().grid->robotRadius();
      if (Status st = held.value().grid->checker().checkPath(positionsOf(p), radius); !st) {
        failures.warn(what + ": subdivided path failed the grid check (" + st.message() +
                      "); publishing its vertices only");
        p = toRosPath(path, goal_q, rc.frame_id, p.header.stamp, 0.0,
                      config.limits.max_path_points);
      }
    }
    return p;
  }

  void takeCompleted() {
    std::deque<Completed> done;
    {
      std::lock_guard<std::mutex> lock(mutex);
      done.swap(completed);
    }
    for (auto& c : done) {
      const Request& r = c.request;
      if (c.result.status != StatusCode::Ok) {
        fail(r, {c.result.status, c.result.message}, false);
        continue;
      }
      Outgoing out;
      out.request = r;
      out.ok = true;
      out.path = rosPathOf(c.result.path, r.query.goal_orientation, r.map_version, label(r));
      log->info("{} map '{}' v{}: ok, {} vertices -> {} poses, length {} m, {:.1f} ms", label(r),
                rc.map_id, r.map_version, c.result.path.size(), out.path.poses.size(),
                numberText(c.result.length),
                std::chrono::duration<double, std::milli>(Clock::now() - r.received).count());
      queueOut(std::move(out));
    }
  }

  enum class Presence { Yes, Maybe, Gone };

  // rmw_cyclonedds's check_for_response_reader(): is the client's reply reader matched?
  Presence presence(const Outgoing& o) {
    const auto writer_data = requests->matchedWriterUserData(o.request.publication_handle);
    if (!writer_data) return Presence::Gone;
    const auto client = ros2::userDataValue(*writer_data, "clientid");
    if (!client) return Presence::Yes;  // a client without an id (older rmw): just send
    for (const auto& reader : replies->matchedReaderUserData()) {
      if (ros2::userDataValue(reader, "clientid") == client) return Presence::Yes;
    }
    return Presence::Maybe;
  }

  void publishPlan(const ros2::Path& path, const std::string& what) {
    if (!plans || path.poses.empty()) return;
    if (Status st = plans->write(path); !st) {
      failures.error(what + ": plan topic write failed: " + st.toString());
      return;
    }
    count(&Counters::plans_published);
  }

  void sendOutgoing() {
    const auto now = Clock::now();
    std::vector<Outgoing> keep;
    for (auto& o : waiting) {
      const std::string what = label(o.request);
      if (o.request.kind == Kind::Goal) {
        publishPlan(o.path, what);
        continue;
      }
      const Presence p = presence(o);
      if (p == Presence::Maybe && now < o.give_up) {
        keep.push_back(std::move(o));
        continue;
      }
      if (p != Presence::Yes) {
        count(&Counters::replies_dropped);
        failures.warn(what + ": reply dropped: " +
                      (p == Presence::Gone ? std::string("the client is gone")
                                           : "the client's reply reader did not match within " +
                                                 std::to_string(rc.reply_wait_ms) + " ms"));
        continue;
      }
      ros2::GetPlanResponse reply;
      reply.header = o.request.header;
      reply.plan = o.path;
      if (Status st = replies->write(reply); !st) {
        count(&Counters::replies_dropped);
        failures.error(what + ": reply write failed: " + st.toString());
        continue;
      }
      count(o.ok ? &Counters::replies_ok : &Counters::replies_empty);
      if (o.ok) publishPlan(o.path, what);
    }
    waiting.swap(keep);
  }

  // --- thread ----------------------------------------------------------------------------

  void loop() noexcept {
    for (;;) {
      try {
        const bool busy = !waiting.empty();
        waitset->wait(busy ? std::chrono::nanoseconds(kMatchPoll)
                           : std::chrono::nanoseconds(kIdlePeriod));
        wake->reset();
        if (maps) takeMaps();
        if (requests) takeRequests();
        if (starts) takeStarts();
        if (goals) takeGoals();
        takeCompleted();
        sendOutgoing();
        if (stopping.load()) {
          bool idle = false;
          {
            std::lock_guard<std::mutex> lock(mutex);
            idle = completed.empty();
          }
          if ((idle && waiting.empty()) || Clock::now() >= stop_deadline) break;
        }
      } catch (const std::exception& e) {
        // Only allocation failure gets here; keep serving.
        failures.error(std::string("ros2 face: ") + e.what());
      }
    }
    if (!waiting.empty()) {
      failures.warn("ros2 face stopped with " + std::to_string(waiting.size()) +
                    " replies undelivered");
    }
  }
};

Ros2Face::Ros2Face(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Ros2Face::~Ros2Face() {
  stop();
}

common::Result<std::unique_ptr<Ros2Face>> Ros2Face::create(const ServerConfig& config,
                                                           const dds::Participant& participant,
                                                           Ros2Host& host,
                                                           std::shared_ptr<spdlog::logger> log) {
  auto impl = std::make_unique<Impl>(config, host, std::move(log));
  Impl& s = *impl;
  const Ros2Config& rc = s.rc;
  auto fq = [](const std::string& name, const char* what) -> common::Result<std::string> {
    if (name.empty()) return std::string();
    return ros2::fullyQualifiedName(name, what);
  };
  for (auto [name, out, what] : {std::tuple{&rc.map_topic, &s.map_topic, "ros2.map_topic"},
                                 std::tuple{&rc.plan_service, &s.service_name, "ros2.plan_service"},
                                 std::tuple{&rc.plan_topic, &s.plan_topic, "ros2.plan_topic"},
                                 std::tuple{&rc.goal_topic, &s.goal_topic, "ros2.goal_topic"},
                                 std::tuple{&rc.start_topic, &s.start_topic, "ros2.start_topic"}}) {
    auto r = fq(*name, what);
    if (!r) return r.status();
    *out = r.value();
  }

  Status error;
  s.wake = take(dds::GuardCondition::create(participant), error);
  if (!error) return error;
  s.waitset = take(dds::WaitSet::create(participant), error);
  if (!error) return error;
  s.maps = take(ros2::Reader<ros2::OccupancyGrid>::create(
                    participant, {ros2::topicDdsName(s.map_topic), kMapQos, ""}),
                error);
  if (!error) return error;
  if (!s.service_name.empty()) {
    const std::string user_data = ros2::serviceUserData(
        ros2::makeServiceId(ros2::participantGuid(participant), kServiceIdCounter));
    s.requests =
        take(ros2::Reader<ros2::GetPlanRequest>::create(
                 participant, {ros2::requestDdsName(s.service_name), kRequestQos, user_data}),
             error);
    if (!error) return error;
    s.replies = take(ros2::Writer<ros2::GetPlanResponse>::create(
                         participant, {ros2::replyDdsName(s.service_name), kReplyQos, user_data}),
                     error);
    if (!error) return error;
  }
  if (!s.plan_topic.empty()) {
    s.plans = take(ros2::Writer<ros2::Path>::create(
                       participant, {ros2::topicDdsName(s.plan_topic), kPlanQos, ""}),
                   error);
    if (!error) return error;
  }
  if (!s.goal_topic.empty()) {
    s.goals = take(ros2::Reader<ros2::PoseStamped>::create(
                       participant, {ros2::topicDdsName(s.goal_topic), kGoalQos, ""}),
                   error);
    if (!error) return error;
    s.starts = take(ros2::Reader<ros2::PoseWithCovarianceStamped>::create(
                        participant, {ros2::topicDdsName(s.start_topic), kStartQos, ""}),
                    error);
    if (!error) return error;
  }
  auto attach = [&](dds::Entity e, std::intptr_t token) { return s.waitset->attach(e, token); };
  if (Status st = attach(s.wake->handle(), kTokenWake); !st) return st;
  if (Status st = attach(s.maps->readCondition(), kTokenMap); !st) return st;
  if (s.requests) {
    if (Status st = attach(s.requests->readCondition(), kTokenRequests); !st) return st;
  }
  if (s.goals) {
    if (Status st = attach(s.goals->readCondition(), kTokenGoals); !st) return st;
    if (Status st = attach(s.starts->readCondition(), kTokenStarts); !st) return st;
  }
  s.log->info(
      "ros2 face: map {} -> '{}' (frame '{}', robot radius {} m), service {}, plans on {}{}",
      s.map_topic, rc.map_id, rc.frame_id, numberText(rc.robot_radius_m),
      s.service_name.empty() ? "(none)"
                             : s.service_name + " (" + ros2::requestDdsName(s.service_name) + ")",
      s.plan_topic.empty() ? "(none)" : s.plan_topic,
      s.goal_topic.empty() ? "" : ", goals on " + s.goal_topic + " from " + s.start_topic);
  return std::unique_ptr<Ros2Face>(new Ros2Face(std::move(impl)));
}

void Ros2Face::start() {
  if (!impl_->thread.joinable()) impl_->thread = std::thread([this] { impl_->loop(); });
}

void Ros2Face::stopAccepting() noexcept {
  impl_->accepting = false;
}

void Ros2Face::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->accepting = false;
  impl_->stop_deadline =
      Clock::now() + std::chrono::milliseconds(impl_->rc.reply_wait_ms) + kIdlePeriod;
  impl_->stopping = true;
  impl_->wake->trigger();
  impl_->thread.join();
}

void Ros2Face::onHppmPlan(const PlanJob& job, const common::PlanResult& result) {
  Impl& s = *impl_;
  if (!s.rc.publish_all_plans || !s.plans || job.map_id != s.rc.map_id ||
      result.status != StatusCode::Ok || result.path.size() < 2) {
    return;
  }
  try {
    const common::Vec2 d = result.path.back() - result.path[result.path.size() - 2];
    const ros2::Quaternion goal_q = yawToQuaternion(std::atan2(d.y, d.x));
    s.publishPlan(s.rosPathOf(result.path, goal_q, job.map_version, "req " + job.id.toString()),
                  "req " + job.id.toString());
  } catch (const std::exception& e) {
    s.failures.error("ros2 plan topic: " + std::string(e.what()));
  }
}

Ros2Face::Counters Ros2Face::counters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->counts;
}

}  // namespace hppm::server::ros2face
