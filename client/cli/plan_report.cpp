// Printing `hppm plan` results and drawing them.
#include <cstdio>
#include <ostream>

#include "exit_codes.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/svg.hpp"
#include "hppm/common/text.hpp"
#include "plan_support.hpp"

namespace hppm::cli {
namespace {

using namespace hppm::common;

std::string num(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string point(Vec2 p) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  std::string out = "(";
  out += num("%.6g", p.x);
  out += ", ";
  out += num("%.6g", p.y);
  out += ')';
  return out;
}

void printHuman(std::ostream& out, const Map& map, const std::vector<Query>& queries,
                const std::vector<PlanResult>& results, const PlanArgs& args) {
  out << "map " << escapeNonPrintable(map.name) << ": " << map.circles.size() << " circles, bounds "
      << point(map.bounds.min) << " - " << point(map.bounds.max) << ", robot radius "
      << num("%g", map.robot_radius) << "; strategy " << strategyName(args.options.strategy)
      << "\n";
  std::size_t ok = 0;
  double total_ms = 0.0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PlanResult& r = results[i];
    total_ms += r.time_ms;
    out << "query " << i << ": " << statusName(r.status) << "  " << point(queries[i].start)
        << " -> " << point(queries[i].goal);
    if (r.status == StatusCode::Ok) {
      ++ok;
      const double straight = distance(queries[i].start, queries[i].goal);
      out << "  length " << num("%.6f", r.length);
      if (straight > 0) out << " (" << num("%.3f", r.length / straight) << " x straight line)";
      out << ", " << r.path.size() << " vertices";
    }
    out << ", " << r.steps << " steps, " << num("%.3f", r.time_ms) << " ms";
    if (!r.message.empty()) out << "\n  " << escapeNonPrintable(r.message);
    out << "\n";
  }
  if (results.size() > 1) {
    out << "summary: " << ok << "/" << results.size() << " ok, " << num("%.3f", total_ms)
        << " ms planning in total\n";
  }
}

}  // namespace

int reportResults(const Map& map, const std::vector<Query>& queries,
                  const std::vector<PlanResult>& results, const PlanArgs& args, std::ostream& out,
                  std::ostream& err, const GridMap* grid) {
  if (args.json) {
    for (const PlanResult& r : results) out << pathResultJson(r) << "\n";
  } else {
    printHuman(out, map, queries, results, args);
  }
  out.flush();

  int code = kExitOk;
  for (const PlanResult& r : results) {
    if (r.status != StatusCode::Ok) code = kExitQueryFailed;
  }

  if (!args.svg_file.empty()) {
    std::vector<SvgQuery> drawn;
    drawn.reserve(queries.size());
    for (std::size_t i = 0; i < queries.size(); ++i) {
      drawn.push_back({queries[i].start, queries[i].goal, &results[i]});
    }
    SvgOptions options;
    if (grid != nullptr) {
      options.grid = &grid->grid();
      options.grid_unknown = grid->unknownPolicy();
    }
    options.title = map.name + "  (" + std::string(strategyName(args.options.strategy)) + ")";
    if (const Status s = writeTextFile(args.svg_file, renderSvg(map, drawn, options)); !s) {
      err << "hppm: error: " << s.message() << "\n";
      return kExitOutputError;
    }
    if (!args.json) out << "svg written to " << args.svg_file << "\n";
  }
  return code;
}

}  // namespace hppm::cli
