#pragma once
/// @file args.hpp
/// Small, strict command-line helpers: `--flag VALUE` and `--flag=VALUE`, numbers parsed
/// completely (no trailing junk, finite), points as `X,Y`. Errors are UsageError exceptions
/// caught by the command and turned into exit code 2.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"

namespace hppm::cli {

/// A command-line mistake; what() is the message printed after "hppm: error: ".
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Walks an argument list. Typical loop:
///   ArgReader in(args);
///   while (in.next()) { if (in.is("--json")) ...; else if (auto v = in.value("--map")) ...; }
class ArgReader {
 public:
  explicit ArgReader(const std::vector<std::string>& args) : args_(args) {}

  /// Advances to the next argument; false at the end.
  bool next();
  /// The current argument as typed.
  const std::string& current() const { return args_[pos_]; }
  /// True when the current argument is the flag `name` (without a value).
  bool is(const char* name) const { return current() == name; }
  /// When the current argument is `name VALUE` or `name=VALUE`, consumes and returns VALUE;
  /// throws UsageError when the value is missing. nullopt for any other argument.
  std::optional<std::string> value(const char* name);
  /// Throws the usual "unknown argument" UsageError for the current argument.
  [[noreturn]] void unknown() const;

 private:
  const std::vector<std::string>& args_;
  std::size_t pos_ = 0;
  bool started_ = false;
};

/// A finite double; `what` names the flag in the error.
double parseDouble(const std::string& text, const std::string& what);
/// A non-negative integer that fits `max`.
std::uint64_t parseUnsigned(const std::string& text, const std::string& what, std::uint64_t max);
/// `X,Y` with both finite.
common::Vec2 parsePoint(const std::string& text, const std::string& what);

}  // namespace hppm::cli
