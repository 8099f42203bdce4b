// PNG decoding through libpng (Debian's libpng16), classic API.
//
// libpng reports errors by longjmp to the setjmp in decodeRows(); that function therefore
// holds only trivially destructible locals that it does not modify after setjmp, and writes
// its results through a pointer (C++ objects with destructors live in the caller). The
// transforms ask libpng for 8- or 16-bit samples without gamma or colour conversion: palette
// images become RGB(A), low-bit grey becomes 8-bit grey (scaled to 0..255), a tRNS chunk
// becomes an alpha channel. The mean of the colour channels is then taken here, as map_server
// does (libpng's own rgb_to_gray uses weighted coefficients instead).
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "grid/map_image.hpp"

namespace hppm::common::detail {
namespace {

struct PngError {
  char message[256] = {0};
};

void onError(png_structp png, png_const_charp msg) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(err->message, sizeof err->message, "%s", msg != nullptr ? msg : "libpng error");
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

struct DecodeOut {
  std::uint32_t width = 0, height = 0;
  std::uint32_t channels = 0;  // after transforms: 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  std::uint32_t bit_depth = 0;
  OccupancyGrid* grid = nullptr;
  const PixelRule* rule = nullptr;
  std::vector<png_byte>* buffer = nullptr;  // row storage (one row, or all rows if interlaced)
  bool too_big = false;
};

void classifyRow(DecodeOut& out, const png_byte* row, std::uint32_t image_row) {
  const std::uint32_t colour = out.channels >= 3 ? 3 : 1;
  const bool alpha = out.channels == 2 || out.channels == 4;
  const bool wide = out.bit_depth == 16;
  const std::uint32_t maxval = wide ? 65535 : 255;
  const std::uint32_t grid_row = out.height - 1 - image_row;
  for (std::uint32_t col = 0; col < out.width; ++col) {
    std::uint64_t sum = 0;
    const png_byte* px = row + static_cast<std::size_t>(col) * out.channels * (wide ? 2 : 1);
    auto sample = [&](std::uint32_t c) -> std::uint32_t {
      return wide ? (std::uint32_t{px[2 * c]} << 8) | px[2 * c + 1] : px[c];
    };
    for (std::uint32_t c = 0; c < colour; ++c) sum += sample(c);
    const bool transparent = alpha && sample(out.channels - 1) == 0;
    out.grid->cells[out.grid->index(col, grid_row)] =
        out.rule->classify(sum, colour, maxval, transparent);
  }
}

/// Returns false on a libpng error (message in err). Only POD locals: see the file comment.
bool decodeRows(std::FILE* fp, PngError* err, DecodeOut* out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, onError, onWarning);
  if (png == nullptr) {
    std::snprintf(err->message, sizeof err->message, "cannot create the libpng reader");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(err->message, sizeof err->message, "cannot create the libpng info");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, fp);
  png_set_user_limits(png, kMaxGridSide, kMaxGridSide);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  if (static_cast<std::size_t>(w) * h > kMaxGridCells) {
    out->too_big = true;
    out->width = w;
    out->height = h;
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_expand(png);  // palette -> RGB, grey < 8 bits -> 8 bits, tRNS -> alpha
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->width = w;
  out->height = h;
  out->channels = png_get_channels(png, info);
  out->bit_depth = png_get_bit_depth(png, info);
  const std::size_t rowbytes = png_get_rowbytes(png, info);
  if (out->channels < 1 || out->channels > 4 || (out->bit_depth != 8 && out->bit_depth != 16)) {
    std::snprintf(err->message, sizeof err->message, "unsupported layout (%u channels, %u bits)",
                  out->channels, out->bit_depth);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  out->grid->width = w;
  out->grid->height = h;
  try {
    out->grid->cells.assign(static_cast<std::size_t>(w) * h, CellState::Unknown);
    out->buffer->assign(passes == 1 ? rowbytes : rowbytes * h, 0);
  } catch (const std::bad_alloc&) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  if (passes == 1) {
    for (png_uint_32 r = 0; r < h; ++r) {
      png_read_row(png, out->buffer->data(), nullptr);
      classifyRow(*out, out->buffer->data(), r);
    }
  } else {
    // Interlaced: every pass refines all rows, so all rows are kept until the last pass.
    for (int pass = 0; pass < passes; ++pass) {
      for (png_uint_32 r = 0; r < h; ++r) {
        png_read_row(png, out->buffer->data() + rowbytes * r, nullptr);
      }
    }
    for (png_uint_32 r = 0; r < h; ++r) classifyRow(*out, out->buffer->data() + rowbytes * r, r);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

Result<OccupancyGrid> decodePng(const std::string& file, const PixelRule& rule) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> fp(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!fp) return Status{StatusCode::InvalidRequest, file + ": cannot open for reading"};
  png_byte sig[8];
  if (std::fread(sig, 1, sizeof sig, fp.get()) != sizeof sig || png_sig_cmp(sig, 0, 8) != 0) {
    return Status{StatusCode::InvalidMap, file + ": PNG: not a PNG file (bad signature)"};
  }
  std::rewind(fp.get());
  OccupancyGrid grid;
  std::vector<png_byte> buffer;
  PngError err;
  DecodeOut out;
  out.grid = &grid;
  out.rule = &rule;
  out.buffer = &buffer;
  bool ok = false;
  try {
    ok = decodeRows(fp.get(), &err, &out);
  } catch (const std::bad_alloc&) {
    return Status{StatusCode::RequestTooLarge, file + ": PNG: out of memory decoding the image"};
  }
  if (out.too_big) {
    return Status{StatusCode::InvalidMap, file + ": PNG: size " + std::to_string(out.width) +
                                              " x " + std::to_string(out.height) + ": at most " +
                                              std::to_string(kMaxGridCells) + " pixels allowed"};
  }
  if (!ok) return Status{StatusCode::InvalidMap, file + ": PNG: " + err.message};
  return grid;
}

}  // namespace hppm::common::detail
