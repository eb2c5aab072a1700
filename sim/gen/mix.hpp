#pragma once
// A distribution of generated worlds (docs/worlds.md#training-on-generated-worlds): which
// generators, how their parameters vary, and which world an episode's seed picks. What a run config's
// `env.worlds: {generate: ...}` says; the env builds each episode's world in memory.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/gen/generate.hpp"

namespace rlnav {

// The seeds of a mix's worlds have this bit set and `rlnav worlds generate` refuses seeds that do:
// a world a run trained on is never one of a generated evaluation set.
inline constexpr std::uint64_t kMixSeedBit = std::uint64_t{1} << 63;

// Drawn uniformly between lo and hi per world (whole parameters rounded); lo == hi: fixed. With a
// curriculum, lo is the easy end and hi the hard one, in either order.
struct ParamRange {
  double lo = 0, hi = 0;
  bool operator==(const ParamRange&) const = default;
};

// By difficulty, as arena-rosnav's (Kaestner et al. 2021): level k of `levels` draws each ranged
// parameter from the first (k + 1) / levels of its range, from its easy end; a run starts at level
// 0 and goes up one level when the training successes of the last `window` episodes at its level
// reach `promote_at`. Evaluation always draws from the whole ranges (the last level).
struct Curriculum {
  int levels = 1;  // 1: none
  double promote_at = 0.8;
  int window = 50;
  bool operator==(const Curriculum&) const = default;
};
// The level after these training successes (in episode order), and the episodes that promoted.
int curriculum_level(const Curriculum& c, const std::vector<bool>& successes, std::vector<int>* promoted_after = nullptr);

struct WorldMix {
  std::vector<std::string> kinds;  // drawn with equal probability
  std::uint64_t seed = 0;
  // 0: a fresh world for every episode seed; N: a pool of N worlds, each episode picking one.
  long long count = 0;
  int width = 30, height = 30;  // cells, border walls included
  double cell_m = 0.25;
  std::map<std::string, std::map<std::string, ParamRange>> params;  // kind -> parameter -> range
  Curriculum curriculum;
  bool operator==(const WorldMix&) const = default;
};

// The most worlds a pool may hold (count): its worlds are named by index in 64-bit seeds, but a
// run's summary lists none of them, so this only keeps the number sane.
inline constexpr long long kMaxMixCount = 1'000'000'000;

// Checks kinds (known, none twice), sizes, every range (both ends valid for the kind) and the curriculum:
// InputError "<where>: <key>: what is wrong".
void validate(const WorldMix& m, const std::string& where);

// The world an episode seed picks: its generator request (parameters drawn) and world seed.
struct MixPick {
  GenRequest request;
  std::uint64_t seed = 0;  // with kMixSeedBit set
  long long index = -1;    // the pool's index; -1: fresh
};
// inflate_m and top_speed_mps: the robot's (GenRequest); level: the curriculum's (-1: the last).
MixPick pick_world(const WorldMix& m, std::uint64_t episode_seed, double inflate_m, double top_speed_mps, int level = -1);

// The picked world, in memory: what load_world gives for the files `rlnav worlds generate` would
// write for it, with the robot, wall height and physics rates of `like` (World::generated names the
// command). A pick whose parameters leave no navigable layout is drawn again from derived seeds (at
// most 16 times, then InputError).
std::shared_ptr<const World> mix_world(const WorldMix& m, std::uint64_t episode_seed, double inflate_m,
                                       double top_speed_mps, const World& like, int level = -1);

}  // namespace rlnav
