#include "remote_support.hpp"

#include <ostream>

#include "exit_codes.hpp"

namespace hppm::cli {

std::chrono::milliseconds remoteTimeout(std::optional<double> seconds) {
  const double s = (seconds && *seconds > 0) ? *seconds : kDefaultRemoteTimeoutS;
  return std::chrono::milliseconds(static_cast<long long>(s * 1000.0 + 0.5));
}

std::optional<client::Client> connectToServer(const GlobalOptions& global,
                                              std::chrono::milliseconds timeout, const char* who,
                                              std::ostream& err, int& exit_code) {
  client::ClientOptions options;
  options.domain_id = global.domain.value_or(0);
  options.default_timeout = timeout;
  auto created = client::Client::create(options);
  if (!created) {
    err << who << ": error: cannot start DDS: " << created.status().message() << "\n";
    exit_code = kExitInternal;
    return std::nullopt;
  }
  client::Client c = std::move(created).value();
  if (const common::Status s = c.connect(timeout); !s) {
    err << who << ": error: " << s.message() << "\n";
    exit_code = kExitUnavailable;
    return std::nullopt;
  }
  exit_code = kExitOk;
  return c;
}

}  // namespace hppm::cli
