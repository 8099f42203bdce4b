// Occupancy-grid maps on the command line (grid_support.hpp).
#include "grid_support.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "exit_codes.hpp"
#include "hppm/common/grid_import.hpp"
#include "hppm/common/grid_sidecar.hpp"

namespace hppm::cli {

bool readGridFlag(ArgReader& in, GridFlags& flags) {
  std::optional<std::string> v;
  if ((v = in.value("--robot-radius"))) {
    const double r = parseDouble(*v, "--robot-radius");
    if (r < 0) throw UsageError("--robot-radius: must be >= 0 (got " + *v + ")");
    flags.robot_radius = r;
  } else if ((v = in.value("--unknown"))) {
    const auto p = common::parseUnknownPolicy(*v);
    if (!p) throw UsageError("--unknown: expected obstacle or free (got '" + *v + "')");
    flags.unknown = *p;
  } else if ((v = in.value("--tolerance"))) {
    flags.tolerance = parseDouble(*v, "--tolerance");
    if (flags.tolerance <= 0) throw UsageError("--tolerance: must be > 0 (got " + *v + ")");
  } else if ((v = in.value("--name"))) {
    if (v->empty()) throw UsageError("--name: must not be empty");
    flags.name = *v;
  } else {
    return false;
  }
  return true;
}

bool isGridFile(const std::string& path) {
  return common::gridFileKind(path).has_value();
}

std::shared_ptr<const common::GridMap> loadGridMap(const std::string& path, const GridFlags& flags,
                                                   const char* who, std::ostream& err,
                                                   int& exit_code) {
  auto grid = common::loadGridFile(path);
  if (!grid) {
    err << who << ": error: " << grid.status().message() << "\n";
    exit_code = kExitBadInput;
    return nullptr;
  }
  common::GridMapOptions options;
  options.robot_radius = flags.robot_radius.value_or(0.0);
  options.unknown = flags.unknown;
  options.tolerance = flags.tolerance;
  options.name = flags.name.empty() ? std::filesystem::path(path).stem().string() : flags.name;
  // Progress on a terminal, for conversions that take a while (a big grid): one line,
  // rewritten in place, shown after half a second (HPPM_PROGRESS_AFTER_MS: another delay in
  // milliseconds, e.g. 0 for the test that runs the CLI on a pseudo-terminal).
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  double after_s = 0.5;
  if (const char* env = std::getenv("HPPM_PROGRESS_AFTER_MS"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const double ms = std::strtod(env, &end);
    if (end != env && *end == '\0' && std::isfinite(ms) && ms >= 0.0) after_s = ms / 1000.0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  int shown = -1;
  if (tty) {
    options.progress = [&](double fraction) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const int pct = static_cast<int>(fraction * 100.0);
      if (s < after_s || pct == shown) return;
      shown = pct;
      std::fprintf(stderr, "\rconverting %s: %3d%%", path.c_str(), pct);
      std::fflush(stderr);
    };
  }
  auto map = common::GridMap::build(std::move(grid).value(), options);
  if (shown >= 0) {
    std::fprintf(stderr, "\r%*s\r", static_cast<int>(path.size()) + 20, "");
    std::fflush(stderr);
  }
  if (!map) {
    err << who << ": error: " << path << ": " << map.status().message() << "\n";
    exit_code =
        map.status().code() == common::StatusCode::InvalidOption ? kExitUsage : kExitBadInput;
    return nullptr;
  }
  return std::move(map).value();
}

}  // namespace hppm::cli
