#include "hppm/client/client.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>
#include <unordered_map>
#include <utility>

#include "hppm/common/map_id.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/dds/entities.hpp"

namespace hppm::client {

using common::PlanResult;
using common::Result;
using common::Status;
using common::StatusCode;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

PlanResult failure(StatusCode code, std::string message) {
  PlanResult r;
  r.status = code;
  r.message = std::move(message);
  return r;
}

std::string ms(std::chrono::milliseconds t) {
  return std::to_string(t.count()) + " ms";
}

// Runs a user callback; user exceptions must not escape onto the receive thread.
void deliver(const std::function<void(PlanResult)>& done, PlanResult result) noexcept {
  try {
    done(std::move(result));
  } catch (...) {  // NOLINT(bugprone-empty-catch): documented: dropped
  }
}

ServerInfo toInfo(const dds::ServerStatusMsg& m) {
  ServerInfo s;
  s.server_id = m.server_id;
  s.version = m.version;
  s.uptime_s = m.uptime_s;
  s.maps_held = m.maps_held;
  s.workers = m.workers;
  s.queue_depth = m.queue_depth;
  s.queue_capacity = m.queue_capacity;
  s.requests_served = m.requests_served;
  s.requests_failed = m.requests_failed;
  s.requests_rejected = m.requests_rejected;
  s.samples_dropped = m.samples_dropped;
  s.latency_p50_ms = m.latency_p50_ms;
  s.latency_p90_ms = m.latency_p90_ms;
  s.latency_p99_ms = m.latency_p99_ms;
  s.shutting_down = m.shutting_down;
  s.in_flight = m.in_flight;
  for (const auto& h : m.maps) s.maps.push_back({h.map_id, h.version, h.digest});
  s.maps_listed_all = m.maps_listed_all;
  return s;
}

// Tokens of the receive thread's waitset.
constexpr std::intptr_t kWake = 0;
constexpr std::intptr_t kReplies = 1;
constexpr std::intptr_t kAcks = 2;
constexpr std::intptr_t kStatus = 3;
constexpr std::intptr_t kRegistry = 4;
// Versions of one map id whose entries the client keeps for checking replies.
constexpr std::size_t kVersionsKept = 4;
// Upload tries when a server already holds the version with other content.
constexpr int kUploadTries = 6;

}  // namespace

struct Client::Impl {
  struct Pending {
    dds::PlanRequestMsg request;
    bool sent = false;
    std::string server;            // server_id it was sent to
    std::uint64_t server_pub = 0;  // that server's status writer (its incarnation)
    Clock::time_point deadline;
    std::chrono::milliseconds timeout{0};
    std::function<void(PlanResult)> done;
    // An ok reply whose map entry has not arrived yet (checked when it does).
    std::optional<dds::PlanReplyMsg> parked;
    std::string lost_note;                 // why it was resent, for a later timeout message
    std::set<std::string> busy_at;         // servers that answered busy (queue full): not again
    std::optional<PlanResult> busy_reply;  // the last busy answer, returned if no one else can
  };

  struct Server {
    dds::ServerStatusMsg status;
    std::uint64_t publisher = 0;  // status writer's instance handle: the process
    std::optional<dds::ClientId> participant;
    bool alive = true;
    std::size_t outstanding = 0;  // this client's requests it has not answered
    std::uint64_t last_pick = 0;  // when it was last chosen (ties go to the longest unused)
    std::uint64_t samples = 0;    // status samples received from it
  };

  struct Entry {
    dds::MapEntryMsg msg;
    std::shared_ptr<const common::PreparedMap> prepared;  // built on first check
  };

  ClientOptions options;
  dds::Participant participant;
  dds::Writer<dds::PlanRequestMsg> request_writer;
  // Made on the first upload: an identity without the map-operator grant (DDS Security)
  // may not even create the topic, and still plans.
  std::mutex upload_mutex;
  std::optional<dds::Writer<dds::MapUploadMsg>> upload_writer;
  dds::Reader<dds::PlanReplyMsg> reply_reader;
  // Made with the upload writer; ack_ready tells the receive thread it exists.
  std::optional<dds::Reader<dds::MapUploadAckMsg>> ack_reader;
  std::atomic<bool> ack_ready{false};
  dds::Reader<dds::ServerStatusMsg> status_reader;
  dds::Reader<dds::MapEntryMsg> registry_reader;
  dds::GuardCondition wake;
  dds::WaitSet waitset;
  dds::ClientId id{};

  std::atomic<std::uint64_t> next_seq{1};
  std::atomic<bool> stopping{false};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> resent{0};
  std::atomic<std::uint64_t> busy_resent{0};
  std::thread receiver;

  mutable std::mutex mutex;
  std::condition_variable changed;  // connection state, acks, status, registry
  bool alive = false;               // at least one usable server
  std::uint64_t generation = 0;
  std::uint64_t status_samples = 0;
  std::map<std::string, Server> servers;
  std::set<std::string> usable;  // alive, not stopping, both directions matched
  std::unordered_map<std::uint64_t, Pending> pending;
  std::unordered_map<std::uint64_t, std::vector<dds::MapUploadAckMsg>> acks;
  std::unordered_map<std::uint64_t, dds::ClientId> reply_writers;  // handle -> participant
  std::map<std::string, std::map<std::uint32_t, Entry>> registry;
  std::map<std::string, std::uint32_t> uploaded;  // acked uploads of this client
  std::uint64_t rr = 0;                           // choices made so far (Server::last_pick)
  std::vector<dds::PlanRequestMsg> outbox;        // reassigned after a busy reply, to be sent

  Impl(ClientOptions o, dds::Participant p, dds::Writer<dds::PlanRequestMsg> rw,
       dds::Reader<dds::PlanReplyMsg> rr_, dds::Reader<dds::ServerStatusMsg> sr,
       dds::Reader<dds::MapEntryMsg> reg, dds::GuardCondition g, dds::WaitSet ws)
      : options(std::move(o)),
        participant(std::move(p)),
        request_writer(std::move(rw)),
        reply_reader(std::move(rr_)),
        status_reader(std::move(sr)),
        registry_reader(std::move(reg)),
        wake(std::move(g)),
        waitset(std::move(ws)) {
    id = request_writer.guid();
  }

  ~Impl() {
    stopping = true;
    wake.trigger();
    if (receiver.joinable()) receiver.join();
    std::unordered_map<std::uint64_t, Pending> left;
    {
      std::lock_guard lock(mutex);
      left.swap(pending);
    }
    for (auto& [seq, p] : left) {
      deliver(p.done, failure(StatusCode::Cancelled, "client destroyed before the reply"));
    }
    changed.notify_all();
  }

  void event(const ServerEvent& e) noexcept {
    if (!options.on_server_event) return;
    try {
      options.on_server_event(e);
    } catch (...) {  // NOLINT(bugprone-empty-catch): documented: dropped
    }
  }

  // ---- receive thread --------------------------------------------------------------------

  void run() noexcept {
    auto next_poll = Clock::now();
    while (!stopping) {
      waitset.wait(nextWait());
      wake.reset();
      try {
        std::vector<std::pair<Pending, PlanResult>> done;
        std::vector<ServerEvent> events;
        takeRegistry(done);
        takeStatus(events, done);
        takeReplies(done);
        takeAcks();
        if (Clock::now() >= next_poll) {  // matching: polled, it has no sample to wake us
          updateUsable();
          next_poll = Clock::now() + 20ms;
        }
        sendUnsent(done);
        expire(done);
        for (auto& e : events) event(e);
        for (auto& [p, r] : done) deliver(p.done, std::move(r));
      } catch (...) {
        // Only std::bad_alloc can get here; keep the thread alive and try again.
        std::this_thread::sleep_for(10ms);
      }
    }
  }

  std::chrono::nanoseconds nextWait() {
    auto wait = std::chrono::nanoseconds(20ms);
    const auto now = Clock::now();
    std::lock_guard lock(mutex);
    for (const auto& [seq, p] : pending) {
      wait = std::min<std::chrono::nanoseconds>(wait, std::max(p.deadline - now, 0ns));
    }
    return wait;
  }

  // The server's requests (sent, unanswered) are resent elsewhere or fail. Under the mutex.
  ServerEvent loseLocked(const std::string& sid, ServerEvent::Kind kind, const std::string& why,
                         std::vector<std::pair<Pending, PlanResult>>& done) {
    ServerEvent e;
    e.kind = kind;
    e.server_id = sid;
    e.reason = why;
    usable.erase(sid);
    alive = !usable.empty();
    bool other = false;
    for (const auto& u : usable) other = other || u != sid;
    for (auto it = pending.begin(); it != pending.end();) {
      Pending& p = it->second;
      if (!p.sent || p.server != sid) {
        ++it;
        continue;
      }
      ++e.requests_outstanding;
      if (options.failover && other) {
        p.sent = false;  // sendUnsent() picks another server
        p.lost_note = "server '" + sid + "' " + why + ", resent";
        ++e.requests_resent;
        ++resent;
        ++it;
        continue;
      }
      done.emplace_back(std::move(p),
                        failure(StatusCode::ShuttingDown,
                                "server lost (" + why + ") before replying: '" + sid + "'" +
                                    (options.failover ? ", no other server" : "")));
      it = pending.erase(it);
    }
    auto s = servers.find(sid);
    if (s != servers.end()) s->second.outstanding = 0;
    return e;
  }

  void takeStatus(std::vector<ServerEvent>& events,
                  std::vector<std::pair<Pending, PlanResult>>& done) {
    auto samples = status_reader.take(64);
    if (samples.empty()) return;
    std::vector<std::pair<std::uint64_t, std::optional<dds::ClientId>>> who;
    for (const auto& s : samples) {
      if (s.valid_data) who.emplace_back(s.publication_handle, std::nullopt);
    }
    for (auto& [h, p] : who) p = status_reader.writerParticipant(h);
    std::lock_guard lock(mutex);
    std::size_t w = 0;
    // A writer gone (deleted, liveliness expired): DDS marks the instance not alive on its
    // newest unread sample, which is a data sample when the server's last status had not been
    // taken yet (it publishes every 100 ms), else a sample without data. Either is the loss;
    // reading it only off the data-less kind missed it, and the pending requests waited for
    // their deadline instead (a Client test, 1 run in many under load).
    auto lost = [&](const std::string& sid) {
      auto it = servers.find(sid);
      if (it == servers.end() || !it->second.alive) return;
      it->second.alive = false;
      events.push_back(
          loseLocked(sid, ServerEvent::Kind::Lost, "liveliness expired or stopped", done));
    };
    for (auto& s : samples) {
      const std::string sid = s.msg.server_id;
      if (!s.valid_data) {
        if (!s.instance_alive) lost(sid);
        continue;
      }
      const auto participant_key = who[w++].second;
      if (!s.status) {  // malformed status: ignore its content
        if (!s.instance_alive) lost(sid);
        continue;
      }
      auto it = servers.find(sid);
      ++status_samples;
      if (it == servers.end()) {
        it = servers.emplace(sid, Server{}).first;
        it->second.publisher = s.publication_handle;
        events.push_back({ServerEvent::Kind::Joined, sid, "", 0, 0});
      } else if (it->second.publisher != s.publication_handle) {
        // A new process under the same id: the old one's requests are lost.
        events.push_back(
            loseLocked(sid, ServerEvent::Kind::Restarted, "restarted (new process)", done));
        it->second.publisher = s.publication_handle;
        it->second.alive = true;
      } else if (!it->second.alive) {
        it->second.alive = true;
        events.push_back({ServerEvent::Kind::Joined, sid, "", 0, 0});
      }
      it->second.status = std::move(s.msg);
      ++it->second.samples;
      if (participant_key) it->second.participant = participant_key;
      if (it->second.status.shutting_down) usable.erase(sid);
      if (!s.instance_alive) lost(sid);
    }
    alive = !usable.empty();
    changed.notify_all();
  }

  // Which servers can take a request now: alive, not stopping, its request reader matched
  // to our writer and its reply writer to our reader.
  void updateUsable() {
    const auto readers = request_writer.matchedReaderParticipants();
    const auto writers = reply_reader.matchedWriterParticipants();
    auto has = [](const std::vector<dds::ClientId>& v, const dds::ClientId& x) {
      return std::find(v.begin(), v.end(), x) != v.end();
    };
    std::lock_guard lock(mutex);
    const bool was = alive;
    const std::size_t before = usable.size();
    for (auto& [sid, s] : servers) {
      const bool ok = s.alive && !s.status.shutting_down && s.participant &&
                      has(readers, *s.participant) && has(writers, *s.participant);
      if (ok && !usable.count(sid)) {
        usable.insert(sid);
        ++generation;
      } else if (!ok) {
        usable.erase(sid);
      }
    }
    alive = !usable.empty();
    if (was != alive || before != usable.size()) changed.notify_all();
  }

  // The newest version of `map_id` any usable server lists (0 = none lists it).
  std::uint32_t newestListedLocked(const std::string& map_id) const {
    std::uint32_t v = 0;
    for (const auto& sid : usable) {
      for (const auto& h : servers.at(sid).status.maps) {
        if (h.map_id == map_id) v = std::max(v, h.version);
      }
    }
    return v;
  }

  // Chooses the server for a request: the least loaded usable server that lists the map at
  // the wanted version; when none does, the least loaded usable one (it answers why).
  // Load = (its queue + running jobs + our unanswered requests there) / workers.
  // `busy_at` (servers that answered busy): never chosen, and then only a server listing
  // the map version is (null when there is none).
  const std::string* chooseLocked(const std::string& map_id, std::uint32_t version,
                                  const std::set<std::string>& busy_at = {}) {
    const std::uint32_t want = version != 0 ? version : newestListedLocked(map_id);
    const std::string* best = nullptr;
    double best_load = 0.0;
    bool best_holds = false;
    std::uint64_t best_pick = 0;
    for (const auto& sid : usable) {
      if (busy_at.count(sid)) continue;
      const Server& s = servers.at(sid);
      bool holds = false;
      for (const auto& h : s.status.maps) {
        holds = holds || (h.map_id == map_id && (want == 0 || h.version == want));
      }
      if (!busy_at.empty() && !holds) continue;
      const double load =
          (static_cast<double>(s.status.queue_depth) + s.status.in_flight + s.outstanding) /
          std::max<std::uint32_t>(1, s.status.workers);
      // Ties go to the server chosen longest ago, so equally loaded servers share the work.
      const bool better = best == nullptr || (holds && !best_holds) ||
                          (holds == best_holds &&
                           (load < best_load || (load == best_load && s.last_pick < best_pick)));
      if (better) {
        best = &sid;
        best_load = load;
        best_holds = holds;
        best_pick = s.last_pick;
      }
    }
    if (best != nullptr) servers.at(*best).last_pick = ++rr;
    return best;
  }

  void sendUnsent(std::vector<std::pair<Pending, PlanResult>>& done) {
    std::vector<dds::PlanRequestMsg> to_send;
    {
      std::lock_guard lock(mutex);
      to_send.swap(outbox);
      for (auto it = pending.begin(); it != pending.end() && !usable.empty();) {
        Pending& p = it->second;
        if (p.sent) {
          ++it;
          continue;
        }
        const std::string* sid = chooseLocked(p.request.map_id, p.request.map_version, p.busy_at);
        if (sid != nullptr) {
          assignLocked(p, *sid);
          to_send.push_back(p.request);
        } else if (p.busy_reply) {
          // Resent after a busy reply, that server lost, and every other one was busy (it
          // would drop the same request id as a duplicate): the busy answer stands.
          PlanResult r = std::move(*p.busy_reply);
          done.emplace_back(std::move(p), std::move(r));
          it = pending.erase(it);
          continue;
        }
        ++it;
      }
    }
    for (auto& r : to_send) send(r, done);
  }

  void assignLocked(Pending& p, const std::string& sid) {
    Server& s = servers.at(sid);
    p.sent = true;
    p.server = sid;
    p.server_pub = s.publisher;
    p.request.target_server = sid;
    ++s.outstanding;
  }

  void answeredLocked(const Pending& p) {
    auto s = servers.find(p.server);
    if (s != servers.end() && s->second.publisher == p.server_pub && s->second.outstanding > 0) {
      --s->second.outstanding;
    }
  }

  void takeReplies(std::vector<std::pair<Pending, PlanResult>>& done) {
    auto replies = reply_reader.take(256);
    if (replies.empty()) return;
    // Which participant wrote each reply (cached per writer).
    std::vector<std::optional<dds::ClientId>> from(replies.size());
    for (std::size_t i = 0; i < replies.size(); ++i) {
      const std::uint64_t h = replies[i].publication_handle;
      {
        std::lock_guard lock(mutex);
        auto c = reply_writers.find(h);
        if (c != reply_writers.end()) {
          from[i] = c->second;
          continue;
        }
      }
      from[i] = reply_reader.writerParticipant(h);
      if (from[i]) {
        std::lock_guard lock(mutex);
        if (reply_writers.size() > 4096) reply_writers.clear();
        reply_writers[h] = *from[i];
      }
    }
    for (std::size_t i = 0; i < replies.size(); ++i) complete(std::move(replies[i]), from[i], done);
  }

  // One reply: accepted only for a request in flight, from the participant of the server
  // it went to, for the map asked for; an ok path is checked against the map entry.
  void complete(dds::Received<dds::PlanReplyMsg> r, const std::optional<dds::ClientId>& from,
                std::vector<std::pair<Pending, PlanResult>>& done) {
    std::unique_lock lock(mutex);
    auto it = pending.find(r.msg.seq);
    if (it == pending.end() || !it->second.sent) {
      ++dropped;  // late, duplicate, or for no request of ours
      return;
    }
    Pending& p = it->second;
    auto s = servers.find(p.server);
    if (!from || s == servers.end() || !s->second.participant || *from != *s->second.participant) {
      ++dropped;  // not from the server the request went to: forged or stray
      return;
    }
    if (!r.status) {
      answeredLocked(p);
      done.emplace_back(std::move(p),
                        failure(StatusCode::Internal, "malformed reply: " + r.status.toString()));
      pending.erase(it);
      return;
    }
    if (r.msg.map_id != p.request.map_id ||
        (p.request.map_version != 0 && r.msg.map_version != p.request.map_version &&
         r.msg.result.status == StatusCode::Ok)) {
      ++dropped;
      return;
    }
    if (r.msg.result.status == StatusCode::ShuttingDown && options.failover) {
      // The server is stopping: another one can take it.
      usable.erase(p.server);
      bool other = !usable.empty();
      if (other) {
        answeredLocked(p);
        p.sent = false;
        p.lost_note = "server '" + p.server + "' shutting down, resent";
        ++resent;
        return;
      }
    }
    if (r.msg.result.status == StatusCode::Busy && options.failover) {
      // Queue full there: another usable server listing the map version takes it (its own
      // de-duplication has not seen this id), before the deadline; when none can, the
      // busy answer is returned, naming every server that was busy.
      answeredLocked(p);
      p.busy_at.insert(p.server);
      const std::string* other = chooseLocked(p.request.map_id, p.request.map_version, p.busy_at);
      if (other != nullptr) {
        p.lost_note = "busy at '" + p.server + "', resent";
        p.busy_reply = std::move(r.msg.result);
        assignLocked(p, *other);
        outbox.push_back(p.request);
        ++resent;
        ++busy_resent;
        wake.trigger();
        return;
      }
      if (p.busy_at.size() > 1) {
        std::string names;
        for (const auto& b : p.busy_at) names += (names.empty() ? "'" : ", '") + b + "'";
        r.msg.result.message += " (busy at every server holding the map: " + names + ")";
      }
      done.emplace_back(std::move(p), std::move(r.msg.result));
      pending.erase(it);
      return;
    }
    if (r.msg.result.status == StatusCode::Ok && options.verify_paths) {
      const std::uint64_t seq = r.msg.seq;
      p.parked = std::move(r.msg);
      lock.unlock();
      checkParked(seq, done);
      return;
    }
    answeredLocked(p);
    done.emplace_back(std::move(p), std::move(r.msg.result));
    pending.erase(it);
  }

  // The prepared map of (id, version) from the registry; null when not held yet.
  std::shared_ptr<const common::PreparedMap> preparedLocked(const std::string& map_id,
                                                            std::uint32_t version) {
    auto m = registry.find(map_id);
    if (m == registry.end()) return nullptr;
    auto v = m->second.find(version);
    if (v == m->second.end()) return nullptr;
    if (!v->second.prepared) {
      auto built = common::PreparedMap::build(v->second.msg.map);
      if (!built) return nullptr;
      v->second.prepared = built.value();
    }
    return v->second.prepared;
  }

  bool gridCoverLocked(const std::string& map_id, std::uint32_t version) const {
    auto m = registry.find(map_id);
    if (m == registry.end()) return false;
    auto v = m->second.find(version);
    return v != m->second.end() && v->second.msg.grid_cover;
  }

  // A grid map's path (the grid is not on the wire): its ends and that it stays inside the
  // bounds; its clearance is the server's grid check.
  static Status checkEnds(const common::Map& map, const common::Polyline& path, common::Vec2 a,
                          common::Vec2 b) {
    if (path.size() < 2) return {StatusCode::InvalidPath, "fewer than 2 vertices"};
    if (!(path.front() == a) || !(path.back() == b)) {
      return {StatusCode::InvalidPath, "does not run from the query's start to its goal"};
    }
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (!map.bounds.contains(path[i])) {
        return {StatusCode::InvalidPath, "vertex " + std::to_string(i) + " outside the bounds"};
      }
    }
    return {};
  }

  // Completes a parked ok reply once its map entry is held: the path is checked on it.
  void checkParked(std::uint64_t seq, std::vector<std::pair<Pending, PlanResult>>& done) {
    std::lock_guard lock(mutex);
    auto it = pending.find(seq);
    if (it == pending.end() || !it->second.parked) return;
    Pending& p = it->second;
    const dds::PlanReplyMsg& reply = *p.parked;
    auto map = preparedLocked(reply.map_id, reply.map_version);
    if (!map) return;  // waits for the registry (or its deadline)
    PlanResult result = std::move(p.parked->result);
    p.parked.reset();
    if (Status st = gridCoverLocked(reply.map_id, reply.map_version)
                        ? checkEnds(map->map(), result.path, p.request.request.start,
                                    p.request.request.goal)
                        : common::validatePath(*map, result.path, p.request.request.start,
                                               p.request.request.goal);
        !st) {
      result = failure(StatusCode::InvalidPath,
                       "client check: the path does not hold on map '" + p.request.map_id + "' v" +
                           std::to_string(reply.map_version) + ": " + st.message());
    }
    answeredLocked(p);
    done.emplace_back(std::move(p), std::move(result));
    pending.erase(it);
  }

  void takeRegistry(std::vector<std::pair<Pending, PlanResult>>& done) {
    auto entries = registry_reader.take(64);
    if (entries.empty()) return;
    std::vector<std::uint64_t> parked;
    {
      std::lock_guard lock(mutex);
      for (auto& e : entries) {
        if (!e.status) continue;
        auto& versions = registry[e.msg.map.name];
        // A restarted server without a store may number afresh: the newest sample wins.
        versions[e.msg.version] = Entry{std::move(e.msg), nullptr};
        while (versions.size() > kVersionsKept) versions.erase(versions.begin());
      }
      for (const auto& [seq, p] : pending) {
        if (p.parked) parked.push_back(seq);
      }
      changed.notify_all();
    }
    for (auto seq : parked) checkParked(seq, done);
  }

  void takeAcks() {
    if (!ack_ready.load()) return;
    auto samples = ack_reader->take();
    if (samples.empty()) return;
    std::lock_guard lock(mutex);
    for (auto& a : samples) {
      auto it = acks.find(a.msg.seq);
      if (it == acks.end()) continue;
      if (!a.status) {
        a.msg.status = Status(StatusCode::Internal, "malformed ack: " + a.status.toString());
      }
      it->second.push_back(std::move(a.msg));
    }
    changed.notify_all();
  }

  void expire(std::vector<std::pair<Pending, PlanResult>>& done) {
    const auto now = Clock::now();
    std::lock_guard lock(mutex);
    for (auto it = pending.begin(); it != pending.end();) {
      Pending& p = it->second;
      if (p.deadline > now) {
        ++it;
        continue;
      }
      std::string why;
      if (p.parked) {
        why = "reply not verifiable within " + ms(p.timeout) + ": map '" + p.request.map_id +
              "' v" + std::to_string(p.parked->map_version) + " is not in the registry";
        done.emplace_back(std::move(p), failure(StatusCode::Internal, why));
      } else {
        why = p.sent ? "no reply within " + ms(p.timeout)
                     : "no hppm server available within " + ms(p.timeout);
        if (!p.lost_note.empty()) why += " (" + p.lost_note + ")";
        done.emplace_back(std::move(p), failure(StatusCode::Timeout, why));
      }
      if (done.back().first.sent) answeredLocked(done.back().first);
      it = pending.erase(it);
    }
  }

  // Writes a request; on failure completes it with the write's status.
  void send(const dds::PlanRequestMsg& request, std::vector<std::pair<Pending, PlanResult>>& done) {
    Status s = request_writer.write(request);
    if (s) return;
    std::lock_guard lock(mutex);
    auto it = pending.find(request.seq);
    if (it == pending.end()) return;
    answeredLocked(it->second);
    done.emplace_back(std::move(it->second),
                      failure(s.code(), "sending the request: " + s.message()));
    pending.erase(it);
  }

  // ---- calls -------------------------------------------------------------------------------

  void submit(const PlanQuery& q, std::chrono::milliseconds timeout,
              std::function<void(PlanResult)> done) {
    Pending p;
    p.request.client_id = id;
    p.request.seq = next_seq++;
    p.request.map_id = q.map_id;
    p.request.map_version = q.map_version;
    p.request.request = {q.start, q.goal, q.options};
    p.deadline = Clock::now() + timeout;
    p.timeout = timeout;
    p.done = std::move(done);
    // The server would refuse it the same way (common::validateMapId); no round trip.
    if (Status s = common::validateMapId(q.map_id); !s) {
      deliver(p.done, failure(s.code(), s.message()));
      return;
    }
    std::optional<dds::PlanRequestMsg> request;
    {
      std::lock_guard lock(mutex);
      if (const std::string* sid = chooseLocked(q.map_id, q.map_version)) {
        assignLocked(p, *sid);
        request = p.request;
      }
      pending.emplace(p.request.seq, std::move(p));
    }
    if (request) {
      std::vector<std::pair<Pending, PlanResult>> failed;
      send(*request, failed);
      for (auto& [f, r] : failed) deliver(f.done, std::move(r));
    } else {
      wake.trigger();  // the receive thread recomputes its wait and sends on connection
    }
  }

  bool waitAlive(Clock::time_point deadline) {
    std::unique_lock lock(mutex);
    return changed.wait_until(lock, deadline, [&] { return alive || stopping; }) && alive;
  }

  // Whether every map the usable servers list is in the registry at that version, and
  // every map this client uploaded at least at its acknowledged version.
  bool registryCompleteLocked() const {
    for (const auto& sid : usable) {
      for (const auto& h : servers.at(sid).status.maps) {
        auto m = registry.find(h.map_id);
        if (m == registry.end() || !m->second.count(h.version)) return false;
      }
    }
    for (const auto& [name, version] : uploaded) {
      auto m = registry.find(name);
      if (m == registry.end() || m->second.rbegin()->first < version) return false;
    }
    return true;
  }

  // The newest version of each map some usable server lists (all entries when no status
  // lists maps: a stand-in server).
  std::vector<std::pair<std::string, const dds::MapEntryMsg*>> listedLocked() const {
    std::map<std::string, std::uint32_t> listed;
    bool any_list = false;
    for (const auto& sid : usable) {
      const auto& st = servers.at(sid).status;
      any_list = any_list || !st.maps.empty() || st.maps_held == 0;
      for (const auto& h : st.maps) listed[h.map_id] = std::max(listed[h.map_id], h.version);
    }
    std::vector<std::pair<std::string, const dds::MapEntryMsg*>> out;
    for (const auto& [name, versions] : registry) {
      if (versions.empty()) continue;
      if (!any_list) {
        out.emplace_back(name, &versions.rbegin()->second.msg);
        continue;
      }
      auto l = listed.find(name);
      if (l == listed.end()) continue;
      auto v = versions.find(l->second);
      out.emplace_back(name, v != versions.end() ? &v->second.msg : &versions.rbegin()->second.msg);
    }
    return out;
  }
};

// ---- Client ----------------------------------------------------------------------------------

Result<Client> Client::create(ClientOptions options) {
  auto participant = dds::Participant::create(options.domain_id);
  if (!participant) return participant.status();
  auto& p = participant.value();
  auto request_writer = dds::Writer<dds::PlanRequestMsg>::create(p);
  if (!request_writer) return request_writer.status();
  const dds::ClientId id = request_writer.value().guid();
  dds::ReaderOptions mine;
  mine.only_client = id;
  mine.limits.max_path_points = options.max_path_points;
  auto reply_reader = dds::Reader<dds::PlanReplyMsg>::create(p, mine);
  if (!reply_reader) return reply_reader.status();
  dds::ReaderOptions states;
  states.instance_states = true;
  auto status_reader = dds::Reader<dds::ServerStatusMsg>::create(p, states);
  if (!status_reader) return status_reader.status();
  auto registry_reader = dds::Reader<dds::MapEntryMsg>::create(p);
  if (!registry_reader) return registry_reader.status();
  auto guard = dds::GuardCondition::create(p);
  if (!guard) return guard.status();
  auto ws = dds::WaitSet::create(p);
  if (!ws) return ws.status();
  for (Status s :
       {ws.value().attach(guard.value(), kWake), ws.value().attach(reply_reader.value(), kReplies),
        ws.value().attach(status_reader.value(), kStatus),
        ws.value().attach(registry_reader.value(), kRegistry)}) {
    if (!s) return s;
  }
  auto impl = std::make_unique<Impl>(
      std::move(options), std::move(participant).value(), std::move(request_writer).value(),
      std::move(reply_reader).value(), std::move(status_reader).value(),
      std::move(registry_reader).value(), std::move(guard).value(), std::move(ws).value());
  Impl* raw = impl.get();
  impl->receiver = std::thread([raw] { raw->run(); });
  return Client(std::move(impl));
}

Client::Client(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;
Client::~Client() = default;

Status Client::connect(std::chrono::milliseconds timeout) {
  if (impl_->waitAlive(Clock::now() + timeout)) return {};
  return {StatusCode::Timeout, "no hppm server on DDS domain " +
                                   std::to_string(impl_->options.domain_id) + " within " +
                                   ms(timeout)};
}

bool Client::connected() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->alive;
}

std::uint64_t Client::serverGeneration() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->generation;
}

std::vector<ServerInfo> Client::servers() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<ServerInfo> out;
  for (const auto& [sid, s] : impl_->servers) {
    out.push_back(toInfo(s.status));
    out.back().alive = s.alive;
    out.back().ready = impl_->usable.count(sid) > 0;
  }
  return out;
}

std::uint64_t Client::droppedReplies() const {
  return impl_->dropped.load();
}

std::uint64_t Client::resentRequests() const {
  return impl_->resent.load();
}

std::uint64_t Client::busyResentRequests() const {
  return impl_->busy_resent.load();
}

Result<std::uint32_t> Client::uploadMap(const common::Map& map) {
  return uploadMap(map, impl_->options.default_timeout);
}

Result<std::uint32_t> Client::uploadMap(const common::Map& map, std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  // As the server answers an unsafe id, without waiting for one.
  if (Status s = common::validateMapId(map.name, "map_id", StatusCode::InvalidMap); !s) return s;
  const auto deadline = Clock::now() + timeout;
  std::unique_lock upload_lock(m.upload_mutex);  // one upload at a time per client
  if (!m.upload_writer) {
    auto w = dds::Writer<dds::MapUploadMsg>::create(m.participant);
    if (!w) {
      return Status(w.status().code(),
                    "cannot upload maps (with DDS Security: this identity's grant has no "
                    "map upload, e.g. a planner-client): " +
                        w.status().message());
    }
    dds::ReaderOptions mine;
    mine.only_client = m.id;
    auto a = dds::Reader<dds::MapUploadAckMsg>::create(m.participant, mine);
    if (!a) return a.status();
    if (Status s = m.waitset.attach(a.value(), kAcks); !s) return s;
    m.ack_reader.emplace(std::move(a).value());
    m.ack_ready = true;
    m.upload_writer.emplace(std::move(w).value());
  }
  if (!m.waitAlive(deadline)) {
    return Status(StatusCode::Timeout, "no hppm server available within " + ms(timeout));
  }
  while (m.upload_writer->matchedReaders() == 0 || m.ack_reader->matchedWriters() == 0) {
    if (Clock::now() >= deadline) {
      return Status(StatusCode::Timeout, "map upload topics not matched within " + ms(timeout));
    }
    std::this_thread::sleep_for(2ms);
  }
  // The version: the newest any server lists (or this client holds) + 1.
  std::uint32_t version = 0;
  {
    std::lock_guard lock(m.mutex);
    version = m.newestListedLocked(map.name);
    auto r = m.registry.find(map.name);
    if (r != m.registry.end() && !r->second.empty()) {
      version = std::max(version, r->second.rbegin()->first);
    }
    auto u = m.uploaded.find(map.name);
    if (u != m.uploaded.end()) version = std::max(version, u->second);
  }
  // Seeded per client and call: racing uploaders (maybe in one process) back off differently.
  std::uint32_t who = 2166136261u;  // FNV-1a of the client id (its GUID: prefix per participant)
  for (std::uint8_t b : m.id) who = (who ^ b) * 16777619u;
  std::seed_seq seed{who, static_cast<std::uint32_t>(Clock::now().time_since_epoch().count())};
  std::mt19937 jitter(seed);
  Status last;
  for (int attempt = 0; attempt < kUploadTries; ++attempt) {
    if (version == UINT32_MAX) {
      return Status(StatusCode::MapVersionMismatch, "version: no newer version possible");
    }
    ++version;
    dds::MapUploadMsg msg;
    msg.client_id = m.id;
    msg.seq = m.next_seq++;
    msg.version = version;
    msg.map = map;
    std::set<std::string> targets;
    {
      std::lock_guard lock(m.mutex);
      targets = m.usable;
      m.acks.emplace(msg.seq, std::vector<dds::MapUploadAckMsg>{});
    }
    if (Status s = m.upload_writer->write(msg); !s) {
      std::lock_guard lock(m.mutex);
      m.acks.erase(msg.seq);
      return s;
    }
    // Wait for an ack from every target, or until one of them is lost (then the upload is
    // not acknowledged: that server may hold it or not, and may hold another content under
    // this version; see docs/multi-server.md "Racing uploads").
    std::unique_lock lock(m.mutex);
    std::string lost;
    auto complete = [&] {
      if (m.stopping) return true;
      const auto& got = m.acks[msg.seq];
      std::set<std::string> from;
      for (const auto& a : got) from.insert(a.server_id);
      bool all = true;
      for (const auto& t : targets) {
        if (from.count(t)) continue;
        if (!m.usable.count(t)) {
          lost = t;
          return true;
        }
        all = false;
      }
      return all;
    };
    m.changed.wait_until(lock, deadline, complete);
    const bool all = complete() && lost.empty();
    std::vector<dds::MapUploadAckMsg> got = std::move(m.acks[msg.seq]);
    m.acks.erase(msg.seq);
    lock.unlock();
    if (m.stopping) return Status(StatusCode::Cancelled, "client destroyed");
    if (got.empty() && lost.empty()) {
      return Status(StatusCode::Timeout, "no upload acknowledgement within " + ms(timeout));
    }
    bool mismatch = false;
    std::uint32_t newest = 0;
    std::optional<Status> refused;
    std::uint32_t agreed = 0;
    bool agree = true;
    for (const auto& a : got) {
      if (!a.status) {
        if (a.status.code() == StatusCode::MapVersionMismatch) {
          mismatch = true;
          newest = std::max(newest, a.version);
          last = a.status;
        } else if (!refused) {
          refused = a.status;
        }
        continue;
      }
      if (agreed != 0 && a.version != agreed) agree = false;
      agreed = a.version;
    }
    if (refused) return *refused;
    if (!mismatch && !lost.empty()) {
      return Status(StatusCode::ShuttingDown,
                    "upload of map '" + map.name + "' v" + std::to_string(version) +
                        " not acknowledged: server '" + lost +
                        "' was lost before acknowledging it (the others may hold it; upload "
                        "again)");
    }
    if (!mismatch && agree && all) {
      std::lock_guard ulock(m.mutex);
      m.uploaded[map.name] = agreed;
      return agreed;
    }
    if (!mismatch && agree) {
      std::string missing;
      lock.lock();
      for (const auto& t : targets) {
        bool acked = false;
        for (const auto& a : got) acked = acked || a.server_id == t;
        if (!acked && m.usable.count(t)) missing += (missing.empty() ? "'" : ", '") + t + "'";
      }
      lock.unlock();
      return Status(StatusCode::Timeout, "no upload acknowledgement from server " + missing +
                                             " within " + ms(timeout) + " (others hold v" +
                                             std::to_string(agreed) + ")");
    }
    // A server holds this version already (another uploader was first): next number.
    version = std::max(version, newest);
    if (Clock::now() >= deadline) break;
    // Racing uploaders retry at different moments, more spread out with every try.
    std::this_thread::sleep_for(std::chrono::milliseconds((1 + jitter() % 20) * (attempt + 1)));
  }
  return last ? Status(StatusCode::MapVersionMismatch,
                       "upload of map '" + map.name + "' kept meeting newer versions (" +
                           std::to_string(kUploadTries) + " tries): " + last.message())
              : Status(StatusCode::Timeout, "no upload acknowledgement within " + ms(timeout));
}

Result<std::vector<MapInfo>> Client::listMaps() {
  return listMaps(impl_->options.default_timeout);
}

Result<std::vector<MapInfo>> Client::listMaps(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  const auto deadline = Clock::now() + timeout;
  if (!m.waitAlive(deadline)) {
    return Status(StatusCode::Timeout, "no hppm server available within " + ms(timeout));
  }
  std::unique_lock lock(m.mutex);
  // The registry is TRANSIENT_LOCAL: the held maps arrive shortly after matching. Complete
  // means every map the servers list (their status) is there at that version.
  const std::uint64_t mark = m.status_samples;
  m.changed.wait_until(lock, deadline, [&] {
    return m.stopping || (m.status_samples > mark && m.registryCompleteLocked());
  });
  std::vector<MapInfo> out;
  for (const auto& [name, e] : m.listedLocked()) {
    out.push_back({name, e->version, e->map.bounds, e->map.robot_radius, e->map.circles.size()});
  }
  return out;
}

Result<common::Map> Client::getMap(const std::string& map_id) {
  return getMap(map_id, impl_->options.default_timeout);
}

Result<common::Map> Client::getMap(const std::string& map_id, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  Impl& m = *impl_;
  std::map<std::string, std::uint64_t> seen;  // status samples per server at the call
  {
    std::lock_guard lock(m.mutex);
    for (const auto& [sid, srv] : m.servers) seen[sid] = srv.samples;
  }
  auto listed = listMaps(timeout);
  if (!listed) return listed.status();
  std::unique_lock lock(m.mutex);
  auto find = [&]() -> const dds::MapEntryMsg* {
    for (const auto& [name, e] : m.listedLocked()) {
      if (name == map_id) return e;
    }
    return nullptr;
  };
  // Not listed: it may have been uploaded (by another client) just before this call, after
  // the last status a server published. A usable server's status was already seen when it
  // became usable, so a newer one from every usable server was published after this call
  // began and lists every map acknowledged before it (one status period, 0.5 s by default).
  if (find() == nullptr) {
    m.changed.wait_until(lock, deadline, [&] {
      if (m.stopping || find() != nullptr) return true;
      for (const auto& sid : m.usable) {
        auto at = seen.find(sid);
        if (m.servers.at(sid).samples <= (at == seen.end() ? 0 : at->second)) return false;
      }
      return m.registryCompleteLocked();
    });
  }
  if (const dds::MapEntryMsg* e = find()) return e->map;
  return Status(StatusCode::UnknownMap, "map_id: the server holds no map '" + map_id + "'");
}

PlanResult Client::plan(const PlanQuery& query) {
  return plan(query, impl_->options.default_timeout);
}

PlanResult Client::plan(const PlanQuery& query, std::chrono::milliseconds timeout) {
  return planAsync(query, timeout).get();
}

std::future<PlanResult> Client::planAsync(const PlanQuery& query) {
  return planAsync(query, impl_->options.default_timeout);
}

std::future<PlanResult> Client::planAsync(const PlanQuery& query,
                                          std::chrono::milliseconds timeout) {
  auto promise = std::make_shared<std::promise<PlanResult>>();
  std::future<PlanResult> future = promise->get_future();
  impl_->submit(query, timeout, [promise](PlanResult r) { promise->set_value(std::move(r)); });
  return future;
}

void Client::planAsync(const PlanQuery& query, std::chrono::milliseconds timeout,
                       std::function<void(PlanResult)> done) {
  impl_->submit(query, timeout, std::move(done));
}

Result<ServerInfo> Client::serverStatus() {
  return serverStatus(impl_->options.default_timeout);
}

Result<ServerInfo> Client::serverStatus(std::chrono::milliseconds timeout) {
  if (!impl_->waitAlive(Clock::now() + timeout)) {
    return Status(StatusCode::Timeout, "no hppm server on DDS domain " +
                                           std::to_string(impl_->options.domain_id) + " within " +
                                           ms(timeout));
  }
  std::lock_guard lock(impl_->mutex);
  if (impl_->usable.empty()) return Status(StatusCode::Internal, "server status missing");
  // The first usable server by id (servers() lists them all).
  return toInfo(impl_->servers.at(*impl_->usable.begin()).status);
}

std::string Client::clientId() const {
  return dds::toHex(impl_->id);
}

}  // namespace hppm::client
