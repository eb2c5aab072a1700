#include "sim/env/grid_env.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

const char* to_string(Collision c) {
  switch (c) {
    case Collision::None: return "none";
    case Collision::Wall: return "wall";
    case Collision::Obstacle: return "obstacle";
  }
  return "?";
}

namespace {
constexpr int kPatch = 2;  // local occupancy window radius: 5x5 cells
// Coarse coding of position: Gaussian bumps at kRbf evenly spaced centres per axis. Raw x, y
// alone make an MLP learn sharp turns (the corner of a wall) slowly; bumps localise them.
constexpr int kRbf = 10;
float rbf(float u, int k) {  // u in [0, 1]
  const float c = (static_cast<float>(k) + 0.5f) / kRbf, w = 1.0f / kRbf;
  const float z = (u - c) / w;
  return std::exp(-0.5f * z * z);
}
}

GridEnv::GridEnv(std::shared_ptr<const World> world, GridRewardConfig reward, TabularState tabular)
    : world_(std::move(world)), reward_(reward), tabular_(tabular), schedule_(world_->dynamic_obstacles) {
  dist_ = distance_field(world_->map, world_->goal);
  if (!std::isfinite(dist_[world_->map.index(world_->start)]))
    throw NoAnswer(world_->file + ": the goal cannot be reached from the start on the static map");
  const long long states = static_cast<long long>(world_->map.cells.size()) * schedule_.num_phases();
  if (states > 200000000LL) throw InputError(world_->file + ": tabular state space too large (" + std::to_string(states) + ")");
}

int GridEnv::num_states() const {
  const int cells = static_cast<int>(world_->map.cells.size());
  return tabular_ == TabularState::Cell ? cells : cells * schedule_.num_phases();
}

const std::vector<std::string>& GridEnv::feature_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"x", "y", "goal_dx", "goal_dy"};
    for (int dy = kPatch; dy >= -kPatch; --dy)
      for (int dx = -kPatch; dx <= kPatch; ++dx)
        if (dx || dy) n.push_back("occ_" + std::to_string(dx) + "_" + std::to_string(dy));
    n.insert(n.end(), {"obst_dx", "obst_dy", "obst_vx", "obst_vy"});
    for (const char* axis : {"x", "y"})
      for (int k = 0; k < kRbf; ++k) n.push_back(std::string("rbf_") + axis + std::to_string(k));
    return n;
  }();
  return names;
}

GridObservation GridEnv::reset(std::uint64_t seed) {
  rng_ = Rng(seed, "grid_env");
  robot_ = world_->start;
  t_ = 0;
  path_length_ = 0.0;
  done_ = false;
  return observe();
}

GridObservation GridEnv::place(CellXY cell) {
  RLNAV_CHECK(world_->map.free(cell));
  robot_ = cell;
  return observe();
}

bool GridEnv::legal(int move) const { return move_legal(world_->map, robot_, move); }

double GridEnv::potential(CellXY c) const { return -reward_.shaping_scale * dist_[world_->map.index(c)]; }

GridStep GridEnv::step_continuous(float ax, float ay) { return step(move_from_direction(ax, ay)); }

GridStep GridEnv::step(int move) {
  RLNAV_CHECK(!done_);
  RLNAV_CHECK(move >= 0 && move < kNumMoves);
  const GridMap& m = world_->map;
  GridStep out;
  const CellXY from = robot_;
  const int ph0 = schedule_.phase(t_);
  ++t_;
  const int ph1 = schedule_.phase(t_);
  if (!move_legal(m, from, move)) {
    out.info.illegal_action = true;
    out.info.collision = Collision::Wall;  // the robot stays where it was
  } else {
    robot_ = {from.x + kMoveDx[move], from.y + kMoveDy[move]};
    path_length_ += move_length(move);
    out.reward += reward_.step * move_length(move);
    for (int i = 0; i < schedule_.num_obstacles(); ++i) {
      const CellXY o0 = schedule_.cell(i, ph0), o1 = schedule_.cell(i, ph1);
      if (robot_ == o1 || (robot_ == o0 && o1 == from)) out.info.collision = Collision::Obstacle;
    }
  }
  if (out.info.collision != Collision::None) {
    out.reward += reward_.collision;
    out.terminated = true;
  } else if (robot_ == world_->goal) {
    out.reward += reward_.goal;
    out.info.goal_reached = true;
    out.terminated = true;
  } else if (t_ >= world_->max_steps) {
    out.truncated = true;
  }
  if (reward_.shaping) {
    // Terminal states keep their cell's potential rather than 0: the goal's is 0 anyway, and
    // since Phi <= 0 a crash far from the goal is not paid a bonus of -Phi(s). An optimal policy
    // that reaches the goal stays optimal (README, "Reward shaping").
    out.reward += reward_.shaping_gamma * potential(robot_) - potential(from);
  }
  done_ = out.terminated || out.truncated;
  out.info.steps = t_;
  out.info.path_length = path_length_;
  out.obs = observe();
  return out;
}

GridObservation GridEnv::observe() const {
  const GridMap& m = world_->map;
  GridObservation o;
  const int ph = schedule_.phase(t_);
  o.state = tabular_ == TabularState::Cell ? m.index(robot_) : m.index(robot_) * schedule_.num_phases() + ph;
  o.features.reserve(feature_names().size());
  const float W = static_cast<float>(m.width), H = static_cast<float>(m.height);
  o.features.push_back(2.0f * (static_cast<float>(robot_.x) + 0.5f) / W - 1.0f);
  o.features.push_back(2.0f * (static_cast<float>(robot_.y) + 0.5f) / H - 1.0f);
  o.features.push_back(static_cast<float>(world_->goal.x - robot_.x) / W);
  o.features.push_back(static_cast<float>(world_->goal.y - robot_.y) / H);
  for (int dy = kPatch; dy >= -kPatch; --dy)
    for (int dx = -kPatch; dx <= kPatch; ++dx)
      if (dx || dy) o.features.push_back(m.free(robot_.x + dx, robot_.y + dy) ? 0.0f : 1.0f);
  // Nearest dynamic obstacle: offset (clipped at 5 cells) and its last-step velocity.
  float odx = 1.0f, ody = 1.0f, ovx = 0.0f, ovy = 0.0f;
  int best = -1;
  for (int i = 0; i < schedule_.num_obstacles(); ++i) {
    const CellXY c = schedule_.cell(i, ph);
    const int d = std::max(std::abs(c.x - robot_.x), std::abs(c.y - robot_.y));
    if (best < 0 || d < best) {
      best = d;
      odx = std::clamp(static_cast<float>(c.x - robot_.x) / 5.0f, -1.0f, 1.0f);
      ody = std::clamp(static_cast<float>(c.y - robot_.y) / 5.0f, -1.0f, 1.0f);
      const CellXY prev = schedule_.cell(i, t_ > 0 ? schedule_.phase(t_ - 1) : ph);
      ovx = static_cast<float>(c.x - prev.x);
      ovy = static_cast<float>(c.y - prev.y);
    }
  }
  o.features.insert(o.features.end(), {odx, ody, ovx, ovy});
  const float ux = (static_cast<float>(robot_.x) + 0.5f) / W, uy = (static_cast<float>(robot_.y) + 0.5f) / H;
  for (int k = 0; k < kRbf; ++k) o.features.push_back(rbf(ux, k));
  for (int k = 0; k < kRbf; ++k) o.features.push_back(rbf(uy, k));
  return o;
}

}  // namespace rlnav
