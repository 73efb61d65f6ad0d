// The JSON writer of every torrt output: exact bytes for the cases that once went wrong.
#include "torrt/core/json.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

using torrt::Json;
using torrt::jsonEscape;

TEST(Json, UnsignedSeedsKeepTheirFullRange) {
  // A 64-bit seed at or above 2^63 must not come out negative.
  EXPECT_EQ(Json(std::numeric_limits<std::uint64_t>::max()).dump(), "18446744073709551615\n");
  EXPECT_EQ(Json(std::uint64_t{1} << 63).dump(), "9223372036854775808\n");
  EXPECT_EQ(Json(std::numeric_limits<long long>::min()).dump(), "-9223372036854775808\n");
  Json o = Json::object();
  o.set("seed", std::uint64_t{18000000000000000000ULL});
  EXPECT_NE(o.dump().find("\"seed\": 18000000000000000000"), std::string::npos) << o.dump();
}

TEST(Json, EscapesControlsAndQuotes) { EXPECT_EQ(jsonEscape("a\"b\\c\nd\te\x01"), "a\\\"b\\\\c\\nd\\te\\u0001"); }

TEST(Json, WellFormedUtf8PassesThrough) {
  const std::string s = "Delft \xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x81";  // é, €, 🚁
  EXPECT_EQ(jsonEscape(s), s);
}

TEST(Json, BytesThatAreNotUtf8BecomeCodePoints) {
  // Latin-1 "é" (0xE9) alone, a stray continuation byte, an overlong '/', a UTF-16 surrogate,
  // and a sequence cut off at the end: each byte that is not part of well-formed UTF-8 is
  // written as \u00XX, so the document is valid JSON whatever the file name was.
  EXPECT_EQ(jsonEscape("caf\xE9.ply"), "caf\\u00e9.ply");
  EXPECT_EQ(jsonEscape("a\x80"
                       "b"),
            "a\\u0080b");
  EXPECT_EQ(jsonEscape("\xC0\xAF"), "\\u00c0\\u00af");
  EXPECT_EQ(jsonEscape("\xED\xA0\x80"), "\\u00ed\\u00a0\\u0080");
  EXPECT_EQ(jsonEscape("x\xE2\x82"), "x\\u00e2\\u0082");
  EXPECT_EQ(jsonEscape("\xF4\x90\x80\x80"), "\\u00f4\\u0090\\u0080\\u0080");  // above U+10FFFF
}
