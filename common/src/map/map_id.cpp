#include "hppm/common/map_id.hpp"

#include <algorithm>
#include <string>

#include "hppm/common/text.hpp"

namespace hppm::common {
namespace {

bool safe(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-' || c == '/';
}

}  // namespace

Status validateMapId(std::string_view id, std::string_view field, StatusCode invalid_code,
                     std::size_t max_length) {
  const std::string name(field);
  const auto invalid = [&](const std::string& what) {
    return Status{invalid_code, name + ": " + what};
  };
  if (id.empty()) return invalid("must not be empty");
  if (id.size() > max_length) {
    return {StatusCode::RequestTooLarge, name + ": " + std::to_string(id.size()) +
                                             " bytes exceed the limit of " +
                                             std::to_string(max_length) + " bytes"};
  }
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (!safe(id[i])) {
      std::string what = "byte ";
      what += std::to_string(i);
      what += " ('";
      what += escapeNonPrintable(id.substr(i, 1));
      what += "') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)";
      return invalid(what);
    }
  }
  if (id.front() == '/') return invalid("must not start with '/' (map ids are relative)");
  if (id.front() == '-') return invalid("must not start with '-'");
  std::size_t begin = 0;
  while (begin <= id.size()) {
    const std::size_t end = std::min(id.find('/', begin), id.size());
    const std::string_view segment = id.substr(begin, end - begin);
    if (segment.empty()) return invalid("empty path segment (\"//\" or a trailing '/')");
    if (segment == "." || segment == "..") {
      std::string what = "'";  // appended piecewise: GCC 12 warns falsely on "lit" + string&&
      what += segment;
      what += "' path segment not allowed";
      return invalid(what);
    }
    begin = end + 1;
  }
  return Status::ok();
}

}  // namespace hppm::common
