// A secured domain (issue 10): DDS Security with config/security (governance: discovery,
// liveliness and every hppm topic protected). Throw-away PKI made at test time with
// config/security/make-pki.sh in the build folder. Domain ids 68-70.
//
// hppmd runs as `server`, the CLI as `planner-client` / `map-operator`; this test process is
// a participant without any identity (the plain loopback profile).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "cli_run.hpp"
#include "hppm/dds/entities.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;

namespace {

constexpr std::uint32_t kDomain = 68;

std::string pkiDir() {
  return std::string(HPPM_SYSTEST_LOG_DIR) + "/pki-security-" + std::to_string(::getpid());
}

std::string secureUri() {
  return std::string("file://") + HPPM_LOOPBACK_PROFILE + ",file://" + HPPM_SOURCE_DIR +
         "/config/security/cyclonedds-secure.xml";
}

using hppm::test::CliRun;

// Runs the CLI as `identity` on the secured domain; out holds stdout then stderr (the checks
// look for messages of either).
CliRun cli(const std::string& identity, const std::string& args) {
  const std::string env = "env CYCLONEDDS_URI=" + hppm::test::shellQuote(secureUri()) +
                          " HPPM_SECURITY_DIR=" + hppm::test::shellQuote(pkiDir()) +
                          " HPPM_IDENTITY=" + identity + " timeout 60 ";
  CliRun r = hppm::test::runHppmLine("--domain " + std::to_string(kDomain) + " " + args, env);
  r.out += r.err;
  return r;
}

class SecuredDomain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::filesystem::remove_all(pkiDir());
    const std::string cmd = std::string("bash ") + HPPM_SOURCE_DIR +
                            "/config/security/make-pki.sh --throwaway --out '" + pkiDir() +
                            "' --domains 68-70 server:srv planner-client:planner "
                            "map-operator:operator > '" +
                            pkiDir() + ".log' 2>&1";
    pki_ok_ = std::system(cmd.c_str()) == 0;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(pkiDir());
    std::filesystem::remove(pkiDir() + ".log");
  }

  hppm::test::ServerOptions serverOptions() const {
    hppm::test::ServerOptions o;
    o.domain = kDomain;
    o.args = {"--server-id", "secured"};
    o.dds_uri = secureUri();
    o.env = {"HPPM_SECURITY_DIR=" + pkiDir(), "HPPM_IDENTITY=srv"};
    return o;
  }

  static bool pki_ok_;
};
bool SecuredDomain::pki_ok_ = false;

template <typename M>
hppm::dds::Reader<M> reader(const hppm::dds::Participant& p) {
  auto r = hppm::dds::Reader<M>::create(p);
  if (!r) std::abort();
  return std::move(r).value();
}

}  // namespace

TEST_F(SecuredDomain, AuthenticatedClientsWorkOutsidersSeeAndChangeNothing) {
  ASSERT_TRUE(pki_ok_) << "make-pki.sh failed; see " << pkiDir() << ".log";
  hppm::test::ServerProcess server(serverOptions());
  ASSERT_TRUE(server.start()) << server.error();

  // The outsider: a participant with no identity on the same domain (plain loopback).
  auto outsider = hppm::dds::Participant::create(kDomain);
  ASSERT_TRUE(outsider);
  auto replies = reader<hppm::dds::PlanReplyMsg>(outsider.value());
  auto requests = reader<hppm::dds::PlanRequestMsg>(outsider.value());
  auto uploads = reader<hppm::dds::MapUploadMsg>(outsider.value());
  auto registry = reader<hppm::dds::MapEntryMsg>(outsider.value());
  auto status = reader<hppm::dds::ServerStatusMsg>(outsider.value());
  auto forge_reply = hppm::dds::Writer<hppm::dds::PlanReplyMsg>::create(outsider.value());
  auto forge_upload = hppm::dds::Writer<hppm::dds::MapUploadMsg>::create(outsider.value());
  ASSERT_TRUE(forge_reply && forge_upload);

  // An authenticated planner-client plans (several queries) while the outsider writes
  // forged replies and an upload blindly.
  std::atomic<bool> stop{false};
  std::thread forger([&] {
    hppm::dds::MapUploadMsg up;
    up.map.name = "intruder/m";
    up.map.bounds = {{0, 0}, {1, 1}};
    up.version = 0;
    while (!stop) {
      for (std::uint64_t seq = 1; seq < 20; ++seq) {
        hppm::dds::PlanReplyMsg r;
        r.seq = seq;
        r.map_id = "paper-200-s1";
        r.result.path = {{0, 0}, {1, 1}};
        (void)forge_reply.value().write(r);
      }
      up.seq++;
      (void)forge_upload.value().write(up);
      std::this_thread::sleep_for(20ms);
    }
  });
  const CliRun planned = cli("planner", "plan --map paper-200-s1 --start 0,0 --goal 1,1");
  EXPECT_EQ(planned.code, 0) << planned.out;
  EXPECT_NE(planned.out.find("ok"), std::string::npos) << planned.out;
  const CliRun st = cli("planner", "status");
  EXPECT_EQ(st.code, 0) << st.out;
  EXPECT_NE(st.out.find("secured"), std::string::npos) << st.out;

  // A map-operator uploads; a planner-client may not.
  const std::string map_file = std::string(HPPM_TEST_DATA_DIR) + "/maps/paper-200-s1.map.json";
  const CliRun up = cli("operator", "maps upload " + map_file);
  EXPECT_EQ(up.code, 0) << up.out;
  EXPECT_NE(up.out.find("version 2"), std::string::npos) << up.out;
  const CliRun refused = cli("planner", "maps upload " + map_file);
  EXPECT_NE(refused.code, 0) << refused.out;
  EXPECT_NE(refused.out.find("Not Allowed By Security"), std::string::npos) << refused.out;
  stop = true;
  forger.join();

  // Nothing of it reached the outsider, and nothing of the outsider's landed: every sample
  // and every match it has is its own (one process: its readers see its own writers).
  const auto own = forge_reply.value().guid();
  auto mine = [&](const hppm::dds::ClientId& participant) {
    return std::equal(own.begin(), own.begin() + 12, participant.begin());
  };
  auto foreign = [&](auto& reader) {
    std::size_t n = 0;
    for (const auto& s : reader.take(256)) {
      const auto p = reader.writerParticipant(s.publication_handle);
      n += (!p || !mine(*p)) ? 1 : 0;
    }
    for (const auto& p : reader.matchedWriterParticipants()) n += mine(p) ? 0 : 1;
    return n;
  };
  EXPECT_EQ(foreign(replies), 0u);
  EXPECT_EQ(foreign(requests), 0u);
  EXPECT_EQ(foreign(uploads), 0u);
  EXPECT_EQ(foreign(registry), 0u);
  EXPECT_EQ(foreign(status), 0u);
  for (const auto& p : forge_reply.value().matchedReaderParticipants()) EXPECT_TRUE(mine(p));
  for (const auto& p : forge_upload.value().matchedReaderParticipants()) EXPECT_TRUE(mine(p));
  const CliRun listed = cli("operator", "maps list");
  EXPECT_EQ(listed.code, 0) << listed.out;
  EXPECT_EQ(listed.out.find("intruder"), std::string::npos) << listed.out;
  EXPECT_NE(listed.out.find("paper-200-s1"), std::string::npos) << listed.out;
  const std::string log = server.log();
  EXPECT_EQ(log.find("intruder"), std::string::npos) << log;
  // The one upload (the operator's) is the only one the server saw.
  EXPECT_NE(log.find("stored as version 2"), std::string::npos) << log;
  EXPECT_EQ(server.stop(), 0) << log;
}

// An identity whose certificate another CA signed is not let in.
TEST_F(SecuredDomain, ForeignCertificateIsRefused) {
  ASSERT_TRUE(pki_ok_);
  hppm::test::ServerProcess server(serverOptions());
  ASSERT_TRUE(server.start()) << server.error();
  const std::string rogue = pkiDir() + "-rogue";
  std::filesystem::remove_all(rogue);
  ASSERT_EQ(std::system((std::string("bash ") + HPPM_SOURCE_DIR +
                         "/config/security/make-pki.sh --throwaway --out '" + rogue +
                         "' --domains 68-70 planner-client:planner > /dev/null 2>&1")
                            .c_str()),
            0);
  const std::string cmd = "env CYCLONEDDS_URI='" + secureUri() + "' HPPM_SECURITY_DIR='" + rogue +
                          "' HPPM_IDENTITY=planner timeout 60 " + HPPM_CLI_PATH + " --domain " +
                          std::to_string(kDomain) + " status --timeout 3 > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  EXPECT_NE(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 0);
  std::filesystem::remove_all(rogue);
  EXPECT_EQ(server.stop(), 0);
}
