#pragma once
// Classical planners on the physics tier (docs/planners.md), evaluated as a checkpoint is: the
// same env, sensors, test set and JSON. They see what a policy sees, never ground truth: the EKF
// pose, the lidar scan (through the lidar's mounting in the URDF) and the A* route the env plans
// on the known map at reset.
#include <memory>
#include <string>
#include <vector>

#include "agent/learner.hpp"
#include "experiments/run/make.hpp"
#include "sim/control/dwa.hpp"
#include "sim/control/pure_pursuit.hpp"
#include "sim/env/robot_env.hpp"

namespace rlnav::exp {

// dwa, pure_pursuit.
const std::vector<std::string>& planner_names();

// A planner behind the learner interface: act() reads the env, not the observation. It learns
// nothing; save and load refuse. InputError naming the known planners for another name.
std::unique_ptr<agent::Learner> make_planner(const std::string& name, const RobotEnv& env, const DwaConfig& dwa = {},
                                             const PursuitConfig& pursuit = {});

// The lidar's returns in the robot frame: each finite range at least range_min, through the
// lidar's mounting (the URDF's fixed frames).
void scan_points(const RobotEnv& env, std::vector<Eigen::Vector2d>& out);

// `rlnav eval --planner NAME`: as evaluate_checkpoint, with the env of the run config `config`
// (a physics config; default the shipped experiments/paper/physics_improved_ddpg.yaml), its a
// priori filter off (a planner brings its own collision checks).
CheckpointEval evaluate_planner(const std::string& name, const std::string& config, const std::vector<std::string>& worlds,
                                int episodes, std::uint64_t seed, bool random_pairs, const std::string& record_dir = {},
                                int record = 0, const Randomization& perturb = {});

}  // namespace rlnav::exp
