#include "hppm/server/rate_limiter.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace hppm::server {

TokenBucket::TokenBucket(double rate_per_s, double burst)
    : rate_per_s_(rate_per_s > 0 ? rate_per_s : 0.0),
      burst_(burst >= 1 ? burst : 1.0),
      tokens_(burst_) {}

bool TokenBucket::tryTake(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (!started_) {
    started_ = true;
    last_ = now;
  } else if (now > last_) {
    const double dt = std::chrono::duration<double>(now - last_).count();
    tokens_ = std::min(burst_, tokens_ + dt * rate_per_s_);
    last_ = now;
  }
  if (tokens_ >= 1.0) {
    tokens_ -= 1.0;
    return true;
  }
  return false;
}

RateLimitedLog::RateLimitedLog(std::shared_ptr<spdlog::logger> logger, double rate_per_s,
                               double burst)
    : logger_(std::move(logger)), bucket_(rate_per_s, burst) {}

bool RateLimitedLog::error(const std::string& message, TokenBucket::Clock::time_point now) {
  return emit(spdlog::level::err, message, now);
}

bool RateLimitedLog::info(const std::string& message, TokenBucket::Clock::time_point now) {
  return emit(spdlog::level::info, message, now);
}

bool RateLimitedLog::warn(const std::string& message, TokenBucket::Clock::time_point now) {
  return emit(spdlog::level::warn, message, now);
}

bool RateLimitedLog::emit(int level, const std::string& message,
                          TokenBucket::Clock::time_point now) {
  std::uint64_t dropped = 0;
  {
    std::lock_guard lock(mutex_);
    if (!bucket_.tryTake(now)) {
      ++suppressed_total_;
      ++suppressed_since_last_;
      return false;
    }
    dropped = suppressed_since_last_;
    suppressed_since_last_ = 0;
  }
  if (!logger_) return true;
  const auto lvl = static_cast<spdlog::level::level_enum>(level);
  if (dropped > 0) {
    logger_->log(lvl, "{} ({} similar lines suppressed)", message, dropped);
  } else {
    logger_->log(lvl, "{}", message);
  }
  return true;
}

std::uint64_t RateLimitedLog::suppressed() const {
  std::lock_guard lock(mutex_);
  return suppressed_total_;
}

}  // namespace hppm::server
