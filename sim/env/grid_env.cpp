#include "sim/env/grid_env.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::None: return "none";
    case Outcome::Goal: return "goal";
    case Outcome::Wall: return "wall";
    case Outcome::Obstacle: return "obstacle";
    case Outcome::TimeLimit: return "time_limit";
    case Outcome::Diverged: return "diverged";
  }
  return "?";
}

const char* to_string(Tier t) { return t == Tier::Grid ? "grid" : "physics"; }

bool parse_tier(const std::string& s, Tier& out) {
  if (s == "grid") out = Tier::Grid;
  else if (s == "physics") out = Tier::Physics;
  else return false;
  return true;
}

bool is_collision(Outcome o) { return o == Outcome::Wall || o == Outcome::Obstacle; }

bool Box::contains(const std::vector<float>& v) const {
  if (v.size() != names.size()) return false;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] >= low[i] && v[i] <= high[i])) return false;
  return true;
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
    : world_(std::move(world)), task_(reward, *world_, dist_), tabular_(tabular), schedule_(world_->dynamic_obstacles) {
  info_.world = world_;
  dist_ = distance_field(world_->map, world_->goal);
  if (!std::isfinite(dist_[world_->map.index(world_->start)]))
    throw NoAnswer(world_->file + ": the goal cannot be reached from the start on the static map");
  const long long states = static_cast<long long>(world_->map.cells.size()) * schedule_.num_phases();
  if (states > 200000000LL) throw InputError(world_->file + ": tabular state space too large (" + std::to_string(states) + ")");
  auto path = astar(world_->map, world_->start, world_->goal);
  RLNAV_CHECK(path.has_value());  // the distance field says it is reachable
  opt_path_ = std::move(*path);
  spec_.tier = Tier::Grid;
  spec_.observation.names = feature_names();
  spec_.observation.low.assign(feature_names().size(), -1.0f);
  spec_.observation.high.assign(feature_names().size(), 1.0f);
  spec_.action.names = {"dir_x", "dir_y"};
  spec_.action.low = {-1.0f, -1.0f};
  spec_.action.high = {1.0f, 1.0f};
  spec_.num_states = num_states();
  spec_.num_actions = kNumMoves;
  spec_.control_dt = world_->control_dt;
}

long long GridEnv::num_states() const {
  const auto cells = static_cast<long long>(world_->map.cells.size());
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

TimeStep GridEnv::reset(std::uint64_t seed) {
  rng_ = Rng(seed, "grid_env");
  robot_ = world_->start;
  t_ = 0;
  last_move_ = -1;
  path_length_ = 0.0;
  done_ = false;
  return observe();
}

TimeStep GridEnv::place(CellXY cell) {
  RLNAV_CHECK(world_->map.free(cell));
  robot_ = cell;
  return observe();
}

bool GridEnv::legal(int move) const { return move_legal(world_->map, robot_, move); }

int GridEnv::nearest_legal(int move) const {
  for (int k = 1; k <= 4; ++k)
    for (int s : {k, -k}) {
      const int m = ((move + s) % kNumMoves + kNumMoves) % kNumMoves;
      if (legal(m)) return m;
    }
  return -1;
}

bool GridEnv::expert_action(EnvAction& out) {
  if (done_) return false;
  int move = -1;
  const auto& cells = opt_path_.cells;
  if (t_ + 1 < static_cast<int>(cells.size()) && cells[static_cast<std::size_t>(t_)] == robot_) {
    const CellXY a = cells[static_cast<std::size_t>(t_)], b = cells[static_cast<std::size_t>(t_) + 1];
    for (int m = 0; m < kNumMoves; ++m)
      if (a.x + kMoveDx[m] == b.x && a.y + kMoveDy[m] == b.y) move = m;
  } else {
    double best = dist_[world_->map.index(robot_)];
    for (int m = 0; m < kNumMoves; ++m)
      if (legal(m)) {
        const double d = dist_[world_->map.index({robot_.x + kMoveDx[m], robot_.y + kMoveDy[m]})];
        if (d < best) best = d, move = m;
      }
  }
  if (move < 0) return false;
  out.index = move;
  out.value = {static_cast<float>(std::cos(move * M_PI / 4.0)), static_cast<float>(std::sin(move * M_PI / 4.0))};
  return true;
}

void GridEnv::scene(SceneState& out) const {
  const GridMap& m = world_->map;
  out.robot = {m.center_x(robot_.x), m.center_y(robot_.y),
               last_move_ < 0 ? world_->start_yaw : std::remainder(last_move_ * M_PI / 4.0, 2 * M_PI)};
  out.obstacles.clear();
  for (int i = 0; i < schedule_.num_obstacles(); ++i) {
    const CellXY c = obstacle(i);
    out.obstacles.push_back({m.center_x(c.x), m.center_y(c.y), 0.0});
  }
}

TimeStep GridEnv::step(const EnvAction& a) {
  if (a.index >= 0) return step(a.index);
  RLNAV_CHECK(a.value.size() == 2);
  return step(move_from_direction(a.value[0], a.value[1]));
}

TimeStep GridEnv::step_continuous(float ax, float ay) { return step(move_from_direction(ax, ay)); }

TimeStep GridEnv::step(int move) {
  RLNAV_CHECK(!done_);
  RLNAV_CHECK(move >= 0 && move < kNumMoves);
  const GridMap& m = world_->map;
  StepInfo info;
  const CellXY from = robot_;
  if (!move_legal(m, from, move)) {
    info.illegal = true;
    if (filter_) {
      const int alt = nearest_legal(move);
      if (alt >= 0) {
        move = alt;
        info.filtered = true;
      }
    }
  }
  const int ph0 = schedule_.phase(t_);
  ++t_;
  const int ph1 = schedule_.phase(t_);
  Outcome collision = Outcome::None;
  last_move_ = move;  // the robot faces where it went, or tried to go
  const bool legal = move_legal(m, from, move);
  if (!legal) {
    collision = Outcome::Wall;  // the robot stays where it was
  } else {
    robot_ = {from.x + kMoveDx[move], from.y + kMoveDy[move]};
    path_length_ += move_length(move);
    for (int i = 0; i < schedule_.num_obstacles(); ++i) {
      const CellXY o0 = schedule_.cell(i, ph0), o1 = schedule_.cell(i, ph1);
      if (robot_ == o1 || (robot_ == o0 && o1 == from)) collision = Outcome::Obstacle;
    }
  }
  const GridStepResult r = task_.step(from, robot_, legal, legal ? move_length(move) : 0.0, collision, t_);
  const double reward = r.reward;
  const bool terminated = r.terminated, truncated = r.truncated;
  const Outcome outcome = r.outcome;
  done_ = terminated || truncated;
  TimeStep out = observe();
  out.reward = reward;
  out.terminated = terminated;
  out.truncated = truncated;
  info.outcome = outcome;
  info.steps = t_;
  info.path_m = path_length_ * m.resolution;
  info.time_s = t_ * world_->control_dt;
  info.executed = {static_cast<float>(move)};
  out.info = std::move(info);
  return out;
}

TimeStep GridEnv::observe() {
  const GridMap& m = world_->map;
  const int ph = schedule_.phase(t_);
  state_ = tabular_ == TabularState::Cell ? m.index(robot_) : m.index(robot_) * schedule_.num_phases() + ph;
  std::vector<float>& f = features_;
  f.clear();
  const float W = static_cast<float>(m.width), H = static_cast<float>(m.height);
  f.push_back(2.0f * (static_cast<float>(robot_.x) + 0.5f) / W - 1.0f);
  f.push_back(2.0f * (static_cast<float>(robot_.y) + 0.5f) / H - 1.0f);
  f.push_back(static_cast<float>(world_->goal.x - robot_.x) / W);
  f.push_back(static_cast<float>(world_->goal.y - robot_.y) / H);
  for (int dy = kPatch; dy >= -kPatch; --dy)
    for (int dx = -kPatch; dx <= kPatch; ++dx)
      if (dx || dy) f.push_back(m.free(robot_.x + dx, robot_.y + dy) ? 0.0f : 1.0f);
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
  f.insert(f.end(), {odx, ody, ovx, ovy});
  const float ux = (static_cast<float>(robot_.x) + 0.5f) / W, uy = (static_cast<float>(robot_.y) + 0.5f) / H;
  for (int k = 0; k < kRbf; ++k) f.push_back(rbf(ux, k));
  for (int k = 0; k < kRbf; ++k) f.push_back(rbf(uy, k));
  TimeStep ts;
  ts.obs = &features_;
  ts.state = state_;
  ts.info.steps = t_;
  ts.info.path_m = path_length_ * m.resolution;
  ts.info.time_s = t_ * world_->control_dt;
  return ts;
}

}  // namespace rlnav
