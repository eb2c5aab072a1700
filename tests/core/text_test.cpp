#include "core/text.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

namespace rlnav {

TEST(Text, ShortestTextReadsBackExactly) {
  for (double v : {0.1, 1e-4, 0.027999999999999997, 1.0 / 3, 2.5e-310, 1e300, -0.0, 123456789.0}) {
    const std::string t = shortest_text(v);
    EXPECT_EQ(std::strtod(t.c_str(), nullptr), v) << t;
  }
  EXPECT_EQ(shortest_text(0.1), "0.1");
  EXPECT_EQ(shortest_text(1e-4), "0.0001");
}

TEST(Text, ParseDoubleAcceptsDecimalsAndNamesWhatElseItGot) {
  double v = 0;
  std::string why;
  EXPECT_TRUE(parse_double("1.5e-3", v, why));
  EXPECT_EQ(v, 1.5e-3);
  EXPECT_TRUE(parse_double("-2", v, why));
  EXPECT_EQ(v, -2);
  EXPECT_TRUE(parse_double("+.5", v, why));
  EXPECT_EQ(v, 0.5);
  // Denormals and underflows are numbers (the caller's range check speaks about them).
  EXPECT_TRUE(parse_double("1e-310", v, why));
  EXPECT_GT(v, 0);
  EXPECT_LT(v, DBL_MIN);
  EXPECT_TRUE(parse_double("1e-400", v, why));
  EXPECT_EQ(v, 0);
  EXPECT_FALSE(parse_double("1e400", v, why));
  EXPECT_EQ(why, "out of range (beyond +-1.8e308)");
  for (const char* bad : {"", " 1", "1 ", "abc", "0x10", "inf", "nan", "1e", "--1", "1,5", "."}) {
    EXPECT_FALSE(parse_double(bad, v, why)) << bad;
    EXPECT_EQ(why, "not a number") << bad;
  }
}

TEST(Text, InvalidUtf8IsFoundWhereItStarts) {
  constexpr auto ok = std::string::npos;
  EXPECT_EQ(invalid_utf8_at(""), ok);
  EXPECT_EQ(invalid_utf8_at("plain <robot name=\"r\"/>"), ok);
  EXPECT_EQ(invalid_utf8_at("\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80 \xF4\x8F\xBF\xBF"), ok);  // é € 😀 U+10FFFF
  EXPECT_EQ(invalid_utf8_at("ab\x80"), 2u);                 // a continuation byte alone
  EXPECT_EQ(invalid_utf8_at("ab\xC3"), 2u);                 // cut at the end
  EXPECT_EQ(invalid_utf8_at("\xF4\x93\x93"), 0u);          // above U+10FFFF and cut (fuzz_urdf's input)
  EXPECT_EQ(invalid_utf8_at("x\xC0\xAF"), 1u);              // overlong '/'
  EXPECT_EQ(invalid_utf8_at("x\xE0\x80\xAF"), 1u);         // overlong, three bytes
  EXPECT_EQ(invalid_utf8_at("\xED\xA0\x80"), 0u);          // a surrogate
  EXPECT_EQ(invalid_utf8_at("\xE2\x82x"), 0u);              // a bad continuation
  EXPECT_EQ(invalid_utf8_at("\xFF"), 0u);
}

TEST(Text, ClosestWordFindsTyposOnly) {
  const std::vector<std::string> keys = {"hidden", "actor_lr", "critic_lr", "episodes", "eval_every"};
  EXPECT_EQ(closest_word("hiden", keys), "hidden");
  EXPECT_EQ(closest_word("actro_lr", keys), "actor_lr");  // a swap of neighbours is one edit
  EXPECT_EQ(closest_word("episods", keys), "episodes");
  EXPECT_EQ(closest_word("colour", keys), "");
  EXPECT_EQ(closest_word("hidden", keys), "");  // the word itself is not a suggestion
  EXPECT_EQ(closest_word("", keys), "");
  EXPECT_EQ(closest_word(std::string(1000, 'a'), keys), "");
}

}  // namespace rlnav
