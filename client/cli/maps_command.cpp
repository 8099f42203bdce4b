// `hppm maps list | upload FILE | show ID`: the server's map registry.
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "command.hpp"
#include "exit_codes.hpp"
#include "hppm/common/map_id.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/text.hpp"
#include "remote_support.hpp"

namespace hppm::cli {
namespace {

void printMapsHelp(std::ostream& out) {
  out << "Usage:\n"
         "  hppm [--domain N] maps list [--timeout S]\n"
         "  hppm [--domain N] maps upload FILE [--timeout S]\n"
         "  hppm [--domain N] maps show ID [--timeout S]\n"
         "\n"
         "The maps an hppmd server holds. `upload` sends a map file (hppm-map/1); its map id\n"
         "is the file's `name`, and uploading the same id again replaces the map (new\n"
         "version). `list` prints id, version, circle count and bounds, one map per line.\n"
         "`show` prints the map as an hppm-map/1 document.\n"
         "  --timeout S  seconds to wait for a server and for each answer (default 10)\n"
         "\n"
         "Exit status: 0 done; 2 usage error; 3 map file unreadable or invalid, map rejected\n"
         "by the server, or unknown map id; 5 no server answered in time; 9 internal error.\n";
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

int runMaps(const GlobalOptions& global, const std::vector<std::string>& argv) {
  std::string action;
  std::string operand;
  std::optional<double> timeout_s;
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
    if (action.empty()) throw UsageError("give list, upload FILE or show ID");
    if (action == "list") {
      if (!operand.empty()) throw UsageError("list takes no argument");
    } else if (action == "upload" || action == "show") {
      if (operand.empty()) {
        throw UsageError(action + (action == "upload" ? " needs a map FILE" : " needs a map ID"));
      }
    } else {
      throw UsageError("unknown maps action '" + action + "' (list, upload, show)");
    }
  } catch (const UsageError& e) {
    std::cerr << "hppm maps: error: " << e.what() << "\n(see hppm maps --help)\n";
    return kExitUsage;
  }

  // Read the file before waiting for a server: a bad file fails fast.
  std::optional<common::Map> upload;
  if (action == "upload") {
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
