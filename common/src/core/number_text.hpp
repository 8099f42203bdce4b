#pragma once
/// @file number_text.hpp
/// Private helper: doubles as text in the shortest form that reads back exactly, for
/// error messages ("got 0.1") and anything else that prints numbers for people.

#include <charconv>
#include <cmath>
#include <string>

namespace hppm::common::detail {

/// Shortest round-trip decimal form of `v`; "nan", "inf" and "-inf" for non-finite values.
inline std::string numberText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace hppm::common::detail
