#include "hppm/server/log_format.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string_view>

#include "hppm/common/text.hpp"

namespace hppm::server {
namespace {

/// Escapes the message, then formats it with the wrapped pattern formatter. The common case
/// (a plain message) costs one scan and no copy.
class EscapingFormatter final : public spdlog::formatter {
 public:
  explicit EscapingFormatter(std::unique_ptr<spdlog::formatter> inner) : inner_(std::move(inner)) {}

  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    const std::string_view payload(msg.payload.data(), msg.payload.size());
    if (common::isPlainPrintable(payload)) {
      inner_->format(msg, dest);
      return;
    }
    const std::string escaped = common::escapeNonPrintable(payload);
    spdlog::details::log_msg copy = msg;
    copy.payload = spdlog::string_view_t(escaped.data(), escaped.size());
    inner_->format(copy, dest);
  }

  std::unique_ptr<spdlog::formatter> clone() const override {
    return std::make_unique<EscapingFormatter>(inner_->clone());
  }

 private:
  std::unique_ptr<spdlog::formatter> inner_;
};

}  // namespace

void useEscapingFormat(spdlog::logger& logger, const std::string& pattern) {
  logger.set_formatter(
      std::make_unique<EscapingFormatter>(std::make_unique<spdlog::pattern_formatter>(pattern)));
}

}  // namespace hppm::server
