// hppm: the HPPM path planner's command-line client. Global flags, then a subcommand.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "exit_codes.hpp"

#ifndef HPPM_VERSION
#define HPPM_VERSION "unknown"
#endif

namespace {

using namespace hppm::cli;

void printHelp(std::ostream& out) {
  out << "hppm " HPPM_VERSION
         " - HPPM path planner (homotopy path planning, circular obstacles)\n"
         "\n"
         "Usage: hppm [GLOBAL OPTIONS] <command> [ARGS]\n"
         "       hppm <command> --help\n"
         "\n"
         "Commands:\n";
  for (const Command& c : commands()) {
    out << "  " << c.name << std::string(c.name.size() < 10 ? 10 - c.name.size() : 1, ' ')
        << c.summary << "\n";
  }
  out << "\n"
         "Global options:\n"
         "  --domain N   DDS domain id for commands that talk to hppmd\n"
         "  --help, -h   this text\n"
         "  --version    print the version\n"
         "\n"
         "Example:\n"
         "  hppm plan --local --map tests/data/maps/paper-200-s1.map.json \\\n"
         "            --start 0,0 --goal 1,1 --svg out/path.svg\n"
         "\n"
      << kExitCodeHelp;
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  GlobalOptions global;
  std::size_t i = 0;
  try {
    for (; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--help" || a == "-h" || a == "help") {
        if (a == "help" && i + 1 < args.size()) {
          for (const Command& c : commands()) {
            if (c.name == args[i + 1]) {
              c.help(std::cout);
              return kExitOk;
            }
          }
          throw UsageError("unknown command '" + args[i + 1] + "'");
        }
        printHelp(std::cout);
        return kExitOk;
      }
      if (a == "--version") {
        std::cout << "hppm " HPPM_VERSION "\n";
        return kExitOk;
      }
      if (a == "--domain" || a.rfind("--domain=", 0) == 0) {
        std::string value;
        if (a == "--domain") {
          if (i + 1 >= args.size()) throw UsageError("--domain needs a value");
          value = args[++i];
        } else {
          value = a.substr(9);
        }
        // DDS domain ids 0..232: the standard port mapping (7400 + 250 * id) has room for no more;
        // the same range hppmd accepts.
        global.domain = static_cast<unsigned>(parseUnsigned(value, "--domain", 232));
        continue;
      }
      if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
      break;
    }
    if (i >= args.size()) throw UsageError("no command given");
    for (const Command& c : commands()) {
      if (c.name == args[i]) {
        const std::vector<std::string> rest(args.begin() + static_cast<long>(i) + 1, args.end());
        return c.run(global, rest);
      }
    }
    throw UsageError("unknown command '" + args[i] + "'");
  } catch (const UsageError& e) {
    std::cerr << "hppm: error: " << e.what() << "\n(see hppm --help)\n";
    return kExitUsage;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "hppm: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "hppm: internal error\n";
  }
  return kExitInternal;
}
