#include "core/serial.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace rlnav {

TEST(Hash64, KnownValueOfTheEmptyInput) {
  // XXH64 of no bytes with seed 0 (the construction's published value).
  EXPECT_EQ(hash64("", 0), 0xEF46DB3751D8E999ULL);
}

TEST(Hash64, StreamingInAnyChunksEqualsOneCall) {
  std::string s;
  for (int i = 0; i < 1000; ++i) s += static_cast<char>(i * 37 % 251);
  const std::uint64_t whole = hash64(s);
  for (std::size_t chunk : {1u, 3u, 7u, 31u, 32u, 33u, 100u}) {
    Hash64 h;
    for (std::size_t p = 0; p < s.size(); p += chunk) h.update(s.data() + p, std::min(chunk, s.size() - p));
    EXPECT_EQ(h.digest(), whole) << chunk;
  }
}

TEST(Hash64, EveryBitFlipChangesTheHash) {
  std::string s(97, 'x');
  const std::uint64_t h0 = hash64(s);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int b = 0; b < 8; ++b) {
      std::string t = s;
      t[i] = static_cast<char>(t[i] ^ (1 << b));
      ASSERT_NE(hash64(t), h0) << i << ":" << b;
    }
  EXPECT_NE(hash64(s.data(), s.size() - 1), h0);  // truncation too
}

TEST(Serial, RoundTripsAndRefusesTruncatedOrOversizedInput) {
  std::ostringstream o;
  put(o, 42);
  put(o, 2.5);
  put_string(o, "hello");
  put_vector(o, std::vector<float>{1, 2, 3});
  const std::string bytes = o.str();
  std::istringstream i(bytes);
  EXPECT_EQ(get<int>(i), 42);
  EXPECT_EQ(get<double>(i), 2.5);
  EXPECT_EQ(get_string(i), "hello");
  std::vector<float> v;
  get_vector(i, v);
  EXPECT_EQ(v, (std::vector<float>{1, 2, 3}));
  std::istringstream cut(bytes.substr(0, bytes.size() - 2));
  get<int>(cut);
  get<double>(cut);
  get_string(cut);
  EXPECT_THROW(get_vector(cut, v), std::runtime_error);
  std::istringstream big(bytes.substr(12));  // the string's length read as a vector's: refused by the bound
  EXPECT_THROW(get_string(big, 4), std::runtime_error);
}

}  // namespace rlnav
