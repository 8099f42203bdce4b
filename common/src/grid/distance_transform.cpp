// Exact half-cell-lattice distance transform (see distance_transform.hpp).
//
// Pass 1 (along X, contiguous): for every lattice row, the distance along the row to the
// nearest feature point (two sweeps). Pass 2 (along Y): for every lattice column, the lower
// envelope of the parabolas (Y - q)^2 + f(q) (Felzenszwalb & Huttenlocher 2012), processed in
// blocks of columns copied to a contiguous buffer so the strided reads stay cache friendly.
#include "grid/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hppm::common::detail {

namespace {

constexpr std::uint32_t kInf = 0xFFFFFFFFu;

/// 1D lower envelope: out[y] = min_q (y - q)^2 + f[q] over finite f[q], capped at kCap.
void envelope(const std::uint32_t* f, int n, std::uint32_t* out, std::vector<int>& v,
              std::vector<double>& z) {
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  constexpr double kInfD = std::numeric_limits<double>::infinity();
  auto value = [&](int q) { return static_cast<double>(f[q]) + static_cast<double>(q) * q; };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInfD;
      z[1] = kInfD;
      continue;
    }
    // Where the new parabola q overtakes the envelope's last one; z[0] = -inf ends the loop.
    double s = (value(q) - value(v[static_cast<std::size_t>(k)])) /
               (2.0 * (q - v[static_cast<std::size_t>(k)]));
    while (s <= z[static_cast<std::size_t>(k)]) {
      --k;
      s = (value(q) - value(v[static_cast<std::size_t>(k)])) /
          (2.0 * (q - v[static_cast<std::size_t>(k)]));
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = kInfD;
  }
  if (k < 0) {
    std::fill(out, out + n, kInf);
    return;
  }
  int j = 0;
  for (int y = 0; y < n; ++y) {
    while (z[static_cast<std::size_t>(j) + 1] < y) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    const double d = static_cast<double>(y - p) * (y - p) + static_cast<double>(f[p]);
    out[y] = d >= static_cast<double>(HalfLatticeDistance::kCap) ? HalfLatticeDistance::kCap
                                                                 : static_cast<std::uint32_t>(d);
  }
}

}  // namespace

HalfLatticeDistance::HalfLatticeDistance(std::uint32_t width, std::uint32_t height,
                                         const std::vector<std::uint8_t>& blocked)
    : nx_(2 * static_cast<int>(width) + 1), ny_(2 * static_cast<int>(height) + 1) {
  const int W = static_cast<int>(width), H = static_cast<int>(height);
  d2_.assign(static_cast<std::size_t>(nx_) * ny_, kInf);
  std::vector<std::uint8_t> row_free(static_cast<std::size_t>(W));
  std::vector<std::uint8_t> feat(static_cast<std::size_t>(nx_));
  for (int Y = 0; Y < ny_; ++Y) {
    // Cell rows whose closed squares contain lattice row Y: l with 2l <= Y <= 2l + 2.
    const int l_hi = std::min(Y / 2, H - 1);
    const int l_lo = std::max((Y - 1) / 2, 0);
    const int l_lo2 = Y % 2 == 0 ? std::max(Y / 2 - 1, 0) : l_lo;
    std::fill(row_free.begin(), row_free.end(), 0);
    for (int l = l_lo2; l <= l_hi; ++l) {
      const std::uint8_t* b = blocked.data() + static_cast<std::size_t>(l) * W;
      for (int k = 0; k < W; ++k) row_free[static_cast<std::size_t>(k)] |= b[k] == 0;
    }
    bool any = false;
    for (int X = 0; X < nx_; ++X) {
      const int k_hi = std::min(X / 2, W - 1);
      const int k_lo = X % 2 == 0 ? std::max(X / 2 - 1, 0) : k_hi;
      const bool f =
          row_free[static_cast<std::size_t>(k_lo)] || row_free[static_cast<std::size_t>(k_hi)];
      feat[static_cast<std::size_t>(X)] = f;
      any |= f;
    }
    if (!any) continue;
    no_feature_ = false;
    std::uint32_t* out = d2_.data() + static_cast<std::size_t>(Y) * nx_;
    // Two sweeps: distance along the row to the nearest feature.
    long long last = -1;
    for (int X = 0; X < nx_; ++X) {
      if (feat[static_cast<std::size_t>(X)]) last = X;
      if (last >= 0) {
        const long long d = X - last;
        out[X] = static_cast<std::uint32_t>(std::min<long long>(d * d, kCap));
      }
    }
    last = -1;
    for (int X = nx_ - 1; X >= 0; --X) {
      if (feat[static_cast<std::size_t>(X)]) last = X;
      if (last >= 0) {
        const long long d = last - X;
        out[X] = std::min(out[X], static_cast<std::uint32_t>(std::min<long long>(d * d, kCap)));
      }
    }
  }
  if (no_feature_) return;

  // Pass 2 in blocks of columns.
  constexpr int kBlock = 32;
  std::vector<std::uint32_t> col(static_cast<std::size_t>(ny_) * kBlock);
  std::vector<std::uint32_t> res(static_cast<std::size_t>(ny_));
  std::vector<int> v;
  std::vector<double> z;
  for (int X0 = 0; X0 < nx_; X0 += kBlock) {
    const int nb = std::min(kBlock, nx_ - X0);
    for (int Y = 0; Y < ny_; ++Y) {
      const std::uint32_t* src = d2_.data() + static_cast<std::size_t>(Y) * nx_ + X0;
      for (int b = 0; b < nb; ++b) col[static_cast<std::size_t>(b) * ny_ + Y] = src[b];
    }
    for (int b = 0; b < nb; ++b) {
      std::uint32_t* c = col.data() + static_cast<std::size_t>(b) * ny_;
      envelope(c, ny_, res.data(), v, z);
      std::copy(res.begin(), res.end(), c);
    }
    for (int Y = 0; Y < ny_; ++Y) {
      std::uint32_t* dst = d2_.data() + static_cast<std::size_t>(Y) * nx_ + X0;
      for (int b = 0; b < nb; ++b) dst[b] = col[static_cast<std::size_t>(b) * ny_ + Y];
    }
  }
}

std::vector<float> centreDistanceToCells(std::uint32_t width, std::uint32_t height,
                                         const std::vector<std::uint8_t>& target) {
  const int W = static_cast<int>(width), H = static_cast<int>(height);
  // Column pass, in doubled units: G4 = (2 * gap)^2 with gap = |j - l| - 1/2 to the nearest
  // target cell l of the column (0 in a target cell).
  std::vector<std::uint32_t> g4(static_cast<std::size_t>(W) * H, kInf);
  for (int i = 0; i < W; ++i) {
    long long last = -1;
    for (int j = 0; j < H; ++j) {
      if (target[static_cast<std::size_t>(j) * W + i]) last = j;
      if (last >= 0) {
        const long long d = j == last ? 0 : 2 * (j - last) - 1;
        g4[static_cast<std::size_t>(j) * W + i] =
            static_cast<std::uint32_t>(std::min<long long>(d * d, HalfLatticeDistance::kCap));
      }
    }
    last = -1;
    for (int j = H - 1; j >= 0; --j) {
      if (target[static_cast<std::size_t>(j) * W + i]) last = j;
      if (last >= 0) {
        const long long d = j == last ? 0 : 2 * (last - j) - 1;
        auto& v = g4[static_cast<std::size_t>(j) * W + i];
        v = std::min(
            v, static_cast<std::uint32_t>(std::min<long long>(d * d, HalfLatticeDistance::kCap)));
      }
    }
  }
  // Row pass: sites at doubled positions 2k, queries at 2i - 1 and 2i + 1 (the square's
  // near edge on either side); the cell's own column counts with gap 0.
  std::vector<float> out(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
  const int n = 2 * W + 1;
  std::vector<std::uint32_t> f(static_cast<std::size_t>(n)), e(static_cast<std::size_t>(n));
  std::vector<int> v;
  std::vector<double> z;
  for (int j = 0; j < H; ++j) {
    std::fill(f.begin(), f.end(), kInf);
    for (int k = 0; k < W; ++k)
      f[static_cast<std::size_t>(2 * k + 1)] = g4[static_cast<std::size_t>(j) * W + k];
    // Sites at 2k + 1 (cell k's centre in doubled units); queries at the centre +- 1.
    envelope(f.data(), n, e.data(), v, z);
    for (int i = 0; i < W; ++i) {
      std::uint32_t best = g4[static_cast<std::size_t>(j) * W + i];
      // Query 2i + 1 - 1 = 2i: parabolas of columns k < i give ((2i + 1 - 1) - (2k + 1))^2 =
      // (2(i - k) - 1)^2, the doubled gap to square k; columns k >= i only overestimate.
      best = std::min(best, e[static_cast<std::size_t>(2 * i)]);
      best = std::min(best, e[static_cast<std::size_t>(2 * i + 2)]);
      if (best != kInf)
        out[static_cast<std::size_t>(j) * W + i] =
            static_cast<float>(0.5 * std::sqrt(static_cast<double>(best)));
    }
  }
  return out;
}

double HalfLatticeDistance::distance(int X, int Y) const {
  const std::uint32_t v = d2(X, Y);
  if (v == kInf) return std::numeric_limits<double>::infinity();
  return 0.5 * std::sqrt(static_cast<double>(v));
}

}  // namespace hppm::common::detail
