#include "sim/env/randomize.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/text.hpp"

namespace rlnav {

namespace {

// Bounds keep every draw physical: a scale stays positive, an error cannot flip a wheel.
constexpr std::array<KnobInfo, kKnobs> kInfo{{
    {"action_delay_steps", "control steps", 0, 100, true, 0},
    {"latency_s", "s", 0, 10, false, 0},
    {"control_jitter_s", "s", 0, 1, false, 0},
    {"wheel_speed_noise", "relative sigma", 0, 1, false, 0},
    {"wheel_gain_error", "relative", -0.9, 0.9, false, 0},
    {"wheel_radius_error", "relative", -0.5, 0.5, false, 0},
    {"wheel_separation_error", "relative", -0.5, 0.5, false, 0},
    {"mass_scale", "x", 0.1, 10, false, 1},
    {"friction_scale", "x", 0.05, 10, false, 1},
    {"lidar_range_offset_m", "m", -1, 1, false, 0},
    {"lidar_range_scale_error", "relative", -0.5, 0.5, false, 0},
    {"lidar_burst_prob", "per scan", 0, 1, false, 0},
    {"lidar_burst_beams", "beams", 1, 100000, true, 0},
    {"lidar_yaw_offset_deg", "degrees", -180, 180, false, 0},
    {"imu_gyro_bias", "rad/s", -1, 1, false, 0},
    {"imu_accel_bias", "m/s^2", -10, 10, false, 0},
    {"obstacle_speed_scale", "x", 0, 10, false, 1},
}};
constexpr const char* kModels = "lidar_models";
// A burst without a length given blanks 10 to 30 beams (10-30 degrees of an LDS-01).
constexpr Span kDefaultBurst{10, 30};

double draw(const Span& s, bool integer, Rng& rng) {
  if (s.lo == s.hi) return s.lo;
  if (integer) return s.lo + static_cast<double>(rng.below(static_cast<std::uint64_t>(s.hi - s.lo) + 1));
  return rng.uniform(s.lo, s.hi);
}

LidarModel parse_model(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw InputError(where + ": expected a lidar model BEAMSxFOV_DEG, 720x270 say");
  const std::string t = n.Scalar();
  const auto x = t.find('x');
  LidarModel m;
  try {
    std::size_t used = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    const long long beams = std::stoll(t.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("beams");
    const std::string f = t.substr(x + 1);
    m.fov_deg = std::stod(f, &used);
    if (used != f.size()) throw std::invalid_argument("fov");
    if (beams < 1 || beams > 100000) throw InputError(where + ": '" + t + "': beams must be in 1..100000");
    m.beams = static_cast<int>(beams);
  } catch (const std::logic_error&) {
    throw InputError(where + ": '" + t + "': expected BEAMSxFOV_DEG, 720x270 say");
  }
  if (!(m.fov_deg > 0 && m.fov_deg <= 360))
    throw InputError(where + ": '" + t + "': the field of view must be in (0, 360] degrees");
  return m;
}

}  // namespace

std::string lidar_model_text(const LidarModel& m) { return std::to_string(m.beams) + "x" + shortest_text(m.fov_deg); }

const KnobInfo& knob_info(Knob k) {
  RLNAV_CHECK(k != Knob::Count);
  return kInfo[static_cast<std::size_t>(k)];
}

Knob knob_of(const std::string& key) {
  for (std::size_t i = 0; i < kKnobs; ++i)
    if (key == kInfo[i].key) return static_cast<Knob>(i);
  return Knob::Count;
}

bool Randomization::any() const {
  for (const auto& k : knobs)
    if (k) return true;
  return !lidar_models.empty();
}

void parse_randomization_key(const std::string& key, const YAML::Node& v, const std::string& where,
                             Randomization& into) {
  if (key == kModels) {
    into.lidar_models.clear();
    if (v.IsSequence()) {
      if (v.size() == 0) throw InputError(where + ": expected at least one lidar model");
      for (std::size_t i = 0; i < v.size(); ++i)
        into.lidar_models.push_back(parse_model(v[i], where + "[" + std::to_string(i) + "]"));
    } else {
      into.lidar_models.push_back(parse_model(v, where));
    }
    return;
  }
  const Knob k = knob_of(key);
  if (k == Knob::Count) {
    std::string known = kModels;
    for (const auto& i : kInfo) known += std::string(", ") + i.key;
    throw InputError(where + ": unknown randomization '" + key + "' (known: " + known + ")");
  }
  const KnobInfo& info = knob_info(k);
  Span s;
  if (v.IsScalar()) {
    s.lo = s.hi = info.integer ? static_cast<double>(YamlReader::as_int(v, where)) : YamlReader::as_double(v, where);
  } else if (v.IsSequence() && v.size() == 2) {
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string w = where + "[" + std::to_string(i) + "]";
      (i ? s.hi : s.lo) = info.integer ? static_cast<double>(YamlReader::as_int(v[i], w)) : YamlReader::as_double(v[i], w);
    }
  } else {
    throw InputError(where + ": expected a number or [lo, hi]");
  }
  const std::string range = "[" + shortest_text(info.lo) + ", " + shortest_text(info.hi) + "] " + info.unit;
  if (!(s.lo >= info.lo && s.hi <= info.hi)) throw InputError(where + ": must be within " + range);
  if (!(s.lo <= s.hi)) throw InputError(where + ": lo must not exceed hi");
  if (k == Knob::MassScale || k == Knob::FrictionScale)
    if (!(s.lo > 0)) throw InputError(where + ": must be positive");
  into[k] = s;
}

Randomization parse_randomization(const YamlReader& parent, const std::string& key) {
  const YAML::Node node = parent.raw(key);
  if (!node.IsMap()) parent.fail(key, "expected a mapping of randomizations (docs/environments.md#domain-randomization)");
  const YamlReader r = parent.child(key);
  Randomization out;
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    (void)r.has(k);
    parse_randomization_key(k, kv.second, r.where(k), out);
  }
  return out;
}

YAML::Node randomization_yaml(const Randomization& r) {
  YAML::Node y(YAML::NodeType::Map);
  for (std::size_t i = 0; i < kKnobs; ++i) {
    if (!r.knobs[i]) continue;
    const Span& s = *r.knobs[i];
    if (s.lo == s.hi) {
      y[kInfo[i].key] = shortest_text(s.lo);
    } else {
      YAML::Node l(YAML::NodeType::Sequence);
      l.push_back(shortest_text(s.lo));
      l.push_back(shortest_text(s.hi));
      l.SetStyle(YAML::EmitterStyle::Flow);
      y[kInfo[i].key] = l;
    }
  }
  if (!r.lidar_models.empty()) {
    YAML::Node l(YAML::NodeType::Sequence);
    for (const auto& m : r.lidar_models) l.push_back(lidar_model_text(m));
    l.SetStyle(YAML::EmitterStyle::Flow);
    y[kModels] = l;
  }
  return y;
}

void apply_perturbation(const std::string& kv, const std::string& option, Randomization& into) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
    throw InputError(option + " '" + kv + "': expected key=value, latency_s=0.1 say");
  const std::string key = kv.substr(0, eq);
  const std::string where = option + " " + key;
  parse_randomization_key(key, load_yaml_text(kv.substr(eq + 1), where), where, into);
}

std::string randomization_text(const Randomization& r) {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  for (std::size_t i = 0; i < kKnobs; ++i) {
    if (!r.knobs[i]) continue;
    const Span& s = *r.knobs[i];
    add(std::string(kInfo[i].key) + "=" +
        (s.lo == s.hi ? shortest_text(s.lo) : "[" + shortest_text(s.lo) + ", " + shortest_text(s.hi) + "]"));
  }
  if (!r.lidar_models.empty()) {
    std::string m;
    for (const auto& l : r.lidar_models) m += (m.empty() ? "" : ",") + lidar_model_text(l);
    add(std::string(kModels) + "=" + m);
  }
  return out;
}

EpisodePerturbation draw_episode_perturbation(const Randomization& r, std::uint64_t episode_seed, const World& w,
                                              const LidarConfig& lidar) {
  EpisodePerturbation p;
  // One stream per knob: turning one knob on changes no other knob's draws.
  auto stream = [&](Knob k) { return Rng(episode_seed, std::string("randomize.") + knob_info(k).key); };
  auto value = [&](Knob k, double fallback) {
    const auto& s = r[k];
    if (!s) return fallback;
    Rng rng = stream(k);
    return draw(*s, knob_info(k).integer, rng);
  };
  const int delay_steps = static_cast<int>(value(Knob::ActionDelaySteps, 0));
  const double latency = value(Knob::LatencyS, 0);
  p.delay_substeps = delay_steps * w.substeps + static_cast<int>(std::lround(latency / w.physics_dt));
  p.jitter_sigma_s = value(Knob::ControlJitterS, 0);
  p.wheel_noise = value(Knob::WheelSpeedNoise, 0);
  if (const auto& s = r[Knob::WheelGainError]) {
    Rng g = stream(Knob::WheelGainError);
    p.gain_left = 1 + draw(*s, false, g);
    p.gain_right = 1 + draw(*s, false, g);
  }
  // The true wheel is (1 + e) x the URDF's: it drives (1 + e) x as fast as commanded, and the
  // odometry, which counts with the URDF's, sees 1 / (1 + e) of the way.
  const double er = value(Knob::WheelRadiusError, 0), es = value(Knob::WheelSeparationError, 0);
  p.gain_left *= 1 + er;
  p.gain_right *= 1 + er;
  p.odom_radius_scale = 1 / (1 + er);
  p.turn_scale = 1 / (1 + es);
  p.odom_separation_scale = 1 / (1 + es);
  p.actuation = r[Knob::ActionDelaySteps] || r[Knob::LatencyS] || r[Knob::ControlJitterS] || r[Knob::WheelSpeedNoise] ||
                r[Knob::WheelGainError] || r[Knob::WheelRadiusError] || r[Knob::WheelSeparationError];
  p.dynamics.mass_scale = value(Knob::MassScale, 1);
  p.dynamics.friction_scale = value(Knob::FrictionScale, 1);
  p.dynamics.obstacle_speed_scale = value(Knob::ObstacleSpeedScale, 1);
  SensorPerturbation& S = p.sensors;
  if (!r.lidar_models.empty()) {
    Rng m(episode_seed, "randomize.lidar_models");
    const LidarModel& l = r.lidar_models[r.lidar_models.size() == 1 ? 0 : m.below(r.lidar_models.size())];
    S.lidar_beams = l.beams;
    S.lidar_fov = l.fov_deg * std::numbers::pi / 180;
    S.lidar_angle_min = l.fov_deg >= 360 ? lidar.angle_min : -S.lidar_fov / 2;
  }
  S.lidar_range_offset = value(Knob::LidarRangeOffsetM, 0);
  S.lidar_range_scale = 1 + value(Knob::LidarRangeScaleError, 0);
  S.lidar_burst_prob = value(Knob::LidarBurstProb, 0);
  const Span burst = r[Knob::LidarBurstBeams].value_or(kDefaultBurst);
  S.lidar_burst_min = static_cast<int>(burst.lo);
  S.lidar_burst_max = static_cast<int>(burst.hi);
  S.lidar_yaw_offset = value(Knob::LidarYawOffsetDeg, 0) * std::numbers::pi / 180;
  if (const auto& s = r[Knob::ImuGyroBias]) {
    Rng g = stream(Knob::ImuGyroBias);
    for (int i = 0; i < 3; ++i) S.gyro_bias[i] = draw(*s, false, g);
  }
  if (const auto& s = r[Knob::ImuAccelBias]) {
    Rng g = stream(Knob::ImuAccelBias);
    for (int i = 0; i < 3; ++i) S.accel_bias[i] = draw(*s, false, g);
  }
  if (S.lidar_burst_prob == 0) S.lidar_burst_min = S.lidar_burst_max = 0;
  return p;
}

}  // namespace rlnav
