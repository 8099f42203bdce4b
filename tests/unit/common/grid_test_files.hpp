#pragma once
/// @file grid_test_files.hpp
/// Test helpers: a private temporary folder per test, and writers for PGM, PNG (libpng's
/// classic write API, so every sample is written exactly as given) and YAML files.

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace hppm::test {

/// A fresh folder named after the running test and the pid, removed at destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() /
            ("hppm-grid-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream out(file(name), std::ios::binary);
    out << bytes;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

/// P5 bytes for `rows` (top row first), maxval <= 255 (8-bit) or > 255 (16-bit big-endian).
inline std::string pgmP5(int w, int h, int maxval, const std::vector<int>& px,
                         const std::string& comment = "") {
  std::string s = "P5\n" + (comment.empty() ? "" : "# " + comment + "\n") + std::to_string(w) +
                  " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  for (int v : px) {
    if (maxval > 255) s.push_back(static_cast<char>((v >> 8) & 0xFF));
    s.push_back(static_cast<char>(v & 0xFF));
  }
  return s;
}

/// P2 text for `px` (top row first).
inline std::string pgmP2(int w, int h, int maxval, const std::vector<int>& px) {
  std::string s = "P2\n# plain\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                  std::to_string(maxval) + "\n";
  for (std::size_t k = 0; k < px.size(); ++k) {
    s += std::to_string(px[k]);
    s += (k + 1) % static_cast<std::size_t>(w) == 0 ? "\n" : " ";
  }
  return s;
}

/// Writes a PNG: colour_type PNG_COLOR_TYPE_{GRAY, GRAY_ALPHA, RGB, RGB_ALPHA, PALETTE},
/// bit depth 1..16, samples row-major top row first (channels per pixel interleaved).
/// For PALETTE, `samples` are indices and `palette` holds RGB triples.
inline bool writePng(const std::string& file, int w, int h, int colour_type, int bit_depth,
                     const std::vector<int>& samples, const std::vector<int>& palette = {},
                     bool interlaced = false) {
  std::FILE* fp = std::fopen(file.c_str(), "wb");
  if (fp == nullptr) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  const int channels = colour_type == PNG_COLOR_TYPE_GRAY         ? 1
                       : colour_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                       : colour_type == PNG_COLOR_TYPE_RGB        ? 3
                       : colour_type == PNG_COLOR_TYPE_RGB_ALPHA  ? 4
                                                                  : 1;
  // Pack rows (PNG packs sub-byte depths MSB first; 16-bit big-endian).
  std::vector<std::vector<png_byte>> rows(static_cast<std::size_t>(h));
  for (int r = 0; r < h; ++r) {
    auto& row = rows[static_cast<std::size_t>(r)];
    const int per_row = w * channels;
    if (bit_depth < 8) {
      row.assign(static_cast<std::size_t>((per_row * bit_depth + 7) / 8), 0);
      for (int k = 0; k < per_row; ++k) {
        const int v = samples[static_cast<std::size_t>(r * per_row + k)];
        const int bit = k * bit_depth;
        row[static_cast<std::size_t>(bit / 8)] |=
            static_cast<png_byte>(v << (8 - bit_depth - bit % 8));
      }
    } else {
      for (int k = 0; k < per_row; ++k) {
        const int v = samples[static_cast<std::size_t>(r * per_row + k)];
        if (bit_depth == 16) row.push_back(static_cast<png_byte>(v >> 8));
        row.push_back(static_cast<png_byte>(v & 0xFF));
      }
    }
  }
  std::vector<png_bytep> ptrs;
  for (auto& row : rows) ptrs.push_back(row.data());
  std::vector<png_color> pal;
  for (std::size_t k = 0; k + 2 < palette.size(); k += 3) {
    pal.push_back({static_cast<png_byte>(palette[k]), static_cast<png_byte>(palette[k + 1]),
                   static_cast<png_byte>(palette[k + 2])});
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), bit_depth,
               colour_type, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) {
    png_set_PLTE(png, info, pal.data(), static_cast<int>(pal.size()));
  }
  png_write_info(png, info);
  png_write_image(png, ptrs.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(fp);
  return true;
}

/// A map_server YAML text.
inline std::string yamlText(const std::string& image, double res = 0.05,
                            const std::string& extra =
                                "negate: 0\noccupied_thresh: 0.65\n"
                                "free_thresh: 0.196\n",
                            const std::string& origin = "[0.0, 0.0, 0.0]") {
  return "image: " + image + "\nresolution: " + std::to_string(res) + "\norigin: " + origin + "\n" +
         extra;
}

}  // namespace hppm::test
