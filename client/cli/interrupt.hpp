#pragma once
/// @file interrupt.hpp
/// SIGINT/SIGTERM during `hppm plan`: the first one is recorded (the batch then prints what
/// is complete and reports the rest as cancelled); a second one terminates at once (the
/// default action is restored by the handler).

namespace hppm::cli {

/// Installs the handlers for its lifetime; restores the previous ones on destruction.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// The first signal received (SIGINT or SIGTERM), 0 if none. Async-signal-safe to set,
  /// safe to read from any thread.
  static int received();
};

/// The exit code of a run ended by `signal`: 128 + signal (130 for SIGINT, 143 for SIGTERM),
/// the shells' convention.
inline int interruptedExitCode(int signal) {
  return 128 + signal;
}

}  // namespace hppm::cli
