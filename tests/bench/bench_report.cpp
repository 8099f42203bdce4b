#include "bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hppm::bench {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return (n % 2 == 1) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

RowSummary summarize(const RowResult& row) {
  RowSummary s;
  std::vector<double> times;
  std::vector<double> solvable_times;
  std::vector<double> ratios;
  std::vector<double> steps;
  for (const QueryOutcome& q : row.outcomes) {
    ++s.queries;
    times.push_back(q.time_ms);
    s.worst_ms = std::max(s.worst_ms, q.worst_ms);
    steps.push_back(static_cast<double>(q.steps));
    if (!q.deterministic) ++s.nondeterministic;
    if (q.ok) {
      ++s.ok_total;
      if (q.valid) ++s.valid;
    }
    if (q.solvable) {
      ++s.solvable;
      solvable_times.push_back(q.time_ms);
      if (q.ok) ++s.solved;
      if (q.ok && q.valid) ratios.push_back(q.ratio);
      if (q.no_path) ++s.no_path_wrong;
    } else {
      ++s.unsolvable;
      if (q.no_path) ++s.no_path_correct;
      s.no_path_worst_ms = std::max(s.no_path_worst_ms, q.worst_ms);
    }
  }
  s.median_ms = median(times);
  s.p95_ms = percentile(times, 0.95);
  s.median_solvable_ms = median(solvable_times);
  if (!ratios.empty()) {
    s.median_ratio = median(ratios);
    s.worst_ratio = *std::max_element(ratios.begin(), ratios.end());
  }
  s.median_steps = median(steps);
  return s;
}

void ResultStore::put(RowResult row) {
  std::lock_guard lock(mutex_);
  for (auto& r : rows_) {
    if (r.family == row.family && r.planner == row.planner) {
      r = std::move(row);
      return;
    }
  }
  rows_.push_back(std::move(row));
}

std::optional<RowResult> ResultStore::find(const std::string& family,
                                           const std::string& planner) const {
  std::lock_guard lock(mutex_);
  for (const auto& r : rows_) {
    if (r.family == family && r.planner == planner) return r;
  }
  return std::nullopt;
}

std::vector<RowResult> ResultStore::rows() const {
  std::lock_guard lock(mutex_);
  return rows_;
}

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string ms(double v) {
  if (v < 10.0) return fmt("%.3f", v);
  if (v < 1000.0) return fmt("%.1f", v);
  return fmt("%.0f", v);
}

std::string pct(std::size_t a, std::size_t b) {
  if (b == 0) return "–";
  std::ostringstream o;
  o << a << "/" << b;
  if (a != b)
    o << " (" << fmt("%.0f", 100.0 * static_cast<double>(a) / static_cast<double>(b)) << " %)";
  return o.str();
}

}  // namespace

std::string markdownReport(const std::vector<RowResult>& rows, const std::string& header) {
  std::ostringstream md;
  md << header;
  md << "| family | planner | success | valid | no_path (worst ms) | median ms | p95 ms | worst ms "
        "| median len/opt | worst len/opt | median steps |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RowResult& r : rows) {
    const RowSummary s = summarize(r);
    md << "| " << r.family << " | " << r.planner << " | " << pct(s.solved, s.solvable) << " | "
       << pct(s.valid, s.ok_total) << " | ";
    if (s.unsolvable == 0) {
      md << "–";
    } else if (!r.can_prove_no_path) {
      md << "cannot prove (0/" << s.unsolvable << ")";
    } else {
      md << s.no_path_correct << "/" << s.unsolvable << " (" << ms(s.no_path_worst_ms) << ")";
    }
    if (s.no_path_wrong > 0) md << ", **" << s.no_path_wrong << " wrong no_path**";
    md << " | " << ms(s.median_ms) << " | " << ms(s.p95_ms) << " | " << ms(s.worst_ms) << " | "
       << (s.median_ratio ? fmt("%.4f", *s.median_ratio) : "–") << " | "
       << (s.worst_ratio ? fmt("%.4f", *s.worst_ratio) : "–") << " | "
       << (r.has_steps ? fmt("%.0f", s.median_steps) : "–") << " |\n";
  }

  // Every query that was not a success, so failures are visible, not hidden in a rate.
  std::ostringstream notes;
  std::vector<std::pair<std::string, std::string>> grouped;
  for (const RowResult& r : rows) {
    for (const QueryOutcome& q : r.outcomes) {
      std::string what;
      if (q.ok && !q.valid) {
        what = "**INVALID PATH**: " + q.invalid_reason;
      } else if (q.solvable && !q.ok) {
        what = q.status + (q.message.empty() ? "" : ": " + q.message);
      } else if (!q.solvable && r.can_prove_no_path && !q.no_path) {
        what =
            "unsolvable query answered " + q.status + (q.message.empty() ? "" : ": " + q.message);
      } else if (!q.deterministic) {
        what = "path differs between rounds (not deterministic)";
      } else if (!q.note.empty()) {
        what = q.note;
      }
      if (what.empty()) continue;
      if (what.size() > 220) what = what.substr(0, 217) + "...";
      // Group identical reasons of one row (e.g. OMPL timeouts) into one line.
      auto it = std::find_if(grouped.begin(), grouped.end(),
                             [&](const auto& g) { return g.first == what; });
      // hppm entries carry the time to the answer; OMPL failures run to their budget anyway.
      const std::string entry = r.can_prove_no_path
                                    ? std::to_string(q.query) + " (" + ms(q.time_ms) + " ms)"
                                    : std::to_string(q.query);
      if (it == grouped.end()) {
        grouped.emplace_back(what, entry);
      } else {
        it->second += ", " + entry;
      }
    }
    for (const auto& [what, queries] : grouped) {
      notes << "- " << r.family << " / " << r.planner << " / queries " << queries << ": " << what
            << "\n";
    }
    grouped.clear();
  }
  const std::string n = notes.str();
  md << "\n";
  if (n.empty()) {
    md << "No failed, invalid or non-deterministic query.\n";
  } else {
    md << "Queries that did not succeed (OMPL rows on unsolvable queries are omitted: OMPL "
          "cannot prove that no path exists):\n\n"
       << n;
  }
  return md.str();
}

}  // namespace hppm::bench
