#include "scenario_set.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hppm/common/map_io.hpp"

namespace hppm::bench {

namespace {

std::vector<std::optional<double>> loadOptimal(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  nlohmann::json doc;
  try {
    in >> doc;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  std::vector<std::optional<double>> out;
  const auto& qs = doc.at("queries");
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const auto& q = qs[i];
    if (q.at("query").get<std::size_t>() != i) {
      throw std::runtime_error(path + ": queries[" + std::to_string(i) + "] out of order");
    }
    const std::string status = q.at("status").get<std::string>();
    if (status == "no_path") {
      out.emplace_back(std::nullopt);
    } else if (status == "ok") {
      out.emplace_back(q.at("length").get<double>());
    } else {
      throw std::runtime_error(path + ": queries[" + std::to_string(i) + "].status: " + status);
    }
  }
  return out;
}

std::vector<std::string> splitComma(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double parseDouble(const char* var, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v >= 0.0)) {
    throw std::runtime_error(std::string(var) + ": expected a number >= 0, got '" + text + "'");
  }
  return v;
}

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

}  // namespace

std::size_t Family::solvable() const {
  std::size_t n = 0;
  for (const auto& o : optimal) n += o.has_value() ? 1 : 0;
  return n;
}

Family loadFamily(const std::string& dir, const std::string& name, std::size_t max_queries) {
  Family f;
  f.name = name;
  const std::string base = dir + "/" + name;
  auto map = common::loadMapFile(base + ".map.json");
  if (!map) throw std::runtime_error(base + ".map.json: " + map.status().toString());
  f.map = std::move(map).value();
  auto queries = common::loadQueriesFile(base + ".queries.json");
  if (!queries) throw std::runtime_error(base + ".queries.json: " + queries.status().toString());
  f.queries = queries.value().queries;
  f.optimal = loadOptimal(base + ".optimal.json");
  if (f.optimal.size() != f.queries.size()) {
    throw std::runtime_error(base + ".optimal.json: " + std::to_string(f.optimal.size()) +
                             " entries for " + std::to_string(f.queries.size()) + " queries");
  }
  if (max_queries > 0 && f.queries.size() > max_queries) {
    f.queries.resize(max_queries);
    f.optimal.resize(max_queries);
  }
  // The benchmark's own configuration space (map-v1.md), independent of the library's.
  const double rr = f.map.robot_radius;
  common::Bounds b = f.map.bounds;
  b.min = b.min + common::Vec2{rr, rr};
  b.max = b.max - common::Vec2{rr, rr};
  std::vector<common::Circle> grown = f.map.circles;
  for (auto& c : grown) c.r += rr;
  f.checker = std::make_shared<const ExactChecker>(b, std::move(grown));
  return f;
}

BenchConfig readBenchConfig(const std::string& default_maps_dir) {
  BenchConfig c;
  c.maps_dir = default_maps_dir;
  if (const char* v = env("HPPM_BENCH_MAPS_DIR")) c.maps_dir = v;
  c.families = {"paper-200-s1", "paper-2000-s1", "scale-20000-s1", "narrow-s1", "enclosed-s1"};
  if (const char* v = env("HPPM_BENCH_FAMILIES")) c.families = splitComma(v);
  if (const char* v = env("HPPM_BENCH_QUERIES")) {
    c.max_queries = static_cast<std::size_t>(parseDouble("HPPM_BENCH_QUERIES", v));
  }
  c.budgets_s = {0.05, 1.0};
  if (const char* v = env("HPPM_BENCH_BUDGETS")) {
    c.budgets_s.clear();
    for (const auto& item : splitComma(v)) {
      c.budgets_s.push_back(parseDouble("HPPM_BENCH_BUDGETS", item));
    }
  }
  if (const char* v = env("HPPM_BENCH_ROUNDS")) {
    c.rounds = std::max(1u, static_cast<unsigned>(parseDouble("HPPM_BENCH_ROUNDS", v)));
  }
  if (const char* v = env("HPPM_BENCH_DEADLINE_MS")) {
    c.hppm_deadline_ms = parseDouble("HPPM_BENCH_DEADLINE_MS", v);
  }
  if (const char* v = env("HPPM_BENCH_RRTCONNECT_TIMEOUT")) {
    c.rrtconnect_timeout_s = parseDouble("HPPM_BENCH_RRTCONNECT_TIMEOUT", v);
  }
  if (const char* v = env("HPPM_BENCH_TENX_CAP")) {
    c.ten_x_cap_s = std::max(1e-4, parseDouble("HPPM_BENCH_TENX_CAP", v));
  }
  if (const char* v = env("HPPM_BENCH_OMPL_THREADS")) {
    c.ompl_threads = std::max(1u, static_cast<unsigned>(parseDouble("HPPM_BENCH_OMPL_THREADS", v)));
  }
  if (const char* v = env("HPPM_BENCH_OMPL")) c.run_ompl = std::string(v) != "0";
  if (const char* v = env("HPPM_BENCH_CLOCK")) {
    const std::string clock = v;
    if (clock != "wall" && clock != "cpu") {
      throw std::runtime_error("HPPM_BENCH_CLOCK: expected 'wall' or 'cpu', got '" + clock + "'");
    }
    c.cpu_clock = clock == "cpu";
  }
  if (const char* v = env("HPPM_BENCH_MARKDOWN")) c.markdown_path = v;
  return c;
}

}  // namespace hppm::bench
