// `hppm maps list | upload FILE | show ID`: the server's map registry; `hppm maps import
// FILE`: an occupancy grid converted to a map file, locally.
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "command.hpp"
#include "exit_codes.hpp"
#include "grid_support.hpp"
#include "hppm/common/map_id.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/svg.hpp"
#include "hppm/common/text.hpp"
#include "remote_support.hpp"

namespace hppm::cli {
namespace {

void printMapsHelp(std::ostream& out) {
  out << "Usage:\n"
         "  hppm maps import GRID -o OUT.map.json [--svg FILE] [grid options]\n"
         "  hppm [--domain N] maps list [--timeout S]\n"
         "  hppm [--domain N] maps upload FILE [--timeout S]\n"
         "  hppm [--domain N] maps upload GRID --robot-radius R [grid options] [--timeout S]\n"
         "  hppm [--domain N] maps show ID [--timeout S]\n"
         "\n"
         "`import` converts an occupancy grid (GRID: a ROS map_server .yaml with its PGM/PNG\n"
         "image, or a MovingAI .map; see formats/occupancy-grids.md) into circles, writes the\n"
         "hppm-map/1 file and prints cells, blocked cells, circles, the largest intrusion\n"
         "into free space and the time. No server is needed.\n"
         "The other actions use the maps an hppmd server holds. `upload` sends a map file\n"
         "(hppm-map/1), or converts a GRID here and sends its circles; the map id is the\n"
         "file's `name` (a GRID's: --name or its file name), and uploading the same id again\n"
         "replaces the map (new version). `list` prints id, version, circle count and\n"
         "bounds, one map per line. `show` prints the map as an hppm-map/1 document.\n"
         "  -o, --output FILE       import: the map file to write\n"
         "  --svg FILE              import: draw the grid and its circles\n"
         "  --timeout S             seconds to wait for a server and for each answer (default 10)\n"
         "Grid options:\n"
      << kGridFlagsHelp
      << "\n"
         "Exit status: 0 done; 2 usage error; 3 map file unreadable or invalid, map rejected\n"
         "by the server, or unknown map id; 4 output file cannot be written; 5 no server\n"
         "answered in time; 9 internal error.\n";
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

int runImport(const std::string& file, const GridFlags& flags, const std::string& output,
              const std::string& svg) {
  int code = kExitOk;
  auto grid = loadGridMap(file, flags, "hppm maps", std::cerr, code);
  if (!grid) return code;
  const common::GridCoverStats& st = grid->coverStats();
  const common::OccupancyGrid& g = grid->grid();
  const common::Map& map = grid->prepared().map();
  if (const common::Status s = common::writeTextFile(output, common::serializeMap(map) + "\n");
      !s) {
    std::cerr << "hppm maps: error: " << s.message() << "\n";
    return kExitOutputError;
  }
  std::cout << "imported " << file << " as '" << map.name << "'\n"
            << "  cells " << st.cells << " (" << g.width << " x " << g.height << " at "
            << fmt(g.resolution) << ", origin (" << fmt(g.origin.x) << ", " << fmt(g.origin.y)
            << "))\n"
            << "  blocked cells " << st.blocked_cells << " (occupied " << st.occupied_cells
            << ", unknown " << st.unknown_cells << " as "
            << common::unknownPolicyName(grid->unknownPolicy()) << "), free " << st.free_cells
            << "\n"
            << "  circles " << st.circles << " ("
            << fmt(st.blocked_cells > 0 ? static_cast<double>(st.circles) / st.blocked_cells : 0.0)
            << " per blocked cell)\n"
            << "  largest intrusion into free space " << fmt(st.max_intrusion) << " (tolerance "
            << fmt(st.tolerance) << ")\n"
            << "  passages the robot fits through reopened by a lower tolerance "
            << st.passages_tightened << " (still closed " << st.passages_still_closed << ")\n"
            << "  robot radius " << fmt(grid->robotRadius()) << "\n"
            << "  time " << fmt(st.time_ms) << " ms\n"
            << "wrote " << output << "\n";
  if (!svg.empty()) {
    common::SvgOptions options;
    options.grid = &g;
    options.grid_unknown = grid->unknownPolicy();
    options.title = map.name + "  (" + std::to_string(st.circles) + " circles)";
    if (const common::Status s = common::writeTextFile(svg, common::renderSvg(map, {}, options));
        !s) {
      std::cerr << "hppm maps: error: " << s.message() << "\n";
      return kExitOutputError;
    }
    std::cout << "svg written to " << svg << "\n";
  }
  return kExitOk;
}

int runMaps(const GlobalOptions& global, const std::vector<std::string>& argv) {
  std::string action;
  std::string operand;
  std::optional<double> timeout_s;
  GridFlags grid_flags;
  std::string output_file;
  std::string svg_file;
  try {
    ArgReader in(argv);
    std::optional<std::string> v;
    while (in.next()) {
      if (in.is("--help") || in.is("-h")) {
        printMapsHelp(std::cout);
        return kExitOk;
      } else if ((v = in.value("--timeout"))) {
        timeout_s = parseDouble(*v, "--timeout");
        if (*timeout_s <= 0) throw UsageError("--timeout: must be > 0 seconds");
      } else if ((v = in.value("-o")) || (v = in.value("--output"))) {
        output_file = *v;
      } else if ((v = in.value("--svg"))) {
        svg_file = *v;
      } else if (readGridFlag(in, grid_flags)) {
        // a grid flag
      } else if (!in.current().empty() && in.current()[0] == '-') {
        in.unknown();
      } else if (action.empty()) {
        action = in.current();
      } else if (operand.empty()) {
        operand = in.current();
      } else {
        throw UsageError("unexpected argument '" + in.current() + "'");
      }
    }
    if (action.empty()) throw UsageError("give import GRID, list, upload FILE or show ID");
    if (action == "import") {
      if (operand.empty()) throw UsageError("import needs a GRID file (.yaml or .map)");
      if (!isGridFile(operand)) {
        throw UsageError("import: '" + operand +
                         "' is not an occupancy grid (expected a map_server .yaml or a MovingAI "
                         ".map)");
      }
      if (output_file.empty()) throw UsageError("import needs -o OUT.map.json");
    } else if (!output_file.empty() || !svg_file.empty()) {
      throw UsageError("-o and --svg go with import");
    }
    if (action == "upload" && isGridFile(operand) && !grid_flags.robot_radius) {
      throw UsageError("upload of an occupancy grid needs --robot-radius R (map units)");
    }
    if (action == "import") {
      // checked above
    } else if (action == "list") {
      if (!operand.empty()) throw UsageError("list takes no argument");
    } else if (action == "upload" || action == "show") {
      if (operand.empty()) {
        throw UsageError(action + (action == "upload" ? " needs a map FILE" : " needs a map ID"));
      }
    } else {
      throw UsageError("unknown maps action '" + action + "' (import, list, upload, show)");
    }
  } catch (const UsageError& e) {
    std::cerr << "hppm maps: error: " << e.what() << "\n(see hppm maps --help)\n";
    return kExitUsage;
  }

  if (action == "import") return runImport(operand, grid_flags, output_file, svg_file);

  // Read the file before waiting for a server: a bad file fails fast.
  std::optional<common::Map> upload;
  if (action == "upload" && isGridFile(operand)) {
    int code = kExitOk;
    auto grid = loadGridMap(operand, grid_flags, "hppm maps", std::cerr, code);
    if (!grid) return code;
    upload = grid->prepared().map();
    std::cout << "converted " << operand << ": " << grid->coverStats().circles
              << " circles, largest intrusion " << fmt(grid->coverStats().max_intrusion)
              << ", robot radius " << fmt(grid->robotRadius()) << "\n";
  } else if (action == "upload") {
    auto map = common::loadMapFile(operand);
    if (!map) {
      std::cerr << "hppm maps: error: " << map.status().message() << "\n";
      return kExitBadInput;
    }
    // The file's name is the map id: the server would refuse an unsafe one the same way.
    if (const common::Status s =
            common::validateMapId(map.value().name, "name", common::StatusCode::InvalidMap);
        !s) {
      std::cerr << "hppm maps: error: " << operand << ": " << s.message() << "\n";
      return kExitBadInput;
    }
    upload = std::move(map).value();
  }

  const auto timeout = remoteTimeout(timeout_s);
  int code = kExitOk;
  auto client = connectToServer(global, timeout, "hppm maps", std::cerr, code);
  if (!client) return code;

  if (action == "upload") {
    auto version = client->uploadMap(*upload, timeout);
    if (!version) {
      const auto c = version.status().code();
      std::cerr << "hppm maps: error: upload of '" << upload->name
                << "' failed: " << version.status().toString() << "\n";
      return (c == common::StatusCode::Timeout || c == common::StatusCode::ShuttingDown)
                 ? kExitUnavailable
                 : kExitBadInput;
    }
    std::cout << "uploaded " << upload->name << " version " << version.value() << " ("
              << upload->circles.size() << " circles)\n";
    return kExitOk;
  }
  if (action == "list") {
    auto maps = client->listMaps(timeout);
    if (!maps) {
      std::cerr << "hppm maps: error: " << maps.status().message() << "\n";
      return kExitUnavailable;
    }
    for (const client::MapInfo& m : maps.value()) {
      // Ids come from the server: printed escaped, so no byte can drive the terminal.
      std::cout << common::escapeNonPrintable(m.id) << "  version " << m.version << "  "
                << m.circles << " circles  bounds [" << fmt(m.bounds.min.x) << ", "
                << fmt(m.bounds.min.y) << "] - [" << fmt(m.bounds.max.x) << ", "
                << fmt(m.bounds.max.y) << "]  robot radius " << fmt(m.robot_radius) << "\n";
    }
    return kExitOk;
  }
  auto map = client->getMap(operand, timeout);
  if (!map) {
    std::cerr << "hppm maps: error: " << map.status().message() << "\n";
    return map.status().code() == common::StatusCode::UnknownMap ? kExitBadInput : kExitUnavailable;
  }
  std::cout << common::serializeMap(map.value()) << "\n";
  return kExitOk;
}

}  // namespace

const Command& mapsCommand() {
  static const Command command{"maps", "list, upload or show the maps an hppmd server holds",
                               &runMaps, &printMapsHelp};
  return command;
}

}  // namespace hppm::cli
