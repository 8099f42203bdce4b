// A short-lived hppm client at the hppm::dds layer, for test_instance_growth (issue 11 soak):
//   dds_churn_client DOMAIN COUNT [cancel]
// Creates a participant, a request writer and a reply reader filtered on its own client id
// (the request writer's GUID, as hppm::client does), sends COUNT plan requests (seq 1..COUNT),
// waits for a reply to each and exits (deleting the participant, as a CLI call does). With
// `cancel` it exits right after sending, as a CLI batch cancelled by SIGINT does: the server
// answers a client that is gone.
// Exit 0 when every seq was answered exactly once (or, with cancel, when all were sent), 1
// otherwise, 2 on a DDS error.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "hppm/dds/entities.hpp"

using namespace hppm::dds;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  const bool cancel = argc == 4 && std::string(argv[3]) == "cancel";
  if (argc != 3 && !cancel) {
    std::fprintf(stderr, "usage: dds_churn_client DOMAIN COUNT [cancel]\n");
    return 2;
  }
  const auto domain = static_cast<std::uint32_t>(std::strtoul(argv[1], nullptr, 10));
  const std::uint64_t count = std::strtoull(argv[2], nullptr, 10);
  auto participant = Participant::create(domain);
  if (!participant) return 2;
  auto writer = Writer<PlanRequestMsg>::create(participant.value());
  if (!writer) return 2;
  const ClientId me = writer.value().guid();
  auto reader = Reader<PlanReplyMsg>::create(participant.value(), {Limits{}, me});
  if (!reader) return 2;
  auto ws = WaitSet::create(participant.value());
  if (!ws || !ws.value().attach(reader.value(), 1)) return 2;
  // Failure bounds only (the test's parent answers at once).
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  while ((writer.value().matchedReaders() == 0 || reader.value().matchedWriters() == 0) &&
         std::chrono::steady_clock::now() < give_up) {
    ws.value().wait(5ms);
  }
  for (std::uint64_t seq = 1; seq <= count; ++seq) {
    PlanRequestMsg rq;
    rq.client_id = me;
    rq.seq = seq;
    rq.map_id = "churn";
    rq.request.start = {0.0, 0.0};
    rq.request.goal = {1.0, 1.0};
    if (!writer.value().write(rq)) return 2;
  }
  if (cancel) return 0;
  std::set<std::uint64_t> answered;
  bool duplicate = false;
  while (answered.size() < count && std::chrono::steady_clock::now() < give_up) {
    ws.value().wait(50ms);
    for (auto& r : reader.value().take(256)) {
      if (r.msg.client_id != me || r.msg.seq < 1 || r.msg.seq > count) return 1;
      if (!answered.insert(r.msg.seq).second) duplicate = true;
    }
  }
  if (answered.size() != count || duplicate) {
    std::fprintf(stderr, "dds_churn_client: %zu of %llu answered%s\n", answered.size(),
                 static_cast<unsigned long long>(count), duplicate ? ", duplicates" : "");
    return 1;
  }
  return 0;
}
