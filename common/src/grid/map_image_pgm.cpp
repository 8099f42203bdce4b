// PGM (netpbm grey map) decoding, P2 (plain) and P5 (raw), maxval 1..65535.
//
// Hand-written on purpose: PGM is a few lines of header plus a raster, and netpbm's library
// (libnetpbm) reports malformed input by printing and exiting the process (pm_error), which a
// daemon loading user files cannot accept. This reader is strict: it checks every header
// token, the maxval, every sample against maxval and the raster's length, and names the field
// in every error.
#include <cctype>
#include <charconv>
#include <fstream>
#include <string>

#include "grid/map_image.hpp"

namespace hppm::common::detail {
namespace {

Status bad(const std::string& file, const std::string& field, const std::string& what) {
  return Status{StatusCode::InvalidMap, file + ": " + field + ": " + what};
}

/// Header tokenizer: skips whitespace and '#' comments (to end of line), as netpbm allows.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : b_(bytes) {}

  void skipSpaceAndComments() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        return;
      }
    }
  }
  /// A decimal unsigned number; false when none is there (or it overflows 2^32).
  bool number(std::uint32_t& out) {
    skipSpaceAndComments();
    const char* first = b_.data() + pos_;
    const char* last = b_.data() + b_.size();
    if (first == last || !std::isdigit(static_cast<unsigned char>(*first))) return false;
    const auto res = std::from_chars(first, last, out);
    if (res.ec != std::errc()) return false;
    pos_ = static_cast<std::size_t>(res.ptr - b_.data());
    return true;
  }
  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }
  bool atEnd() const { return pos_ >= b_.size(); }
  char peek() const { return b_[pos_]; }

 private:
  std::string_view b_;
  std::size_t pos_ = 0;
};

}  // namespace

Result<OccupancyGrid> decodePgm(std::string_view bytes, const std::string& file,
                                const PixelRule& rule) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '2' && bytes[1] != '5')) {
    return bad(file, "header", "not a PGM (expected magic P2 or P5)");
  }
  const bool plain = bytes[1] == '2';
  Cursor cur(bytes);
  cur.advance(2);
  std::uint32_t w = 0, h = 0, maxval = 0;
  if (!cur.number(w)) return bad(file, "header", "width: expected a decimal number");
  if (!cur.number(h)) return bad(file, "header", "height: expected a decimal number");
  if (!cur.number(maxval)) return bad(file, "header", "maxval: expected a decimal number");
  if (w < 1 || h < 1 || w > kMaxGridSide || h > kMaxGridSide) {
    return bad(file, "header",
               "size " + std::to_string(w) + " x " + std::to_string(h) +
                   ": each side must be in 1.." + std::to_string(kMaxGridSide));
  }
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (n > kMaxGridCells) {
    return bad(file, "header",
               "size " + std::to_string(w) + " x " + std::to_string(h) + ": at most " +
                   std::to_string(kMaxGridCells) + " pixels allowed");
  }
  if (maxval < 1 || maxval > 65535) {
    return bad(file, "header", "maxval must be in 1..65535 (got " + std::to_string(maxval) + ")");
  }

  OccupancyGrid grid;
  grid.width = w;
  grid.height = h;
  grid.cells.resize(n);
  // Image row r (0 = top) is grid row h - 1 - r.
  auto put = [&](std::size_t k, std::uint32_t v) {
    const std::uint32_t col = static_cast<std::uint32_t>(k % w);
    const std::uint32_t row = static_cast<std::uint32_t>(k / w);
    grid.cells[grid.index(col, h - 1 - row)] = rule.classify(v, 1, maxval, false);
  };
  auto tooBig = [&](std::size_t k, std::uint32_t v) {
    return bad(file, "raster",
               "pixel (" + std::to_string(k % w) + ", " + std::to_string(k / w) + ") value " +
                   std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
  };

  if (plain) {
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t v = 0;
      if (!cur.number(v)) {
        cur.skipSpaceAndComments();
        if (cur.atEnd()) {
          return bad(
              file, "raster",
              "truncated: expected " + std::to_string(n) + " values, got " + std::to_string(k));
        }
        return bad(file, "raster",
                   "value " + std::to_string(k) + " (pixel (" + std::to_string(k % w) + ", " +
                       std::to_string(k / w) + ")): expected a decimal number");
      }
      if (v > maxval) return tooBig(k, v);
      put(k, v);
    }
    return grid;
  }

  // P5: exactly one whitespace byte after maxval, then the raster (big-endian 16-bit samples
  // when maxval > 255).
  if (cur.atEnd() || !std::isspace(static_cast<unsigned char>(cur.peek()))) {
    return bad(file, "header", "expected one whitespace byte after maxval");
  }
  cur.advance(1);
  const std::size_t bps = maxval > 255 ? 2 : 1;
  const std::size_t need = n * bps;
  const std::size_t have = bytes.size() - cur.pos();
  if (have < need) {
    return bad(file, "raster",
               "truncated: expected " + std::to_string(need) + " bytes after the header, got " +
                   std::to_string(have));
  }
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + cur.pos());
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t v = bps == 1 ? p[k] : (std::uint32_t{p[2 * k]} << 8) | p[2 * k + 1];
    if (v > maxval) return tooBig(k, v);
    put(k, v);
  }
  return grid;
}

Result<std::string> readWholeFile(const std::string& file, std::size_t max_bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Status{StatusCode::InvalidRequest, file + ": cannot open for reading"};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Status{StatusCode::InvalidRequest, file + ": cannot read (not a file?)"};
  if (static_cast<std::uint64_t>(size) > max_bytes) {
    return Status{StatusCode::RequestTooLarge, file + ": " + std::to_string(size) +
                                                   " bytes, more than the " +
                                                   std::to_string(max_bytes) + " allowed"};
  }
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(data.data(), size)) {
    return Status{StatusCode::InvalidRequest, file + ": read error"};
  }
  return data;
}

}  // namespace hppm::common::detail
