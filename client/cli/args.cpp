#include "args.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace hppm::cli {

bool ArgReader::next() {
  if (started_) ++pos_;
  started_ = true;
  return pos_ < args_.size();
}

std::optional<std::string> ArgReader::value(const char* name) {
  const std::string& arg = current();
  const std::string flag(name);
  if (arg == flag) {
    if (pos_ + 1 >= args_.size()) throw UsageError(flag + " needs a value");
    return args_[++pos_];
  }
  if (arg.size() > flag.size() && arg.compare(0, flag.size(), flag) == 0 &&
      arg[flag.size()] == '=') {
    return arg.substr(flag.size() + 1);
  }
  return std::nullopt;
}

void ArgReader::unknown() const {
  const std::string& arg = current();
  if (!arg.empty() && arg[0] == '-') throw UsageError("unknown option '" + arg + "'");
  throw UsageError("unexpected argument '" + arg + "'");
}

double parseDouble(const std::string& text, const std::string& what) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  const auto res = std::from_chars(first, last, v);
  if (res.ec != std::errc() || res.ptr != last || first == last) {
    throw UsageError(what + ": expected a number (got '" + text + "')");
  }
  if (!std::isfinite(v)) throw UsageError(what + ": must be finite (got '" + text + "')");
  return v;
}

std::uint64_t parseUnsigned(const std::string& text, const std::string& what, std::uint64_t max) {
  std::uint64_t v = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  const auto res = std::from_chars(first, last, v);
  if (res.ec != std::errc() || res.ptr != last || first == last) {
    throw UsageError(what + ": expected a non-negative integer (got '" + text + "')");
  }
  if (v > max) {
    throw UsageError(what + ": must be <= " + std::to_string(max) + " (got " + text + ")");
  }
  return v;
}

common::Vec2 parsePoint(const std::string& text, const std::string& what) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw UsageError(what + ": expected X,Y (got '" + text + "')");
  }
  return {parseDouble(text.substr(0, comma), what + " x"),
          parseDouble(text.substr(comma + 1), what + " y")};
}

}  // namespace hppm::cli
