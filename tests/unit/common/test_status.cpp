#include <gtest/gtest.h>

#include <set>
#include <string>

#include "hppm/common/status.hpp"

namespace hppm::common {
namespace {

TEST(Status, NamesAreUniqueSnakeCaseAndKnown) {
  std::set<std::string> names;
  for (StatusCode code : kAllStatusCodes) {
    const std::string name(statusName(code));
    EXPECT_NE(name, "unknown_status") << static_cast<int>(code);
    EXPECT_FALSE(name.empty());
    for (char c : name) EXPECT_TRUE((c >= 'a' && c <= 'z') || c == '_') << name;
    EXPECT_TRUE(names.insert(name).second) << "duplicate name " << name;
  }
  EXPECT_EQ(names.size(), std::size(kAllStatusCodes));
}

TEST(Status, AllCodesListedInNumericOrder) {
  for (std::size_t i = 1; i < std::size(kAllStatusCodes); ++i) {
    EXPECT_LT(static_cast<int>(kAllStatusCodes[i - 1]), static_cast<int>(kAllStatusCodes[i]));
  }
}

TEST(Status, SpecificNames) {
  EXPECT_EQ(statusName(StatusCode::Ok), "ok");
  EXPECT_EQ(statusName(StatusCode::StartNotFree), "start_not_free");
  EXPECT_EQ(statusName(StatusCode::Timeout), "timeout");
  EXPECT_EQ(statusName(StatusCode::NoPath), "no_path");
  EXPECT_EQ(statusName(static_cast<StatusCode>(4242)), "unknown_status");
}

TEST(Status, MapV1Mapping) {
  for (StatusCode code : kAllStatusCodes) {
    const int v = static_cast<int>(code);
    const std::string_view s = mapV1StatusString(code);
    if (code == StatusCode::Ok) {
      EXPECT_EQ(s, "ok");
    } else if (code == StatusCode::NoPath) {
      EXPECT_EQ(s, "no_path");
    } else if (v >= 100 && v < 200) {
      EXPECT_EQ(s, "invalid_request") << statusName(code);
    } else {
      EXPECT_EQ(s, "failed") << statusName(code);
    }
  }
  EXPECT_EQ(mapV1StatusString(StatusCode::Timeout), "failed");
  EXPECT_EQ(mapV1StatusString(StatusCode::Busy), "failed");
  EXPECT_EQ(mapV1StatusString(StatusCode::InvalidMap), "invalid_request");
}

TEST(Status, ToString) {
  EXPECT_EQ(Status::ok().toString(), "ok");
  EXPECT_EQ(Status(StatusCode::Timeout, "after 5 ms").toString(), "timeout: after 5 ms");
  EXPECT_EQ(Status(StatusCode::Internal, "").toString(), "internal");
  EXPECT_TRUE(Status::ok());
  EXPECT_FALSE(Status(StatusCode::Failed, "x"));
}

TEST(Status, ResultHoldsValueOrError) {
  Result<int> good(7);
  ASSERT_TRUE(good);
  EXPECT_EQ(good.value(), 7);
  EXPECT_TRUE(good.status().isOk());
  Result<int> bad(Status(StatusCode::InvalidMap, "m"));
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), StatusCode::InvalidMap);
}

}  // namespace
}  // namespace hppm::common
