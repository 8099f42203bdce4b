// hppmd's log format: client-sent text can neither forge log lines nor send terminal
// escape sequences.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <sstream>
#include <string>

#include "hppm/server/log_format.hpp"

namespace hppm::server {
namespace {

TEST(LogFormat, EscapesEverythingOutsidePrintableAscii) {
  std::ostringstream out;
  auto logger = std::make_shared<spdlog::logger>(
      "escape", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  useEscapingFormat(*logger, "[%l] %v");
  const std::string id = "evil\n[2026-01-01T00:00:00.000] [info] forged\r\x1b[2J";
  logger->info("upload map '{}': rejected", id);
  logger->warn("plain line stays as it is");
  logger->info("utf-8 \xc3\xa9 and a backslash \\ are escaped too");
  logger->flush();
  EXPECT_EQ(out.str(),
            "[info] upload map 'evil\\n[2026-01-01T00:00:00.000] [info] forged\\r\\x1b[2J': "
            "rejected\n"
            "[warning] plain line stays as it is\n"
            "[info] utf-8 \\xc3\\xa9 and a backslash \\\\ are escaped too\n");
}

TEST(LogFormat, SurvivesCloningToNewSinks) {
  // spdlog clones the formatter into every sink: each clone escapes.
  std::ostringstream a;
  std::ostringstream b;
  auto logger = std::make_shared<spdlog::logger>(
      "two", spdlog::sinks_init_list{std::make_shared<spdlog::sinks::ostream_sink_mt>(a),
                                     std::make_shared<spdlog::sinks::ostream_sink_mt>(b)});
  useEscapingFormat(*logger, "%v");
  logger->error("x\ny");
  EXPECT_EQ(a.str(), "x\\ny\n");
  EXPECT_EQ(b.str(), "x\\ny\n");
}

}  // namespace
}  // namespace hppm::server
