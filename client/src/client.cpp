#include "hppm/client/client.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <utility>

#include "hppm/common/map_id.hpp"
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
  return s;
}

// Tokens of the receive thread's waitset.
constexpr std::intptr_t kWake = 0;
constexpr std::intptr_t kReplies = 1;
constexpr std::intptr_t kAcks = 2;
constexpr std::intptr_t kStatus = 3;

}  // namespace

struct Client::Impl {
  struct Pending {
    dds::PlanRequestMsg request;
    bool sent = false;
    std::uint64_t generation = 0;  // server generation it was sent to
    Clock::time_point deadline;
    std::chrono::milliseconds timeout{0};
    std::function<void(PlanResult)> done;
  };

  ClientOptions options;
  dds::Participant participant;
  dds::Writer<dds::PlanRequestMsg> request_writer;
  dds::Writer<dds::MapUploadMsg> upload_writer;
  dds::Reader<dds::PlanReplyMsg> reply_reader;
  dds::Reader<dds::MapUploadAckMsg> ack_reader;
  dds::Reader<dds::ServerStatusMsg> status_reader;
  dds::GuardCondition wake;
  dds::WaitSet waitset;
  dds::ClientId id{};

  std::atomic<std::uint64_t> next_seq{1};
  std::atomic<bool> stopping{false};
  std::thread receiver;

  mutable std::mutex mutex;
  std::condition_variable changed;  // connection state, acks, status
  bool alive = false;
  std::uint64_t generation = 0;
  std::optional<dds::ServerStatusMsg> status;
  std::uint64_t status_samples = 0;  // status samples received so far
  std::uint64_t status_publisher = 0;
  std::uint64_t connected_publisher = 0;  // status writer of the server we are connected to
  std::unordered_map<std::uint64_t, Pending> pending;
  std::unordered_map<std::uint64_t, std::optional<dds::MapUploadAckMsg>> acks;

  // Map registry: created on first use, read by the calling threads (under registry_mutex).
  std::mutex registry_mutex;
  std::optional<dds::Reader<dds::MapEntryMsg>> registry_reader;
  std::map<std::string, dds::MapEntryMsg> registry;
  std::uint64_t registry_generation = 0;
  std::uint64_t registry_status_mark = 0;  // status_samples when the registry reader was made
  std::map<std::string, std::uint32_t> uploaded;  // acked uploads of this client: id -> version

  Impl(ClientOptions o, dds::Participant p, dds::Writer<dds::PlanRequestMsg> rw,
       dds::Writer<dds::MapUploadMsg> uw, dds::Reader<dds::PlanReplyMsg> rr,
       dds::Reader<dds::MapUploadAckMsg> ar, dds::Reader<dds::ServerStatusMsg> sr,
       dds::GuardCondition g, dds::WaitSet ws)
      : options(o),
        participant(std::move(p)),
        request_writer(std::move(rw)),
        upload_writer(std::move(uw)),
        reply_reader(std::move(rr)),
        ack_reader(std::move(ar)),
        status_reader(std::move(sr)),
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

  // ---- receive thread --------------------------------------------------------------------

  void run() noexcept {
    while (!stopping) {
      waitset.wait(nextWait());
      wake.reset();
      try {
        takeStatus();
        takeReplies();
        takeAcks();
        updateConnection();
        expire();
      } catch (...) {
        // Only std::bad_alloc can get here; keep the thread alive and try again.
        std::this_thread::sleep_for(10ms);
      }
    }
  }

  std::chrono::nanoseconds nextWait() {
    // Wake at least every 20 ms to poll liveliness / matching (no status condition needed),
    // earlier when a pending deadline is due.
    auto wait = std::chrono::nanoseconds(20ms);
    const auto now = Clock::now();
    std::lock_guard lock(mutex);
    for (const auto& [seq, p] : pending) {
      wait = std::min<std::chrono::nanoseconds>(wait, std::max(p.deadline - now, 0ns));
    }
    return wait;
  }

  void takeStatus() {
    auto samples = status_reader.take();
    if (samples.empty()) return;
    std::lock_guard lock(mutex);
    for (auto& s : samples) {
      if (!s.status) continue;  // malformed status: ignore
      status = std::move(s.msg);
      status_publisher = s.publication_handle;
      ++status_samples;
    }
    changed.notify_all();
  }

  void takeReplies() {
    for (auto& r : reply_reader.take(256)) complete(std::move(r));
  }

  void complete(dds::Received<dds::PlanReplyMsg> r) {
    std::function<void(PlanResult)> done;
    {
      std::lock_guard lock(mutex);
      auto it = pending.find(r.msg.seq);
      if (it == pending.end() || !it->second.sent) return;  // late or duplicate: dropped
      done = std::move(it->second.done);
      pending.erase(it);
    }
    if (!r.status) {
      deliver(done, failure(StatusCode::Internal, "malformed reply: " + r.status.toString()));
    } else {
      deliver(done, std::move(r.msg.result));
    }
  }

  void takeAcks() {
    auto samples = ack_reader.take();
    if (samples.empty()) return;
    std::lock_guard lock(mutex);
    for (auto& a : samples) {
      auto it = acks.find(a.msg.seq);
      if (it == acks.end()) continue;
      if (!a.status) {
        a.msg.status = Status(StatusCode::Internal, "malformed ack: " + a.status.toString());
      }
      it->second = std::move(a.msg);
    }
    changed.notify_all();
  }

  void updateConnection() {
    std::vector<Pending> lost;
    std::vector<Pending> to_send;
    const char* why = nullptr;
    const bool writers_alive = status_reader.aliveWriters() > 0 && reply_reader.aliveWriters() > 0;
    const bool matched = request_writer.matchedReaders() > 0;
    {
      std::lock_guard lock(mutex);
      const bool was_alive = alive;
      // A status from another writer than the one we connected with: a new server process
      // (the old one may not even be detected dead yet).
      const bool restarted = was_alive && status && connected_publisher != 0 &&
                             status_publisher != connected_publisher;
      const bool now_alive = status.has_value() && writers_alive && matched;
      if (restarted) why = "server restarted before replying";
      if (was_alive && !now_alive) {
        why = "server lost (liveliness expired) before replying";
        // Require a fresh status sample from whichever server comes next.
        status.reset();
        status_publisher = 0;
        connected_publisher = 0;
      }
      if (why != nullptr) {
        for (auto it = pending.begin(); it != pending.end();) {
          if (it->second.sent) {
            lost.push_back(std::move(it->second));
            it = pending.erase(it);
          } else {
            ++it;
          }
        }
      }
      if (now_alive && (!was_alive || restarted)) {
        ++generation;
        connected_publisher = status_publisher;
        for (auto& [seq, p] : pending) {
          if (!p.sent) {
            p.sent = true;
            p.generation = generation;
            to_send.push_back(p);  // copy: the entry stays to receive the reply
            to_send.back().done = nullptr;
          }
        }
      }
      alive = now_alive;
      if (was_alive != now_alive || restarted) changed.notify_all();
    }
    if (!lost.empty()) {
      // Replies that arrived with the loss notification still count.
      takeReplies();
      for (auto& p : lost) deliver(p.done, failure(StatusCode::ShuttingDown, why));
    }
    for (auto& p : to_send) send(p.request);
  }

  void expire() {
    std::vector<Pending> due;
    const auto now = Clock::now();
    {
      std::lock_guard lock(mutex);
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->second.deadline <= now) {
          due.push_back(std::move(it->second));
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (auto& p : due) {
      deliver(p.done, p.sent ? failure(StatusCode::Timeout, "no reply within " + ms(p.timeout))
                             : failure(StatusCode::Timeout,
                                       "no hppm server available within " + ms(p.timeout)));
    }
  }

  // Writes a request; on failure completes it with the write's status.
  void send(const dds::PlanRequestMsg& request) {
    Status s = request_writer.write(request);
    if (s) return;
    std::function<void(PlanResult)> done;
    {
      std::lock_guard lock(mutex);
      auto it = pending.find(request.seq);
      if (it == pending.end()) return;
      done = std::move(it->second.done);
      pending.erase(it);
    }
    deliver(done, failure(s.code(), "sending the request: " + s.message()));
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
    bool send_now = false;
    const dds::PlanRequestMsg request = p.request;
    {
      std::lock_guard lock(mutex);
      if (alive) {
        p.sent = true;
        p.generation = generation;
        send_now = true;
      }
      pending.emplace(request.seq, std::move(p));
    }
    if (send_now) {
      send(request);
    } else {
      wake.trigger();  // the receive thread recomputes its wait and sends on connection
    }
  }

  bool waitAlive(Clock::time_point deadline) {
    std::unique_lock lock(mutex);
    return changed.wait_until(lock, deadline, [&] { return alive || stopping; }) && alive;
  }
};

// ---- Client ----------------------------------------------------------------------------------

Result<Client> Client::create(ClientOptions options) {
  auto participant = dds::Participant::create(options.domain_id);
  if (!participant) return participant.status();
  auto& p = participant.value();
  auto request_writer = dds::Writer<dds::PlanRequestMsg>::create(p);
  if (!request_writer) return request_writer.status();
  auto upload_writer = dds::Writer<dds::MapUploadMsg>::create(p);
  if (!upload_writer) return upload_writer.status();
  const dds::ClientId id = request_writer.value().guid();
  dds::ReaderOptions mine;
  mine.only_client = id;
  mine.limits.max_path_points = options.max_path_points;
  auto reply_reader = dds::Reader<dds::PlanReplyMsg>::create(p, mine);
  if (!reply_reader) return reply_reader.status();
  auto ack_reader = dds::Reader<dds::MapUploadAckMsg>::create(p, mine);
  if (!ack_reader) return ack_reader.status();
  auto status_reader = dds::Reader<dds::ServerStatusMsg>::create(p);
  if (!status_reader) return status_reader.status();
  auto guard = dds::GuardCondition::create(p);
  if (!guard) return guard.status();
  auto ws = dds::WaitSet::create(p);
  if (!ws) return ws.status();
  for (Status s :
       {ws.value().attach(guard.value(), kWake), ws.value().attach(reply_reader.value(), kReplies),
        ws.value().attach(ack_reader.value(), kAcks),
        ws.value().attach(status_reader.value(), kStatus)}) {
    if (!s) return s;
  }
  auto impl = std::make_unique<Impl>(
      options, std::move(participant).value(), std::move(request_writer).value(),
      std::move(upload_writer).value(), std::move(reply_reader).value(),
      std::move(ack_reader).value(), std::move(status_reader).value(), std::move(guard).value(),
      std::move(ws).value());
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

Result<std::uint32_t> Client::uploadMap(const common::Map& map) {
  return uploadMap(map, impl_->options.default_timeout);
}

Result<std::uint32_t> Client::uploadMap(const common::Map& map, std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  // As the server answers an unsafe id, without waiting for one.
  if (Status s = common::validateMapId(map.name, "map_id", StatusCode::InvalidMap); !s) return s;
  const auto deadline = Clock::now() + timeout;
  if (!m.waitAlive(deadline)) {
    return Status(StatusCode::Timeout, "no hppm server available within " + ms(timeout));
  }
  while (m.upload_writer.matchedReaders() == 0 || m.ack_reader.matchedWriters() == 0) {
    if (Clock::now() >= deadline) {
      return Status(StatusCode::Timeout, "map upload topics not matched within " + ms(timeout));
    }
    std::this_thread::sleep_for(2ms);
  }
  dds::MapUploadMsg msg;
  msg.client_id = m.id;
  msg.seq = m.next_seq++;
  msg.version = 0;
  msg.map = map;
  {
    std::lock_guard lock(m.mutex);
    m.acks.emplace(msg.seq, std::nullopt);
  }
  if (Status s = m.upload_writer.write(msg); !s) {
    std::lock_guard lock(m.mutex);
    m.acks.erase(msg.seq);
    return s;
  }
  std::unique_lock lock(m.mutex);
  m.changed.wait_until(lock, deadline, [&] { return m.stopping || m.acks[msg.seq].has_value(); });
  std::optional<dds::MapUploadAckMsg> ack = std::move(m.acks[msg.seq]);
  m.acks.erase(msg.seq);
  lock.unlock();
  if (!ack) {
    if (m.stopping) return Status(StatusCode::Cancelled, "client destroyed");
    return Status(StatusCode::Timeout, "no upload acknowledgement within " + ms(timeout));
  }
  if (!ack->status) return ack->status;
  lock.lock();
  m.uploaded[ack->map_id] = ack->version;
  lock.unlock();
  return ack->version;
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
  std::lock_guard registry_lock(m.registry_mutex);
  if (!m.registry_reader) {
    auto r = dds::Reader<dds::MapEntryMsg>::create(m.participant);
    if (!r) return r.status();
    m.registry_reader.emplace(std::move(r).value());
    std::lock_guard lock(m.mutex);
    m.registry_status_mark = m.status_samples;
  }
  // The registry is TRANSIENT_LOCAL: a new reader receives the held maps shortly after it
  // matches. Complete means: matched, a status published after the reader appeared, as many
  // maps as that status reports, and every map this client had acknowledged at its version.
  for (;;) {
    std::uint32_t expected = 0;
    std::uint64_t generation = 0;
    bool fresh_status = false;
    {
      std::lock_guard lock(m.mutex);
      expected = m.status ? m.status->maps_held : 0;
      generation = m.generation;
      fresh_status = m.status_samples > m.registry_status_mark;
    }
    if (generation != m.registry_generation) {
      m.registry.clear();  // entries of a previous server process
      m.registry_generation = generation;
      std::lock_guard lock(m.mutex);
      m.uploaded.clear();  // a new server numbers versions afresh
    }
    for (auto& e : m.registry_reader->take(1024)) {
      if (e.status) m.registry[e.msg.map.name] = std::move(e.msg);
    }
    bool complete =
        fresh_status && m.registry_reader->matchedWriters() > 0 && m.registry.size() >= expected;
    {
      std::lock_guard lock(m.mutex);
      for (const auto& [name, version] : m.uploaded) {
        auto it = m.registry.find(name);
        if (it == m.registry.end() || it->second.version < version) complete = false;
      }
    }
    if (complete || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(2ms);
  }
  std::vector<MapInfo> out;
  for (const auto& [name, e] : m.registry) {
    out.push_back({name, e.version, e.map.bounds, e.map.robot_radius, e.map.circles.size()});
  }
  return out;
}

Result<common::Map> Client::getMap(const std::string& map_id) {
  return getMap(map_id, impl_->options.default_timeout);
}

Result<common::Map> Client::getMap(const std::string& map_id, std::chrono::milliseconds timeout) {
  auto listed = listMaps(timeout);
  if (!listed) return listed.status();
  std::lock_guard registry_lock(impl_->registry_mutex);
  auto it = impl_->registry.find(map_id);
  if (it == impl_->registry.end()) {
    return Status(StatusCode::UnknownMap, "map_id: the server holds no map '" + map_id + "'");
  }
  return it->second.map;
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
  if (!impl_->status) return Status(StatusCode::Internal, "server status missing");
  return toInfo(*impl_->status);
}

std::string Client::clientId() const {
  return dds::toHex(impl_->id);
}

}  // namespace hppm::client
