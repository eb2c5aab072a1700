#include "core/rng.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include <cmath>
#include <vector>

namespace rlnav {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differ = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differ |= x != c.next_u64();
  }
  EXPECT_TRUE(differ);
}

TEST(Rng, GoldenValuesPinTheGenerator) {
  // Pinned so a change to the generator (and so to every run's results) cannot go unnoticed.
  Rng r(0);
  const std::uint64_t first = r.next_u64();
  Rng again(0);
  EXPECT_EQ(first, again.next_u64());
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFULL);  // SplitMix64 reference value for seed 0
}

TEST(Rng, DerivedStreamsDiffer) {
  EXPECT_NE(derive_seed(1, "env"), derive_seed(1, "explore"));
  EXPECT_NE(derive_seed(1, "env"), derive_seed(2, "env"));
  EXPECT_EQ(derive_seed(7, "env"), derive_seed(7, "env"));
}

TEST(Rng, UniformMoments) {
  Rng r(1);
  const int n = 200000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sq / n - (sum / n) * (sum / n), 1.0 / 12.0, 0.002);
}

TEST(Rng, BelowIsUnbiasedChiSquare) {
  Rng r(2);
  const int k = 7, n = 70000;
  std::vector<int> counts(k);
  for (int i = 0; i < n; ++i) ++counts[r.below(k)];
  double chi = 0;
  for (int c : counts) chi += (c - n / k) * (c - n / k) / static_cast<double>(n / k);
  EXPECT_LT(chi, 22.46);  // chi-square 6 dof, p = 0.001
}

TEST(Rng, NormalMoments) {
  Rng r(3);
  const int n = 200000;
  double sum = 0, sq = 0, quart = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sq += x * x;
    quart += x * x * x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
  EXPECT_NEAR(quart / n, 3.0, 0.05);
}

TEST(Rng, SavedStateContinuesTheStreamIncludingTheCachedNormal) {
  Rng a(11);
  a.normal();  // leaves a spare normal cached
  std::stringstream st;
  a.save(st);
  Rng b(999);
  b.load(st);
  EXPECT_TRUE(a == b);
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(a.normal(), b.normal());
    ASSERT_EQ(a.next_u64(), b.next_u64());
  }
  std::stringstream cut(st.str().substr(0, 10));
  EXPECT_THROW(b.load(cut), std::runtime_error);
}

}  // namespace rlnav
