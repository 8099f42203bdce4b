#pragma once
/// @file strategy_grid.hpp
/// Free-space grids for the robust strategy (private).
///
/// One uniform grid over the shrunk bounds holds two bitsets:
/// - `over`  : a cell is blocked only when it lies entirely inside one grown circle (all four
///             corners inside the same closed disk; a disk is convex). Every free point lies in
///             an unblocked cell, so the unblocked cells OVER-approximate free space. If a
///             4-connected flood fill from the start cell cannot reach the goal cell, start and
///             goal are provably in different free components (no_path).
/// - `under` : a cell is free only when no grown circle (+ clearance) touches it. Free cells
///             UNDER-approximate free space; a polyline through centres of 4-adjacent free
///             cells (diagonal moves only when both side cells are free) is an exactly free
///             path: the roadmap.
/// Rasterisation works row by row with word-wide bit ranges; no per-cell allocation.

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/status.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/tuning.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

/// A plain bitset over the grid cells.
class CellBits {
 public:
  void reset(std::size_t n) { words_.assign((n + 63) / 64, 0); }
  bool test(std::size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1u; }
  void set(std::size_t i) { words_[i >> 6] |= std::uint64_t{1} << (i & 63); }
  /// Sets bits [first, last] (inclusive).
  void setRange(std::size_t first, std::size_t last);
  std::size_t heapBytes() const { return words_.capacity() * sizeof(std::uint64_t); }

 private:
  std::vector<std::uint64_t> words_;
};

class FreeSpaceGrid {
 public:
  /// Rasterises `space` at about `cells_per_side` cells along the longer side.
  FreeSpaceGrid(const ConfigSpace& space, int cells_per_side, double clearance);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::size_t cells() const { return static_cast<std::size_t>(nx_) * ny_; }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  double cellWidth() const { return cw_; }
  double cellHeight() const { return ch_; }
  /// The cell containing p (clamped into the grid).
  void cellOf(Vec2 p, int& i, int& j) const;
  Vec2 centre(int i, int j) const {
    return {origin_.x + (i + 0.5) * cw_, origin_.y + (j + 0.5) * ch_};
  }
  Bounds cellBounds(int i, int j) const {
    return {{origin_.x + i * cw_, origin_.y + j * ch_},
            {origin_.x + (i + 1) * cw_, origin_.y + (j + 1) * ch_}};
  }
  bool overBlocked(std::size_t c) const { return over_.test(c); }
  bool underFree(std::size_t c) const { return !under_.test(c); }
  std::size_t heapBytes() const { return over_.heapBytes() + under_.heapBytes(); }

 private:
  Vec2 origin_;
  double cw_ = 1.0, ch_ = 1.0;
  int nx_ = 1, ny_ = 1;
  CellBits over_;   // set = entirely inside one grown circle
  CellBits under_;  // set = touched by a grown circle (+ clearance)
};

/// The 4-connected components of the over-approximation's unblocked cells, labelled once per
/// map and resolution (RoadmapCache::components), so that the flood fill's no_path proof costs
/// one comparison per query: two free points whose cells carry different labels lie in
/// different free components (exactly what a flood fill from one of them would prove).
class OverComponents {
 public:
  explicit OverComponents(const FreeSpaceGrid& grid);
  /// Label of cell c: 0 for an over-blocked cell, 1, 2, ... for the components (numbered in
  /// the order of their lowest cell index).
  std::uint32_t label(std::size_t c) const { return label_[c]; }
  /// Cells of component `label` (>= 1).
  std::size_t size(std::uint32_t label) const { return size_[label]; }
  std::size_t count() const { return size_.size() - 1; }
  std::size_t heapBytes() const {
    return label_.capacity() * sizeof(std::uint32_t) + size_.capacity() * sizeof(std::uint32_t);
  }

 private:
  std::vector<std::uint32_t> label_;
  std::vector<std::uint32_t> size_;  // size_[0] unused
};

/// The lattice of the roadmap search (roadmapPath) decided once per map and resolution: which
/// cell centres are exactly free points and which of the 16 moves from each are exactly free
/// edges (the box of cells the edge spans entirely free in the under-approximation, or else
/// the exact segment test with the strategies' clearance). Each undirected edge is decided
/// once, from its lower-indexed cell's canonical move. With it the search does no geometry.
class LatticeEdges {
 public:
  LatticeEdges(const FreeSpaceGrid& grid, const CircleIndex& index);
  bool nodeFree(std::size_t c) const { return node_.test(c); }
  /// Bit k: move kMoves[k] from cell c is a free edge to a free node (c itself free).
  std::uint16_t moves(std::size_t c) const { return moves_[c]; }
  std::size_t heapBytes() const {
    return node_.heapBytes() + moves_.capacity() * sizeof(std::uint16_t);
  }

 private:
  CellBits node_;
  std::vector<std::uint16_t> moves_;
};

/// The robust strategy's per-map cache, owned by the prepared map (PreparedMapData::roadmaps):
/// the free-space grids (strategies' clearance) per resolution and the base roadmap
/// resolution, each built on first use (std::call_once) and then shared by every query of
/// the map. Thread-safe.
class RoadmapCache {
 public:
  /// Over `space`, which must outlive the cache (the prepared map's own).
  RoadmapCache(const ConfigSpace& space, double clearance);
  RoadmapCache(const RoadmapCache&) = delete;
  RoadmapCache& operator=(const RoadmapCache&) = delete;

  /// The free-space grid at `cells_per_side`: powers of two up to 2^15 are built once and
  /// cached, other resolutions are built on every call.
  std::shared_ptr<const FreeSpaceGrid> grid(int cells_per_side) const;
  /// The components of grid(cells_per_side) (a power of two up to 2^15; labelled once).
  std::shared_ptr<const OverComponents> components(int cells_per_side) const;
  /// Builds now what every query of the map uses (PreparedMap::build calls it, so its cost
  /// is the map's, not the first query's): the grids of the first roadmap search and the
  /// components of the resolutions the no_path proof runs at before any search.
  /// The lattices of those grids are decided with `index` (the strategies' view of the map).
  void warm(const CircleIndex& index) const;
  /// The lattice decided by warm() at `cells_per_side`, or null (roadmapPath then decides
  /// nodes and edges as it goes).
  const LatticeEdges* edges(int cells_per_side) const;
  /// Heap held by the cached grids and components (bytes), including the reach memo.
  std::size_t heapBytes() const;
  /// Lattice reachability learnt from exhausted searches at `cells_per_side` (roadmapPath
  /// with a ReachMemo): true when lattice node s lies in a recorded set (every node an
  /// exhausted search reached from some node) and t does not, so a search from s cannot reach
  /// t. The lattice is query-independent, so this is exactly what that search would answer.
  bool knownApart(int cells_per_side, std::size_t s, std::size_t t) const;
  /// Records `cells`, every node an exhausted search closed, at `cells_per_side` (recorded
  /// sets stay disjoint; one meeting a recorded set is dropped); grids above
  /// kReachMemoMaxCells cells keep none, and a resolution stops recording after
  /// kReachMemoMaxSets sets (16-bit labels: the memo of a resolution is two bytes per cell).
  void recordReach(int cells_per_side, const std::vector<std::uint32_t>& cells) const;
  static constexpr std::size_t kReachMemoMaxCells = std::size_t{1} << 20;
  static constexpr std::uint32_t kReachMemoMaxSets = 65535;
  /// Upper bound (bytes) on the heap this cache can still allocate: the grids of every
  /// power-of-two resolution up to 2 kMaxRoadmapCells not built yet (two bits per cell plus
  /// their headers) and a full reach memo (two bytes per cell) at every resolution up to
  /// kReachMemoMaxCells cells, minus what it already holds. Queries never make the cache grow
  /// beyond heapBytes() + lazyBytesBound() as measured after warm(): a fixed cap that a map
  /// registry can count when the map is uploaded (issue 9).
  std::size_t lazyBytesBound() const;
  /// The base roadmap resolution (cells per side): a power of two from kMinRoadmapCells up to
  /// kMaxRoadmapCells resolving the median grown radius (or, on sparse maps, the mean
  /// spacing) with about kCellsPerMedianRadius cells.
  int baseResolution() const;

 private:
  struct Slot {
    std::once_flag once;
    std::shared_ptr<const FreeSpaceGrid> grid;
    std::once_flag components_once;
    std::shared_ptr<const OverComponents> components;
    std::unique_ptr<const LatticeEdges> edges;  // set by warm() only, before any query
    std::shared_mutex reach_mutex;              // guards reach / reach_count
    std::vector<std::uint16_t> reach;           // lattice component id per cell, 0 unknown
    std::uint32_t reach_count = 0;
  };
  const ConfigSpace& space_;
  const double clearance_;
  mutable std::array<Slot, 16> slots_;  // slot k: 2^k cells per side
  mutable std::once_flag base_once_;
  mutable int base_ = 0;
};

/// Outcome of the over-approximation connectivity test.
struct SeparationProof {
  bool separated = false;
  std::string reason;  ///< names the circles closing the chain and the sides it closes against
};

/// Flood fill on the over-approximation. `separated` is true only when provable.
SeparationProof proveSeparated(const FreeSpaceGrid& grid, const ConfigSpace& space,
                               const CircleIndex& index, Vec2 start, Vec2 goal);
/// The same proof from the grid's precomputed components (`comps` of `grid`): one label
/// comparison, plus a scan of the labels to describe the separating chain when separated.
/// Same answer and message as the flood fill.
SeparationProof proveSeparated(const FreeSpaceGrid& grid, const OverComponents& comps,
                               const ConfigSpace& space, const CircleIndex& index, Vec2 start,
                               Vec2 goal);

/// A* on the under-approximation (8-connected, no corner cutting). The result runs from
/// exactly `start` to exactly `goal` through cell centres; every segment is exactly free
/// (checked with `index` where it leaves the cell graph). nullopt when no roadmap path exists
/// at this resolution; Timeout/Cancelled are reported through `stop_code`.
/// `edges`: the grid's lattice decided in advance (RoadmapCache::edges) or null; the same
/// answer either way up to which of an edge's two directions was tested.
/// `memo`: a search that exhausts its component records it there, and a query whose end nodes
/// the memo already knows apart returns nullopt without searching (the same answer).
/// Where roadmapPath learns and looks up lattice reachability (RoadmapCache::knownApart):
/// the map's cache and the resolution of `grid` (its cells_per_side), or none.
struct ReachMemo {
  const RoadmapCache* cache = nullptr;
  int cells_per_side = 0;
};

std::optional<Polyline> roadmapPath(const FreeSpaceGrid& grid, const CircleIndex& index, Vec2 start,
                                    Vec2 goal, const StopCondition& stop, StatusCode& stop_code,
                                    const LatticeEdges* edges = nullptr,
                                    double heuristic_weight = tuning::kLatticeHeuristicWeight,
                                    ReachMemo memo = {});

/// The lattice A* of roadmapPath run from both ends at once, in rounds, so that two threads
/// share one search (issue 9: the base level's one-sided search ran alone on one thread while
/// the other finished the coarser level in half the time, which capped 2 threads at 1.5x).
/// A round is advance(0) (the side from start) and advance(1) (the side from goal), which may
/// run at the same time on different threads (each writes only its own side; the only
/// cross-side read is whether a cell was reached in an earlier round), then settle() on one
/// thread. Each side closes cells in A* order towards the other end (heuristic weight as
/// roadmapPath's); a cell one side closes that the other reached in an earlier round is a
/// meeting, mu its g on both sides. settle() stops at the best meeting once one side's least
/// open f is no less than mu (weight 1: no shorter lattice path can remain; weight w: within
/// w of the lattice optimum, as the one-sided search), or with no path when a side exhausts
/// its component. What a round does depends only on the state after the previous one, so
/// the answer is the same on one thread or two, in any order. Same contract otherwise as
/// roadmapPath without a memo.
class LatticeRounds {
 public:
  LatticeRounds(const FreeSpaceGrid& grid, const CircleIndex& index, Vec2 start, Vec2 goal,
                const LatticeEdges* edges, double heuristic_weight);
  ~LatticeRounds();
  LatticeRounds(const LatticeRounds&) = delete;
  LatticeRounds& operator=(const LatticeRounds&) = delete;

  /// Whether the answer is in (path(), stopCode()); then advance() and settle() do nothing.
  bool finished() const;
  /// One round of side `side` (0: from start, 1: from goal): closes up to `pops` cells.
  void advance(int side, std::size_t pops);
  /// After both sides' advance() of a round: records the round's meetings, decides whether
  /// the search is finished and checks `stop` (Timeout/Cancelled end it, in stopCode()).
  void settle(const StopCondition& stop);
  /// Once finished: the path (as roadmapPath's), or nullopt for no lattice path or a stop.
  const std::optional<Polyline>& path() const;
  StatusCode stopCode() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Whether the closed loop p (A -> B) followed by q reversed (B -> A) has winding number 0
/// around every circle centre, i.e. p and q pass every circle on the same side. For the
/// shortcut roadmap corridors the robust strategy compares this is their homotopy class
/// (winding numbers see the class up to commutators, which two such corridors do not form).
/// p and q must share their end points. Centres outside the loop's bounding box are skipped.
bool sameWinding(const Polyline& p, const Polyline& q, const std::vector<Circle>& circles);

}  // namespace hppm::common::detail
