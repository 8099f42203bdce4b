#pragma once
/// @file fuzz_check.hpp
/// FUZZ_CHECK(cond): a property the code under test promises; a violation aborts (libFuzzer
/// saves the input as a crash). Also used by the replay driver (tests/fuzz/replay_main.cpp).

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                                 \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)
