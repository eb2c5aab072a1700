#include "experiments/run/report_json.hpp"

#include <cmath>

#include "experiments/run/make.hpp"
#include "sim/fusion/pipeline.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav::exp {

nlohmann::json eval_report(const std::string& checkpoint, const RunConfig& cfg, bool random_pairs, std::uint64_t seed,
                           const EvalSummary& s, double wall_time_s) {
  nlohmann::json j;
  j["checkpoint"] = checkpoint;
  j["tier"] = to_string(cfg.tier);
  j["worlds"] = cfg.worlds;
  if (cfg.generate) {
    // Worlds generated from the evaluation's episode seeds: none of them a training world.
    j["generated"] = {{"kinds", cfg.generate->kinds}, {"seed", cfg.generate->seed}, {"count", cfg.generate->count},
                      {"size", {cfg.generate->width, cfg.generate->height}}, {"cell_m", cfg.generate->cell_m}};
  }
  j["random_pairs"] = random_pairs;
  j["seed"] = seed;
  j["perturb"] = perturb_json(cfg.robot.randomize);  // what the episodes ran under (rlnav eval --perturb)
  j.update(to_json(s));
  j["wall_time_s"] = wall_time_s;
  return j;
}

nlohmann::json eval_report(const std::string& checkpoint, bool random_pairs, std::uint64_t seed, const CheckpointEval& e) {
  nlohmann::json j = eval_report(checkpoint, e.cfg, random_pairs, seed, e.pooled, e.wall_time_s);
  j["policy"] = e.policy;
  j["policy_episode"] = e.policy_episode > 0 ? nlohmann::json(e.policy_episode) : nlohmann::json(nullptr);
  if (!e.worlds.empty()) {
    j["per_world"] = nlohmann::json::array();
    for (const auto& [w, s] : e.worlds) {
      nlohmann::json x = to_json(s);
      x["world"] = w;
      j["per_world"].push_back(std::move(x));
    }
  }
  return j;
}

nlohmann::json perturb_json(const Randomization& r) {
  nlohmann::json pj = nlohmann::json::object();
  for (std::size_t k = 0; k < kKnobs; ++k)
    if (const auto& v = r.knobs[k]) {
      const KnobInfo& info = knob_info(static_cast<Knob>(k));
      auto num = [&](double x) { return info.integer ? nlohmann::json(static_cast<long long>(x)) : nlohmann::json(x); };
      pj[info.key] = v->lo == v->hi ? num(v->lo) : nlohmann::json{num(v->lo), num(v->hi)};
    }
  for (const auto& m : r.lidar_models) pj["lidar_models"].push_back(lidar_model_text(m));
  return pj;
}

nlohmann::json sensor_reading(const SensorSuite& sensors, const PlanarPose& p, const Perception& perception) {
  nlohmann::json j;
  const LaserScan& s = sensors.lidar();
  j["lidar"] = {{"angle_min", s.angle_min}, {"angle_max", s.angle_max}, {"angle_increment", s.angle_increment},
                {"range_min", s.range_min}, {"range_max", s.range_max},
                {"origin", {{"x", s.x}, {"y", s.y}, {"z", s.z}, {"yaw", s.yaw}}}};
  j["lidar"]["ranges"] = nlohmann::json::array();
  for (double r : s.ranges) j["lidar"]["ranges"].push_back(finite_or_null(r));
  j["ultrasonic"] = nlohmann::json::array();
  for (const RangeReading& r : sensors.ultrasonic())
    j["ultrasonic"].push_back({{"frame", r.frame}, {"field_of_view", r.field_of_view}, {"min_range", r.min_range},
                               {"max_range", r.max_range}, {"range", finite_or_null(r.range)},
                               {"too_close", std::isinf(r.range) && r.range < 0}});
  const ImuReading& m = sensors.imu();
  j["imu"] = {{"angular_velocity", {m.angular_velocity.x(), m.angular_velocity.y(), m.angular_velocity.z()}},
              {"linear_acceleration", {m.linear_acceleration.x(), m.linear_acceleration.y(), m.linear_acceleration.z()}}};
  j["encoders"] = {{"left", sensors.encoders().left}, {"right", sensors.encoders().right},
                   {"ticks_per_rev", sensors.encoders().ticks_per_rev}};
  j["pose"] = {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
  j["state"] = {{"names", perception.names()}, {"values", perception.state()}};
  return j;
}

}  // namespace rlnav::exp
