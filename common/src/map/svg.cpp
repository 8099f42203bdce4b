// SVG rendering of a map, queries and planner results (see svg.hpp).
#include "hppm/common/svg.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "grid/grid_png.hpp"

namespace hppm::common {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                    "#17becf", "#8c564b", "#e377c2", "#bcbd22", "#7f7f7f"};
constexpr std::size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
constexpr double kMarginPx = 24.0;
constexpr double kTitlePx = 28.0;
constexpr double kLegendPx = 26.0;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Map frame -> picture pixels (y flipped so the map's y axis points up).
struct Frame {
  double x0, y1, scale, left, top;
  double px(double x) const { return left + (x - x0) * scale; }
  double py(double y) const { return top + (y1 - y) * scale; }
  double len(double d) const { return d * scale; }
};

void polyline(std::string& out, const Frame& f, const Polyline& pts, const std::string& cls,
              const std::string& style) {
  out += "<polyline class=\"" + cls + "\" " + style + " points=\"";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) out += ' ';
    out += fmt(f.px(pts[i].x)) + "," + fmt(f.py(pts[i].y));
  }
  out += "\"/>\n";
}

void cross(std::string& out, double cx, double cy, double h, const char* colour) {
  out += "<path class=\"failed-end\" stroke=\"" + std::string(colour) +
         "\" stroke-width=\"2\" fill=\"none\" d=\"M" + fmt(cx - h) + "," + fmt(cy - h) + " L" +
         fmt(cx + h) + "," + fmt(cy + h) + " M" + fmt(cx - h) + "," + fmt(cy + h) + " L" +
         fmt(cx + h) + "," + fmt(cy - h) + "\"/>\n";
}

}  // namespace

std::string renderSvg(const Map& map, const std::vector<SvgQuery>& queries,
                      const SvgOptions& options) {
  // Show a little beyond the bounds: circles may cross them.
  const double w = std::max(map.bounds.width(), 1e-12);
  const double h = std::max(map.bounds.height(), 1e-12);
  const double pad = 0.03 * std::max(w, h);
  const double ext_w = w + 2 * pad;
  const double ext_h = h + 2 * pad;
  const double scale = options.size_px / std::max(ext_w, ext_h);
  const Frame f{map.bounds.min.x - pad, map.bounds.max.y + pad, scale, kMarginPx,
                kMarginPx + kTitlePx};
  const double pic_w = ext_w * scale + 2 * kMarginPx;
  const double pic_h = ext_h * scale + 2 * kMarginPx + kTitlePx + kLegendPx;
  const double marker = std::clamp(options.size_px / 150.0, 3.0, 8.0);

  std::string out;
  out.reserve(4096 + map.circles.size() * 160);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + fmt(pic_w) +
         "\" height=\"" + fmt(pic_h) + "\" viewBox=\"0 0 " + fmt(pic_w) + " " + fmt(pic_h) +
         "\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  std::string title = options.title.empty() ? map.name : options.title;
  if (queries.size() == 1 && queries[0].result != nullptr) {
    const PlanResult& r = *queries[0].result;
    title += "  |  " + std::string(statusName(r.status));
    if (r.status == StatusCode::Ok) title += "  length " + fmt(r.length);
    title += "  steps " + std::to_string(r.steps);
  } else if (!queries.empty()) {
    std::size_t ok = 0;
    for (const auto& q : queries) ok += (q.result && q.result->status == StatusCode::Ok) ? 1 : 0;
    title += "  |  " + std::to_string(ok) + "/" + std::to_string(queries.size()) + " ok";
  }
  out += "<text class=\"title\" x=\"" + fmt(kMarginPx) + "\" y=\"" + fmt(kMarginPx + 8) +
         "\" font-family=\"sans-serif\" font-size=\"16\">" + xmlEscape(title) + "</text>\n";

  // Everything in the map frame is clipped to the shown extent.
  out += "<defs><clipPath id=\"mapclip\"><rect x=\"" + fmt(f.px(f.x0)) + "\" y=\"" +
         fmt(f.py(f.y1)) + "\" width=\"" + fmt(f.len(ext_w)) + "\" height=\"" + fmt(f.len(ext_h)) +
         "\"/></clipPath></defs>\n";
  out += "<g clip-path=\"url(#mapclip)\">\n";

  // Bounds: the four walls.
  out += "<rect class=\"bounds\" x=\"" + fmt(f.px(map.bounds.min.x)) + "\" y=\"" +
         fmt(f.py(map.bounds.max.y)) + "\" width=\"" + fmt(f.len(w)) + "\" height=\"" +
         fmt(f.len(h)) + "\" fill=\"#fcfcf7\" stroke=\"black\" stroke-width=\"2\"/>\n";

  const bool grid = options.grid != nullptr && !options.grid->cells.empty();
  if (grid) {
    // The grid as one embedded image, pixel-exact over its extent.
    const OccupancyGrid& g = *options.grid;
    const std::string png = detail::encodeGridPng(g, options.grid_unknown);
    if (!png.empty()) {
      const Bounds e = g.extent();
      out += "<image class=\"grid\" x=\"" + fmt(f.px(e.min.x)) + "\" y=\"" + fmt(f.py(e.max.y)) +
             "\" width=\"" + fmt(f.len(e.width())) + "\" height=\"" + fmt(f.len(e.height())) +
             "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" "
             "href=\"data:image/png;base64," +
             detail::base64(png) + "\"/>\n";
    }
  }
  const double rr = map.robot_radius;
  if (rr > 0.0) {
    // Configuration space, lightly: grown circles and the shrunk bounds.
    out += "<rect class=\"shrunk-bounds\" x=\"" + fmt(f.px(map.bounds.min.x + rr)) + "\" y=\"" +
           fmt(f.py(map.bounds.max.y - rr)) + "\" width=\"" + fmt(f.len(w - 2 * rr)) +
           "\" height=\"" + fmt(f.len(h - 2 * rr)) +
           "\" fill=\"none\" stroke=\"#999\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>\n";
    out += grid ? "<g class=\"grown\" fill=\"#8080ff\" fill-opacity=\"0.18\" stroke=\"none\">\n"
                : "<g class=\"grown\" fill=\"#e4e4ee\" stroke=\"none\">\n";
    for (const Circle& c : map.circles) {
      out += "<circle class=\"grown\" cx=\"" + fmt(f.px(c.x)) + "\" cy=\"" + fmt(f.py(c.y)) +
             "\" r=\"" + fmt(f.len(c.r + rr)) + "\"/>\n";
    }
    out += "</g>\n";
  }
  out += grid ? "<g class=\"obstacles\" fill=\"#c04040\" fill-opacity=\"0.25\" stroke=\"#a02020\" "
                "stroke-width=\"0.4\">\n"
              : "<g class=\"obstacles\" fill=\"#7a7a7a\" stroke=\"#555\" stroke-width=\"0.5\">\n";
  for (const Circle& c : map.circles) {
    out += "<circle class=\"obstacle\" cx=\"" + fmt(f.px(c.x)) + "\" cy=\"" + fmt(f.py(c.y)) +
           "\" r=\"" + fmt(f.len(c.r)) + "\"/>\n";
  }
  out += "</g>\n";

  // Failed tracks first so paths are drawn on top of them.
  if (options.show_failed_tracks) {
    for (const SvgQuery& q : queries) {
      if (!q.result) continue;
      for (const FailedTrack& t : q.result->failed_tracks) {
        if (t.points.empty()) continue;
        polyline(out, f, t.points, "failed-track",
                 "fill=\"none\" stroke=\"#ff8c00\" stroke-width=\"1.5\" "
                 "stroke-dasharray=\"5 3\" stroke-opacity=\"0.9\"");
        cross(out, f.px(t.points.back().x), f.py(t.points.back().y), marker, "#ff4500");
      }
    }
  }
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const SvgQuery& q = queries[i];
    if (!q.result || q.result->path.size() < 2) continue;
    const char* colour = kPalette[i % kPaletteSize];
    polyline(out, f, q.result->path, "path",
             std::string("fill=\"none\" stroke=\"") + colour +
                 "\" stroke-width=\"2.5\" stroke-linejoin=\"round\"");
  }
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const SvgQuery& q = queries[i];
    out += "<circle class=\"start\" cx=\"" + fmt(f.px(q.start.x)) + "\" cy=\"" +
           fmt(f.py(q.start.y)) + "\" r=\"" + fmt(marker) +
           "\" fill=\"#00a000\" stroke=\"black\" stroke-width=\"1\"/>\n";
    out += "<rect class=\"goal\" x=\"" + fmt(f.px(q.goal.x) - marker) + "\" y=\"" +
           fmt(f.py(q.goal.y) - marker) + "\" width=\"" + fmt(2 * marker) + "\" height=\"" +
           fmt(2 * marker) + "\" fill=\"#e00000\" stroke=\"black\" stroke-width=\"1\"/>\n";
  }
  out += "</g>\n";

  // Labels outside the clip so that they stay readable near the walls.
  auto label = [&](Vec2 at, const std::string& text) {
    const double x =
        std::min(f.px(at.x) + marker + 2, pic_w - 6.5 * static_cast<double>(text.size()));
    const double y = std::max(f.py(at.y) - marker - 2, kMarginPx + kTitlePx - 4);
    out += "<text class=\"label\" x=\"" + fmt(x) + "\" y=\"" + fmt(y) +
           "\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#222\">" + xmlEscape(text) +
           "</text>\n";
  };
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const SvgQuery& q = queries[i];
    const bool failed = q.result && q.result->status != StatusCode::Ok;
    if (queries.size() <= 1 && !failed) continue;
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
    std::string text = "q";
    text += std::to_string(i);
    if (queries.size() > 1) label(q.goal, text);  // goal marked with the query's index
    if (failed) {
      text += ' ';
      text += statusName(q.result->status);
    }
    label(q.start, text);
  }

  // Legend.
  const double ly = pic_h - kLegendPx / 2 - 4;
  double lx = kMarginPx;
  auto legendText = [&](const std::string& text) {
    out += "<text x=\"" + fmt(lx) + "\" y=\"" + fmt(ly + 4) +
           "\" font-family=\"sans-serif\" font-size=\"12\">" + text + "</text>\n";
    lx += 7.0 * static_cast<double>(text.size()) + 24;
  };
  out += "<g class=\"legend\">\n";
  out += "<circle cx=\"" + fmt(lx + 5) + "\" cy=\"" + fmt(ly) +
         "\" r=\"5\" fill=\"#00a000\" stroke=\"black\"/>\n";
  lx += 14;
  legendText("start");
  out += "<rect x=\"" + fmt(lx) + "\" y=\"" + fmt(ly - 5) +
         "\" width=\"10\" height=\"10\" fill=\"#e00000\" stroke=\"black\"/>\n";
  lx += 14;
  legendText("goal");
  out += "<line x1=\"" + fmt(lx) + "\" y1=\"" + fmt(ly) + "\" x2=\"" + fmt(lx + 24) + "\" y2=\"" +
         fmt(ly) + "\" stroke=\"" + kPalette[0] + "\" stroke-width=\"2.5\"/>\n";
  lx += 30;
  legendText("path");
  out += "<line x1=\"" + fmt(lx) + "\" y1=\"" + fmt(ly) + "\" x2=\"" + fmt(lx + 24) + "\" y2=\"" +
         fmt(ly) + "\" stroke=\"#ff8c00\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>\n";
  lx += 30;
  legendText("failed track (x = where it stopped)");
  if (grid) legendText("grid: free white, occupied black, unknown grey; red: circles");
  if (rr > 0.0) legendText("light: circles grown by robot radius " + fmt(rr));
  out += "</g>\n";
  out += "</svg>\n";
  return out;
}

Status writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return {StatusCode::InvalidRequest, path + ": cannot open for writing"};
  file << text;
  file.flush();
  if (!file) return {StatusCode::InvalidRequest, path + ": write failed"};
  return Status::ok();
}

}  // namespace hppm::common
