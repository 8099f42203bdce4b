#include "hppm/ros2/names.hpp"

#include <cstdio>

namespace hppm::ros2 {

namespace {

// Room for the "rq"/"rr" prefix and "Request"/"Reply" suffix within rmw's 255-byte limit on
// DDS topic names, with margin.
constexpr std::size_t kMaxNameBytes = 200;

common::Status invalid(std::string_view what, const std::string& why, std::string_view got) {
  return {common::StatusCode::InvalidRequest,
          std::string(what) + ": " + why + " (got \"" + std::string(got) + "\")"};
}

bool isTokenChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

}  // namespace

common::Result<std::string> fullyQualifiedName(std::string_view name, std::string_view what) {
  if (name.empty()) return invalid(what, "must not be empty", name);
  std::string fq;
  fq.reserve(name.size() + 1);
  if (name.front() != '/') fq.push_back('/');
  fq.append(name);
  if (fq.size() > kMaxNameBytes) {
    return invalid(what, "longer than " + std::to_string(kMaxNameBytes) + " bytes", name);
  }
  if (fq.size() == 1) return invalid(what, "must name a topic, not the root namespace", name);
  if (fq.back() == '/') return invalid(what, "must not end with '/'", name);
  bool token_start = true;
  for (std::size_t i = 1; i < fq.size(); ++i) {
    const char c = fq[i];
    if (c == '/') {
      if (token_start) return invalid(what, "must not contain \"//\"", name);
      token_start = true;
      continue;
    }
    if (!isTokenChar(c)) {
      return invalid(what, "may contain only letters, digits, '_' and '/'", name);
    }
    if (token_start && c >= '0' && c <= '9') {
      return invalid(what, "a name token must not start with a digit", name);
    }
    token_start = false;
  }
  return fq;
}

std::string topicDdsName(std::string_view fq_name) {
  return "rt" + std::string(fq_name);
}

std::string requestDdsName(std::string_view fq_name) {
  return "rq" + std::string(fq_name) + "Request";
}

std::string replyDdsName(std::string_view fq_name) {
  return "rr" + std::string(fq_name) + "Reply";
}

ServiceId makeServiceId(const std::array<std::uint8_t, 16>& participant_guid,
                        std::uint32_t counter) {
  ServiceId id{};
  for (std::size_t i = 0; i < 12; ++i) id[i] = participant_guid[i];
  for (std::size_t i = 0; i < 4; ++i) {
    id[12 + i] = static_cast<std::uint8_t>(counter >> (24 - 8 * i));
  }
  return id;
}

std::string serviceIdString(const ServiceId& id) {
  std::string s;
  char buf[4];
  std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned>(id[0]));
  s += buf;
  for (std::size_t i = 1; i < id.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%x", static_cast<unsigned>(id[i]));
    s += '.';
    s += buf;
  }
  return s;
}

std::string serviceUserData(const ServiceId& id) {
  return "serviceid=" + serviceIdString(id) + ";";
}

std::string clientUserData(const ServiceId& id) {
  return "clientid=" + serviceIdString(id) + ";";
}

std::optional<std::string> userDataValue(std::string_view user_data, std::string_view key) {
  std::size_t pos = 0;
  while (pos < user_data.size()) {
    std::size_t end = user_data.find(';', pos);
    if (end == std::string_view::npos) end = user_data.size();
    const std::string_view pair = user_data.substr(pos, end - pos);
    const std::size_t eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == key) {
      return std::string(pair.substr(eq + 1));
    }
    pos = end + 1;
  }
  return std::nullopt;
}

}  // namespace hppm::ros2
