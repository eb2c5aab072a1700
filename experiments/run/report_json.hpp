#pragma once
// The JSON shapes the CLI prints and Python returns, built once here so both give the same keys
// (docs/formats.md#eval-json, docs/formats.md#sensor-json).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/run/config.hpp"
#include "experiments/run/results.hpp"

namespace rlnav {
class SensorSuite;
class Perception;
struct PlanarPose;
}  // namespace rlnav

namespace rlnav::exp {

// `rlnav eval --json` and Python's rlnav.eval: what was evaluated, the summary's fields, and
// the evaluation's wall time.
nlohmann::json eval_report(const std::string& checkpoint, const RunConfig& cfg, bool random_pairs, std::uint64_t seed,
                           const EvalSummary& s, double wall_time_s);

// The same for a CheckpointEval: the pool's fields at the top, and with worlds given a
// `per_world` list of {world, the summary's fields}.
struct CheckpointEval;
nlohmann::json eval_report(const std::string& checkpoint, bool random_pairs, std::uint64_t seed, const CheckpointEval& e);
// The eval JSON's `perturb`: each key set, a number or [lo, hi] (integers as integers), and the lidar models.
nlohmann::json perturb_json(const Randomization& r);

// `rlnav sense --json` and Python's Env.sense(): every sensor's reading, the true pose and the
// state vector. Non-finite ranges are null (no return; a sonar's too_close says which).
nlohmann::json sensor_reading(const SensorSuite& sensors, const PlanarPose& pose, const Perception& perception);

}  // namespace rlnav::exp
