// `hppm plan`: argument parsing, input loading and dispatch (local or through hppmd).
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "args.hpp"
#include "command.hpp"
#include "exit_codes.hpp"
#include "grid_support.hpp"
#include "hppm/common/map_io.hpp"
#include "interrupt.hpp"
#include "plan_support.hpp"

namespace hppm::cli {
namespace {

using namespace hppm::common;

void printPlanHelp(std::ostream& out) {
  out << "Usage:\n"
         "  hppm plan --local --map FILE --start X,Y --goal X,Y [options]\n"
         "  hppm plan --local --map FILE --queries FILE [options]\n"
         "  hppm [--domain N] plan --map ID (--start X,Y --goal X,Y | --queries FILE) [options]\n"
         "\n"
         "Plans collision-free paths with the HPPM planner. --local runs the planning core\n"
         "in this process on a map file; without --local the hppmd server plans on the map\n"
         "it holds under ID (see hppm maps), with identical paths for identical inputs.\n"
         "\n"
         "Input:\n"
         "  --local                 plan in-process on a map file\n"
         "  --map FILE              map file (hppm-map/1, see formats/map-v1.md), or with\n"
         "                          --local an occupancy grid: a ROS map_server .yaml or a\n"
         "                          MovingAI .map (formats/occupancy-grids.md); results are in\n"
         "                          the map's world coordinates, every path checked on the grid\n"
         "  --start X,Y --goal X,Y  one query\n"
         "  --queries FILE          a batch (hppm-queries/1); results in query order\n"
         "Output:\n"
         "  --json                  one map-v1 path result JSON object per line, per query\n"
         "                          (keys status, path, length, steps, time_ms, message)\n"
         "                          default: human-readable summary lines\n"
         "  --svg FILE              draw the map, start/goal, path(s) and failed tracks\n"
         "Planner options:\n"
         "  --strategy NAME         direct | paper | robust (default robust)\n"
         "  --deadline-ms N         wall-clock budget per query in ms, 0 = none (default "
      << kDefaultDeadlineMs
      << ")\n"
         "  --max-steps N           step limit per traced curve (default automatic)\n"
         "  --obstacle-repulsion P  |p_i| of every circle, normalised units (default automatic)\n"
         "  --wall-repulsion P      |p_i| of the four walls (default automatic)\n"
         "  --threads N             local planning threads (default: number of cores)\n"
         "  --timeout S             remote: seconds to wait for the server (default 10)\n"
         "Occupancy-grid maps (--local --map FILE.yaml|FILE.map):\n"
      << kGridFlagsHelp
      << "  (--robot-radius is required)\n"
         "\n"
         "Exit status: 0 every query ok; 1 some query not ok; 2 usage error; 3 bad map or\n"
         "query file; 4 --svg cannot be written; 5 no server answered; 6 server lost\n"
         "mid-batch; 9 internal error; 130/143 interrupted by SIGINT/SIGTERM (see hppm --help).\n"
         "Results are printed as they complete, in query order. On SIGINT/SIGTERM the complete\n"
         "results are printed and the rest reported cancelled (a second signal ends at once).\n";
}

PlanArgs parsePlanArgs(const std::vector<std::string>& args, bool& help) {
  PlanArgs a;
  a.threads = std::max(1u, std::thread::hardware_concurrency());
  ArgReader in(args);
  std::optional<std::string> v;
  while (in.next()) {
    if (in.is("--help") || in.is("-h")) {
      help = true;
      return a;
    }
    if (in.is("--local")) {
      a.local = true;
    } else if (in.is("--json")) {
      a.json = true;
    } else if ((v = in.value("--map"))) {
      a.map = *v;
    } else if ((v = in.value("--start"))) {
      a.start = parsePoint(*v, "--start");
    } else if ((v = in.value("--goal"))) {
      a.goal = parsePoint(*v, "--goal");
    } else if ((v = in.value("--queries"))) {
      a.queries_file = *v;
    } else if ((v = in.value("--svg"))) {
      a.svg_file = *v;
    } else if ((v = in.value("--strategy"))) {
      const auto s = parseStrategy(*v);
      if (!s) throw UsageError("--strategy: expected direct, paper or robust (got '" + *v + "')");
      a.options.strategy = *s;
    } else if ((v = in.value("--deadline-ms"))) {
      a.options.deadline_ms = parseDouble(*v, "--deadline-ms");
      if (a.options.deadline_ms < 0) {
        throw UsageError("--deadline-ms: must be >= 0 (got " + *v + ")");
      }
    } else if ((v = in.value("--max-steps"))) {
      a.options.max_steps =
          static_cast<std::uint32_t>(parseUnsigned(*v, "--max-steps", 0xffffffffu));
    } else if ((v = in.value("--obstacle-repulsion"))) {
      a.options.obstacle_repulsion = parseDouble(*v, "--obstacle-repulsion");
    } else if ((v = in.value("--wall-repulsion"))) {
      a.options.wall_repulsion = parseDouble(*v, "--wall-repulsion");
    } else if ((v = in.value("--threads"))) {
      a.threads = static_cast<unsigned>(parseUnsigned(*v, "--threads", 256));
      if (a.threads == 0) throw UsageError("--threads: must be >= 1");
    } else if ((v = in.value("--timeout"))) {
      a.timeout_s = parseDouble(*v, "--timeout");
      if (*a.timeout_s <= 0) throw UsageError("--timeout: must be > 0 seconds");
    } else if (readGridFlag(in, a.grid)) {
      // an occupancy-grid flag
    } else {
      in.unknown();
    }
  }
  if (a.map.empty()) throw UsageError("--map is required");
  if (isGridFile(a.map)) {
    if (!a.local) {
      throw UsageError(
          "an occupancy-grid file plans with --local; for hppmd, upload it first "
          "(hppm maps upload " +
          a.map + " --robot-radius R) and plan on its id");
    }
    if (!a.grid.robot_radius) {
      throw UsageError(
          "--robot-radius R is required with an occupancy-grid map (metres; cells "
          "for a MovingAI .map)");
    }
  } else if (a.grid.robot_radius || !a.grid.name.empty() || a.grid.tolerance != 0 ||
             a.grid.unknown != UnknownPolicy::Obstacle) {
    throw UsageError(
        "--robot-radius, --unknown, --tolerance and --name go with an occupancy-grid --map "
        "(.yaml or .map); a map file carries its own robot_radius");
  }
  const bool single = a.start || a.goal;
  if (single && !a.queries_file.empty()) {
    throw UsageError("give either --start/--goal or --queries, not both");
  }
  if (!single && a.queries_file.empty()) throw UsageError("give --start and --goal, or --queries");
  if (single && !(a.start && a.goal)) throw UsageError("--start and --goal go together");
  if (const Status s = validateOptions(a.options); !s) throw UsageError(s.message());
  return a;
}

int runLocalPlan(const PlanArgs& args) {
  std::shared_ptr<const GridMap> grid;
  Result<Map> map = Status{StatusCode::InvalidMap, ""};
  if (isGridFile(args.map)) {
    int code = kExitOk;
    grid = loadGridMap(args.map, args.grid, "hppm", std::cerr, code);
    if (!grid) return code;
    map = grid->prepared().map();
  } else {
    map = loadMapFile(args.map);
  }
  if (!map) {
    std::cerr << "hppm: error: " << map.status().message() << "\n";
    return kExitBadInput;
  }
  std::vector<Query> queries;
  if (!args.queries_file.empty()) {
    Result<QuerySet> set = loadQueriesFile(args.queries_file);
    if (!set) {
      std::cerr << "hppm: error: " << set.status().message() << "\n";
      return kExitBadInput;
    }
    if (!set.value().map.empty() && set.value().map != map.value().name) {
      std::cerr << "hppm: warning: " << args.queries_file << " is for map '" << set.value().map
                << "', planning on '" << map.value().name << "'\n";
    }
    queries = std::move(set.value().queries);
  } else {
    queries.push_back({*args.start, *args.goal});
  }

  std::shared_ptr<const PreparedMap> prepared;
  if (!grid) {
    auto built = PreparedMap::build(map.value());
    if (!built) {
      std::cerr << "hppm: error: " << args.map << ": " << built.status().message() << "\n";
      return kExitBadInput;
    }
    prepared = std::move(built).value();
  }
  // Results print as they complete (in query order); SIGINT/SIGTERM cancels the queries
  // still running, which are then reported cancelled.
  InterruptGuard interrupt;
  ResultPrinter printer(map.value(), queries, args, std::cout);
  CancelToken cancel;
  std::atomic<bool> done{false};
  std::thread planner([&] {
    if (grid) {
      (void)planLocally(*grid, queries, args, &printer, cancel);
    } else {
      (void)planLocally(*prepared, queries, args, &printer, cancel);
    }
    done.store(true);
  });
  int signal = 0;
  while (!done.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (signal == 0 && (signal = InterruptGuard::received()) != 0) cancel.cancel();
  }
  planner.join();
  if (signal == 0) signal = InterruptGuard::received();
  const int code = printer.finish(StatusCode::Internal, "no result", std::cerr, grid.get());
  if (signal != 0) {
    std::cerr << "hppm plan: interrupted by " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
              << ": queries not yet started were cancelled\n";
    return interruptedExitCode(signal);
  }
  return code;
}

int runPlan(const GlobalOptions& global, const std::vector<std::string>& argv) {
  PlanArgs args;
  try {
    bool help = false;
    args = parsePlanArgs(argv, help);
    if (help) {
      printPlanHelp(std::cout);
      return kExitOk;
    }
  } catch (const UsageError& e) {
    std::cerr << "hppm plan: error: " << e.what() << "\n(see hppm plan --help)\n";
    return kExitUsage;
  }
  return args.local ? runLocalPlan(args) : runRemotePlan(global, args);
}

}  // namespace

const Command& planCommand() {
  static const Command command{"plan", "plan paths on a map (--local: in-process)", &runPlan,
                               &printPlanHelp};
  return command;
}

}  // namespace hppm::cli
