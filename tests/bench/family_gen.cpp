#include "family_gen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

namespace hppm::bench {

using common::Circle;
using common::Query;
using common::Vec2;

namespace {

constexpr double kEndpointClearance = 0.02;  // shared/maps/README.md
constexpr double kMinPairDistance = 0.5;
constexpr int kRandomPairs = 20;

/// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, and fully specified, unlike the
/// standard distributions, so every platform draws the same maps.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

std::uint64_t seedOf(const std::string& family, unsigned seed) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (const char c : family) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h ^ (0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(seed) + 1));
}

bool tooClose(const Circle& c, const std::vector<Vec2>& keep_clear) {
  for (const Vec2& p : keep_clear) {
    if (std::hypot(p.x - c.x, p.y - c.y) - c.r < kEndpointClearance) return true;
  }
  return false;
}

void addRandomCircles(Rng& rng, std::size_t count, double r_lo, double r_hi,
                      const std::vector<Vec2>& keep_clear, std::vector<Circle>& out) {
  out.reserve(out.size() + count);
  while (count > 0) {
    const double r = rng.uniform(r_lo, r_hi);
    const Circle c{rng.uniform(r, 1.0 - r), rng.uniform(r, 1.0 - r), r};
    if (tooClose(c, keep_clear)) continue;
    out.push_back(c);
    --count;
  }
}

/// `count` circles of radius r evenly on the arc of radius R round `centre` from angle a0 to
/// a1 (both ends included when `closed_ends`, else a full ring without repeating a0).
void addRing(Vec2 centre, double radius, double a0, double a1, int count, bool closed_ends,
             double r, std::vector<Circle>& out) {
  const int steps = closed_ends ? count - 1 : count;
  for (int k = 0; k < count; ++k) {
    const double a = a0 + (a1 - a0) * static_cast<double>(k) / static_cast<double>(steps);
    out.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a), r});
  }
}

/// Random pairs at least kMinPairDistance apart with both endpoints accepted by `allowed`.
/// Endpoints are drawn before the random circles, which then keep clear of them: in the
/// dense families almost no point of the square has 0.02 clearance from every circle.
template <typename Allowed>
void addRandomPairs(Rng& rng, Allowed&& allowed, std::vector<Query>& out) {
  auto draw = [&] {
    for (;;) {
      const Vec2 p{rng.uniform(), rng.uniform()};
      if (allowed(p)) return p;
    }
  };
  for (int k = 0; k < kRandomPairs; ++k) {
    const Vec2 s = draw();
    Vec2 g = draw();
    while (std::hypot(g.x - s.x, g.y - s.y) < kMinPairDistance) g = draw();
    out.push_back({s, g});
  }
}

std::vector<Vec2> endpointsOf(const std::vector<Query>& queries) {
  std::vector<Vec2> out;
  for (const Query& q : queries) {
    out.push_back(q.start);
    out.push_back(q.goal);
  }
  return out;
}

void randomFamily(Rng& rng, std::size_t count, double r_lo, double r_hi, GeneratedFamily& f) {
  f.queries.push_back({{0.0, 0.0}, {1.0, 1.0}});
  addRandomPairs(
      rng, [](Vec2) { return true; }, f.queries);
  addRandomCircles(rng, count, r_lo, r_hi, endpointsOf(f.queries), f.map.circles);
}

void narrowFamily(Rng& rng, GeneratedFamily& f) {
  constexpr double kR = 0.02;
  constexpr double kGap = 0.011;         // free width between the two circles at the gap
  constexpr double kMaxSpacing = 0.012;  // overlapping circles seal the wall elsewhere
  for (int k = 1; k <= 5; ++k) {
    const double x = static_cast<double>(k) / 6.0;
    const double mid = rng.uniform(0.1, 0.9);
    const double lo = mid - 0.5 * kGap - kR;  // centre of the circle below the gap
    const double hi = mid + 0.5 * kGap + kR;  // centre of the circle above it
    auto fill = [&](double y0, double y1) {
      const int intervals = std::max(1, static_cast<int>(std::ceil((y1 - y0) / kMaxSpacing)));
      for (int i = 0; i <= intervals; ++i) {
        f.map.circles.push_back({x, y0 + (y1 - y0) * i / intervals, kR});
      }
    };
    fill(0.0, lo);
    fill(hi, 1.0);
  }
  f.queries.push_back({{0.02, 0.5}, {0.98, 0.5}});
}

void enclosedFamily(Rng& rng, GeneratedFamily& f) {
  constexpr double kRingCircle = 0.012;
  constexpr double kQuarter = 0.08;
  constexpr double kFull = 0.06;
  const Vec2 a{0.0, 0.0};
  const Vec2 b{1.0, 1.0};
  const Vec2 p{rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8)};
  f.queries.push_back({a, b});
  f.queries.push_back({a, p});
  // Random endpoints keep clear of the rings and out of their interiors.
  const double keep_b = kQuarter + kRingCircle + kEndpointClearance;
  const double keep_p = kFull + kRingCircle + kEndpointClearance;
  addRandomPairs(
      rng,
      [&](Vec2 q) {
        return std::hypot(q.x - b.x, q.y - b.y) > keep_b &&
               std::hypot(q.x - p.x, q.y - p.y) > keep_p;
      },
      f.queries);
  addRandomCircles(rng, 200, 0.010, 0.035, endpointsOf(f.queries), f.map.circles);
  const double pi = std::numbers::pi;
  addRing(b, kQuarter, pi, 1.5 * pi, 19, true, kRingCircle, f.map.circles);
  addRing(p, kFull, 0.0, 2.0 * pi, 53, false, kRingCircle, f.map.circles);
}

}  // namespace

const std::vector<std::string>& generatedFamilyNames() {
  static const std::vector<std::string> names = {"paper-200", "paper-2000", "scale-20000",
                                                 "narrow",    "enclosed",   "scale-200000"};
  return names;
}

GeneratedFamily generateFamily(const std::string& family, unsigned seed) {
  GeneratedFamily f;
  f.family = family;
  f.seed = seed;
  f.map.name = family + "-g" + std::to_string(seed);
  f.map.bounds = {{0.0, 0.0}, {1.0, 1.0}};
  f.map.robot_radius = 0.0;
  Rng rng(seedOf(family, seed));
  const double root10 = std::sqrt(10.0);
  if (family == "paper-200") {
    randomFamily(rng, 200, 0.010, 0.035, f);
  } else if (family == "paper-2000") {
    randomFamily(rng, 2000, 0.003, 0.011, f);
  } else if (family == "scale-20000") {
    randomFamily(rng, 20000, 0.001, 0.0035, f);
  } else if (family == "scale-200000") {
    randomFamily(rng, 200000, 0.001 / root10, 0.0035 / root10, f);
  } else if (family == "narrow") {
    narrowFamily(rng, f);
  } else if (family == "enclosed") {
    enclosedFamily(rng, f);
  } else {
    throw std::invalid_argument("unknown family '" + family + "'");
  }
  return f;
}

}  // namespace hppm::bench
