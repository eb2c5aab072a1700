#include "sim/env/checked_env.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "sim/env/grid_env.hpp"
#include "test_util.hpp"

namespace rlnav {
namespace {

std::shared_ptr<const World> maze() {
  const auto d = test::temp_dir();
  test::write(d / "m.txt", "S..\n...\n..G\n");
  return load_world(test::write(d / "w.yaml", "map: m.txt\ncell_size: 0.25\nmax_steps: 20\n"));
}

// An env that returns what it is told to: a NaN in its observation or reward on request.
class Faulty final : public Env {
 public:
  explicit Faulty(std::shared_ptr<const World> w) : grid_(std::move(w)) {}
  bool bad_obs = false, bad_reward = false;
  const EnvSpec& spec() const override { return grid_.spec(); }
  TimeStep reset(std::uint64_t s) override { return spoil(grid_.reset(s)); }
  TimeStep step(const EnvAction& a) override { return spoil(grid_.step(a)); }
  bool expert_action(EnvAction& out) override { return grid_.expert_action(out); }
  void scene(SceneState& out) const override { grid_.scene(out); }
  double reference_length_m() const override { return grid_.reference_length_m(); }
  double reference_time_s() const override { return grid_.reference_time_s(); }
  bool done() const override { return grid_.done(); }
  const SceneInfo& scene_info() const override { return grid_.scene_info(); }

 private:
  TimeStep spoil(TimeStep ts) {
    obs_ = *ts.obs;
    if (bad_obs) obs_[2] = std::numeric_limits<float>::quiet_NaN();
    if (bad_reward) ts.reward = INFINITY;
    ts.obs = &obs_;
    return ts;
  }
  GridEnv grid_;
  std::vector<float> obs_;
};

}  // namespace

TEST(CheckedEnv, OrderActionsAndOutputsAreChecked) {
  CheckedEnv env(std::make_unique<GridEnv>(maze()));
  EXPECT_THROW(env.step(EnvAction{0, {}}), std::runtime_error);  // before reset
  env.reset(1);
  EXPECT_THROW(env.step(EnvAction{8, {}}), InputError);                         // out of range
  EXPECT_THROW(env.step(EnvAction{-1, {0.5f, 0.5f, 0.5f}}), InputError);         // size 3
  EXPECT_THROW(env.step(EnvAction{-1, {NAN, 0.5f}}), InputError);                // not finite
  const TimeStep ts = env.step(EnvAction{-1, {1.0f, 0.0f}});                     // a direction
  EXPECT_EQ(ts.info.steps, 1);
  while (!env.done()) env.step(EnvAction{4, {}});  // west into the wall: ends the episode
  try {
    env.step(EnvAction{0, {}});
    ADD_FAILURE() << "stepped a finished episode";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("finished"), std::string::npos);
  }
}

TEST(CheckedEnv, NonFiniteObservationsAndRewardsNameTheElement) {
  auto inner = std::make_unique<Faulty>(maze());
  Faulty* f = inner.get();
  CheckedEnv env(std::move(inner));
  env.reset(1);
  f->bad_obs = true;
  try {
    env.step(EnvAction{0, {}});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("observation 'goal_dx' is not finite"), std::string::npos) << e.what();
  }
  f->bad_obs = false;
  f->bad_reward = true;
  EXPECT_THROW(env.reset(2), std::runtime_error);
  // What the decorator forwards is the inner env's.
  f->bad_reward = false;
  env.reset(3);
  EXPECT_EQ(env.scene_info().world.get(), f->scene_info().world.get());
  EXPECT_EQ(&env.inner(), f);
}

}  // namespace rlnav
