#pragma once
// Episode recordings (docs/formats.md#recordings): what happened in one episode, compactly enough
// to keep many per run, and everything rendering needs to film it afterwards. No GL here: films
// are experiments/media's.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/learner.hpp"
#include "sim/env/env.hpp"
#include "sim/world/world.hpp"
#include "sim/physics/obstacle_path.hpp"
#include "sim/sensors/raycast.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav::exp {

// The run config's `record:` section.
struct RecordConfig {
  int every = 0;        // every Nth training episode (0: none)
  bool last = true;     // and the last one
  bool eval = true;     // with the greedy evaluation after each recorded episode, when there is one
  bool lidar = false;   // a noise-free scan of the world's lidar at every step
};

struct EpisodeRecord {
  Tier tier = Tier::Grid;
  std::string kind = "train";  // train | eval | greedy | drive
  std::string world;           // world file (absolute)
  // A world made in memory (World::generated): save_record writes it beside the recording, in
  // worlds/, and names that file.
  std::shared_ptr<const World> generated;
  std::string robot;           // URDF on the physics tier; empty on the grid
  int episode = 0;
  double fps = 5.0;            // playback rate: one frame per control step
  std::vector<PlanarPose> robot_poses;                // steps + 1 (the reset state first)
  std::vector<std::vector<PlanarPose>> obstacles;     // steps + 1, one pose per dynamic obstacle
  std::vector<std::vector<double>> actions;           // steps: what was executed (grid: the move index)
  std::vector<double> rewards;                        // steps
  std::string outcome;                                // goal | wall | obstacle | time_limit | diverged | "" (still running)
  // Lidar, when recorded: the sensor's pose in the robot frame and one scan per pose.
  bool has_lidar = false;
  Eigen::Vector3d lidar_offset = Eigen::Vector3d::Zero();
  double lidar_yaw = 0.0, angle_min = 0.0, angle_increment = 0.0, range_max = 0.0;
  std::vector<std::vector<float>> ranges;             // steps + 1

  // Physics tier (format 3; empty in older recordings): the EKF's pose estimate (steps + 1), the
  // commands the policy proposed before the drive's limits and the filter (steps, v and omega; the
  // executed ones are `actions`), whether the filter replaced each, the sonars' ranges (steps + 1,
  // in sonar_frames' order; +inf nothing in the cone), the episode's route (metres) and goal.
  std::vector<PlanarPose> ekf_poses;
  std::vector<std::vector<double>> proposed;
  std::vector<bool> filtered;
  std::vector<std::string> sonar_frames;
  std::vector<std::vector<float>> sonar;
  std::vector<PlanarPose> route;
  PlanarPose goal;

  int steps() const { return static_cast<int>(rewards.size()); }
  double total_return() const;
};

// JSON, numbers rounded to 0.1 mm / 0.1 mrad / 1 mm of range; written atomically.
void save_record(const std::string& file, const EpisodeRecord& r);
// InputError naming the file and what is wrong.
EpisodeRecord load_record(const std::string& file);


// Records an episode of any env as the run loop plays it, from the env's scene state and, at each
// begin(), the episode's world (SceneInfo): a multi-world run records each episode on its own
// world. Lidar scans, when asked, are noise-free casts of the episode's lidar from the recorded
// pose (the sensor where the env mounts it, or under env.randomize the model and true mount the
// episode drew; the grid, which has no sensors, casts `grid_lidar` from the cell centre).
class Recorder {
 public:
  explicit Recorder(bool lidar, const LidarConfig& grid_lidar = {});
  void begin(const Env& env, int episode, const std::string& kind);  // after reset
  // proposed: the action the learner gave for this step (physics: recorded as its command).
  void step(const Env& env, const TimeStep& ts, const EnvAction* proposed = nullptr);
  const EpisodeRecord& record() const { return rec_; }

 private:
  void sample(const Env& env);
  bool lidar_ = false;
  LidarConfig grid_lidar_, lidar_cfg_;
  std::shared_ptr<const World> world_;  // the world the raycaster was built for (held: a generated one is freed at the next reset)
  EpisodeRecord rec_;
  std::optional<Raycaster2D> raycaster_;
  Eigen::Isometry3d X_RS_ = Eigen::Isometry3d::Identity();
  std::vector<double> radii_;
  SceneState scene_;
};

}  // namespace rlnav::exp
