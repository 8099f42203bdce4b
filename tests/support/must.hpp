#pragma once
/// @file must.hpp
/// The value of a Result a test cannot go on without.

#include <gtest/gtest.h>

#include <cstdlib>
#include <utility>

#include "hppm/common/status.hpp"

namespace hppm::test {

/// `r`'s value; a test failure naming the status and an abort of the test program when `r`
/// holds an error (e.g. no DDS participant could be created).
template <typename T>
T must(common::Result<T> r) {
  if (!r) {
    ADD_FAILURE() << r.status().toString();
    std::abort();
  }
  return std::move(r).value();
}

}  // namespace hppm::test
