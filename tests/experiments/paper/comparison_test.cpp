#include "experiments/paper/reproduce.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

// The shipped comparison with the command's --only, --seeds and --episodes applied.
TEST(Comparison, TheShippedSweepWithTheCommandsChanges) {
  const std::string spec = test::source_dir() + "/experiments/sweeps/paper_grid.yaml";
  ReproduceOptions o;
  o.only = {"q_learning", "improved_ddpg"};
  o.seeds = 3;
  o.episodes = 7;
  const Comparison c = load_comparison(spec, o);
  ASSERT_EQ(c.spec.variants.size(), 2u);
  EXPECT_EQ(c.spec.seeds, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(c.cfgs.size(), 2u);
  EXPECT_EQ(c.cfgs.at("q_learning").train.episodes, 7);
  o.only = {"quantum"};
  try {
    load_comparison(spec, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--only quantum: unknown algorithm"), std::string::npos) << e.what();
  }
  // A spec that is not a list of variants with their configs is not a comparison.
  const auto d = test::temp_dir();
  const std::string bad = test::write(d / "s.yaml", "configs: [" + test::source_dir() +
                                                        "/experiments/paper/grid_q_learning.yaml]\nseeds: [0]\n");
  EXPECT_THROW(load_comparison(bad, ReproduceOptions{}), InputError);
}

TEST(Comparison, FixedDecimalsSpellMissingValuesPerFormat) {
  EXPECT_EQ(md_fixed(0.12345, 3), "0.123");
  EXPECT_EQ(csv_fixed(2.5, 1), "2.5");
  EXPECT_EQ(md_fixed(NAN, 2), "-");
  EXPECT_EQ(csv_fixed(NAN, 2), "");
}

}  // namespace rlnav::exp
