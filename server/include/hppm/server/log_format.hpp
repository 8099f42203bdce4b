#pragma once
/// @file log_format.hpp
/// hppmd's log line format. Every message is passed through common::escapeNonPrintable
/// before it is formatted, so nothing a client sends (a map id, a message) can break a log
/// line (`\n`, `\r`) or reach a terminal as an escape sequence (ESC): anything outside
/// printable ASCII appears as `\n`, `\r`, `\t`, `\\` or `\xHH`.

#include <string>

namespace spdlog {
class logger;
}

namespace hppm::server {

/// The pattern hppmd logs with: ISO-8601 local time with milliseconds, level, message.
inline constexpr const char* kLogPattern = "[%Y-%m-%dT%H:%M:%S.%e] [%l] %v";

/// Gives `logger` the escaping formatter with `pattern` (spdlog pattern syntax). Not
/// thread-safe with respect to concurrent logging on `logger`: call it at set-up.
void useEscapingFormat(spdlog::logger& logger, const std::string& pattern = kLogPattern);

}  // namespace hppm::server
