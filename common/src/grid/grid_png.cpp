// Occupancy grid -> grey PNG in memory (grid_png.hpp). libpng reports errors by longjmp to
// the setjmp in writeRows(); that function holds only trivially destructible locals that it
// does not modify after setjmp.
#include "grid/grid_png.hpp"

#include <png.h>

#include <csetjmp>
#include <vector>

namespace hppm::common::detail {
namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void flushNothing(png_structp) {}
void onError(png_structp png, png_const_charp) {
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

bool writeRows(const OccupancyGrid* grid, const std::vector<png_byte>* pixels, std::string* out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, onError, onWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, appendBytes, flushNothing);
  png_set_IHDR(png, info, grid->width, grid->height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (std::uint32_t r = 0; r < grid->height; ++r) {
    png_write_row(png, pixels->data() + static_cast<std::size_t>(r) * grid->width);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encodeGridPng(const OccupancyGrid& grid, UnknownPolicy policy) {
  std::vector<png_byte> pixels(grid.cells.size());
  const png_byte unknown = policy == UnknownPolicy::Free ? 232 : 200;
  for (std::uint32_t r = 0; r < grid.height; ++r) {
    const std::uint32_t row = grid.height - 1 - r;  // image top row = largest y
    for (std::uint32_t c = 0; c < grid.width; ++c) {
      const CellState s = grid.at(c, row);
      pixels[static_cast<std::size_t>(r) * grid.width + c] = s == CellState::Free       ? 255
                                                             : s == CellState::Occupied ? 40
                                                                                        : unknown;
    }
  }
  std::string out;
  if (!writeRows(&grid, &pixels, &out)) return {};
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace hppm::common::detail
