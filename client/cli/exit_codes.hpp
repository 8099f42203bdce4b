#pragma once
/// @file exit_codes.hpp
/// The `hppm` CLI's exit codes: part of its contract with scripts and tools (documented in
/// `hppm --help` and README.md). Never renumber.

namespace hppm::cli {

enum ExitCode : int {
  kExitOk = 0,           ///< everything asked for succeeded (every query ok)
  kExitQueryFailed = 1,  ///< ran, but at least one query is not ok (no_path, failed, ...)
  kExitUsage = 2,        ///< bad command line (unknown flag, malformed number, bad option)
  kExitBadInput = 3,     ///< a map or query file cannot be read or is invalid
  kExitOutputError = 4,  ///< an output file (e.g. --svg) cannot be written
  kExitUnavailable = 5,  ///< no hppmd server answered in time (remote subcommands)
  kExitServerLost = 6,   ///< the server went away (or began shutting down) mid-batch
  kExitInternal = 9,     ///< a bug: an unexpected internal error
  // 130 / 143 (128 + signal): `hppm plan` interrupted by SIGINT / SIGTERM (interrupt.hpp).
};

/// The exit-code table as printed by `hppm --help`.
inline constexpr const char* kExitCodeHelp =
    "Exit codes:\n"
    "  0  success (every query ok)\n"
    "  1  at least one query not ok (no_path, failed, invalid start/goal...); results printed\n"
    "  2  usage error (unknown flag, malformed value, option out of range)\n"
    "  3  map or query file unreadable or invalid (the message names the field)\n"
    "  4  an output file (--svg) cannot be written\n"
    "  5  no hppmd server answered in time (remote subcommands); nothing was planned\n"
    "  6  the server was lost or began shutting down mid-batch: the results that arrived\n"
    "     are printed, every other query is reported shutting_down with the reason\n"
    "  130, 143  hppm plan interrupted by SIGINT / SIGTERM: complete results printed, the\n"
    "     rest reported cancelled\n"
    "  9  internal error\n";

}  // namespace hppm::cli
