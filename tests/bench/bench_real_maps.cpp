// bench_real_maps: occupancy grids end to end on the shared real maps, side by side with a
// grid planner reference at the same robot radius, in one run on one machine.
//
// Per map (tests/data/maps/real/, or the list in HPPM_BENCH_REAL_MAPS):
//   BM_Convert/<map>  coverGrid() alone (the conversion), then GridMap::build (conversion +
//                     circle preparation + grid components). Counters: circles, blocked cells,
//                     circles / blocked, largest intrusion (map units and cells), ms.
//   BM_Plan/<map>     every query once through planOnGrid() (hppm, robust strategy, one core:
//                     InlineExecutor) and once through the reference (grid_reference.hpp: A* on
//                     the inflated grid + any-angle shortening). Queries: HPPM_BENCH_REAL_QUERIES
//                     (default 100) sampled uniformly in the grid's free space at the robot
//                     radius (seeded), plus as many MovingAI scenario queries (cell centres)
//                     for the MovingAI maps. Times are thread CPU time of the planning call
//                     (the machine is shared; wall time is reported too).
//   BM_ConvertSynthetic/<side>  a synthetic side x side grid (rooms with doors, blocks,
//                     an unknown corner, speckle), HPPM_BENCH_SYNTHETIC_SIDE (default 4096).
// At the end: a Markdown table with machine information and the load average.
// "Grid-solvable" = the reference finds a path. success = hppm ok / grid-solvable; length
// ratio = hppm length / reference length over the queries both solve.
// Robot radius: 0.2 m for the 0.05 m/px ROS maps; 0.25 cells for the MovingAI maps (a robot
// half a cell wide: it passes every 1-cell corridor of the octile benchmarks).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_clock.hpp"
#include "grid_reference.hpp"
#include "hppm/common/grid_cover.hpp"
#include "hppm/common/grid_import.hpp"
#include "hppm/common/grid_map.hpp"
#include "hppm/common/task_executor.hpp"

namespace {

using namespace hppm::common;
using hppm::bench::GridReference;

struct MapSpec {
  std::string file;
  double robot_radius = 0.0;
  std::string scenario;  // MovingAI .scen, or empty
  std::string label;
};

struct Row {
  MapSpec spec;
  std::uint32_t width = 0, height = 0;
  double resolution = 1.0;
  GridCoverStats cover;
  double convert_ms = 0.0;  // coverGrid CPU
  double build_ms = 0.0;    // GridMap::build CPU
  int queries = 0, solvable = 0, solved = 0, no_path_ok = 0, no_path_wrong = 0, failed = 0,
      invalid = 0;
  double load_ms = 0.0;  // loadGridFile CPU (import: YAML + image, or .map)
  int bent = 0;          // solvable queries whose start-goal segment is not grid-free
  std::vector<double> hppm_cpu_ms, hppm_wall_ms, ref_cpu_ms, short_cpu_ms, ratios, bent_ratios,
      old_bent_ratios, scen_ratios;
  std::map<std::string, int> failures;
  struct Worst {
    double ratio = 0.0, hppm = 0.0, ref = 0.0;
    Vec2 start, goal;
  };
  std::vector<Worst> worst;  // the longest paths relative to the reference
};

std::map<std::string, Row>& rows() {
  static std::map<std::string, Row> r;
  return r;
}

double envDouble(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  return std::atof(v);
}

double med(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

std::vector<MapSpec> mapList() {
  std::vector<MapSpec> out;
  // HPPM_BENCH_REAL_MAPS="file=radius[=scenario],file=radius,...": other maps, same bench.
  if (const char* env = std::getenv("HPPM_BENCH_REAL_MAPS"); env != nullptr && *env != '\0') {
    std::stringstream s(env);
    for (std::string item; std::getline(s, item, ',');) {
      std::stringstream parts(item);
      std::string file, radius, scen;
      std::getline(parts, file, '=');
      std::getline(parts, radius, '=');
      std::getline(parts, scen, '=');
      if (file.empty()) continue;
      MapSpec m{file, radius.empty() ? 0.2 : std::atof(radius.c_str()), scen, ""};
      out.push_back(m);
    }
  } else {
    const std::string d = std::string(HPPM_BENCH_REAL_DIR) + "/";
    out = {{d + "robotis-turtlebot3_world/map.yaml", 0.2, "", "turtlebot3_world"},
           {d + "cob-ipa-apartment/map.yaml", 0.2, "", "cob-ipa-apartment"},
           {d + "nav2-depot/depot.yaml", 0.2, "", "nav2-depot"},
           {d + "benchmr-freiburg/freiburg.yaml", 0.2, "", "benchmr-freiburg"},
           {d + "movingai-arena/arena.map", 0.25, d + "movingai-arena/arena.map.scen", "arena"},
           {d + "movingai-den312d/den312d.map", 0.25, d + "movingai-den312d/den312d.map.scen",
            "den312d"},
           {d + "movingai-Berlin_1_256/Berlin_1_256.map", 0.25,
            d + "movingai-Berlin_1_256/Berlin_1_256.map.scen", "Berlin_1_256"}};
  }
  for (MapSpec& m : out) {
    if (m.label.empty()) {
      const auto slash = m.file.find_last_of('/');
      m.label = slash == std::string::npos ? m.file : m.file.substr(slash + 1);
    }
  }
  return out;
}

struct Loaded {
  OccupancyGrid grid;
  std::shared_ptr<const GridMap> map;
  std::unique_ptr<GridReference> reference;
  std::vector<Query> queries;
  std::vector<double> scenario_optimum;  // per query; 0 = sampled query
};

std::map<std::string, Loaded>& loaded() {
  static std::map<std::string, Loaded> l;
  return l;
}

void BM_Convert(benchmark::State& state, MapSpec spec) {
  const double l0 = hppm::bench::threadCpuSeconds();
  auto grid = loadGridFile(spec.file);
  const double l1 = hppm::bench::threadCpuSeconds();
  if (!grid) {
    state.SkipWithError(grid.status().toString().c_str());
    return;
  }
  Row& row = rows()[spec.label];
  row.spec = spec;
  row.width = grid.value().width;
  row.height = grid.value().height;
  row.resolution = grid.value().resolution;
  row.load_ms = 1e3 * (l1 - l0);
  GridCoverOptions co;
  co.robot_radius = spec.robot_radius;
  std::vector<double> convert_ms, build_ms;
  std::shared_ptr<const GridMap> built;
  for (auto _ : state) {
    const double c0 = hppm::bench::threadCpuSeconds();
    auto cover = coverGrid(grid.value(), co);
    const double c1 = hppm::bench::threadCpuSeconds();
    benchmark::DoNotOptimize(cover);
    if (!cover) {
      state.SkipWithError(cover.status().toString().c_str());
      return;
    }
    row.cover = cover.value().stats;
    GridMapOptions go;
    go.robot_radius = spec.robot_radius;
    go.name = spec.label;
    const double b0 = hppm::bench::threadCpuSeconds();
    auto map = GridMap::build(grid.value(), go);
    const double b1 = hppm::bench::threadCpuSeconds();
    if (!map) {
      state.SkipWithError(map.status().toString().c_str());
      return;
    }
    built = map.value();
    convert_ms.push_back(1e3 * (c1 - c0));
    build_ms.push_back(1e3 * (b1 - b0));
    state.SetIterationTime(c1 - c0);
  }
  row.convert_ms = med(convert_ms);
  row.build_ms = med(build_ms);
  const GridCoverStats& st = row.cover;
  state.counters["circles"] = static_cast<double>(st.circles);
  state.counters["blocked"] = static_cast<double>(st.blocked_cells);
  state.counters["per_blocked"] = st.blocked_cells ? double(st.circles) / st.blocked_cells : 0.0;
  state.counters["intrusion"] = st.max_intrusion;
  state.counters["intrusion_cells"] = st.max_intrusion / grid.value().resolution;
  state.counters["convert_cpu_ms"] = row.convert_ms;
  state.counters["build_cpu_ms"] = row.build_ms;

  Loaded& l = loaded()[spec.label];
  l.grid = std::move(grid).value();
  l.map = built;
  l.reference = std::make_unique<GridReference>(l.grid, UnknownPolicy::Obstacle, spec.robot_radius);
  // Queries: sampled in free space (seeded), plus scenario queries.
  const int n = static_cast<int>(envDouble("HPPM_BENCH_REAL_QUERIES", 100));
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const OccupancyGrid& g = l.grid;
  auto sample = [&]() {
    for (;;) {
      const auto i = static_cast<std::uint32_t>(rng() % g.width);
      const auto j = static_cast<std::uint32_t>(rng() % g.height);
      if (g.blocked(i, j, UnknownPolicy::Obstacle)) continue;
      const Vec2 p{g.origin.x + (i + u01(rng)) * g.resolution,
                   g.origin.y + (j + u01(rng)) * g.resolution};
      if (l.map->checker().pointFree(p, spec.robot_radius)) return p;
    }
  };
  for (int k = 0; k < n; ++k) {
    l.queries.push_back({sample(), sample()});
    l.scenario_optimum.push_back(0.0);
  }
  if (!spec.scenario.empty()) {
    std::ifstream in(spec.scenario);
    std::string line;
    std::getline(in, line);
    std::vector<std::pair<Query, double>> all;
    while (std::getline(in, line)) {
      std::istringstream s(line);
      int bucket, w, h;
      std::string name;
      double sx, sy, gx, gy, opt;
      if (!(s >> bucket >> name >> w >> h >> sx >> sy >> gx >> gy >> opt)) continue;
      auto centre = [&](double x, double y) { return Vec2{x + 0.5, g.height - y - 0.5}; };
      all.push_back({{centre(sx, sy), centre(gx, gy)}, opt});
    }
    const std::size_t step =
        std::max<std::size_t>(1, all.size() / static_cast<std::size_t>(std::max(1, n)));
    for (std::size_t k = step - 1; k < all.size(); k += step) {
      l.queries.push_back(all[k].first);
      l.scenario_optimum.push_back(all[k].second);
    }
  }
}

void BM_Plan(benchmark::State& state, MapSpec spec) {
  auto it = loaded().find(spec.label);
  if (it == loaded().end() || !it->second.map) {
    state.SkipWithError("map not converted");
    return;
  }
  Loaded& l = it->second;
  Row& row = rows()[spec.label];
  InlineExecutor exec;
  PlannerOptions options;
  options.deadline_ms = envDouble("HPPM_BENCH_DEADLINE_MS", 5000);
  for (auto _ : state) {
    row.queries = row.solvable = row.solved = row.no_path_ok = row.no_path_wrong = row.failed = 0;
    row.invalid = 0;
    row.hppm_cpu_ms.clear();
    row.hppm_wall_ms.clear();
    row.ref_cpu_ms.clear();
    row.short_cpu_ms.clear();
    row.bent = 0;
    row.bent_ratios.clear();
    row.old_bent_ratios.clear();
    row.ratios.clear();
    row.scen_ratios.clear();
    row.failures.clear();
    row.worst.clear();
    double total = 0.0;
    for (std::size_t k = 0; k < l.queries.size(); ++k) {
      const Query& q = l.queries[k];
      const double r0 = hppm::bench::threadCpuSeconds();
      const auto ref = l.reference->plan(q.start, q.goal);
      const double r1 = hppm::bench::threadCpuSeconds();
      const auto best = ref ? l.reference->shortest(q.start, q.goal) : std::nullopt;
      const double r2 = hppm::bench::threadCpuSeconds();
      const auto w0 = std::chrono::steady_clock::now();
      const double h0 = hppm::bench::threadCpuSeconds();
      const StopCondition stop(StopCondition::deadlineAfter(w0, options.deadline_ms),
                               CancelToken{});
      const PlanResult r = planOnGrid(*l.map, {q.start, q.goal, options}, stop, exec);
      const double h1 = hppm::bench::threadCpuSeconds();
      const double wall =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
      total += h1 - h0;
      ++row.queries;
      if (r.status == StatusCode::Ok && !l.map->checker().checkPath(r.path, spec.robot_radius))
        ++row.invalid;
      if (!ref) {
        if (r.status == StatusCode::NoPath) ++row.no_path_ok;
        continue;
      }
      ++row.solvable;
      row.hppm_cpu_ms.push_back(1e3 * (h1 - h0));
      row.hppm_wall_ms.push_back(wall);
      row.ref_cpu_ms.push_back(1e3 * (r1 - r0));
      row.short_cpu_ms.push_back(1e3 * (r2 - r1));
      const bool is_bent = !l.map->checker().segmentFree(q.start, q.goal, spec.robot_radius);
      row.bent += is_bent;
      if (!best) ++row.invalid;  // shortest() must solve what plan() solves
      if (r.status == StatusCode::Ok && best) {
        ++row.solved;
        const double ratio = r.length / polylineLength(*best);
        row.ratios.push_back(ratio);
        row.worst.push_back({ratio, r.length, polylineLength(*best), q.start, q.goal});
        std::sort(row.worst.begin(), row.worst.end(),
                  [](const Row::Worst& x, const Row::Worst& y) { return x.ratio > y.ratio; });
        if (row.worst.size() > 3) row.worst.pop_back();
        if (is_bent) {
          row.bent_ratios.push_back(ratio);
          row.old_bent_ratios.push_back(r.length / polylineLength(*ref));
        }
        if (l.scenario_optimum[k] > 0) row.scen_ratios.push_back(r.length / l.scenario_optimum[k]);
      } else {
        if (r.status == StatusCode::NoPath) ++row.no_path_wrong;
        ++row.failures[std::string(statusName(r.status))];
      }
    }
    state.SetIterationTime(total);
  }
  state.counters["queries"] = row.queries;
  state.counters["solvable"] = row.solvable;
  state.counters["success"] = row.solvable ? double(row.solved) / row.solvable : 0.0;
  state.counters["median_ms"] = med(row.hppm_cpu_ms);
  state.counters["p95_ms"] = pct(row.hppm_cpu_ms, 0.95);
  state.counters["ref_median_ms"] = med(row.ref_cpu_ms);
  state.counters["len_ratio"] = med(row.ratios);
  state.counters["len_ratio_bent"] = med(row.bent_ratios);
  if (row.invalid > 0) state.SkipWithError("an ok path failed the grid check");
}

// A synthetic grid: 100-cell rooms with doors, random blocks, an unknown corner, speckle.
OccupancyGrid synthetic(std::uint32_t n) {
  OccupancyGrid g;
  g.width = g.height = n;
  g.resolution = 0.05;
  g.cells.assign(static_cast<std::size_t>(n) * n, CellState::Free);
  std::mt19937_64 rng(1);
  auto rect = [&](std::uint32_t x0, std::uint32_t y0, std::uint32_t w, std::uint32_t h,
                  CellState s) {
    for (std::uint32_t j = y0; j < std::min(n, y0 + h); ++j) {
      for (std::uint32_t i = x0; i < std::min(n, x0 + w); ++i)
        g.cells[static_cast<std::size_t>(j) * n + i] = s;
    }
  };
  for (std::uint32_t k = 0; k < n; k += 100) {
    rect(k, 0, 2, n, CellState::Occupied);
    rect(0, k, n, 2, CellState::Occupied);
  }
  for (std::uint32_t a = 0; a < n; a += 100) {
    for (std::uint32_t b = 50; b < n; b += 100) {
      rect(a, b, 3, 12, CellState::Free);
      rect(b, a, 12, 3, CellState::Free);
    }
  }
  const std::size_t blocks = static_cast<std::size_t>(n) * n / 5600;
  for (std::size_t k = 0; k < blocks; ++k) {
    rect(static_cast<std::uint32_t>(rng() % n), static_cast<std::uint32_t>(rng() % n),
         2 + static_cast<std::uint32_t>(rng() % 30), 2 + static_cast<std::uint32_t>(rng() % 30),
         CellState::Occupied);
  }
  rect(0, 0, n / 4, n / 4, CellState::Unknown);
  for (std::size_t k = 0; k < static_cast<std::size_t>(n) * n / 84; ++k) {
    g.cells[rng() % g.cells.size()] = CellState::Occupied;
  }
  return g;
}

struct SyntheticResult {
  std::uint32_t side = 0;
  GridCoverStats stats;
  double cpu_ms = 0.0, wall_ms = 0.0;
};
SyntheticResult& syntheticResult() {
  static SyntheticResult s;
  return s;
}

void BM_ConvertSynthetic(benchmark::State& state, std::uint32_t side) {
  const OccupancyGrid g = synthetic(side);
  SyntheticResult& out = syntheticResult();
  out.side = side;
  for (auto _ : state) {
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = hppm::bench::threadCpuSeconds();
    auto cover = coverGrid(g, {});
    const double c1 = hppm::bench::threadCpuSeconds();
    if (!cover) {
      state.SkipWithError(cover.status().toString().c_str());
      return;
    }
    out.stats = cover.value().stats;
    out.cpu_ms = 1e3 * (c1 - c0);
    out.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
    state.SetIterationTime(c1 - c0);
  }
  state.counters["circles"] = static_cast<double>(out.stats.circles);
  state.counters["blocked"] = static_cast<double>(out.stats.blocked_cells);
  state.counters["cpu_ms"] = out.cpu_ms;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

void printTable(const std::string& load_before) {
  std::printf("\n## Real maps: grid -> circles -> hppm, vs the grid reference\n\n");
  std::printf(
      "Machine: %s, %u hardware threads; %s build; load average (1/5/15 min) %s at start, "
      "%s at end. Times: thread CPU time, one core.\n\n",
      cpuModel().c_str(), std::thread::hardware_concurrency(), HPPM_BENCH_BUILD_TYPE,
      load_before.c_str(), loadAverage().c_str());
  std::printf("### Conversion (grid -> circles)\n\n");
  std::printf(
      "| map | cells | robot r | blocked | circles | circles/blocked | intrusion (cells) | "
      "import ms | convert ms | build ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [label, r] : rows()) {
    std::printf("| %s | %ux%u | %g | %zu | %zu | %.4f | %.3f | %.1f | %.1f | %.1f |\n",
                label.c_str(), r.width, r.height, r.spec.robot_radius, r.cover.blocked_cells,
                r.cover.circles,
                r.cover.blocked_cells ? double(r.cover.circles) / r.cover.blocked_cells : 0.0,
                r.cover.max_intrusion / r.resolution, r.load_ms, r.convert_ms, r.build_ms);
  }
  std::printf("\n### Planning (planOnGrid, robust strategy, one core)\n\n");
  std::printf(
      "| map | queries (solvable, bent) | success | no_path ok/wrong | hppm median ms | "
      "hppm p95 ms | hppm median wall ms | A*+PS median ms | A*+PS p95 ms | len/ref median | "
      "len/ref median (bent) | len/ref p95 (bent) | len/ref max | len/(A*+PS) median (bent) | "
      "len/scen-opt median |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [label, r] : rows()) {
    std::string fails;
    for (const auto& [k, v] : r.failures) fails += " " + k + ":" + std::to_string(v);
    const double max_ratio =
        r.ratios.empty() ? 0.0 : *std::max_element(r.ratios.begin(), r.ratios.end());
    std::printf(
        "| %s | %d (%d, %d) | %d/%d (%.1f %%)%s | %d/%d | %.3f | %.3f | %.3f | %.3f | %.3f | "
        "%.4f | %.4f | %.4f | %.4f | %.4f | %s |\n",
        label.c_str(), r.queries, r.solvable, r.bent, r.solved, r.solvable,
        r.solvable ? 100.0 * r.solved / r.solvable : 0.0, fails.c_str(), r.no_path_ok,
        r.no_path_wrong, med(r.hppm_cpu_ms), pct(r.hppm_cpu_ms, 0.95), med(r.hppm_wall_ms),
        med(r.ref_cpu_ms), pct(r.ref_cpu_ms, 0.95), med(r.ratios), med(r.bent_ratios),
        pct(r.bent_ratios, 0.95), max_ratio, med(r.old_bent_ratios),
        r.scen_ratios.empty() ? "-" : std::to_string(med(r.scen_ratios)).c_str());
  }
  std::printf("\nLongest paths relative to the reference (start -> goal, hppm / ref length):\n\n");
  for (const auto& [label, r] : rows()) {
    for (const Row::Worst& w : r.worst) {
      std::printf("- %s: (%.4f, %.4f) -> (%.4f, %.4f): %.4f / %.4f = %.4f\n", label.c_str(),
                  w.start.x, w.start.y, w.goal.x, w.goal.y, w.hppm, w.ref, w.ratio);
    }
  }
  const SyntheticResult& s = syntheticResult();
  if (s.side > 0) {
    std::printf(
        "\nSynthetic %ux%u grid: %zu blocked cells -> %zu circles (%.4f per blocked cell), "
        "conversion %.0f ms CPU (%.0f ms wall).\n",
        s.side, s.side, s.stats.blocked_cells, s.stats.circles,
        s.stats.blocked_cells ? double(s.stats.circles) / s.stats.blocked_cells : 0.0, s.cpu_ms,
        s.wall_ms);
  }
  std::printf(
      "\nsuccess = hppm ok / grid-solvable (the reference finds a path); no_path ok = hppm "
      "no_path on queries the reference cannot solve, wrong = on solvable ones; bent = solvable "
      "queries whose straight start-goal segment is not grid-free (the others are straight "
      "lines for both planners, ratio 1). ref = GridReference::shortest (A* + shortening and "
      "Theta*, both pulled taut with the exact grid check, the shorter; within 5e-5 of "
      "closed-form optima in test_grid_reference); A*+PS = GridReference::plan alone (A* on "
      "the inflated grid + greedy any-angle shortening), the timed grid planner. Ratios over "
      "queries both solve. len/scen-opt = hppm length / the MovingAI scenario's octile optimum "
      "(any-angle paths come in below 1).\n");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::string load_before = loadAverage();
  benchmark::AddCustomContext("cpu_model", cpuModel());
#if defined(__GNUC__)
  benchmark::AddCustomContext("compiler", "gcc " __VERSION__);
#endif
  benchmark::AddCustomContext("hppm_build_type", HPPM_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("load_average", load_before);
  for (const MapSpec& m : mapList()) {
    benchmark::RegisterBenchmark(("BM_Convert/" + m.label).c_str(), BM_Convert, m)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(
            static_cast<benchmark::IterationCount>(envDouble("HPPM_BENCH_CONVERT_ROUNDS", 3)));
    benchmark::RegisterBenchmark(("BM_Plan/" + m.label).c_str(), BM_Plan, m)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  const auto side = static_cast<std::uint32_t>(envDouble("HPPM_BENCH_SYNTHETIC_SIDE", 4096));
  if (side > 0) {
    benchmark::RegisterBenchmark(("BM_ConvertSynthetic/" + std::to_string(side)).c_str(),
                                 BM_ConvertSynthetic, side)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable(load_before);
  int invalid = 0;
  for (const auto& [label, r] : rows()) invalid += r.invalid + r.no_path_wrong;
  if (invalid > 0) {
    std::fprintf(stderr, "bench_real_maps: %d invalid paths or wrong no_path answers\n", invalid);
    return 1;
  }
  return 0;
}
