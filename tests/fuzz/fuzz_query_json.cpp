// libFuzzer harness: the query-file parser (hppm-queries/1, common::parseQueries) and the
// path-result line parser (common::parsePathResult). The first byte picks the parser. Any
// input gives a value or a Status with a message; accepted queries are finite; an accepted
// path result re-serialises (pathResultJson) to a line that parses again to the same fields.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "hppm/common/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hppm::common;
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if ((data[0] & 1) == 0) {
    Result<QuerySet> set = parseQueries(text);
    if (!set) {
      FUZZ_CHECK(!set.status().message().empty());
      return 0;
    }
    for (const Query& q : set.value().queries) {
      FUZZ_CHECK(std::isfinite(q.start.x) && std::isfinite(q.start.y));
      FUZZ_CHECK(std::isfinite(q.goal.x) && std::isfinite(q.goal.y));
    }
    return 0;
  }
  Result<PlanResult> r = parsePathResult(text);
  if (!r) {
    FUZZ_CHECK(!r.status().message().empty());
    return 0;
  }
  Result<PlanResult> again = parsePathResult(pathResultJson(r.value()));
  FUZZ_CHECK(again.isOk());
  FUZZ_CHECK(again.value().status == r.value().status);
  FUZZ_CHECK(again.value().path.size() == r.value().path.size());
  FUZZ_CHECK(again.value().steps == r.value().steps);
  return 0;
}
