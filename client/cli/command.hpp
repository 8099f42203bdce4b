#pragma once
/// @file command.hpp
/// Subcommand registry of the `hppm` CLI. Each subcommand lives in its own file and is
/// listed once in commands.cpp; main.cpp parses the global flags and dispatches.
///
/// Adding a subcommand: write `foo_command.cpp` defining `const Command& fooCommand()`,
/// declare it below, add it to the list in commands.cpp and the file to CMakeLists.txt.

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace hppm::cli {

/// Flags given before the subcommand (`hppm [GLOBAL FLAGS] <command> ...`).
struct GlobalOptions {
  /// --domain N: DDS domain id for commands that talk to hppmd (unset: the default domain).
  std::optional<unsigned> domain;
};

/// One subcommand.
struct Command {
  std::string_view name;     ///< e.g. "plan"
  std::string_view summary;  ///< one line for `hppm --help`
  /// Runs the command with the arguments after its name. @return an ExitCode.
  int (*run)(const GlobalOptions& global, const std::vector<std::string>& args);
  /// Prints `hppm <name> --help`.
  void (*help)(std::ostream& out);
};

/// Every subcommand, in the order `hppm --help` lists them.
const std::vector<Command>& commands();

const Command& planCommand();
const Command& statusCommand();  // remote (client work): status_command.cpp
const Command& mapsCommand();    // remote (client work): maps_command.cpp

}  // namespace hppm::cli
