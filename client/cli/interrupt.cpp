#include "interrupt.hpp"

#include <atomic>
#include <csignal>

namespace hppm::cli {
namespace {

std::atomic<int> g_received{0};
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction g_old_int;
struct sigaction g_old_term;

extern "C" void onInterrupt(int signal) {
  int none = 0;
  g_received.compare_exchange_strong(none, signal);
  // A second signal ends the process at once.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(signal, &dfl, nullptr);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_received.store(0);
  struct sigaction sa {};
  sa.sa_handler = &onInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

int InterruptGuard::received() {
  return g_received.load();
}

}  // namespace hppm::cli
