#include "hppm/common/text.hpp"

namespace hppm::common {
namespace {

bool plain(unsigned char c) noexcept {
  return c >= 0x20 && c <= 0x7e && c != '\\';
}

}  // namespace

bool isPlainPrintable(std::string_view text) noexcept {
  for (const char c : text) {
    if (!plain(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

std::string escapeNonPrintable(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (plain(c)) {
      out += ch;
      continue;
    }
    out += '\\';
    switch (c) {
      case '\\':
        out += '\\';
        break;
      case '\n':
        out += 'n';
        break;
      case '\r':
        out += 'r';
        break;
      case '\t':
        out += 't';
        break;
      default:
        out += 'x';
        out += kHex[c >> 4];
        out += kHex[c & 0xf];
    }
  }
  return out;
}

}  // namespace hppm::common
