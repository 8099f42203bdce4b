// The IDL constants (generated hppm.h) and the C++ enums must be the same lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "hppm.h"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/status.hpp"
#include "hppm/dds/convert.hpp"

namespace {

struct IdlConstant {
  const char* name;  // without the STATUS_ prefix
  unsigned value;
};

#define HPPM_IDL_STATUS(n)  \
  IdlConstant {             \
#n, hppm_idl_STATUS_##n \
  }
// Every STATUS_* constant of idl/hppm.idl. Adding one there without adding it here fails
// the count check below against the number of `const unsigned short STATUS_` lines.
const std::vector<IdlConstant> kIdlStatus = {
    HPPM_IDL_STATUS(OK),
    HPPM_IDL_STATUS(INVALID_REQUEST),
    HPPM_IDL_STATUS(INVALID_MAP),
    HPPM_IDL_STATUS(UNKNOWN_MAP),
    HPPM_IDL_STATUS(START_NOT_FREE),
    HPPM_IDL_STATUS(GOAL_NOT_FREE),
    HPPM_IDL_STATUS(REQUEST_TOO_LARGE),
    HPPM_IDL_STATUS(INVALID_OPTION),
    HPPM_IDL_STATUS(MAP_VERSION_MISMATCH),
    HPPM_IDL_STATUS(NO_PATH),
    HPPM_IDL_STATUS(FAILED),
    HPPM_IDL_STATUS(STEP_LIMIT),
    HPPM_IDL_STATUS(TIMEOUT),
    HPPM_IDL_STATUS(CANCELLED),
    HPPM_IDL_STATUS(CORRECTOR_DIVERGED),
    HPPM_IDL_STATUS(SINGULAR_JACOBIAN),
    HPPM_IDL_STATUS(PREDICTOR_BLOCKED),
    HPPM_IDL_STATUS(REVERSION),
    HPPM_IDL_STATUS(STAGNATION),
    HPPM_IDL_STATUS(LAMBDA_DIVERGED),
    HPPM_IDL_STATUS(INVALID_PATH),
    HPPM_IDL_STATUS(BUSY),
    HPPM_IDL_STATUS(SHUTTING_DOWN),
    HPPM_IDL_STATUS(MAP_MEMORY_FULL),
    HPPM_IDL_STATUS(INTERNAL),
};
#undef HPPM_IDL_STATUS

std::string upper(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return out;
}

}  // namespace

TEST(IdlConstants, EveryStatusCodeHasTheSameIdlConstant) {
  for (hppm::common::StatusCode code : hppm::common::kAllStatusCodes) {
    const std::string name = upper(hppm::common::statusName(code));
    const auto it = std::find_if(kIdlStatus.begin(), kIdlStatus.end(),
                                 [&](const IdlConstant& c) { return name == c.name; });
    ASSERT_NE(it, kIdlStatus.end()) << "no IDL constant STATUS_" << name;
    EXPECT_EQ(it->value, static_cast<unsigned>(code)) << name;
  }
}

TEST(IdlConstants, EveryIdlConstantIsAStatusCode) {
  for (const IdlConstant& c : kIdlStatus) {
    const auto it = std::find_if(
        std::begin(hppm::common::kAllStatusCodes), std::end(hppm::common::kAllStatusCodes),
        [&](hppm::common::StatusCode code) { return static_cast<unsigned>(code) == c.value; });
    ASSERT_NE(it, std::end(hppm::common::kAllStatusCodes)) << "STATUS_" << c.name;
    EXPECT_EQ(upper(hppm::common::statusName(*it)), c.name);
    EXPECT_TRUE(hppm::dds::isKnownStatusCode(static_cast<std::uint16_t>(c.value)));
  }
  EXPECT_EQ(kIdlStatus.size(), std::size(hppm::common::kAllStatusCodes));
}

TEST(IdlConstants, IdlFileHasNoOtherStatusConstants) {
  // Counts the STATUS_ constants in the IDL source so the table above cannot fall behind.
  FILE* f = std::fopen(HPPM_IDL_FILE, "r");
  ASSERT_NE(f, nullptr) << HPPM_IDL_FILE;
  char line[512];
  std::size_t count = 0;
  while (std::fgets(line, sizeof line, f)) {
    if (std::string(line).find("const unsigned short STATUS_") != std::string::npos) ++count;
  }
  std::fclose(f);
  EXPECT_EQ(count, kIdlStatus.size());
}

TEST(IdlConstants, UnknownCodesAreRejected) {
  EXPECT_FALSE(hppm::dds::isKnownStatusCode(1));
  EXPECT_FALSE(hppm::dds::isKnownStatusCode(299));
  EXPECT_FALSE(hppm::dds::isKnownStatusCode(65535));
}

TEST(IdlConstants, StrategyCodesEqualStrategy) {
  using hppm::common::Strategy;
  EXPECT_EQ(hppm_idl_STRATEGY_DIRECT, static_cast<unsigned>(Strategy::Direct));
  EXPECT_EQ(hppm_idl_STRATEGY_PAPER, static_cast<unsigned>(Strategy::Paper));
  EXPECT_EQ(hppm_idl_STRATEGY_ROBUST, static_cast<unsigned>(Strategy::Robust));
}
