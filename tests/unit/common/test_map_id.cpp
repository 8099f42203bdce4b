#include <gtest/gtest.h>

#include <string>

#include "hppm/common/map_id.hpp"
#include "hppm/common/text.hpp"

namespace hppm::common {
namespace {

TEST(MapId, AcceptsTheSafeSet) {
  for (const char* id : {"paper-200-s1", "a", "A.Z_0-9", "warehouse/level_2", "site.a/floor-1.v3",
                         ".hidden", "a/b/c/d", "x..y", "fault-900"}) {
    EXPECT_TRUE(validateMapId(id)) << id << ": " << validateMapId(id).toString();
  }
  EXPECT_TRUE(validateMapId(std::string(128, 'm')));
}

TEST(MapId, RefusalsNameTheFieldAndTheReason) {
  const struct {
    std::string id;
    StatusCode code;
    const char* message;
  } cases[] = {
      {"", StatusCode::InvalidRequest, "map_id: must not be empty"},
      {std::string(129, 'm'), StatusCode::RequestTooLarge,
       "map_id: 129 bytes exceed the limit of 128 bytes"},
      {"../x", StatusCode::InvalidRequest, "map_id: '..' path segment not allowed"},
      {"a/../../etc", StatusCode::InvalidRequest, "map_id: '..' path segment not allowed"},
      {"a/..", StatusCode::InvalidRequest, "map_id: '..' path segment not allowed"},
      {"a/./b", StatusCode::InvalidRequest, "map_id: '.' path segment not allowed"},
      {"/etc/passwd", StatusCode::InvalidRequest,
       "map_id: must not start with '/' (map ids are relative)"},
      {"a//b", StatusCode::InvalidRequest, "map_id: empty path segment (\"//\" or a trailing '/')"},
      {"a/", StatusCode::InvalidRequest, "map_id: empty path segment (\"//\" or a trailing '/')"},
      {"-rf", StatusCode::InvalidRequest, "map_id: must not start with '-'"},
      {"evil\nINFO forged", StatusCode::InvalidRequest,
       "map_id: byte 4 ('\\n') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)"},
      {"cr\r", StatusCode::InvalidRequest,
       "map_id: byte 2 ('\\r') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)"},
      {"\x1b[31mred", StatusCode::InvalidRequest,
       "map_id: byte 0 ('\\x1b') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)"},
      {"with space", StatusCode::InvalidRequest,
       "map_id: byte 4 (' ') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)"},
      {"caf\xc3\xa9", StatusCode::InvalidRequest,
       "map_id: byte 3 ('\\xc3') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)"},
      {std::string("nul\0x", 5), StatusCode::InvalidRequest,
       "map_id: byte 3 ('\\x00') is not allowed in a map id (allowed: A-Z a-z 0-9 . _ - /)"},
  };
  for (const auto& c : cases) {
    const Status s = validateMapId(c.id);
    EXPECT_EQ(s.code(), c.code) << escapeNonPrintable(c.id);
    EXPECT_EQ(s.message(), c.message) << escapeNonPrintable(c.id);
  }
}

TEST(MapId, FieldCodeAndLengthArePassedThrough) {
  const Status s = validateMapId("../x", "name", StatusCode::InvalidMap);
  EXPECT_EQ(s.code(), StatusCode::InvalidMap);
  EXPECT_EQ(s.message(), "name: '..' path segment not allowed");
  EXPECT_EQ(validateMapId("abcd", "map_id", StatusCode::InvalidRequest, 3).code(),
            StatusCode::RequestTooLarge);
  EXPECT_TRUE(validateMapId("abc", "map_id", StatusCode::InvalidRequest, 3));
}

TEST(Text, EscapesEverythingOutsidePrintableAscii) {
  EXPECT_EQ(escapeNonPrintable("plain text 123 ~!"), "plain text 123 ~!");
  EXPECT_EQ(escapeNonPrintable("a\nb\rc\td\\e"), "a\\nb\\rc\\td\\\\e");
  EXPECT_EQ(escapeNonPrintable("\x1b[2J\x7f"), "\\x1b[2J\\x7f");
  EXPECT_EQ(escapeNonPrintable(std::string("\0\xff", 2)), "\\x00\\xff");
  EXPECT_EQ(escapeNonPrintable("\xe2\x80\x93"), "\\xe2\\x80\\x93");  // UTF-8 too
  EXPECT_TRUE(isPlainPrintable("map 'x' v1: ok"));
  EXPECT_FALSE(isPlainPrintable("a\\b"));
  EXPECT_FALSE(isPlainPrintable("line\n"));
  // Every byte value: the escaped form is printable and has no line break.
  for (int b = 0; b < 256; ++b) {
    const std::string e = escapeNonPrintable(std::string(1, static_cast<char>(b)));
    for (const char c : e) {
      EXPECT_GE(static_cast<unsigned char>(c), 0x20) << b;
      EXPECT_LE(static_cast<unsigned char>(c), 0x7e) << b;
    }
  }
}

}  // namespace
}  // namespace hppm::common
