#include "experiments/run/loop_state.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "experiments/run/config.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace {
RunConfig small_config() {
  const auto d = test::temp_dir();
  test::write(d / "m.txt", "S..\n..G\n");
  test::write(d / "w.yaml", "map: m.txt\ncell_size: 0.25\nmax_steps: 20\n");
  return load_run_config(test::write(d / "c.yaml", "world: w.yaml\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.1}}\ntrain: {episodes: 5}\n"));
}
}  // namespace

TEST(LoopState, RoundTripsEveryField) {
  const RunConfig cfg = small_config();
  LoopState L;
  L.episode = 3;
  L.phase = LoopState::InEpisode;
  L.actions = {EnvAction{2, {}}, EnvAction{-1, {0.5f, -0.25f}}};
  L.row.episode = 3;
  L.row.ret = 1.5;
  L.recent[3] = 1;
  L.recent_sum = 1;
  L.total_steps = 40;
  L.env_steps_all = 90;
  L.demo_steps = 10;
  L.test_steps = 20;
  L.rows.resize(2);
  L.rows[1].episode = 2;
  L.rows[1].evaluated = true;
  L.best_policy = "policy bytes";
  L.best_episode = 2;
  L.best_success = 0.5;
  L.best_spl = 0.25;
  const std::string bytes = encode_loop(L);
  const LoopState b = decode_loop(bytes, cfg);
  EXPECT_EQ(encode_loop(b), bytes);
  EXPECT_EQ(b.actions[1].value, (std::vector<float>{0.5f, -0.25f}));
  EXPECT_TRUE(b.rows[1].evaluated);
  Times t;
  t.wall_s = 2.5;
  t.bytes[1] = 77;
  t.row_wall = {1, 2};
  EXPECT_EQ(decode_times(encode_times(t)).bytes[1], 77u);
}

// train.actors > 1: the actors' episodes in flight and those waiting for an earlier one.
TEST(LoopState, ParallelActorsRoundTripAndMustMatchTheConfig) {
  RunConfig cfg = small_config();
  cfg.train.actors = 2;
  LoopState L;
  L.episode = 3;
  L.next_episode = 6;
  L.rows.resize(2);
  L.slots.resize(2);
  L.slots[0].episode = 5;
  L.slots[0].level = 2;
  L.slots[0].row.episode = 5;
  L.slots[0].actions = {EnvAction{-1, {0.5f, 0.25f}}};
  L.slots[1].episode = 3;
  L.slots[1].row.episode = 3;
  L.finished.resize(1);
  L.finished[0].episode = 4;
  const std::string bytes = encode_loop(L);
  EXPECT_NE(bytes, encode_loop(LoopState{}));
  const LoopState b = decode_loop(bytes, cfg);
  EXPECT_EQ(encode_loop(b), bytes);
  EXPECT_EQ(b.slots[0].level, 2);
  EXPECT_EQ(b.slots[0].actions[0].value, (std::vector<float>{0.5f, 0.25f}));
  EXPECT_EQ(b.finished[0].episode, 4);
  EXPECT_EQ(b.next_episode, 6);
  // Another number of actors: named as the config's key.
  RunConfig one = cfg;
  one.train.actors = 1;
  EXPECT_THROW(decode_loop(bytes, one), InputError);
  EXPECT_THROW(decode_loop(encode_loop(LoopState{}), cfg), InputError);
  // An episode in flight outside [episode, next_episode) is refused.
  L.slots[0].episode = L.slots[0].row.episode = 7;
  EXPECT_THROW(decode_loop(encode_loop(L), cfg), std::runtime_error);
}

TEST(LoopState, OtherFormatsAndInconsistentStatesAreRefused) {
  const RunConfig cfg = small_config();
  LoopState L;
  std::string bytes = encode_loop(L);
  std::string other = bytes;
  other[0] = '3';  // LOP3 and others: not this format
  EXPECT_THROW(decode_loop(other, cfg), std::runtime_error);
  L.episode = 9;  // beyond the budget of 5
  EXPECT_THROW(decode_loop(encode_loop(L), cfg), std::runtime_error);
  L.episode = 2;  // one row short
  EXPECT_THROW(decode_loop(encode_loop(L), cfg), std::runtime_error);
}

}  // namespace rlnav::exp
