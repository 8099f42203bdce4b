#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "hppm/server/config.hpp"
#include "hppm/server/log_format.hpp"
#include "hppm/server/server.hpp"

#ifndef HPPM_VERSION
#define HPPM_VERSION "0.0.0"
#endif

namespace hppm::server {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitStartFailure = 1;
constexpr int kExitBadConfig = 2;

int fail(int code, const std::string& message) {
  std::cerr << "hppmd: " << message << "\n";
  return code;
}

}  // namespace

int daemonMain(int argc, char** argv) {
  // Block the stop signals before any thread exists (Cyclone's included), so only the
  // dedicated thread below receives them, via sigwait: no async-signal handler at all.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  try {
    std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
    auto cli = parseCommandLine(args);
    if (!cli) return fail(kExitBadConfig, cli.status().message());
    if (cli.value().help) {
      std::cout << usageText();
      return kExitOk;
    }
    if (cli.value().version) {
      std::cout << "hppmd " << HPPM_VERSION << "\n";
      return kExitOk;
    }
    ServerConfig config;
    if (!cli.value().config_path.empty()) {
      auto loaded = loadConfigFile(cli.value().config_path);
      if (!loaded) return fail(kExitBadConfig, loaded.status().message());
      config = std::move(loaded).value();
    }
    if (auto st = applyCommandLine(cli.value(), config); !st) {
      return fail(kExitBadConfig, st.message());
    }

    auto logger = spdlog::stderr_logger_mt("hppmd");
    useEscapingFormat(*logger);  // client-sent text never breaks a line or reaches a tty raw
    logger->set_level(spdlog::level::from_str(config.log_level));
    logger->flush_on(spdlog::level::info);
    // A failing sink must never take the daemon down (spdlog's error handler).
    spdlog::set_error_handler([](const std::string& msg) {
      std::fprintf(stderr, "hppmd: log error: %s\n", msg.c_str());
    });

    if (!config.dds_profile.empty()) {
      const auto abs = std::filesystem::absolute(config.dds_profile).string();
      setenv("CYCLONEDDS_URI", ("file://" + abs).c_str(), 1);
    }
    const char* uri = std::getenv("CYCLONEDDS_URI");
    logger->info("hppmd {} starting: config '{}', domain {}, CYCLONEDDS_URI '{}'", HPPM_VERSION,
                 cli.value().config_path.empty() ? "(built-in defaults)" : cli.value().config_path,
                 config.domain_id, uri ? uri : "");

    auto server = Server::create(config, logger);
    if (!server) {
      logger->critical("start-up failed: {}", server.status().toString());
      return kExitStartFailure;
    }

    std::atomic<bool> done{false};
    std::thread signals([&] {
      for (;;) {
        int sig = 0;
        if (sigwait(&stop_signals, &sig) != 0) continue;
        if (done.load()) return;
        logger->info("received {}", sig == SIGINT ? "SIGINT" : "SIGTERM");
        server.value()->requestStop();
      }
    });
    const auto st = server.value()->run();
    done = true;
    pthread_kill(signals.native_handle(), SIGTERM);  // wake sigwait so the thread ends
    signals.join();
    server.value().reset();  // deletes the DDS entities: peers see us leave at once
    if (!st) {
      logger->critical("stopped with error: {}", st.toString());
      return kExitStartFailure;
    }
    logger->info("hppmd exiting");
    return kExitOk;
  } catch (const std::exception& e) {
    return fail(kExitStartFailure, std::string("fatal: ") + e.what());
  }
}

}  // namespace hppm::server
