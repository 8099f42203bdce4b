#include "strategies/strategy_shorten.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace hppm::common::detail {

Polyline shortcutPath(const Polyline& path, const CircleIndex& index,
                      std::vector<std::size_t>* kept) {
  if (kept != nullptr) kept->assign(1, 0);
  if (path.size() <= 2) {
    if (kept != nullptr) kept->resize(path.size(), 1);
    return path;
  }
  const std::size_t n = path.size();
  Polyline out;
  out.reserve(n);
  out.push_back(path.front());
  std::size_t i = 0;
  while (i + 1 < n) {
    // The farthest vertex path[i] sees, found by galloping: probes i + 2, i + 3, i + 5,
    // i + 9, ... (the gap doubling) while they are visible, then bisects between the last
    // visible probe and the first hidden one. O(log jump) exact checks per kept vertex
    // instead of one per skipped vertex: an HPPM curve of a few hundred points along a
    // straight corridor cost a quadratic number of checks (issue 9: 16 % of a paper-200
    // query). Visibility along a polyline is not monotone, so this may keep a vertex an
    // exhaustive scan would skip; the relaxation passes of shortenPath take it out.
    std::size_t seen = i + 1, hidden = n;  // path[seen] visible (an edge); hidden: not
    for (std::size_t gap = 1; seen + 1 < n; gap *= 2) {
      const std::size_t k = std::min(i + 1 + gap, n - 1);
      if (!index.segmentFree(path[i], path[k])) {
        hidden = k;
        break;
      }
      seen = k;
    }
    while (hidden < n && hidden - seen > 1) {
      const std::size_t mid = seen + (hidden - seen) / 2;
      if (index.segmentFree(path[i], path[mid])) {
        seen = mid;
      } else {
        hidden = mid;
      }
    }
    out.push_back(path[seen]);
    if (kept != nullptr) kept->push_back(seen);
    i = seen;
  }
  return out;
}

namespace {

/// Slides p[k] toward the foot of its perpendicular on the chord p[k-1]p[k+1], as far as both
/// adjacent segments stay free (bisection). @return true when it moved.
bool relaxVertex(Polyline& p, std::size_t k, const CircleIndex& index) {
  const Vec2 a = p[k - 1], b = p[k + 1], v = p[k];
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  double s = len2 > 0.0 ? dot(v - a, d) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec2 m = a + s * d;
  const Vec2 move = m - v;
  if (norm(move) < 1e-12 * (1.0 + norm(d))) return false;
  auto ok = [&](double t) {
    const Vec2 q = v + t * move;
    return index.segmentFree(a, q) && index.segmentFree(q, b);
  };
  // 8 halvings: the vertex stops within 1/256 of its move from the farthest free position
  // (12 cost 4-6 % more instructions per query for lengths equal to 3-4 digits; issue 9).
  constexpr int kHalvings = 8;
  // A vertex already resting on its obstacles cannot move even 1/256 of the way; on the large
  // maps that is half of all calls, and the bisection would spend 8 probes to find it out.
  if (!ok(std::ldexp(1.0, -kHalvings))) return false;
  double lo = 0.0, hi = 1.0;
  if (ok(1.0)) {
    lo = 1.0;
  } else {
    for (int it = 0; it < kHalvings; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (ok(mid))
        lo = mid;
      else
        hi = mid;
    }
  }
  if (lo <= 0.0) return false;
  p[k] = v + lo * move;
  return true;
}

/// The relaxation passes of shortenPath on the shortcut path `p`, starting from the vertices
/// `active` marks (a vertex that moves or loses a neighbour activates its neighbours).
Polyline relaxPasses(Polyline p, std::vector<char> active, const CircleIndex& index,
                     const StopCondition& stop, int max_passes, double rel_tol) {
  double length = polylineLength(p);
  for (int pass = 0; pass < max_passes; ++pass) {
    if (stop.check() != StatusCode::Ok) break;
    // Drop vertices whose neighbours see each other, then relax the rest.
    bool removed = false;
    {
      Polyline q;
      std::vector<char> qa;
      q.reserve(p.size());
      q.push_back(p.front());
      qa.push_back(0);
      for (std::size_t k = 1; k + 1 < p.size(); ++k) {
        if (active[k] && index.segmentFree(q.back(), p[k + 1])) {
          removed = true;
          if (qa.size() > 1) qa.back() = 1;  // its neighbours may move now
          continue;
        }
        q.push_back(p[k]);
        qa.push_back(static_cast<char>(active[k] || removed));
        removed = false;
      }
      q.push_back(p.back());
      qa.push_back(0);
      p.swap(q);
      active.swap(qa);
    }
    std::vector<char> next(p.size(), 0);
    bool any = false;
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      if (!active[k]) continue;
      if (relaxVertex(p, k, index)) {
        any = true;
        next[k - 1] = next[k] = next[k + 1] = 1;
      }
    }
    next.front() = next.back() = 0;
    active.swap(next);
    const double now = polylineLength(p);
    const bool small_gain = length - now < rel_tol * now;
    length = now;
    if (!any || small_gain) break;
  }
  return shortcutPath(p, index);
}

}  // namespace

Polyline shortenPath(const Polyline& path, const CircleIndex& index, const StopCondition& stop,
                     int max_passes, double rel_tol) {
  Polyline p = shortcutPath(path, index);
  if (p.size() <= 2) return p;
  std::vector<char> active(p.size(), 1);
  return relaxPasses(std::move(p), std::move(active), index, stop, max_passes, rel_tol);
}

namespace {

/// shortenJoints on one thread.
Polyline relaxFromJoints(const Polyline& path, std::span<const std::size_t> joints,
                         const CircleIndex& index, const StopCondition& stop,
                         int max_passes = kShortenMaxPasses) {
  std::vector<std::size_t> kept;
  Polyline p = shortcutPath(path, index, &kept);
  if (p.size() <= 2) return p;
  // Active: the kept joints, and both ends of every shortcut (their neighbour changed).
  std::vector<char> active(p.size(), 0);
  std::size_t j = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    while (j < joints.size() && joints[j] < kept[k]) ++j;
    if (j < joints.size() && joints[j] == kept[k]) active[k] = 1;
    if (k > 0 && kept[k] - kept[k - 1] > 1) active[k - 1] = active[k] = 1;
  }
  active.front() = active.back() = 0;
  return relaxPasses(std::move(p), std::move(active), index, stop, max_passes, kShortenRelTol);
}

}  // namespace

Polyline shortenJoints(const Polyline& path, std::span<const std::size_t> joints,
                       const CircleIndex& index, const StopCondition& stop,
                       TaskExecutor& executor) {
  // Windows from the middle of one piece to the middle of the next (the first from the start,
  // the last to the end), each around one joint; their ends stay fixed, so they are
  // independent and run as one batch. Then the pass over the whole path from the window ends.
  if (joints.size() < 3) return relaxFromJoints(path, joints, index, stop);
  std::vector<std::size_t> cuts{0};
  for (std::size_t j = 1; j + 2 < joints.size(); ++j) {
    cuts.push_back(joints[j] + (joints[j + 1] - joints[j]) / 2);
  }
  cuts.push_back(path.size() - 1);
  const std::size_t windows = cuts.size() - 1;
  std::vector<Polyline> out(windows);
  std::vector<char> failed(windows, 0);
  std::vector<std::function<void()>> tasks;
  tasks.reserve(windows);
  for (std::size_t w = 0; w < windows; ++w) {
    tasks.emplace_back([&, w]() noexcept {
      try {
        const std::size_t lo = cuts[w], hi = cuts[w + 1];
        const Polyline window(path.begin() + static_cast<std::ptrdiff_t>(lo),
                              path.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
        std::vector<std::size_t> local;
        for (const std::size_t j : joints) {
          if (j > lo && j < hi) local.push_back(j - lo);
        }
        out[w] = relaxFromJoints(window, local, index, stop);
      } catch (...) {  // std::bad_alloc: tasks must not throw
        failed[w] = 1;
      }
    });
  }
  executor.runAll(tasks);
  // A window that could not allocate: the whole path on this thread instead (what throws here
  // reaches plan(), which reports Internal).
  if (std::find(failed.begin(), failed.end(), 1) != failed.end()) {
    return relaxFromJoints(path, joints, index, stop);
  }
  Polyline joined{path.front()};
  std::vector<std::size_t> seams{0};
  for (const Polyline& w : out) {
    joined.insert(joined.end(), w.begin() + 1, w.end());
    seams.push_back(joined.size() - 1);
  }
  // One pass: the seams are interior vertices of relaxed pieces whose neighbours the windows
  // moved a little. Relaxing to convergence instead (scale-20000, 25 queries, callgrind): 40 %
  // more of this serial work, for len/opt p95 1.0174 -> 1.0172.
  return relaxFromJoints(joined, seams, index, stop, 1);
}

}  // namespace hppm::common::detail
