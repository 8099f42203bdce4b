#pragma once
/// @file eventually.hpp
/// Polling for a condition in a test, with a failure bound (never a timing assertion).

#include <chrono>
#include <thread>

namespace hppm::test {

/// Waits until `pred()` holds, polling every 5 ms, at most `limit`. @return whether it held.
template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit = std::chrono::seconds(30)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

}  // namespace hppm::test
