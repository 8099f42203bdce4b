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

std::string humanHeader(const Map& map, const PlanArgs& args) {
  std::string out = "map " + escapeNonPrintable(map.name) + ": " +
                    std::to_string(map.circles.size()) + " circles, bounds ";
  out += point(map.bounds.min);
  out += " - ";
  out += point(map.bounds.max);
  out += ", robot radius " + num("%g", map.robot_radius) + "; strategy ";
  out += strategyName(args.options.strategy);
  return out;
}

std::string humanLine(std::size_t i, const Query& q, const PlanResult& r) {
  std::string out = "query " + std::to_string(i) + ": " + std::string(statusName(r.status));
  out += "  ";
  out += point(q.start);
  out += " -> ";
  out += point(q.goal);
  if (r.status == StatusCode::Ok) {
    const double straight = distance(q.start, q.goal);
    out += "  length " + num("%.6f", r.length);
    if (straight > 0) out += " (" + num("%.3f", r.length / straight) + " x straight line)";
    out += ", " + std::to_string(r.path.size()) + " vertices";
  }
  out += ", " + std::to_string(r.steps) + " steps, " + num("%.3f", r.time_ms) + " ms";
  if (!r.message.empty()) out += "\n  " + escapeNonPrintable(r.message);
  return out;
}

}  // namespace

ResultPrinter::ResultPrinter(const Map& map, const std::vector<Query>& queries,
                             const PlanArgs& args, std::ostream& out)
    : map_(map), queries_(queries), args_(args), out_(out), results_(queries.size()) {
  if (!args_.json) out_ << humanHeader(map_, args_) << "\n" << std::flush;
}

void ResultPrinter::add(std::size_t i, PlanResult result) {
  std::lock_guard lock(mutex_);
  if (i >= results_.size() || results_[i]) return;
  results_[i] = std::move(result);
  printDue();
}

bool ResultPrinter::has(std::size_t i) const {
  std::lock_guard lock(mutex_);
  return i < results_.size() && results_[i].has_value();
}

std::size_t ResultPrinter::printed() const {
  std::lock_guard lock(mutex_);
  return printed_;
}

void ResultPrinter::printDue() {
  bool any = false;
  for (; printed_ < results_.size() && results_[printed_]; ++printed_) {
    const PlanResult& r = *results_[printed_];
    total_ms_ += r.time_ms;
    if (r.status == StatusCode::Ok) ++ok_;
    if (args_.json) {
      out_ << pathResultJson(r) << "\n";
    } else {
      out_ << humanLine(printed_, queries_[printed_], r) << "\n";
    }
    any = true;
  }
  if (any) out_.flush();
}

int ResultPrinter::finish(StatusCode status, const std::string& message, std::ostream& err,
                          const GridMap* grid) {
  std::lock_guard lock(mutex_);
  for (auto& r : results_) {
    if (!r) r = failedResult({status, message}, args_.options.strategy);
  }
  printDue();
  if (!args_.json && results_.size() > 1) {
    out_ << "summary: " << ok_ << "/" << results_.size() << " ok, " << num("%.3f", total_ms_)
         << " ms planning in total\n";
  }
  out_.flush();

  int code = ok_ == results_.size() ? kExitOk : kExitQueryFailed;
  if (!args_.svg_file.empty()) {
    std::vector<SvgQuery> drawn;
    drawn.reserve(queries_.size());
    for (std::size_t i = 0; i < queries_.size(); ++i) {
      drawn.push_back({queries_[i].start, queries_[i].goal, &*results_[i]});
    }
    SvgOptions options;
    if (grid != nullptr) {
      options.grid = &grid->grid();
      options.grid_unknown = grid->unknownPolicy();
    }
    options.title = map_.name + "  (" + std::string(strategyName(args_.options.strategy)) + ")";
    if (const Status s = writeTextFile(args_.svg_file, renderSvg(map_, drawn, options)); !s) {
      err << "hppm: error: " << s.message() << "\n";
      return kExitOutputError;
    }
    if (!args_.json) out_ << "svg written to " << args_.svg_file << "\n";
  }
  return code;
}

int reportResults(const Map& map, const std::vector<Query>& queries,
                  const std::vector<PlanResult>& results, const PlanArgs& args, std::ostream& out,
                  std::ostream& err, const GridMap* grid) {
  ResultPrinter printer(map, queries, args, out);
  for (std::size_t i = 0; i < results.size(); ++i) printer.add(i, results[i]);
  return printer.finish(StatusCode::Internal, "no result", err, grid);
}

}  // namespace hppm::cli
