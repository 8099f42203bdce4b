#pragma once
/// @file rate_limiter.hpp
/// A token bucket, and an error logger built on it: a flood of bad samples must not turn
/// into a flood of log lines (or a disk full of them).

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace spdlog {
class logger;
}

namespace hppm::server {

/// Classic token bucket: `burst` tokens, refilled at `rate_per_s`. Time is passed in so the
/// behaviour is testable without sleeping. Thread-safe.
class TokenBucket {
 public:
  using Clock = std::chrono::steady_clock;

  TokenBucket(double rate_per_s, double burst);

  /// Takes one token if available at time `now`. @return whether one was taken.
  [[nodiscard]] bool tryTake(Clock::time_point now = Clock::now());

 private:
  const double rate_per_s_;
  const double burst_;
  std::mutex mutex_;
  double tokens_;
  Clock::time_point last_{};
  bool started_ = false;
};

/// Logs errors/warnings through a token bucket; counts what it suppressed and reports the
/// count with the next line that gets through. Thread-safe.
class RateLimitedLog {
 public:
  RateLimitedLog(std::shared_ptr<spdlog::logger> logger, double rate_per_s, double burst);

  /// Logs `message` at error level unless rate-limited. @return whether it was logged.
  bool error(const std::string& message,
             TokenBucket::Clock::time_point now = TokenBucket::Clock::now());
  /// Same at info level (shares the bucket).
  bool info(const std::string& message,
            TokenBucket::Clock::time_point now = TokenBucket::Clock::now());
  /// Same at warn level (shares the bucket).
  bool warn(const std::string& message,
            TokenBucket::Clock::time_point now = TokenBucket::Clock::now());

  /// Lines suppressed so far (total).
  std::uint64_t suppressed() const;

 private:
  bool emit(int level, const std::string& message, TokenBucket::Clock::time_point now);

  std::shared_ptr<spdlog::logger> logger_;
  TokenBucket bucket_;
  mutable std::mutex mutex_;
  std::uint64_t suppressed_total_ = 0;
  std::uint64_t suppressed_since_last_ = 0;
};

}  // namespace hppm::server
