#include "strategies/strategy_grid.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <queue>
#include <sstream>

#include "hppm/common/tuning.hpp"

namespace hppm::common::detail {

void CellBits::setRange(std::size_t first, std::size_t last) {
  std::size_t w0 = first >> 6, w1 = last >> 6;
  const std::uint64_t lo = ~std::uint64_t{0} << (first & 63);
  const std::uint64_t hi = ~std::uint64_t{0} >> (63 - (last & 63));
  if (w0 == w1) {
    words_[w0] |= lo & hi;
    return;
  }
  words_[w0] |= lo;
  for (std::size_t w = w0 + 1; w < w1; ++w) words_[w] = ~std::uint64_t{0};
  words_[w1] |= hi;
}

FreeSpaceGrid::FreeSpaceGrid(const ConfigSpace& space, int cells_per_side, double clearance)
    : origin_(space.bounds.min) {
  const double w = space.bounds.width(), h = space.bounds.height();
  const double side = std::max(w, h) / std::max(cells_per_side, 1);
  nx_ = std::max(1, static_cast<int>(std::ceil(w / side - 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / side - 1e-9)));
  cw_ = w / nx_;
  ch_ = h / ny_;
  over_.reset(cells());
  under_.reset(cells());
  const double scale = std::max(w, h);
  for (const Circle& c : space.circles) {
    // Under: mark every cell the (slightly inflated) disk touches.
    const double ru = (c.r + clearance) * (1.0 + 1e-12) + 1e-12 * scale;
    // Over: mark cells whose four corners are strictly inside the (slightly shrunk) disk.
    const double ro = c.r * (1.0 - 1e-12) - 1e-12 * scale;
    const int j0 = std::max(0, static_cast<int>(std::floor((c.y - ru - origin_.y) / ch_)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((c.y + ru - origin_.y) / ch_)));
    for (int j = j0; j <= j1; ++j) {
      const double y0 = origin_.y + j * ch_, y1 = y0 + ch_;
      const double dy_min =
          (c.y >= y0 && c.y <= y1) ? 0.0 : std::min(std::abs(y0 - c.y), std::abs(y1 - c.y));
      if (dy_min <= ru) {
        const double hw = std::sqrt(std::max(ru * ru - dy_min * dy_min, 0.0));
        const double xa = std::floor((c.x - hw - origin_.x) / cw_);
        const double xb = std::floor((c.x + hw - origin_.x) / cw_);
        if (xb >= 0.0 && xa <= nx_ - 1) {
          const int i0 = std::max(0, static_cast<int>(xa));
          const int i1 = std::min(nx_ - 1, static_cast<int>(xb));
          under_.setRange(index(i0, j), index(i1, j));
        }
      }
      const double dy_max = std::max(std::abs(y0 - c.y), std::abs(y1 - c.y));
      if (ro > 0.0 && dy_max < ro) {
        const double hw = std::sqrt(ro * ro - dy_max * dy_max);
        const double xa = std::ceil((c.x - hw - origin_.x) / cw_);         // first cell x0 >= ..
        const double xb = std::floor((c.x + hw - origin_.x) / cw_) - 1.0;  // last cell x1 <= ..
        if (xb >= xa && xb >= 0.0 && xa <= nx_ - 1) {
          const int i0 = std::max(0, static_cast<int>(xa));
          const int i1 = std::min(nx_ - 1, static_cast<int>(xb));
          if (i0 <= i1) over_.setRange(index(i0, j), index(i1, j));
        }
      }
    }
  }
}

RoadmapCache::RoadmapCache(const ConfigSpace& space, double clearance)
    : space_(space), clearance_(clearance) {}

std::shared_ptr<const FreeSpaceGrid> RoadmapCache::grid(int cells_per_side) const {
  auto build = [&] {
    return std::make_shared<const FreeSpaceGrid>(space_, cells_per_side, clearance_);
  };
  const bool power_of_two = cells_per_side > 0 && (cells_per_side & (cells_per_side - 1)) == 0;
  if (!power_of_two) return build();
  const int k = std::countr_zero(static_cast<unsigned>(cells_per_side));
  if (k >= static_cast<int>(slots_.size())) return build();
  Slot& slot = slots_[static_cast<std::size_t>(k)];
  std::call_once(slot.once, [&] { slot.grid = build(); });
  return slot.grid;
}

std::shared_ptr<const OverComponents> RoadmapCache::components(int cells_per_side) const {
  const bool power_of_two = cells_per_side > 0 && (cells_per_side & (cells_per_side - 1)) == 0;
  const int k = power_of_two ? std::countr_zero(static_cast<unsigned>(cells_per_side)) : -1;
  if (k < 0 || k >= static_cast<int>(slots_.size())) {
    return std::make_shared<const OverComponents>(*grid(cells_per_side));
  }
  Slot& slot = slots_[static_cast<std::size_t>(k)];
  std::call_once(slot.components_once, [&] {
    slot.components = std::make_shared<const OverComponents>(*grid(cells_per_side));
  });
  return slot.components;
}

void RoadmapCache::warm(const CircleIndex& index) const {
  const int base = baseResolution();
  // The resolutions RoadmapSearch::run searches first (strategy_robust.cpp).
  for (const int level : {base / 2, base, base * 2}) {
    if (level == base || (level == base / 2 && level >= tuning::kMinAlternativeCells) ||
        (level == base * 2 && level <= tuning::kMaxAlternativeCells)) {
      const auto g = grid(level);
      const auto k = static_cast<std::size_t>(std::countr_zero(static_cast<unsigned>(level)));
      if (k < slots_.size() && !slots_[k].edges) {
        slots_[k].edges = std::make_unique<const LatticeEdges>(*g, index);
      }
    }
  }
  for (int level = base; level <= 2 * base && level <= tuning::kProofFirstCells; level *= 2) {
    components(level);
  }
  if (base > tuning::kProofFirstCells) components(base);
}

const LatticeEdges* RoadmapCache::edges(int cells_per_side) const {
  const bool power_of_two = cells_per_side > 0 && (cells_per_side & (cells_per_side - 1)) == 0;
  if (!power_of_two) return nullptr;
  const int k = std::countr_zero(static_cast<unsigned>(cells_per_side));
  if (k >= static_cast<int>(slots_.size())) return nullptr;
  return slots_[static_cast<std::size_t>(k)].edges.get();
}

bool RoadmapCache::knownApart(int cells_per_side, std::size_t s, std::size_t t) const {
  const bool power_of_two = cells_per_side > 0 && (cells_per_side & (cells_per_side - 1)) == 0;
  if (!power_of_two) return false;
  const int k = std::countr_zero(static_cast<unsigned>(cells_per_side));
  if (k >= static_cast<int>(slots_.size())) return false;
  Slot& slot = slots_[static_cast<std::size_t>(k)];
  std::shared_lock lock(slot.reach_mutex);
  if (s >= slot.reach.size() || t >= slot.reach.size()) return false;
  // Only from s's side: the recorded sets are what searches reached FROM a node, and an
  // edge's two directions are decided separately (they agree up to rounding), so t in a
  // component that s is not in proves nothing about s -> t.
  const std::uint16_t ls = slot.reach[s];
  return ls != 0 && slot.reach[t] != ls;
}

void RoadmapCache::recordReach(int cells_per_side, const std::vector<std::uint32_t>& cells) const {
  const bool power_of_two = cells_per_side > 0 && (cells_per_side & (cells_per_side - 1)) == 0;
  if (!power_of_two || cells.empty()) return;
  const int k = std::countr_zero(static_cast<unsigned>(cells_per_side));
  if (k >= static_cast<int>(slots_.size())) return;
  const auto g = grid(cells_per_side);
  if (g->cells() > kReachMemoMaxCells) return;
  Slot& slot = slots_[static_cast<std::size_t>(k)];
  std::unique_lock lock(slot.reach_mutex);
  if (slot.reach_count >= kReachMemoMaxSets) return;  // labels exhausted: nothing new kept
  if (slot.reach.empty()) slot.reach.assign(g->cells(), std::uint16_t{0});
  // Components stay disjoint, so a label names exactly one: a set meeting a recorded one
  // (the same component found by a concurrent search, or, should rounding make an edge
  // free in one direction only, an overlapping reach set) is not recorded.
  for (const std::uint32_t c : cells) {
    if (slot.reach[c] != 0) return;
  }
  const auto id = static_cast<std::uint16_t>(++slot.reach_count);
  for (const std::uint32_t c : cells) slot.reach[c] = id;
}

std::size_t RoadmapCache::heapBytes() const {
  std::size_t bytes = 0;
  for (Slot& slot : slots_) {
    {
      std::shared_lock lock(slot.reach_mutex);
      bytes += slot.reach.capacity() * sizeof(std::uint16_t);
    }
    // Read without the once_flag: called after warm() on the building thread, or for
    // statistics where a slot filled concurrently is simply not counted yet.
    if (slot.grid) bytes += sizeof(FreeSpaceGrid) + slot.grid->heapBytes();
    if (slot.components) bytes += sizeof(OverComponents) + slot.components->heapBytes();
    if (slot.edges) bytes += sizeof(LatticeEdges) + slot.edges->heapBytes();
  }
  return bytes;
}

namespace {

/// Heap of a FreeSpaceGrid of at most `cells` cells built by make_shared: two bitsets (whole
/// 64-bit words) plus the object and its control block (generously: 64 bytes).
std::size_t gridBytesBound(std::size_t cells) {
  return 2 * ((cells + 63) / 64) * sizeof(std::uint64_t) + sizeof(FreeSpaceGrid) + 64;
}

}  // namespace

std::size_t RoadmapCache::lazyBytesBound() const {
  std::size_t bound = 0;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const std::size_t side = std::size_t{1} << k;
    if (side > 2 * static_cast<std::size_t>(tuning::kMaxRoadmapCells)) break;
    const std::size_t cells = side * side;  // a grid has at most side cells along each axis
    Slot& slot = slots_[k];
    // Read without the once_flag, like heapBytes(): called after warm() on the building
    // thread; a grid built concurrently only makes the bound looser.
    if (!slot.grid) bound += gridBytesBound(cells);
    if (cells <= kReachMemoMaxCells) {
      std::shared_lock lock(slot.reach_mutex);
      bound += (cells - std::min(cells, slot.reach.capacity())) * sizeof(std::uint16_t);
    }
  }
  return bound;
}

int RoadmapCache::baseResolution() const {
  std::call_once(base_once_, [&] {
    const double L = std::max(space_.bounds.width(), space_.bounds.height());
    if (space_.circles.empty()) {
      base_ = tuning::kMinRoadmapCells;
      return;
    }
    std::vector<double> r;
    r.reserve(space_.circles.size());
    for (const Circle& c : space_.circles) r.push_back(c.r);
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
    const double median = r[r.size() / 2];
    // Sparse maps: gaps are about the mean spacing, far wider than the circles themselves.
    const double spacing = std::sqrt(space_.bounds.width() * space_.bounds.height() /
                                     static_cast<double>(space_.circles.size()));
    const double feature = std::max(median, tuning::kSpacingFraction * spacing);
    const double cells = L / (tuning::kCellsPerMedianRadius * feature);
    int n = tuning::kMinRoadmapCells;
    while (n < tuning::kMaxRoadmapCells && n * std::sqrt(2.0) < cells) n *= 2;
    base_ = n;
  });
  return base_;
}

OverComponents::OverComponents(const FreeSpaceGrid& g) : label_(g.cells(), 0), size_(1, 0) {
  const int nx = g.nx(), ny = g.ny();
  std::vector<std::uint32_t> queue;
  for (std::size_t start = 0; start < g.cells(); ++start) {
    if (label_[start] != 0 || g.overBlocked(start)) continue;
    const auto id = static_cast<std::uint32_t>(size_.size());
    queue.clear();
    queue.push_back(static_cast<std::uint32_t>(start));
    label_[start] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t c = queue[head];
      const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
      auto visit = [&](int a, int b) {
        if (a < 0 || b < 0 || a >= nx || b >= ny) return;
        const std::size_t n = g.index(a, b);
        if (label_[n] != 0 || g.overBlocked(n)) return;
        label_[n] = id;
        queue.push_back(static_cast<std::uint32_t>(n));
      };
      visit(i - 1, j);
      visit(i + 1, j);
      visit(i, j - 1);
      visit(i, j + 1);
    }
    size_.push_back(static_cast<std::uint32_t>(queue.size()));
  }
}

void FreeSpaceGrid::cellOf(Vec2 p, int& i, int& j) const {
  i = std::clamp(static_cast<int>(std::floor((p.x - origin_.x) / cw_)), 0, nx_ - 1);
  j = std::clamp(static_cast<int>(std::floor((p.y - origin_.y) / ch_)), 0, ny_ - 1);
}

namespace {

/// 4-connected flood fill over cells not blocked in the over-approximation.
std::size_t floodOver(const FreeSpaceGrid& g, std::size_t from, CellBits& seen,
                      std::vector<std::uint32_t>& queue) {
  seen.reset(g.cells());
  queue.clear();
  if (g.overBlocked(from)) return 0;
  seen.set(from);
  queue.push_back(static_cast<std::uint32_t>(from));
  const int nx = g.nx(), ny = g.ny();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t c = queue[head];
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    auto visit = [&](int a, int b) {
      if (a < 0 || b < 0 || a >= nx || b >= ny) return;
      const std::size_t n = g.index(a, b);
      if (seen.test(n) || g.overBlocked(n)) return;
      seen.set(n);
      queue.push_back(static_cast<std::uint32_t>(n));
    };
    visit(i - 1, j);
    visit(i + 1, j);
    visit(i, j - 1);
    visit(i, j + 1);
  }
  return queue.size();
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// The reason of a proved separation: the component `comp` (cells, the smaller one: the
/// goal's when enclosed_is_goal) is closed off by the blocked cells around it; the circles that
/// cover those cells entirely are the chain.
std::string describeSeparation(const FreeSpaceGrid& grid, const ConfigSpace& space,
                               const CircleIndex& index, Vec2 start, Vec2 goal,
                               const std::vector<std::uint32_t>& comp, bool enclosed_is_goal) {
  const int nx = grid.nx(), ny = grid.ny();
  bool left = false, right = false, bottom = false, top = false;
  std::vector<std::uint32_t> ids;
  CellBits frontier_done;
  frontier_done.reset(grid.cells());
  for (const std::uint32_t c : comp) {
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    left |= i == 0;
    right |= i == nx - 1;
    bottom |= j == 0;
    top |= j == ny - 1;
    const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
      const std::size_t n = grid.index(q[0], q[1]);
      if (!grid.overBlocked(n) || frontier_done.test(n)) continue;
      frontier_done.set(n);
      const Bounds cb = grid.cellBounds(q[0], q[1]);
      std::int64_t best = -1;
      index.forEachInBox(cb, [&](std::uint32_t k) {
        const Circle& cc = space.circles[k];
        const double r2 = cc.r * cc.r;
        auto in = [&](double x, double y) {
          return (x - cc.x) * (x - cc.x) + (y - cc.y) * (y - cc.y) < r2;
        };
        if (in(cb.min.x, cb.min.y) && in(cb.max.x, cb.min.y) && in(cb.min.x, cb.max.y) &&
            in(cb.max.x, cb.max.y) && (best < 0 || k < best)) {
          best = k;
        }
      });
      if (best >= 0) ids.push_back(static_cast<std::uint32_t>(best));
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());

  std::ostringstream m;
  const Vec2 p = enclosed_is_goal ? goal : start;
  m << "start (" << fmt(start.x) << ", " << fmt(start.y) << ") and goal (" << fmt(goal.x) << ", "
    << fmt(goal.y) << ") lie in different free components: the "
    << (enclosed_is_goal ? "goal" : "start") << " (" << fmt(p.x) << ", " << fmt(p.y)
    << ") is enclosed by a chain of " << ids.size() << " overlapping circles (ids ";
  const std::size_t shown = std::min<std::size_t>(ids.size(), 12);
  for (std::size_t k = 0; k < shown; ++k) m << (k ? ", " : "") << ids[k];
  if (shown < ids.size()) m << ", ...";
  m << ")";
  std::vector<const char*> sides;
  if (top) sides.push_back("top");
  if (right) sides.push_back("right");
  if (bottom) sides.push_back("bottom");
  if (left) sides.push_back("left");
  if (sides.empty()) {
    m << " forming a closed ring";
  } else {
    m << " closed against the ";
    for (std::size_t k = 0; k < sides.size(); ++k) {
      m << (k == 0 ? "" : (k + 1 == sides.size() ? " and " : ", ")) << sides[k];
    }
    m << (sides.size() == 1 ? " side" : " sides");
  }
  m << " (proved on a " << nx << "x" << ny << " over-approximation of free space)";
  return m.str();
}

}  // namespace

SeparationProof proveSeparated(const FreeSpaceGrid& grid, const ConfigSpace& space,
                               const CircleIndex& index, Vec2 start, Vec2 goal) {
  SeparationProof proof;
  int si, sj, gi, gj;
  grid.cellOf(start, si, sj);
  grid.cellOf(goal, gi, gj);
  const std::size_t s = grid.index(si, sj), g = grid.index(gi, gj);
  if (grid.overBlocked(s) || grid.overBlocked(g)) return proof;  // cannot happen for free points
  CellBits seen;
  std::vector<std::uint32_t> queue;
  const std::size_t from_start = floodOver(grid, s, seen, queue);
  if (seen.test(g)) return proof;
  proof.separated = true;
  // Describe the smaller component.
  std::vector<std::uint32_t> comp = std::move(queue);
  bool enclosed_is_goal = false;
  {
    CellBits seen_g;
    std::vector<std::uint32_t> queue_g;
    const std::size_t from_goal = floodOver(grid, g, seen_g, queue_g);
    if (from_goal <= from_start) {
      comp = std::move(queue_g);
      enclosed_is_goal = true;
    }
  }
  proof.reason = describeSeparation(grid, space, index, start, goal, comp, enclosed_is_goal);
  return proof;
}

SeparationProof proveSeparated(const FreeSpaceGrid& grid, const OverComponents& comps,
                               const ConfigSpace& space, const CircleIndex& index, Vec2 start,
                               Vec2 goal) {
  SeparationProof proof;
  int si, sj, gi, gj;
  grid.cellOf(start, si, sj);
  grid.cellOf(goal, gi, gj);
  const std::uint32_t ls = comps.label(grid.index(si, sj)), lg = comps.label(grid.index(gi, gj));
  if (ls == 0 || lg == 0 || ls == lg) return proof;  // blocked: cannot happen for free points
  proof.separated = true;
  const bool enclosed_is_goal = comps.size(lg) <= comps.size(ls);
  const std::uint32_t want = enclosed_is_goal ? lg : ls;
  std::vector<std::uint32_t> comp;
  comp.reserve(comps.size(want));
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    if (comps.label(c) == want) comp.push_back(static_cast<std::uint32_t>(c));
  }
  proof.reason = describeSeparation(grid, space, index, start, goal, comp, enclosed_is_goal);
  return proof;
}

namespace {

/// Per-query node states of the lattice: whether a cell centre is an exactly free point.
enum : std::uint8_t { kUnknown = 0, kFreeNode = 1, kBlockedNode = 2 };

/// 16-neighbourhood: 8 king moves and 8 knight moves (metric error <= 2.7 % instead of the
/// 8 % of an 8-neighbourhood, which matters for picking the right homotopy class).
constexpr int kMoves[16][2] = {{1, 0},   {-1, 0},  {0, 1},  {0, -1}, {1, 1},  {1, -1},
                               {-1, 1},  {-1, -1}, {2, 1},  {1, 2},  {-1, 2}, {-2, 1},
                               {-2, -1}, {-1, -2}, {1, -2}, {2, -1}};
/// kMoves[kOpposite[k]] == -kMoves[k].
constexpr int kOpposite[16] = {1, 0, 3, 2, 7, 6, 5, 4, 12, 13, 14, 15, 8, 9, 10, 11};

/// Whether the cell centre (i, j) is an exactly free point.
bool centreFree(const FreeSpaceGrid& g, const CircleIndex& index, int i, int j) {
  return g.underFree(g.index(i, j)) || index.pointFree(g.centre(i, j));
}

/// The segment between two cell centres lies in the box of cells spanned by the two; when
/// every cell of that box is entirely free the edge is free without further work. Otherwise
/// it is checked exactly, which lets the lattice thread gaps narrower than a cell. (Both
/// nodes must be free; not checked here.)
bool segmentBetweenCentresFree(const FreeSpaceGrid& g, const CircleIndex& index, int i, int j,
                               int a, int b) {
  for (int y = std::min(j, b); y <= std::max(j, b); ++y) {
    for (int x = std::min(i, a); x <= std::max(i, a); ++x) {
      if (!g.underFree(g.index(x, y))) return index.segmentFree(g.centre(i, j), g.centre(a, b));
    }
  }
  return true;
}

struct Lattice {
  const FreeSpaceGrid& g;
  const CircleIndex& index;
  const LatticeEdges* pre;         // decided in advance, or null
  std::vector<std::uint8_t> node;  // kUnknown / kFreeNode / kBlockedNode (pre == null)

  bool nodeFree(int i, int j) {
    const std::size_t c = g.index(i, j);
    if (pre != nullptr) return pre->nodeFree(c);
    if (node[c] == kUnknown) node[c] = centreFree(g, index, i, j) ? kFreeNode : kBlockedNode;
    return node[c] == kFreeNode;
  }
  /// Lattice edge (i, j) -> (i + di, j + dj) = move k.
  bool edgeFree(int i, int j, int k) {
    if (pre != nullptr) return (pre->moves(g.index(i, j)) >> k) & 1u;
    const int a = i + kMoves[k][0], b = j + kMoves[k][1];
    return nodeFree(a, b) && segmentBetweenCentresFree(g, index, i, j, a, b);
  }
};

/// A lattice node near p that p sees along an exactly free segment, or -1.
std::int64_t attachCell(Lattice& lat, Vec2 p) {
  const FreeSpaceGrid& g = lat.g;
  int pi, pj;
  g.cellOf(p, pi, pj);
  // Rings of growing radius, nearest centre first within a ring (deterministic order).
  for (int ring = 0; ring <= 3; ++ring) {
    std::int64_t best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int j = pj - ring; j <= pj + ring; ++j) {
      for (int i = pi - ring; i <= pi + ring; ++i) {
        if (std::max(std::abs(i - pi), std::abs(j - pj)) != ring) continue;
        if (i < 0 || j < 0 || i >= g.nx() || j >= g.ny()) continue;
        if (!lat.nodeFree(i, j)) continue;
        const double d = distance(p, g.centre(i, j));
        if (d < best_d && lat.index.segmentFree(p, g.centre(i, j))) {
          best_d = d;
          best = static_cast<std::int64_t>(g.index(i, j));
        }
      }
    }
    if (best >= 0) return best;
  }
  return -1;
}

}  // namespace

LatticeEdges::LatticeEdges(const FreeSpaceGrid& g, const CircleIndex& index)
    : moves_(g.cells(), 0) {
  node_.reset(g.cells());
  const int nx = g.nx(), ny = g.ny();
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (centreFree(g, index, i, j)) node_.set(g.index(i, j));
    }
  }
  // Each undirected edge once: the moves whose target lies after the cell in index order.
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = g.index(i, j);
      if (!node_.test(c)) continue;
      for (int k = 0; k < 16; ++k) {
        const int a = i + kMoves[k][0], b = j + kMoves[k][1];
        if (b < j || (b == j && a < i)) continue;  // decided from the other end
        if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
        const std::size_t t = g.index(a, b);
        if (!node_.test(t) || !segmentBetweenCentresFree(g, index, i, j, a, b)) continue;
        moves_[c] |= static_cast<std::uint16_t>(1u << k);
        moves_[t] |= static_cast<std::uint16_t>(1u << kOpposite[k]);
      }
    }
  }
}

namespace {

/// One cell's state in one search: g, parent and pos count only when the stamp carries the
/// search's generation. All four in one struct, so a neighbour visit touches one cache line
/// (the 1024^2 lattice of scale-200000 spans 24 MB, far more than the caches hold).
/// stamp = generation << 32 | round << 1 | closed, where round is the round of a
/// bidirectional search (LatticeRounds) in which the cell was first reached (0 for one-sided
/// searches and for the origin). The other side of a bidirectional search reads it while this
/// side writes it (relaxed atomic_ref on both ends); nothing else is shared during a round.
struct CellState {
  double g;
  std::uint64_t stamp;
  std::int32_t parent;
  std::uint32_t pos;  // the open cell's slot in the open list
};

std::uint64_t loadStamp(const CellState& s) {
  return std::atomic_ref<const std::uint64_t>(s.stamp).load(std::memory_order_relaxed);
}
void storeStamp(CellState& s, std::uint64_t v) {
  std::atomic_ref<std::uint64_t>(s.stamp).store(v, std::memory_order_relaxed);
}

/// An open-list entry. Ties on f are broken toward the larger g (deeper nodes first), then by
/// cell index: a strict total order on distinct entries, so the pop sequence (and the path)
/// does not depend on the heap's layout.
struct OpenEntry {
  double f, g;
  std::uint32_t c;
  bool operator>(const OpenEntry& o) const {
    if (f != o.f) return f > o.f;
    if (g != o.g) return g < o.g;
    return c > o.c;
  }
};

/// A search's per-cell arrays and open-list storage, reused across searches: logically fresh
/// for every search (generation stamps; no O(cells) reset, no fresh pages per query).
struct SearchScratch {
  std::vector<CellState> cell;
  std::vector<OpenEntry> open;
  std::uint32_t generation = 0;

  /// Sized for `cells` and stamped with a generation never used before on these arrays.
  std::uint64_t begin(std::size_t cells) {
    if (cell.size() < cells) cell.resize(cells, CellState{0.0, 0, 0, 0});
    if (generation == std::numeric_limits<std::uint32_t>::max()) {
      for (CellState& s : cell) s.stamp = 0;
      generation = 0;
    }
    ++generation;
    open.clear();
    return std::uint64_t{generation} << 32;
  }
};

/// Scratch arrays are leased from one process-wide pool: a bidirectional search's sides move
/// between threads from round to round, so the arrays belong to the search, not to a thread.
/// Released arrays of at most kScratchMaxCells cells (1024^2: 24 MB) stay for the next
/// searches while the kept ones hold at most kKeptScratchBytes (two concurrent large-map
/// queries lease 8: both levels' two sides each, 120 MB at 1024 + 512 cells per side; fresh
/// arrays cost a page fault per 4 KiB: the first scale-200000 query of a process spent 59
/// instead of 29 ms in its roadmap); finer
/// grids' arrays are freed after use.
constexpr std::size_t kScratchMaxCells = std::size_t{1} << 20;
constexpr std::size_t kKeptScratchBytes = std::size_t{128} << 20;

std::size_t scratchBytes(const SearchScratch& s) {
  return s.cell.capacity() * sizeof(CellState) + s.open.capacity() * sizeof(OpenEntry);
}

class ScratchPool {
 public:
  static ScratchPool& instance() {
    static ScratchPool pool;
    return pool;
  }
  /// The smallest kept scratch of at least `cells` cells, else the largest kept, else a new one.
  std::unique_ptr<SearchScratch> acquire(std::size_t cells) {
    std::lock_guard lock(mutex_);
    std::size_t pick = kept_.size();
    for (std::size_t k = 0; k < kept_.size(); ++k) {
      const std::size_t have = kept_[k]->cell.size();
      if (pick == kept_.size()) {
        pick = k;
        continue;
      }
      const std::size_t best = kept_[pick]->cell.size();
      const bool fits = have >= cells, best_fits = best >= cells;
      if ((fits && (!best_fits || have < best)) || (!fits && !best_fits && have > best)) pick = k;
    }
    if (pick == kept_.size()) return std::make_unique<SearchScratch>();
    std::unique_ptr<SearchScratch> s = std::move(kept_[pick]);
    kept_.erase(kept_.begin() + static_cast<std::ptrdiff_t>(pick));
    bytes_ -= scratchBytes(*s);
    return s;
  }
  void release(std::unique_ptr<SearchScratch> s) {
    if (s->cell.size() > kScratchMaxCells) return;
    const std::size_t bytes = scratchBytes(*s);
    std::lock_guard lock(mutex_);
    if (bytes_ + bytes > kKeptScratchBytes) return;
    bytes_ += bytes;
    kept_.push_back(std::move(s));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<SearchScratch>> kept_;
  std::size_t bytes_ = 0;  // scratchBytes of the kept ones
};

/// One direction of a lattice A*: f = g + weight * |centre - aim|, moves in kMoves order,
/// no re-opening of closed cells. A binary heap with one entry per open cell (decrease-key
/// through CellState::pos) instead of pushing a duplicate per improvement: the greedy fine
/// search re-opened cells so often that two of three pops were stale (narrow: 17k pops for
/// 6k cells). The order is total, so the cells close in the same sequence either way.
class LatticeFront {
 public:
  LatticeFront(const FreeSpaceGrid& grid, const CircleIndex& index, const LatticeEdges* edges,
               double weight)
      : lat_{grid, index, edges,
             std::vector<std::uint8_t>(edges != nullptr ? 0 : grid.cells(), kUnknown)},
        weight_(weight),
        scratch_(ScratchPool::instance().acquire(grid.cells())) {
    gen_ = scratch_->begin(grid.cells());
    const double cw = grid.cellWidth(), ch = grid.cellHeight();
    for (int k = 0; k < 16; ++k) {
      step_cost_[k] = std::hypot(kMoves[k][0] * cw, kMoves[k][1] * ch);
      offset_[k] = kMoves[k][0] + static_cast<std::int64_t>(kMoves[k][1]) * grid.nx();
    }
  }
  ~LatticeFront() { ScratchPool::instance().release(std::move(scratch_)); }
  LatticeFront(const LatticeFront&) = delete;
  LatticeFront& operator=(const LatticeFront&) = delete;

  Lattice& lattice() { return lat_; }
  /// Opens `origin` (g = 0, round 0) and aims the heuristic at cell `aim`.
  void start(std::size_t origin, std::size_t aim) {
    const int nx = lat_.g.nx();
    aim_ = lat_.g.centre(static_cast<int>(aim % nx), static_cast<int>(aim / nx));
    CellState& s = scratch_->cell[origin];
    storeStamp(s, gen_);
    s.g = 0.0;
    s.parent = -1;
    push({heuristic(static_cast<int>(origin % nx), static_cast<int>(origin / nx)), 0.0,
          static_cast<std::uint32_t>(origin)},
         false);
  }
  /// Cells reached from now on are stamped with this round.
  void setRound(std::uint32_t round) { round_ = std::uint64_t{round} << 1; }

  bool empty() const { return scratch_->open.empty(); }
  /// The least f on the open list (+inf when empty).
  double topF() const {
    return empty() ? std::numeric_limits<double>::infinity() : scratch_->open.front().f;
  }
  /// Whether cell c was reached (opened) by this search in a round before `round`. Safe while
  /// the search is advancing on another thread: the answer depends only on what happened
  /// before `round`.
  bool reachedBefore(std::size_t c, std::uint32_t round) const {
    const std::uint64_t st = loadStamp(scratch_->cell[c]);
    return ours(st) && ((st & 0xffffffffu) >> 1) < round;
  }
  /// g and parent of a reached cell (not while the search advances).
  double g(std::size_t c) const { return scratch_->cell[c].g; }
  std::int32_t parent(std::size_t c) const { return scratch_->cell[c].parent; }

  /// Closes the open cell of least f (the list must not be empty), opens or improves its
  /// neighbours and returns it.
  std::uint32_t closeNext() {
    std::vector<CellState>& cell = scratch_->cell;
    const std::uint32_t c = pop();
    CellState& cs = cell[c];
    storeStamp(cs, loadStamp(cs) | 1u);
    const FreeSpaceGrid& grid = lat_.g;
    const int nx = grid.nx(), ny = grid.ny();
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    const double gc = cs.g;
    // Reaching m: its state becomes this search's open m with g ng and parent c.
    auto relax = [&](std::size_t m, int k, bool open) {
      const double ng = gc + step_cost_[k];
      CellState& ms = cell[m];
      if (open && !(ng < ms.g)) return;
      if (!open) storeStamp(ms, gen_ | round_);
      ms.g = ng;
      ms.parent = static_cast<std::int32_t>(c);
      push({ng + weight_ * heuristic(i + kMoves[k][0], j + kMoves[k][1]), ng,
            static_cast<std::uint32_t>(m)},
           open);
    };
    if (lat_.pre != nullptr) {
      // The lattice decided in advance: its mask holds exactly the free moves to free nodes
      // inside the grid, so neither bounds nor geometry are looked at.
      for (unsigned mv = lat_.pre->moves(c); mv != 0; mv &= mv - 1) {
        const int k = std::countr_zero(mv);
        const std::size_t m = static_cast<std::size_t>(static_cast<std::int64_t>(c) + offset_[k]);
        const std::uint64_t st = loadStamp(cell[m]);
        const bool mine = ours(st);
        if (mine && (st & 1u)) continue;  // closed
        relax(m, k, mine);
      }
      return c;
    }
    for (int k = 0; k < 16; ++k) {
      const int a = i + kMoves[k][0], b = j + kMoves[k][1];
      if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
      const std::size_t m = grid.index(a, b);
      const std::uint64_t st = loadStamp(cell[m]);
      const bool mine = ours(st);
      if (mine && (st & 1u)) continue;
      if (mine && !(gc + step_cost_[k] < cell[m].g)) continue;
      if (!lat_.edgeFree(i, j, k)) continue;
      relax(m, k, mine);
    }
    return c;
  }

 private:
  // sqrt of the squared distance: std::hypot (distance()) costs several times more and its
  // overflow care is not needed inside the unit-scale grid.
  /// Whether a stamp is this search's (gen_'s low half is zero).
  bool ours(std::uint64_t st) const { return (st ^ gen_) <= 0xffffffffu; }
  double heuristic(int i, int j) const {
    const Vec2 d = lat_.g.centre(i, j) - aim_;
    return std::sqrt(d.x * d.x + d.y * d.y);
  }
  void place(std::size_t i, const OpenEntry& e) {
    scratch_->open[i] = e;
    scratch_->cell[e.c].pos = static_cast<std::uint32_t>(i);
  }
  void siftDown(std::size_t i, const OpenEntry& e) {
    std::vector<OpenEntry>& open = scratch_->open;
    const std::size_t size = open.size();
    for (;;) {
      const std::size_t l = 2 * i + 1;
      if (l >= size) break;
      const std::size_t best = l + 1 < size && open[l] > open[l + 1] ? l + 1 : l;
      if (!(e > open[best])) break;
      place(i, open[best]);
      i = best;
    }
    place(i, e);
  }
  void siftUp(std::size_t i, const OpenEntry& e) {
    std::vector<OpenEntry>& open = scratch_->open;
    while (i > 0) {
      const std::size_t up = (i - 1) / 2;
      if (!(open[up] > e)) break;
      place(i, open[up]);
      i = up;
    }
    place(i, e);
  }
  // `queued`: the cell is open (has an entry), which e replaces (lower g).
  void push(const OpenEntry& e, bool queued) {
    std::vector<OpenEntry>& open = scratch_->open;
    if (!queued) {
      open.push_back(e);
      siftUp(open.size() - 1, e);
      return;
    }
    const std::size_t i = scratch_->cell[e.c].pos;
    if (i > 0 && open[(i - 1) / 2] > e) {
      siftUp(i, e);
    } else {
      siftDown(i, e);
    }
  }
  std::uint32_t pop() {
    std::vector<OpenEntry>& open = scratch_->open;
    const std::uint32_t top = open.front().c;
    const OpenEntry last = open.back();
    open.pop_back();
    if (!open.empty()) siftDown(0, last);
    return top;
  }

  Lattice lat_;
  const double weight_;
  std::unique_ptr<SearchScratch> scratch_;
  std::uint64_t gen_ = 0;    // generation << 32
  std::uint64_t round_ = 0;  // round << 1
  Vec2 aim_{};
  double step_cost_[16];
  std::int64_t offset_[16];
};

/// The polyline start -> cell centres -> goal (consecutive duplicates dropped).
Polyline throughCells(const FreeSpaceGrid& grid, Vec2 start, const std::vector<std::size_t>& cells,
                      Vec2 goal) {
  const int nx = grid.nx();
  Polyline path;
  path.reserve(cells.size() + 2);
  path.push_back(start);
  for (const std::size_t c : cells) {
    const Vec2 p = grid.centre(static_cast<int>(c % nx), static_cast<int>(c / nx));
    if (!(p == path.back())) path.push_back(p);
  }
  if (!(goal == path.back())) path.push_back(goal);
  return path;
}

/// The cells of `front`'s parent chain from its origin to c.
std::vector<std::size_t> chainTo(const LatticeFront& front, std::size_t c) {
  std::vector<std::size_t> cells;
  for (std::int64_t k = static_cast<std::int64_t>(c); k >= 0; k = front.parent(k)) {
    cells.push_back(static_cast<std::size_t>(k));
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

}  // namespace

std::optional<Polyline> roadmapPath(const FreeSpaceGrid& grid, const CircleIndex& index, Vec2 start,
                                    Vec2 goal, const StopCondition& stop, StatusCode& stop_code,
                                    const LatticeEdges* edges, double heuristic_weight,
                                    ReachMemo memo) {
  stop_code = StatusCode::Ok;
  LatticeFront front(grid, index, edges, heuristic_weight);
  const std::int64_t s = attachCell(front.lattice(), start);
  const std::int64_t t = attachCell(front.lattice(), goal);
  if (s < 0 || t < 0) return std::nullopt;
  if (memo.cache != nullptr &&
      memo.cache->knownApart(memo.cells_per_side, static_cast<std::size_t>(s),
                             static_cast<std::size_t>(t))) {
    return std::nullopt;  // an exhausted search from s or t already showed it
  }
  std::vector<std::uint32_t> closed_cells;  // with a memo: the component, should it exhaust
  front.start(static_cast<std::size_t>(s), static_cast<std::size_t>(t));
  std::size_t pops = 0;
  while (!front.empty()) {
    const std::uint32_t c = front.closeNext();
    if (memo.cache != nullptr) closed_cells.push_back(c);
    if (static_cast<std::int64_t>(c) == t) {
      return throughCells(grid, start, chainTo(front, c), goal);
    }
    if ((++pops & 1023u) == 0) {
      stop_code = stop.check();
      if (stop_code != StatusCode::Ok) return std::nullopt;
    }
  }
  // Exhausted (not stopped): closed_cells is s's whole lattice component.
  if (memo.cache != nullptr) memo.cache->recordReach(memo.cells_per_side, closed_cells);
  return std::nullopt;
}

struct LatticeRounds::Impl {
  Impl(const FreeSpaceGrid& g, const CircleIndex& index, const LatticeEdges* edges, double w)
      : grid(g), weight(w), side{{{g, index, edges, w}, {}}, {{g, index, edges, w}, {}}} {}

  struct Side {
    LatticeFront front;
    std::vector<std::uint32_t> meets;  // cells closed this round that the other side reached
  };
  const FreeSpaceGrid& grid;
  const double weight;
  Side side[2];
  Vec2 ends[2]{};
  std::uint32_t round = 1;
  double best = std::numeric_limits<double>::infinity();  // mu: the best meeting's length
  std::int64_t best_cell = -1;
  bool finished = false;
  std::optional<Polyline> path;
  StatusCode stop_code = StatusCode::Ok;
};

LatticeRounds::LatticeRounds(const FreeSpaceGrid& grid, const CircleIndex& index, Vec2 start,
                             Vec2 goal, const LatticeEdges* edges, double heuristic_weight)
    : impl_(std::make_unique<Impl>(grid, index, edges, heuristic_weight)) {
  Impl& m = *impl_;
  m.ends[0] = start;
  m.ends[1] = goal;
  const std::int64_t s = attachCell(m.side[0].front.lattice(), start);
  const std::int64_t t = attachCell(m.side[1].front.lattice(), goal);
  if (s < 0 || t < 0) {
    m.finished = true;
    return;
  }
  m.side[0].front.start(static_cast<std::size_t>(s), static_cast<std::size_t>(t));
  m.side[1].front.start(static_cast<std::size_t>(t), static_cast<std::size_t>(s));
}

LatticeRounds::~LatticeRounds() = default;

bool LatticeRounds::finished() const {
  return impl_->finished;
}

void LatticeRounds::advance(int which, std::size_t pops) {
  Impl& m = *impl_;
  if (m.finished) return;
  Impl::Side& me = m.side[which];
  const LatticeFront& other = m.side[1 - which].front;
  me.front.setRound(m.round);
  me.meets.clear();
  // Once the least f here reaches the best meeting so far, settle() stops the search (below):
  // closing more cannot change its answer.
  for (std::size_t k = 0; k < pops && !me.front.empty() && m.weight * me.front.topF() < m.best;
       ++k) {
    const std::uint32_t c = me.front.closeNext();
    if (other.reachedBefore(c, m.round)) me.meets.push_back(c);
  }
}

void LatticeRounds::settle(const StopCondition& stop) {
  Impl& m = *impl_;
  if (m.finished) return;
  // Every meeting of this round: a cell one side closed that the other had reached before the
  // round (its g and parent chain are a path to the other end). Both states are at rest now.
  for (const Impl::Side& sd : m.side) {
    for (const std::uint32_t c : sd.meets) {
      const double len = m.side[0].front.g(c) + m.side[1].front.g(c);
      if (len < m.best || (len == m.best && static_cast<std::int64_t>(c) < m.best_cell)) {
        m.best = len;
        m.best_cell = c;
      }
    }
  }
  ++m.round;
  const bool exhausted = m.side[0].front.empty() || m.side[1].front.empty();
  // Any lattice path shorter than mu would still have a cell open on each side with (for
  // weight 1) f below mu. The rule stops once w times a side's least open f reaches mu: that
  // f is within w of the lattice optimum, so mu is within w^2 of it (header); an exhausted
  // side has nothing open.
  if (m.best_cell >= 0 && (exhausted || !(m.weight * m.side[0].front.topF() < m.best) ||
                           !(m.weight * m.side[1].front.topF() < m.best))) {
    std::vector<std::size_t> cells = chainTo(m.side[0].front, m.best_cell);
    const std::vector<std::size_t> back = chainTo(m.side[1].front, m.best_cell);
    cells.insert(cells.end(), back.rbegin() + 1, back.rend());
    m.path = throughCells(m.grid, m.ends[0], cells, m.ends[1]);
    m.finished = true;
    return;
  }
  if (exhausted) {
    // One side closed its whole component without meeting the other's origin (reached in
    // round 0): no lattice path.
    m.finished = true;
    return;
  }
  m.stop_code = stop.check();
  if (m.stop_code != StatusCode::Ok) m.finished = true;
}

const std::optional<Polyline>& LatticeRounds::path() const {
  return impl_->path;
}

StatusCode LatticeRounds::stopCode() const {
  return impl_->stop_code;
}

bool sameWinding(const Polyline& p, const Polyline& q, const std::vector<Circle>& circles) {
  Polyline loop(p.begin(), p.end());
  loop.insert(loop.end(), q.rbegin(), q.rend());
  double x0 = loop.front().x, x1 = x0, y0 = loop.front().y, y1 = y0;
  for (const Vec2& v : loop) {
    x0 = std::min(x0, v.x);
    x1 = std::max(x1, v.x);
    y0 = std::min(y0, v.y);
    y1 = std::max(y1, v.y);
  }
  for (const Circle& c : circles) {
    const Vec2 o{c.x, c.y};
    if (o.x < x0 || o.x > x1 || o.y < y0 || o.y > y1) continue;
    int winding = 0;
    for (std::size_t k = 0; k + 1 < loop.size(); ++k) {
      const Vec2 u = loop[k], v = loop[k + 1];
      const double side = (v.x - u.x) * (o.y - u.y) - (o.x - u.x) * (v.y - u.y);
      if (u.y <= o.y && v.y > o.y && side > 0.0) ++winding;
      if (v.y <= o.y && u.y > o.y && side < 0.0) --winding;
    }
    if (winding != 0) return false;
  }
  return true;
}

}  // namespace hppm::common::detail
