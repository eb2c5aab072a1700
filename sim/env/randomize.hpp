#pragma once
// Domain randomization (docs/environments.md#domain-randomization): what the real robot does
// differently from the simulated one, drawn for each episode from its seed, so that runs stay
// byte-identical and resumable. Every knob is off by default; `rlnav eval --perturb` sets one to
// a fixed value with the same keys.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/rng.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav {

enum class Knob {
  ActionDelaySteps, LatencyS, ControlJitterS, WheelSpeedNoise, WheelGainError, WheelRadiusError,
  WheelSeparationError, MassScale, FrictionScale, LidarRangeOffsetM, LidarRangeScaleError, LidarBurstProb,
  LidarBurstBeams, LidarYawOffsetDeg, ImuGyroBias, ImuAccelBias, ObstacleSpeedScale, Count
};
inline constexpr std::size_t kKnobs = static_cast<std::size_t>(Knob::Count);

struct KnobInfo {
  const char* key;     // under env.randomize
  const char* unit;    // for messages and docs
  double lo, hi;       // what the key accepts
  bool integer;
  double identity;     // the value that changes nothing
};
const KnobInfo& knob_info(Knob k);
// The knob of a key, or Count.
Knob knob_of(const std::string& key);

// Each knob: off, or drawn uniformly from [lo, hi] (lo == hi: fixed) once per episode.
struct Span {
  double lo = 0, hi = 0;
  bool operator==(const Span&) const = default;
};

// A lidar model the episode may carry instead of the world's: "BEAMSxFOV_DEG" (360x360 the
// LDS-01, 720x270 a Hokuyo UST-10LX-like); a field of view below 360 degrees is centred ahead.
struct LidarModel {
  int beams = 0;
  double fov_deg = 0;
  bool operator==(const LidarModel&) const = default;
};
std::string lidar_model_text(const LidarModel& m);  // "720x270"

struct Randomization {
  std::array<std::optional<Span>, kKnobs> knobs{};
  std::vector<LidarModel> lidar_models;  // empty: the world's lidar
  bool any() const;
  const std::optional<Span>& operator[](Knob k) const { return knobs[static_cast<std::size_t>(k)]; }
  std::optional<Span>& operator[](Knob k) { return knobs[static_cast<std::size_t>(k)]; }
  bool operator==(const Randomization&) const = default;
};

// A config's `key` mapping (env.randomize; strict: unknown keys, bounds, lo > hi are InputErrors).
Randomization parse_randomization(const YamlReader& parent, const std::string& key);
// One key's value, a number, [lo, hi] or (lidar_models) a list of models, into `into`.
void parse_randomization_key(const std::string& key, const YAML::Node& value, const std::string& where,
                             Randomization& into);
YAML::Node randomization_yaml(const Randomization& r);
// "key=value" (rlnav eval --perturb) applied to `into`; InputError naming `option`.
void apply_perturbation(const std::string& key_value, const std::string& option, Randomization& into);
// Human text of the knobs that are set, for reports ("latency_s=0.1, lidar_models=720x270").
std::string randomization_text(const Randomization& r);

// One episode's draw.
struct EpisodePerturbation {
  bool actuation = false;   // any of the step-level fields below differ from nominal
  int delay_substeps = 0;   // the command reaches the wheels this many physics steps late
  // Each control step lasts the nominal period + N(0, sigma), to whole physics steps (at least one).
  double jitter_sigma_s = 0;
  double wheel_noise = 0;   // relative sigma of each wheel's speed, each control step
  double gain_left = 1, gain_right = 1, turn_scale = 1;
  double odom_radius_scale = 1, odom_separation_scale = 1;  // what the odometry believes, of the true
  EpisodeDynamics dynamics;
  SensorPerturbation sensors;
};
EpisodePerturbation draw_episode_perturbation(const Randomization& r, std::uint64_t episode_seed, const World& w,
                                              const LidarConfig& lidar);

}  // namespace rlnav
