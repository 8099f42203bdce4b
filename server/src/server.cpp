#include "hppm/server/server.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "client_writer.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/map_id.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/worker_pool.hpp"
#include "hppm/dds/entities.hpp"
#include "hppm/server/admission.hpp"
#include "hppm/server/dedupe_window.hpp"
#include "hppm/server/job_scheduler.hpp"
#include "hppm/server/latency_stats.hpp"
#include "hppm/server/map_registry.hpp"
#include "hppm/server/map_store.hpp"
#include "hppm/server/memory_meter.hpp"
#include "hppm/server/planner_backend.hpp"
#include "hppm/server/rate_limiter.hpp"
#include "ros2/ros2_face.hpp"

#ifndef HPPM_VERSION
#define HPPM_VERSION "0.0.0"
#endif

namespace hppm::server {

using common::PlanResult;
using common::Status;
using common::StatusCode;
using Clock = std::chrono::steady_clock;

namespace {

// WaitSet tokens.
constexpr std::intptr_t kTokenRequests = 1;
constexpr std::intptr_t kTokenUploads = 2;
constexpr std::intptr_t kTokenStop = 3;
constexpr std::intptr_t kTokenRegistry = 4;
// Samples taken per reader and loop turn: keeps one busy topic from starving the other.
constexpr std::size_t kTakeBatch = 64;
// How often the main loop gives malloc's free memory back to the system (releaseFreeHeap,
// memory_meter.hpp): keeps RSS near the heap in use under client churn (tests/soak/README.md).
constexpr std::chrono::seconds kHeapTrimPeriod{10};
// Poll period while waiting for in-flight jobs during shutdown.
constexpr auto kShutdownPoll = std::chrono::milliseconds(10);
// Replies and acks to a client whose reader the server's writer has not matched yet
// (client_writer.hpp): held at most this long, at most this many, flushed this often.
constexpr auto kReplyHold = std::chrono::milliseconds(3000);
constexpr std::size_t kMaxHeldReplies = 1024;
constexpr auto kHeldPoll = std::chrono::milliseconds(2);
// Error lines: at most 20 per second sustained, bursts of 50.
constexpr double kErrorLogRate = 20.0;
constexpr double kErrorLogBurst = 50.0;
// Refused requests (busy, invalid...) are normal operation but can come in floods: at most
// 50 lines per second sustained, bursts of 200; the counters keep the exact numbers.
constexpr double kRejectLogRate = 50.0;
constexpr double kRejectLogBurst = 200.0;

double msSince(Clock::time_point t0, Clock::time_point t1 = Clock::now()) {
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

std::string defaultServerId() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string id = "hppmd-" + std::string(host) + "-" + std::to_string(getpid());
  if (id.size() > 128) id.resize(128);
  return id;
}

dds::Limits wireLimits(const RequestLimits& l) {
  dds::Limits w;
  w.max_circles = l.max_circles;
  w.max_path_points = l.max_path_points;
  w.max_map_id_length = l.max_string_length;
  return w;
}

}  // namespace

struct Server::Impl {
  struct Ros2Bridge;  // the ROS 2 face's view of the server (defined below)

  ServerConfig config;
  std::shared_ptr<spdlog::logger> log;
  RateLimitedLog errors;
  RateLimitedLog rejects;
  std::string server_id;
  Clock::time_point started = Clock::now();

  // Declaration order is destruction order reversed: the scheduler (which waits for every
  // job) goes first, then the pool, then the writers the jobs reply through, then DDS.
  dds::Participant participant;
  dds::Reader<dds::PlanRequestMsg> requests;
  dds::Reader<dds::MapUploadMsg> uploads;
  dds::Reader<dds::MapEntryMsg> peer_entries;  // the registry topic: other servers' maps
  dds::Writer<dds::PlanReplyMsg> replies;
  dds::Writer<dds::MapUploadAckMsg> acks;
  dds::Writer<dds::MapEntryMsg> entries;
  dds::Writer<dds::ServerStatusMsg> status;
  dds::GuardCondition stop_guard;  // also wakes the main loop to flush held replies
  dds::WaitSet waitset;
  // Every reply and ack goes through these (after discovery has matched its client).
  ClientAddressedWriter<dds::PlanReplyMsg> reply_out{replies, kReplyHold, kMaxHeldReplies,
                                                     [this] { stop_guard.trigger(); }};
  ClientAddressedWriter<dds::MapUploadAckMsg> ack_out{acks, kReplyHold, kMaxHeldReplies,
                                                      [this] { stop_guard.trigger(); }};

  MapRegistry registry;
  std::optional<MapStore> store;  // config.map_store; written before every upload's ack
  DedupeWindow plan_dedupe;
  DedupeWindow upload_dedupe;
  LatencyStats latency;
  // The ROS 2 face (null unless ros2.enabled). Destroyed after the scheduler: a job still
  // finishing hands its result to the face.
  std::unique_ptr<ros2face::Ros2Host> ros2_host;
  std::unique_ptr<ros2face::Ros2Face> ros2;
  std::mutex last_failure_mutex;
  // The (id, version) instances written to the registry topic (publishEntries).
  std::mutex published_mutex;
  std::map<std::string, std::set<std::uint32_t>> published;
  std::string last_failure;  // ServerStatus::last_failure
  std::unique_ptr<PlannerBackend> backend;
  std::unique_ptr<common::WorkerPool> pool;
  std::unique_ptr<JobScheduler> scheduler;

  std::atomic<int> stop_requests{0};
  std::atomic<std::uint64_t> served{0}, failed{0}, rejected{0}, dropped{0}, duplicates{0}, busy{0};
  std::uint64_t not_mine = 0;   // requests addressed to another server (intake thread only)
  std::uint64_t converged = 0;  // versions replaced by another server's content (racing uploads)
  // mapDigest of the newest version of each id, as the status lists it (intake thread).
  std::map<std::string, std::pair<const common::PreparedMap*, std::uint64_t>> digests;
  std::set<std::pair<std::string, std::uint32_t>> conflicts_logged;
  std::atomic<bool> shutting_down{false};

  Impl(const ServerConfig& c, std::shared_ptr<spdlog::logger> l, dds::Participant p,
       dds::Reader<dds::PlanRequestMsg> rq, dds::Reader<dds::MapUploadMsg> up,
       dds::Reader<dds::MapEntryMsg> pe, dds::Writer<dds::PlanReplyMsg> rp,
       dds::Writer<dds::MapUploadAckMsg> ak, dds::Writer<dds::MapEntryMsg> en,
       dds::Writer<dds::ServerStatusMsg> st, dds::GuardCondition g, dds::WaitSet ws)
      : config(c),
        log(std::move(l)),
        errors(log, kErrorLogRate, kErrorLogBurst),
        rejects(log, kRejectLogRate, kRejectLogBurst),
        server_id(c.server_id.empty() ? defaultServerId() : c.server_id),
        participant(std::move(p)),
        requests(std::move(rq)),
        uploads(std::move(up)),
        peer_entries(std::move(pe)),
        replies(std::move(rp)),
        acks(std::move(ak)),
        entries(std::move(en)),
        status(std::move(st)),
        stop_guard(std::move(g)),
        waitset(std::move(ws)),
        registry(c.map_versions_kept, c.max_maps, c.limits.max_circles,
                 std::uint64_t{c.max_map_memory_mib} << 20),
        plan_dedupe(c.dedupe_window, c.max_clients_tracked),
        upload_dedupe(c.dedupe_window, c.max_clients_tracked) {}

  // --- replies -------------------------------------------------------------------------

  /// Replies to request `id`: the reply's key is the request's (client id, seq).
  void sendReply(const RequestId& id, const std::string& map_id, std::uint32_t map_version,
                 PlanResult&& result, double total_ms) {
    dds::PlanReplyMsg reply;
    reply.client_id = id.client;
    reply.seq = id.seq;
    reply.map_id = map_id;
    reply.map_version = map_version;
    reply.total_time_ms = total_ms;
    reply.result = std::move(result);
    if (const auto st = reply_out.write(std::move(reply)); !st) {
      errors.error("req " + id.toString() + ": reply write failed: " + st.toString());
    }
  }

  bool holdingReplies() const { return reply_out.holding() || ack_out.holding(); }

  /// Writes the held replies and acks whose clients are matched now or whose hold expired.
  void flushHeldReplies() {
    const std::size_t late = reply_out.flush([this](const dds::PlanReplyMsg& r, const Status& st) {
      errors.error("req " + RequestId{r.client_id, r.seq}.toString() +
                   ": reply write failed: " + st.toString());
    }) + ack_out.flush([this](const dds::MapUploadAckMsg& a, const Status& st) {
      errors.error("upload " + RequestId{a.client_id, a.seq}.toString() +
                   ": ack write failed: " + st.toString());
    });
    if (late > 0) {
      errors.warn(std::to_string(late) +
                  " replies written without a matched reader of their client after " +
                  std::to_string(kReplyHold.count()) + " ms (the client left?)");
    }
  }

  /// A request refused at intake (never queued).
  void reject(const ReceivedRequest& req, const Status& why) {
    ++rejected;
    if (why.code() == StatusCode::Busy) ++busy;
    rejects.info("req " + req.id.toString() + " map '" + req.map_id + "': rejected " +
                 why.toString());
    sendReply(req.id, req.map_id, 0, common::failedResult(why, req.request.options.strategy),
              msSince(req.received));
  }

  /// Called on a worker thread with an accepted job's checked result.
  void jobDone(const PlanJob& job, PlanResult&& result) {
    const double total_ms = msSince(job.received);
    latency.add(total_ms);
    if (result.status == StatusCode::Ok) {
      ++served;
      log->info(
          "req {} map '{}' v{}: ok, {} points, length {:.6g}, {} steps, {:.2f} ms "
          "planning, {:.2f} ms total",
          job.id.toString(), job.map_id, job.map_version, result.path.size(), result.length,
          result.steps, result.time_ms, total_ms);
    } else {
      ++failed;
      log->info("req {} map '{}' v{}: {} ({}), {:.2f} ms total", job.id.toString(), job.map_id,
                job.map_version, common::statusName(result.status), result.message, total_ms);
    }
    if (job.reply_to) {
      job.reply_to(job, std::move(result));
      return;
    }
    if (ros2) ros2->onHppmPlan(job, result);
    sendReply(job.id, job.map_id, job.map_version, std::move(result), total_ms);
  }

  void recordFailure(const std::string& text) {
    std::lock_guard<std::mutex> lock(last_failure_mutex);
    last_failure = text;
  }

  // --- intake ----------------------------------------------------------------------------

  void takeRequests() {
    for (auto& in : requests.take(kTakeBatch)) {
      // Addressed to another server (several servers on the domain): not ours to compute.
      if (!in.msg.target_server.empty() && in.msg.target_server != server_id) {
        ++not_mine;
        continue;
      }
      ReceivedRequest req{{in.msg.client_id, in.msg.seq},
                          std::move(in.msg.map_id),
                          in.msg.map_version,
                          std::move(in.msg.request),
                          Clock::now()};
      if (!plan_dedupe.firstTime(req.id)) {
        ++duplicates;
        log->debug("req {}: duplicate ignored (already answered or in progress)",
                   req.id.toString());
        continue;
      }
      if (!in.status) {
        ++dropped;
        errors.warn("req " + req.id.toString() +
                    ": malformed sample dropped: " + in.status.toString());
        reject(req, in.status);
        continue;
      }
      intakeOne(std::move(req));
    }
  }

  void intakeOne(ReceivedRequest req) {
    if (Status st = enqueue(req, nullptr); !st) reject(req, st);
  }

  /// Admission and queueing of one request, shared by the hppm intake and the ROS 2 face.
  /// @return Ok (queued: `reply_to`, or the hppm reply when it is empty, gets the result)
  /// or the refusal.
  Status enqueue(const ReceivedRequest& req,
                 std::function<void(const PlanJob&, PlanResult&&)> reply_to) {
    if (shutting_down.load()) return {StatusCode::ShuttingDown, "server is shutting down"};
    common::Result<PlanJob> admitted = admit(req, config, registry, *backend);
    if (!admitted) return admitted.status();
    PlanJob& job = admitted.value();
    job.reply_to = std::move(reply_to);
    log->debug("req {} map '{}' v{}: accepted, deadline {:.0f} ms, queue {}/{}", job.id.toString(),
               job.map_id, job.map_version, job.request.options.deadline_ms, scheduler->queued(),
               scheduler->capacity());
    switch (scheduler->submit(std::move(job))) {
      case JobScheduler::Admission::Accepted:
        return Status::ok();
      case JobScheduler::Admission::Busy:
        return {StatusCode::Busy,
                "request queue full (" + std::to_string(scheduler->capacity()) + " waiting)"};
      case JobScheduler::Admission::ShuttingDown:
        break;
    }
    return {StatusCode::ShuttingDown, "server is shutting down"};
  }

  void takeUploads() {
    for (auto& in : uploads.take(8)) {
      const RequestId id{in.msg.client_id, in.msg.seq};
      if (!upload_dedupe.firstTime(id)) {
        ++duplicates;
        continue;
      }
      dds::MapUploadAckMsg ack;
      ack.client_id = in.msg.client_id;
      ack.seq = in.msg.seq;
      ack.map_id = in.msg.map.name;
      ack.server_id = server_id;
      if (!in.status) {
        ++dropped;
        ack.status = in.status;
        errors.warn("upload " + id.toString() + " map '" + ack.map_id +
                    "': rejected on receipt: " + in.status.toString());
      } else {
        const auto t0 = Clock::now();
        const std::size_t circles = in.msg.map.circles.size();
        auto added = acceptMap(std::move(in.msg.map), in.msg.version);
        if (added) {
          ack.version = added.value().version;
          log->info(
              "upload {} map '{}': stored as version {} ({} circles, prepared{} in "
              "{:.1f} ms, {:.1f} MiB; maps hold {:.1f} of {} MiB)",
              id.toString(), ack.map_id, ack.version, circles, store ? " and written" : "",
              msSince(t0), static_cast<double>(added.value().bytes) / 1048576.0,
              static_cast<double>(registry.heldBytes()) / 1048576.0, config.max_map_memory_mib);
          publishEntries(added.value().id);
        } else {
          ack.status = added.status();
          // The uploader learns the newest version held and can name the next one.
          if (auto held = registry.find(ack.map_id, 0); held) ack.version = held.value().version;
          log->info("upload {} map '{}': rejected {}", id.toString(), ack.map_id,
                    ack.status.toString());
        }
      }
      if (auto st = ack_out.write(std::move(ack)); !st) {
        errors.error("upload " + id.toString() + ": ack write failed: " + st.toString());
      }
    }
  }

  /// Accepts an uploaded map: with a map store, the version is fixed first, the file is
  /// written durably (MapStore::put: tmp, fsync, rename, folder fsync), and only then is the
  /// map held and (by the caller) acknowledged; a map the registry then refuses has its file
  /// removed again. Runs on the intake thread only, so version numbering is not raced.
  common::Result<MapVersion> acceptMap(common::Map map, std::uint32_t version) {
    // The same content under the version already held: agreed (several servers: the
    // upload may arrive after the entry another server published for it).
    if (version != 0) {
      if (auto held = registry.find(map.name, version);
          held && mapDigest(held.value().map->map()) == mapDigest(map)) {
        return held;
      }
    }
    if (!store) return registry.add(std::move(map), version);
    // Refusals the registry would give, before anything is written.
    if (!common::validateMapId(map.name, "name", StatusCode::InvalidMap) ||
        map.circles.size() > registry.maxCircles() || !common::validateMap(map)) {
      return registry.add(std::move(map), version);  // fails with the registry's message
    }
    auto held = registry.find(map.name, 0);
    const std::uint32_t newest = held ? held.value().version : 0;
    if (version == 0) {
      if (newest == UINT32_MAX) return registry.add(std::move(map), version);
      version = newest + 1;
    } else if (version <= newest) {
      return registry.add(std::move(map), version);  // MapVersionMismatch
    }
    if (Status st = store->put(map, version); !st) return st;
    const std::string id = map.name;
    auto added = registry.add(std::move(map), version);
    if (!added) {
      if (Status st = store->remove(id, version); !st) {
        errors.error("map store: " + st.toString());
      }
    }
    return added;
  }

  /// Reloads the map store into the registry (after the preloaded maps: a stored version of
  /// a preloaded id that the preload already holds is skipped).
  void reloadStore() {
    const auto t0 = Clock::now();
    StoreContents got = store->load();
    for (const auto& k : got.skipped) {
      log->warn("map store: file {} skipped: {}{}", k.file, k.reason,
                k.removed ? " (deleted)" : "");
    }
    std::size_t loaded = 0;
    for (auto& m : got.maps) {
      const std::string id = m.map.name;
      if (auto held = registry.find(id, m.version); held) {
        const bool same = mapDigest(held.value().map->map()) == m.digest;
        log->warn(
            "map store: {} v{} from {} not loaded: the map folder already gives that "
            "version ({})",
            id, m.version, m.file, same ? "same content" : "different content, kept");
        continue;
      }
      const std::size_t circles = m.map.circles.size();
      auto added = registry.add(std::move(m.map), m.version);
      if (!added) {
        log->error("map store: {} v{} from {} not loaded: {}", id, m.version, m.file,
                   added.status().toString());
        continue;
      }
      ++loaded;
      log->info("map store: reloaded map '{}' v{} ({} circles) from {}", id, m.version, circles,
                m.file);
    }
    for (const auto& v : registry.list()) publishEntries(v.id);
    log->info(
        "map store {}: {} map versions reloaded, {} files skipped, {} bytes held, in "
        "{:.0f} ms",
        store->dir(), loaded, got.skipped.size(), store->bytes(), msSince(t0));
  }

  /// Maps other servers hold (registry topic): a version newer than ours is taken, so a
  /// server that started late, or missed an upload, converges. The same version with other
  /// content comes from racing uploads (two uploaders named one version and the servers took
  /// different ones first): the content with the smaller mapDigest wins on every server
  /// (docs/multi-server.md "Racing uploads"). No uploader had that version acknowledged: its
  /// client requires the same version acked by every server, and one of them held the other
  /// content.
  void takePeerEntries() {
    for (auto& in : peer_entries.take(8)) {
      // A grid map's circles are only its cover: each server converts its own grids
      // (map folder, ROS 2 map topic), it is not taken from another server.
      if (!in.status || !in.valid_data || in.msg.grid_cover) continue;
      const std::string id = in.msg.map.name;
      const std::uint32_t version = in.msg.version;
      if (auto same = registry.find(id, version); same) {
        if (same.value().grid) continue;  // this server's own grid conversion
        const std::uint64_t own = mapDigest(same.value().map->map());
        const std::uint64_t peer = mapDigest(in.msg.map);
        if (peer == own) continue;
        if (peer > own) {
          if (conflicts_logged.emplace(id, version).second) {
            log->warn(
                "map '{}' v{}: another server holds other content under this version (racing "
                "uploads, digest {}); ours ({}) is the smaller digest and stays, it converges "
                "to ours",
                id, version, digestHex(peer), digestHex(own));
          }
          continue;
        }
        convergeTo(std::move(in.msg.map), version, own, peer);
        continue;
      }
      auto held = registry.find(id, 0);
      if (held && held.value().version > version) continue;
      const auto t0 = Clock::now();
      auto added = acceptMap(std::move(in.msg.map), version);
      if (!added) {
        if (conflicts_logged.emplace(id, version).second) {
          errors.error("map '" + id + "' v" + std::to_string(version) +
                       " from another server not taken: " + added.status().toString());
        }
        continue;
      }
      log->info("map '{}' v{} taken from the registry (another server holds it){}, in {:.1f} ms",
                id, version, store ? ", written to the store" : "", msSince(t0));
      publishEntries(added.value().id);
    }
  }

  /// Replaces the content of a held version by another server's (the smaller digest):
  /// written to the map store first (replacing the file), then held; the registry entry is
  /// rewritten. On a failure the old content stays (and the store file is restored).
  void convergeTo(common::Map map, std::uint32_t version, std::uint64_t own, std::uint64_t peer) {
    const std::string id = map.name;
    auto old = registry.find(id, version);
    if (!old) return;
    const auto t0 = Clock::now();
    if (store) {
      if (Status st = store->put(map, version); !st) {
        errors.error("map '" + id + "' v" + std::to_string(version) +
                     ": cannot converge to another server's content: " + st.toString());
        return;
      }
    }
    auto replaced = registry.replace(std::move(map), version);
    if (!replaced) {
      errors.error(
          "map '" + id + "' v" + std::to_string(version) +
          ": cannot converge to another server's content: " + replaced.status().toString());
      if (store) {
        common::Map back = old.value().map->map();
        back.name = id;
        if (Status st = store->put(back, version); !st) errors.error("map store: " + st.toString());
      }
      return;
    }
    ++converged;
    log->warn(
        "map '{}' v{}: converged to another server's content (racing uploads gave this version "
        "two contents; digest {} replaces ours {}: the smaller digest wins){}, in {:.1f} ms",
        id, version, digestHex(peer), digestHex(own), store ? ", written to the store" : "",
        msSince(t0));
    {
      std::lock_guard<std::mutex> lock(published_mutex);
      auto it = published.find(id);
      if (it != published.end()) it->second.erase(version);  // rewritten with the new content
    }
    publishEntries(id);
  }

  void listMaps(dds::ServerStatusMsg& s) {
    const auto held = registry.list();
    s.maps_listed_all = held.size() <= dds::kMaxStatusMaps;
    for (const auto& v : held) {
      if (s.maps.size() >= dds::kMaxStatusMaps) break;
      auto& d = digests[v.id];
      if (d.first != v.map.get()) d = {v.map.get(), mapDigest(v.map->map())};
      s.maps.push_back({v.id, v.version, d.second});
    }
  }

  /// Brings the registry topic in line with the versions of `id` held: a new version is
  /// written, an evicted one disposed. One instance per (id, version), so a client that
  /// joins late can check a reply on any version this server still answers for. Called
  /// after every change of an id's versions (upload, store reload, peer entry, ROS 2 map).
  void publishEntries(const std::string& id) {
    const auto held = registry.versions(id);
    std::lock_guard<std::mutex> lock(published_mutex);
    auto& written = published[id];
    for (const auto& v : held) {
      if (written.count(v.version)) continue;
      dds::MapEntryMsg e;
      e.version = v.version;
      e.grid_cover = v.grid != nullptr;
      e.map = v.map->map();
      e.map.name = v.id;
      if (auto st = entries.write(e); !st) {
        errors.error("map '" + v.id + "' v" + std::to_string(v.version) +
                     ": registry entry write failed: " + st.toString());
        continue;
      }
      written.insert(v.version);
    }
    for (auto it = written.begin(); it != written.end();) {
      const std::uint32_t version = *it;
      bool still = false;
      for (const auto& v : held) still = still || v.version == version;
      if (still) {
        ++it;
        continue;
      }
      dds::MapEntryMsg gone;
      gone.version = version;
      gone.map.name = id;
      if (auto st = entries.dispose(gone); !st) {
        errors.error("map '" + id + "' v" + std::to_string(version) +
                     ": registry entry dispose failed: " + st.toString());
      }
      it = written.erase(it);
    }
    if (written.empty()) published.erase(id);
  }

  void publishStatus() {
    dds::ServerStatusMsg s;
    s.server_id = server_id;
    s.version = HPPM_VERSION;
    s.uptime_s = msSince(started) / 1000.0;
    s.maps_held = static_cast<std::uint32_t>(registry.size());
    s.workers = config.workers;
    s.queue_depth = static_cast<std::uint32_t>(scheduler->queued());
    s.queue_capacity = static_cast<std::uint32_t>(scheduler->capacity());
    s.requests_served = served.load();
    s.requests_failed = failed.load();
    s.requests_rejected = rejected.load();
    s.samples_dropped = dropped.load();
    const auto p = latency.percentiles();
    s.latency_p50_ms = p.p50_ms;
    s.latency_p90_ms = p.p90_ms;
    s.latency_p99_ms = p.p99_ms;
    s.shutting_down = shutting_down.load();
    const std::size_t outstanding = scheduler->outstanding();
    s.in_flight = static_cast<std::uint32_t>(
        outstanding > scheduler->queued() ? outstanding - scheduler->queued() : 0);
    listMaps(s);
    {
      std::lock_guard<std::mutex> lock(last_failure_mutex);
      s.last_failure = last_failure;
    }
    if (auto st = status.write(s); !st) {
      errors.error("server status write failed: " + st.toString());
    } else if (!config.health_file.empty()) {
      writeHealth(s);
    }
  }

  /// The health file: its age is what a container HEALTHCHECK tests (the status loop runs
  /// and DDS accepted the status). Written to a temporary name and renamed.
  void writeHealth(const dds::ServerStatusMsg& s) {
    const std::string tmp = config.health_file + ".tmp";
    if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%s %.1f %u %u\n", s.server_id.c_str(), s.uptime_s, s.maps_held,
                   s.queue_depth);
      const bool ok = std::fclose(f) == 0;
      if (ok && std::rename(tmp.c_str(), config.health_file.c_str()) == 0) return;
    }
    errors.error("health file " + config.health_file + ": cannot write");
  }
};

// What the ROS 2 face may do in the server: store maps, plan through admission and the
// queue, report failures. Everything else stays the server's.
struct Server::Impl::Ros2Bridge final : public ros2face::Ros2Host {
  explicit Ros2Bridge(Impl& s) : s_(s) {}

  common::Result<MapVersion> storeMap(std::shared_ptr<const common::GridMap> grid) override {
    auto added = s_.registry.addGrid(std::move(grid));
    if (added) s_.publishEntries(added.value().id);
    return added;
  }
  common::Result<MapVersion> findMap(const std::string& id, std::uint32_t version) override {
    return s_.registry.find(id, version);
  }
  Status submit(const RequestId& id, const std::string& map_id, std::uint32_t map_version,
                const common::PlanRequest& request, Done done) override {
    const ReceivedRequest req{id, map_id, map_version, request, Clock::now()};
    const Status st = s_.enqueue(req, std::move(done));
    if (!st) {
      ++s_.rejected;
      if (st.code() == StatusCode::Busy) ++s_.busy;
    }
    return st;
  }
  void recordRejected(const std::string& text) override {
    ++s_.rejected;
    s_.recordFailure(text);
  }
  void recordFailure(const std::string& text) override { s_.recordFailure(text); }

  Impl& s_;
};

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() = default;

common::Result<std::unique_ptr<Server>> Server::create(const ServerConfig& config,
                                                       std::shared_ptr<spdlog::logger> logger) {
  auto participant = dds::Participant::create(config.domain_id);
  if (!participant) return participant.status();
  dds::ReaderOptions ropts;
  ropts.limits = wireLimits(config.limits);
  auto requests = dds::Reader<dds::PlanRequestMsg>::create(participant.value(), ropts);
  if (!requests) return requests.status();
  auto uploads = dds::Reader<dds::MapUploadMsg>::create(participant.value(), ropts);
  if (!uploads) return uploads.status();
  auto peer_entries = dds::Reader<dds::MapEntryMsg>::create(participant.value(), ropts);
  if (!peer_entries) return peer_entries.status();
  auto replies = dds::Writer<dds::PlanReplyMsg>::create(participant.value());
  if (!replies) return replies.status();
  auto acks = dds::Writer<dds::MapUploadAckMsg>::create(participant.value());
  if (!acks) return acks.status();
  auto entries = dds::Writer<dds::MapEntryMsg>::create(participant.value());
  if (!entries) return entries.status();
  auto status = dds::Writer<dds::ServerStatusMsg>::create(participant.value());
  if (!status) return status.status();
  auto guard = dds::GuardCondition::create(participant.value());
  if (!guard) return guard.status();
  auto ws = dds::WaitSet::create(participant.value());
  if (!ws) return ws.status();
  for (auto [entity, token] : {std::pair{requests.value().readCondition(), kTokenRequests},
                               std::pair{uploads.value().readCondition(), kTokenUploads},
                               std::pair{peer_entries.value().readCondition(), kTokenRegistry},
                               std::pair{guard.value().handle(), kTokenStop}}) {
    if (auto st = ws.value().attach(entity, token); !st) return st;
  }

  auto impl = std::make_unique<Impl>(
      config, std::move(logger), std::move(participant).value(), std::move(requests).value(),
      std::move(uploads).value(), std::move(peer_entries).value(), std::move(replies).value(),
      std::move(acks).value(), std::move(entries).value(), std::move(status).value(),
      std::move(guard).value(), std::move(ws).value());
  Impl& s = *impl;

  std::unique_ptr<PlannerBackend> backend = std::make_unique<CorePlannerBackend>();
  if (config.fault_injection) {
    backend = std::make_unique<FaultInjectingBackend>(std::move(backend));
    s.log->warn("fault injection is ON: map ids \"fault-<code>\" return that status");
  }
  s.backend = std::move(backend);
  s.pool = std::make_unique<common::WorkerPool>(config.workers);
  common::WorkerPool* pool = s.pool.get();
  // Replies are keyed by the job's request id.
  s.scheduler = std::make_unique<JobScheduler>(
      [pool](std::function<void()> task) { pool->post(std::move(task)); }, *pool,
      config.queue_capacity, *s.backend, config.limits.max_path_points,
      [&s](const PlanJob& job, PlanResult&& result) { s.jobDone(job, std::move(result)); },
      &s.errors);

  if (config.ros2.enabled) {
    s.ros2_host = std::make_unique<Impl::Ros2Bridge>(s);
    auto face = ros2face::Ros2Face::create(config, s.participant, *s.ros2_host, s.log);
    if (!face) return face.status();
    s.ros2 = std::move(face).value();
  }

  if (!config.map_dir.empty()) {
    for (const auto& o : preloadMaps(s.registry, config.map_dir, config.grid_maps)) {
      if (o.loaded() && o.map.grid) {
        const common::GridCoverStats& g = o.map.grid->coverStats();
        s.log->info(
            "preloaded map '{}' v{} from {}: occupancy grid {}x{} ({} blocked cells, unknown "
            "= {}), {} circles, intrusion <= {:.4g}, robot radius {:.4g}, {} narrow passages "
            "reopened ({} still closed), converted in {:.0f} ms",
            o.map.id, o.map.version, o.file, o.map.grid->grid().width, o.map.grid->grid().height,
            g.blocked_cells, common::unknownPolicyName(o.map.grid->unknownPolicy()), g.circles,
            g.max_intrusion, o.map.grid->robotRadius(), g.passages_tightened,
            g.passages_still_closed, g.time_ms);
        s.publishEntries(o.map.id);
      } else if (o.loaded()) {
        s.log->info("preloaded map '{}' v{} ({} circles) from {}", o.map.id, o.map.version,
                    o.map.map->map().circles.size(), o.file);
        s.publishEntries(o.map.id);
      } else if (!o.ignored.empty()) {
        s.log->info("file {} skipped: {}", o.file, o.ignored);
      } else {
        s.log->error("map file {} skipped: {}", o.file, o.status.toString());
      }
    }
  }
  if (!config.map_store.empty()) {
    MapStoreLimits limits;
    limits.max_maps = config.max_maps;
    limits.versions_kept = config.map_versions_kept;
    limits.max_bytes = config.map_store_max_bytes;
    auto opened = MapStore::open(config.map_store, limits);
    if (!opened) return opened.status();
    s.store.emplace(std::move(opened).value());
    s.reloadStore();
  }
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

common::Status Server::run() {
  Impl& s = *impl_;
  const auto period = std::chrono::milliseconds(s.config.status_period_ms);
  s.publishStatus();
  s.log->info("hppmd ready: server id '{}', domain {}, {} maps, {} workers, queue capacity {}",
              s.server_id, s.config.domain_id, s.registry.size(), s.config.workers,
              s.config.queue_capacity);
  if (s.ros2) s.ros2->start();
  // Readiness marker on stdout for supervisors and the system-test fixture.
  std::printf("hppmd ready\n");
  std::fflush(stdout);

  auto next_status = Clock::now() + period;
  auto next_trim = Clock::now() + kHeapTrimPeriod;
  bool stopping = false;
  bool cancelled = false;
  Clock::time_point grace_end{};
  while (true) {
    auto now = Clock::now();
    const int stops = s.stop_requests.load();
    if (stops > 0 && !stopping) {
      stopping = true;
      s.shutting_down = true;
      s.scheduler->stopAccepting();
      if (s.ros2) s.ros2->stopAccepting();
      grace_end = now + std::chrono::milliseconds(s.config.shutdown_grace_ms);
      s.log->info("shutdown requested: {} accepted requests outstanding, grace {} ms",
                  s.scheduler->outstanding(), s.config.shutdown_grace_ms);
      s.publishStatus();
    }
    if (stopping) {
      if (s.scheduler->outstanding() == 0) break;
      if (!cancelled && (now >= grace_end || stops > 1)) {
        cancelled = true;
        s.log->warn("shutdown: cancelling {} outstanding requests", s.scheduler->outstanding());
        s.scheduler->cancelAll();
      }
    }
    if (now >= next_status) {
      s.publishStatus();
      next_status = now + period;
    }
    if (now >= next_trim) {
      const auto t0 = Clock::now();
      const bool released = releaseFreeHeap();
      s.log->debug("heap trim: {} in {:.2f} ms", released ? "memory returned" : "nothing to return",
                   std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      next_trim = now + kHeapTrimPeriod;
    }
    auto wake = std::min(next_status, next_trim);
    if (stopping) wake = std::min(wake, now + kShutdownPoll);
    if (s.holdingReplies()) wake = std::min(wake, now + kHeldPoll);
    s.waitset.wait(std::max(Clock::duration::zero(), wake - Clock::now()));
    s.stop_guard.reset();
    try {
      s.flushHeldReplies();
      s.takeRequests();
      s.takeUploads();
      s.takePeerEntries();
    } catch (const std::exception& e) {
      // Only allocation failure can get here; keep serving.
      s.errors.error(std::string("intake: ") + e.what());
    }
  }
  // Answer what arrived meanwhile (shutting_down), then the final status. Every accepted
  // job has completed: the ROS 2 face delivers its last replies and stops. Held replies
  // are written once their clients match, within kReplyHold.
  s.takeRequests();
  while (s.holdingReplies()) {
    s.flushHeldReplies();
    std::this_thread::sleep_for(kHeldPoll);
  }
  if (s.ros2) s.ros2->stop();
  s.publishStatus();
  s.log->info("shutdown complete: served {}, failed {}, rejected {}, dropped {}", s.served.load(),
              s.failed.load(), s.rejected.load(), s.dropped.load());
  return Status::ok();
}

void Server::requestStop() noexcept {
  impl_->stop_requests.fetch_add(1);
  impl_->stop_guard.trigger();
}

ServerCounters Server::counters() const {
  const Impl& s = *impl_;
  return {s.served.load(),  s.failed.load(),     s.rejected.load(),
          s.dropped.load(), s.duplicates.load(), s.busy.load()};
}

}  // namespace hppm::server
