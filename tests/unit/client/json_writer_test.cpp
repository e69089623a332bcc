// The JSON writer: escaping of every character JSON requires, exact numbers, structure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "json_writer.h"

namespace kerf::client {
namespace {

TEST(JsonQuote, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_quote("plain"), "\"plain\"");
  EXPECT_EQ(json_quote("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(json_quote("a\\b"), "\"a\\\\b\"");
  EXPECT_EQ(json_quote("l1\nl2\r\t"), "\"l1\\nl2\\r\\t\"");
  EXPECT_EQ(json_quote("\b\f"), "\"\\b\\f\"");
  EXPECT_EQ(json_quote(std::string("\x01\x1f\x7f", 3)), "\"\\u0001\\u001f\\u007f\"");
  EXPECT_EQ(json_quote(std::string("a\0b", 3)), "\"a\\u0000b\"");
  EXPECT_EQ(json_quote("/"), "\"/\"");
  EXPECT_EQ(json_quote(""), "\"\"");
}

TEST(JsonQuote, PassesUtf8Through) {
  EXPECT_EQ(json_quote("\xc2\xb1 5 \xce\xbcm"), "\"\xc2\xb1 5 \xce\xbcm\"");
}

TEST(JsonNumber, ShortestRoundTrip) {
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(10.0), "10");
  EXPECT_EQ(json_number(1e5), "1e+05");   // to_chars: the shorter of fixed and scientific
  EXPECT_EQ(json_number(123456.0), "123456");
  EXPECT_EQ(json_number(9.2e-5), "9.2e-05");
  EXPECT_EQ(json_number(-0.5), "-0.5");
  EXPECT_EQ(json_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(json_number(std::numeric_limits<double>::denorm_min()), "5e-324");
  // Every spelling reads back as the same double.
  for (const double x : {1.0 / 3.0, 6.02214076e23, 1.7976931348623157e308, -2.5e-300}) {
    EXPECT_EQ(std::strtod(json_number(x).c_str(), nullptr), x);
  }
}

TEST(JsonNumber, NonFiniteIsNull) {
  EXPECT_EQ(json_number(std::nan("")), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity()), "null");
}

TEST(JsonWriter, ObjectsArraysAndCommas) {
  JsonWriter w;
  w.begin_object();
  w.key("a").integer(1);
  w.key("b").begin_array().number(0.5).string("x").boolean(true).null().end_array();
  w.key("c").begin_object().end_object();
  w.key("d").begin_array().end_array();
  w.key("e").boolean(false);
  w.end_object();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[0.5,"x",true,null],"c":{},"d":[],"e":false})");
}

TEST(JsonWriter, ArrayOfObjects) {
  JsonWriter w;
  w.begin_array();
  w.begin_object().key("k").string("v").end_object();
  w.begin_object().key("k").integer(-9223372036854775807LL - 1).end_object();
  w.end_array();
  EXPECT_EQ(w.str(), R"([{"k":"v"},{"k":-9223372036854775808}])");
}

TEST(JsonWriter, KeysAreEscapedToo) {
  JsonWriter w;
  w.begin_object().key("we\"ird\n").integer(0).end_object();
  EXPECT_EQ(w.str(), R"({"we\"ird\n":0})");
}

TEST(JsonWriter, RawIsEmbeddedVerbatimWithoutSurroundingWhitespace) {
  JsonWriter w;
  w.begin_object();
  w.key("result").raw("{\"removal_rate_m_per_s\": 9.2e-05, \"nested\": [1, 2]}\n");
  w.key("none").raw("  \n");
  w.key("after").integer(2);
  w.end_object();
  EXPECT_EQ(w.str(),
            R"({"result":{"removal_rate_m_per_s": 9.2e-05, "nested": [1, 2]},"none":null,"after":2})");
}

}  // namespace
}  // namespace kerf::client
