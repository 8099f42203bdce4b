#pragma once
/// @file text.hpp
/// Text that is safe on one log line or a terminal: untrusted bytes (map ids, messages,
/// server ids from the wire) must not forge log lines (`\n`, `\r`) or send escape sequences
/// (ESC) to a terminal.

#include <string>
#include <string_view>

namespace hppm::common {

/// True when every byte of `text` is printable ASCII (0x20..0x7e) other than `\`.
bool isPlainPrintable(std::string_view text) noexcept;

/// `text` with every byte outside printable ASCII escaped: `\n`, `\r`, `\t`, `\\` for a
/// backslash, `\xHH` (two lower-case hex digits) for every other byte, UTF-8 bytes
/// included. Reversible; printable ASCII other than `\` passes unchanged. Thread-safe.
std::string escapeNonPrintable(std::string_view text);

}  // namespace hppm::common
