#pragma once
/// @file remote_support.hpp
/// Shared by the remote subcommands (status, maps, plan through hppmd): creating a
/// hppm::client::Client on the --domain given, waiting for a server, and the --timeout rule.
///
/// `--timeout S` is in seconds (decimal allowed) for every remote subcommand; it bounds the
/// wait for a server and each request. Default kDefaultRemoteTimeoutS.

#include <chrono>
#include <iosfwd>
#include <optional>

#include "command.hpp"
#include "hppm/client/client.hpp"

namespace hppm::cli {

inline constexpr double kDefaultRemoteTimeoutS = 10.0;

/// The timeout to use: `seconds` when given (> 0), else the default.
std::chrono::milliseconds remoteTimeout(std::optional<double> seconds);

/// Creates a client on global.domain (0 when not given) and waits up to `timeout` for a
/// server. On failure prints "<who>: error: ..." to `err` and returns nullopt; `exit_code`
/// is then kExitUnavailable (no server) or kExitInternal (DDS could not start).
std::optional<client::Client> connectToServer(const GlobalOptions& global,
                                              std::chrono::milliseconds timeout, const char* who,
                                              std::ostream& err, int& exit_code);

}  // namespace hppm::cli
