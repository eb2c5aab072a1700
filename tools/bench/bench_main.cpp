// rlnav_bench: speed of the hot paths (docs/results/benchmarks.md). Timings live here, never in tests.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "agent/ddpg_learner.hpp"
#include "agent/replay.hpp"
#include "agent/tabular.hpp"
#include "experiments/run/checkpoint.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/planner.hpp"
#include "experiments/run/run.hpp"
#include "sim/env/grid_env.hpp"
#include "sim/fusion/pipeline.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/robot/footprint.hpp"
#include "sim/gen/generate.hpp"
#include "sim/plan/any_angle.hpp"
#include "sim/plan/astar.hpp"
#include "experiments/media/film.hpp"
#include "sim/render/renderer.hpp"
#include "sim/render/video.hpp"
#include "sim/world/world.hpp"

namespace {

using namespace rlnav;

std::string src(const std::string& rel) { return std::string(RLNAV_SOURCE_DIR) + "/" + rel; }

void BM_GridStep(benchmark::State& st) {
  const auto world = load_world(src("worlds/paper30.yaml"));
  GridEnv env(world);
  Rng rng(1);
  env.reset(0);
  for (auto _ : st) {
    int m = static_cast<int>(rng.below(8));
    if (!env.legal(m)) m = 0;
    if (env.done() || !env.legal(m)) {
      env.reset(0);
      continue;
    }
    auto r = env.step(m);
    benchmark::DoNotOptimize(r);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_GridStep);

void BM_AStar(benchmark::State& st) {
  GridMap map;
  CellXY s, g;
  if (st.range(0) == 30) {
    const auto w = load_world(src("worlds/paper30.yaml"));
    map = w->map;
    s = w->start;
    g = w->goal;
  } else {
    const std::string f = src("../shared/testdata/turtlebot3/map/map.yaml");
    try {
      map = load_map(f);
    } catch (const std::exception&) {
      st.SkipWithError("shared testdata absent");
      return;
    }
    // A long query: from the first free cell to the free cell farthest from it by geodesic distance.
    int first = 0;
    while (map.cells[static_cast<std::size_t>(first)] != Cell::Free) ++first;
    s = map.cell_of(first);
    const auto d = distance_field(map, s);
    int far = first;
    for (int i = 0; i < static_cast<int>(d.size()); ++i)
      if (std::isfinite(d[i]) && d[i] > d[far]) far = i;
    g = map.cell_of(far);
    st.counters["path_cells"] = d[far];
  }
  for (auto _ : st) benchmark::DoNotOptimize(astar(map, s, g));
}
BENCHMARK(BM_AStar)->Arg(30)->Arg(384)->Unit(benchmark::kMicrosecond);

void BM_TabularEpisode(benchmark::State& st) {
  const auto cfg = exp::load_run_config(src("experiments/paper/grid_q_learning.yaml"));
  const auto world = load_world(cfg.world);
  GridEnv env(world, cfg.reward);
  auto learner = exp::make_learner(cfg, env.spec());
  std::uint64_t ep = 0;
  long long steps = 0;
  for (auto _ : st) steps += exp::run_episode(env, *learner, exp::EpisodeMode::Train, ++ep).steps;
  st.counters["steps/episode"] = static_cast<double>(steps) / static_cast<double>(st.iterations());
}
BENCHMARK(BM_TabularEpisode)->Unit(benchmark::kMicrosecond);

agent::DdpgConfig bench_cfg(int h, int b) {
  agent::DdpgConfig c;
  c.hidden = h;
  c.batch = b;
  c.tau = 0.005;
  c.buffer = 4096;
  return c;
}

void BM_DdpgUpdate(benchmark::State& st) {
  const int h = static_cast<int>(st.range(0)), b = static_cast<int>(st.range(1));
  agent::DdpgLearner l(30, 2, bench_cfg(h, b), 1);
  Rng rng(2);
  agent::Vec s(30), a(2), s2(30);
  for (int i = 0; i < 4096; ++i) {
    for (int k = 0; k < 30; ++k) s[k] = static_cast<float>(rng.uniform(-1, 1)), s2[k] = static_cast<float>(rng.uniform(-1, 1));
    a << static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1));
    l.replay().add(s, a, static_cast<float>(rng.normal()), s2, i % 50 == 0, false);
  }
  agent::Batch batch;
  l.replay().sample(b, rng, batch);
  for (auto _ : st) l.update_on(batch);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_DdpgUpdate)->Args({64, 64})->Args({64, 256})->Args({256, 64})->Args({256, 256})->Unit(benchmark::kMicrosecond);

void BM_ActorForward(benchmark::State& st) {
  const int h = static_cast<int>(st.range(0));
  agent::DdpgLearner l(30, 2, bench_cfg(h, 64), 1);
  agent::Vec x = agent::Vec::Random(30), y(2);
  for (auto _ : st) {
    l.actor().forward_one(x, y);
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_ActorForward)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

void BM_PerSample(benchmark::State& st) {
  const int n = 1 << 20;  // 1M entries
  agent::PrioritizedReplay r(n, 1, 1, {});
  Rng rng(3);
  agent::Vec v(1);
  v[0] = 0;
  for (int i = 0; i < n; ++i) r.add(v, v, 0, v, false, false);
  std::vector<int> idx(1);
  agent::Vec td(1);
  for (int i = 0; i < n; i += 7) {  // spread priorities
    idx[0] = i;
    td[0] = static_cast<float>(rng.uniform(0, 5));
    r.update_priorities(idx, td);
  }
  agent::Batch b;
  const int batch = static_cast<int>(st.range(0));
  for (auto _ : st) r.sample(batch, rng, b);
}
BENCHMARK(BM_PerSample)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace

// One control step (10 physics substeps at 100 Hz) of the Burger in paper30 with its moving
// obstacle, driving arcs in the open; the world is rebuilt (untimed) every 100 steps.
void BM_PhysicsStep(benchmark::State& st) {
  const auto w = load_world(src("worlds/paper30.yaml"));
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  int i = 0;
  for (auto _ : st) {
    sim.step(0.2, 0.3);
    if (++i % 100 == 0) {
      st.PauseTiming();
      sim.reset();
      st.ResumeTiming();
    }
  }
  st.counters["substeps"] = w->substeps;
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

// Building the Bullet world (merged wall boxes, robot) for the 384x384 TurtleBot3 map.
void BM_PhysicsBuildRosMap(benchmark::State& st) {
  auto w = std::make_shared<World>();
  try {
    w->map = load_map(src("../shared/testdata/turtlebot3/map/map.yaml"));
  } catch (const std::exception&) {
    st.SkipWithError("shared testdata absent");
    return;
  }
  int first = 0;
  while (w->map.cells[static_cast<std::size_t>(first)] != Cell::Free) ++first;
  w->start = w->map.cell_of(first);
  auto robot = std::make_shared<const RobotModel>(load_robot(src("robots/turtlebot3_burger/turtlebot3_burger.urdf")));
  int boxes = 0;
  for (auto _ : st) {
    PhysicsSim sim(w, robot);
    boxes = sim.num_wall_boxes();
  }
  st.counters["wall_boxes"] = boxes;
}
BENCHMARK(BM_PhysicsBuildRosMap)->Unit(benchmark::kMillisecond);

// One 360-beam LDS-01 scan in paper30 (exact grid traversal plus the moving obstacle), noise on.
void BM_LidarScan(benchmark::State& st) {
  const auto w = load_world(src("worlds/paper30.yaml"));
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  for (int i = 0; i < 20; ++i) sim.step(0.2, 0.2);
  const Raycaster2D rc(w->map);
  LidarConfig c;
  c.beams = static_cast<int>(st.range(0));
  const Eigen::Isometry3d X = sim.link_pose("base_scan");
  std::vector<Circle> circles;
  for (const auto& p : sim.obstacle_poses()) circles.push_back({p.x, p.y, w->dynamic_obstacles[0].radius});
  Rng rng(1);
  for (auto _ : st) benchmark::DoNotOptimize(scan_lidar(rc, c, X, circles, &rng));
}
BENCHMARK(BM_LidarScan)->Arg(360)->Unit(benchmark::kMicrosecond);

// All sensors (lidar, three sonars, encoders, the IMU's step mean), odometry, the EKF and the
// state vector for one control step. Untimed: the physics step, with the IMU's samples that
// the substep observer takes inside it.
void BM_SenseAll(benchmark::State& st) {
  const auto w = load_world(src("worlds/paper30.yaml"));
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  SensorSuite sensors(sim, SensorConfig{}, 1);
  Perception per(sensors, sim);
  int i = 0;
  for (auto _ : st) {
    st.PauseTiming();
    sim.step(0.2, 0.3, &sensors);
    if (++i % 100 == 0) sim.reset();
    st.ResumeTiming();
    sensors.sense();
    per.update(0.2, 0.3);
    benchmark::DoNotOptimize(per.state().data());
  }
}
BENCHMARK(BM_SenseAll)->Unit(benchmark::kMicrosecond);

// The shipped improved-DDPG physics config's env and learner, stepping with resets between episodes
// (on another world when one is given).
struct PhysicsAgent {
  explicit PhysicsAgent(const std::string& world = "", std::vector<std::string> sets = {})
      : cfg(exp::load_run_config(src("experiments/paper/physics_improved_ddpg.yaml"), with_world(world, std::move(sets)))) {}
  static std::vector<std::string> with_world(const std::string& world, std::vector<std::string> sets) {
    if (!world.empty()) sets.push_back("world=" + world);
    return sets;
  }
  exp::RunConfig cfg;
  std::unique_ptr<Env> env = exp::make_env(cfg);
  std::unique_ptr<agent::Learner> learner = exp::make_learner(cfg, env->spec());
  std::vector<float> obs = *env->reset(1).obs;
  EnvAction a;
  std::uint64_t ep = 1;
  // One agent step; with learn, exploration and the transition (and its update) too.
  void step(bool learn, bool explore = false) {
    const agent::Observation o{-1, obs.data(), static_cast<int>(obs.size())};
    const agent::Action act = learner->act(o, learn || explore);
    a.value.assign(act.value.data(), act.value.data() + act.value.size());
    const TimeStep ts = env->step(a);
    if (learn)
      learner->observe(o, act, ts.reward, {-1, ts.obs->data(), static_cast<int>(ts.obs->size())}, ts.terminated, ts.truncated);
    obs = *ts.obs;
  }
  void reset_if_done() {
    if (env->done()) obs = *env->reset(++ep).obs;
  }
};

// One full physics-tier agent step in paper30: the actor's forward pass on the observation, the
// a priori filter's check, physics substeps with IMU sampling, every sensor, odometry, the EKF,
// the state vector and the task's reward. The shipped improved-DDPG config's env and sizes.
// Greedy agent steps, resets between episodes untimed.
void greedy_steps(benchmark::State& st, PhysicsAgent& p) {
  for (auto _ : st) {
    p.step(false);
    if (p.env->done()) {
      st.PauseTiming();
      p.reset_if_done();
      st.ResumeTiming();
    }
  }
  st.counters["steps/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void BM_EnvStep(benchmark::State& st) {
  PhysicsAgent p;
  greedy_steps(st, p);
}
BENCHMARK(BM_EnvStep)->Unit(benchmark::kMicrosecond);

// The same step localizing on the map (env.localization: map): the scan matched to the map's
// distance field and the EKF's pose fix on top.
void BM_EnvStepLocalized(benchmark::State& st) {
  PhysicsAgent p("", {"env.localization=map"});
  greedy_steps(st, p);
}
BENCHMARK(BM_EnvStepLocalized)->Unit(benchmark::kMicrosecond);

// An episode's reset on a fresh generated world (env.worlds: {generate: ...}): the world drawn and
// generated, its Bullet world, distance fields, route and samplers built, the sensors' first
// readings. Arg 0: the five kinds' mix; 1 for comparison: a reset on paper30, the same world.
void BM_EnvResetNewWorld(benchmark::State& st) {
  const std::vector<std::string> sets = {
      "env.worlds={generate: {kinds: [cave, rooms, maze, pillars, corridor], seed: 3}}", "env.starts.random=true"};
  exp::RunConfig cfg = exp::load_run_config(src("experiments/paper/physics_improved_ddpg.yaml"),
                                            st.range(0) == 0 ? sets : std::vector<std::string>{sets[1]});
  std::unique_ptr<Env> env = exp::make_env(cfg);
  std::uint64_t ep = 0;
  for (auto _ : st) benchmark::DoNotOptimize(env->reset(++ep).obs);
  st.counters["resets/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EnvResetNewWorld)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// How the agent step's cost grows with the world (issue 24): Arg 0 paper30 (30 x 30 cells, its
// walls and one moving obstacle), 1 a dense 30 x 30 world of pillars two cells apart (BARN-like
// clutter), 2 an open 100 x 100 world with rows of walls. The worlds are written to a temp folder.
std::string scaling_world(int which) {
  if (which == 0) return src("worlds/paper30.yaml");
  const int n = which == 1 ? 30 : 100;
  std::string map;
  for (int y = n - 1; y >= 0; --y) {
    for (int x = 0; x < n; ++x) {
      const bool border = x == 0 || y == 0 || x == n - 1 || y == n - 1;
      const bool pillar = which == 1 && x % 3 == 0 && y % 3 == 0 && x > 2 && y > 2 && x < n - 3 && y < n - 3;
      const bool row = which == 2 && y % 10 == 5 && x % 25 != 12 && x > 0 && x < n - 1;
      map += border || pillar || row ? '#' : '.';
    }
    map += '\n';
  }
  const auto dir = std::filesystem::temp_directory_path() / ("rlnav_bench_world" + std::to_string(which));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "m.txt") << map;
  std::ofstream(dir / "w.yaml") << "map: m.txt\ncell_size: 0.25\nstart: {cell: [1, 1]}\ngoal: {cell: [" << n - 2 << ", " << n - 2
                                << "]}\ntime_limit_s: 2000\nrobot: " << src("robots/turtlebot3_burger/turtlebot3_burger.urdf") << "\n";
  return (dir / "w.yaml").string();
}

void BM_EnvStepScaling(benchmark::State& st) {
  PhysicsAgent p(scaling_world(static_cast<int>(st.range(0))));
  greedy_steps(st, p);
  const auto& w = *p.env->scene_info().world;
  st.counters["cells"] = static_cast<double>(w.map.width) * w.map.height;
  st.counters["blocked"] = static_cast<double>(w.map.count(Cell::Occupied));
  st.counters["wall_boxes"] = PhysicsSim(p.env->scene_info().world, p.env->scene_info().robot).num_wall_boxes();
}
BENCHMARK(BM_EnvStepScaling)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// SPL's reference on the physics tier (sim/plan/any_angle.hpp), computed at every reset: from the
// world's start to its goal on the scaling benchmark's three worlds.
void BM_ShortestPathBound(benchmark::State& st) {
  const auto w = load_world(scaling_world(static_cast<int>(st.range(0))));
  const GridMap& m = w->map;
  const AnyAngle a(m);
  const double sx = m.center_x(w->start.x), sy = m.center_y(w->start.y), gx = m.center_x(w->goal.x), gy = m.center_y(w->goal.y);
  double d = 0;
  for (auto _ : st) benchmark::DoNotOptimize(d = a.shortest_m(sx, sy, gx, gy));
  st.counters["metres"] = d;
  st.counters["corners"] = static_cast<double>(a.corners());
}
BENCHMARK(BM_ShortestPathBound)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// One procedural world of 30 x 30 cells for the Burger (sim/gen): the layout, the footprint's
// inflation, start, goal and route, retries included. Arg: the kind's index in generator_kinds().
void BM_GenerateWorld(benchmark::State& st) {
  GenRequest r;
  r.kind = generator_kinds()[static_cast<std::size_t>(st.range(0))];
  st.SetLabel(r.kind);
  std::uint64_t seed = 0;
  int attempts = 0;
  for (auto _ : st) attempts += generate_world(r, seed++).attempts;
  st.counters["attempts"] = static_cast<double>(attempts) / static_cast<double>(seed);
}
BENCHMARK(BM_GenerateWorld)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

// One DWA command (sim/control/dwa.hpp) on paper30's scan: the window's 7 x 21 arcs rolled out
// 1.7 s against the lidar's returns within 2 m, as `rlnav eval --planner dwa` runs it every step.
// Arg: where the robot stands (0: the start, open; 1: beside the barrier, many returns near).
void BM_DwaCommand(benchmark::State& st) {
  PhysicsAgent p;
  auto& robot = dynamic_cast<RobotEnv&>(static_cast<CheckedEnv&>(*p.env).inner());
  robot.place(st.range(0) == 0 ? PlanarPose{0.625, 0.625, 0} : PlanarPose{3.0, 2.0, 0});
  std::vector<Eigen::Vector2d> pts;
  exp::scan_points(robot, pts);
  FootprintBox box;
  footprint_box(*robot.scenario().robot, box.x_min, box.x_max, box.y_min, box.y_max);
  Dwa dwa({}, robot.limits(), box, 0.1);
  std::vector<PlanarPose> route;
  for (int i = 0; i <= 40; ++i) route.push_back({robot.sim().pose().x + 0.1 * i, robot.sim().pose().y + 0.05 * i, 0});
  int found = 0, n = 0;
  for (auto _ : st) {
    dwa.reset();
    found += dwa.command(robot.perception().ekf().pose(), pts, route).found;
    ++n;
  }
  st.counters["returns"] = static_cast<double>(pts.size());
  st.counters["found"] = static_cast<double>(found) / n;
}
BENCHMARK(BM_DwaCommand)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// BM_EnvStep plus what training adds: exploration noise, storing the transition and one DDPG
// update (prioritized replay) at the shipped config's sizes, past the warm-up.
void BM_TrainStep(benchmark::State& st) {
  PhysicsAgent p;
  for (int i = 0; i < p.cfg.agent.ddpg.warmup + 10; ++i) {
    p.step(true);
    p.reset_if_done();
  }
  for (auto _ : st) {
    p.step(true);
    p.reset_if_done();
  }
  st.counters["steps/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrainStep)->Unit(benchmark::kMicrosecond);

// One core's peak single-precision FMA rate: 10 independent chains of 8-wide FMAs (AVX2), the
// ceiling the networks' updates are measured against (counter GFLOP/s; 2 FLOP per lane and FMA).
void BM_FmaPeak(benchmark::State& st) {
#if defined(__FMA__) && defined(__AVX2__)
  // Ten named accumulators stay in registers (an array's would round-trip through memory).
  constexpr int kChains = 10, kRounds = 4096;
  __m256 c0 = _mm256_set1_ps(0.0f), c1 = _mm256_set1_ps(0.1f), c2 = _mm256_set1_ps(0.2f), c3 = _mm256_set1_ps(0.3f),
         c4 = _mm256_set1_ps(0.4f), c5 = _mm256_set1_ps(0.5f), c6 = _mm256_set1_ps(0.6f), c7 = _mm256_set1_ps(0.7f),
         c8 = _mm256_set1_ps(0.8f), c9 = _mm256_set1_ps(0.9f);
  const __m256 m = _mm256_set1_ps(0.999999f), a = _mm256_set1_ps(1e-7f);
  for (auto _ : st) {
    for (int r = 0; r < kRounds; ++r) {
      c0 = _mm256_fmadd_ps(c0, m, a), c1 = _mm256_fmadd_ps(c1, m, a), c2 = _mm256_fmadd_ps(c2, m, a);
      c3 = _mm256_fmadd_ps(c3, m, a), c4 = _mm256_fmadd_ps(c4, m, a), c5 = _mm256_fmadd_ps(c5, m, a);
      c6 = _mm256_fmadd_ps(c6, m, a), c7 = _mm256_fmadd_ps(c7, m, a), c8 = _mm256_fmadd_ps(c8, m, a);
      c9 = _mm256_fmadd_ps(c9, m, a);
    }
    benchmark::DoNotOptimize(c0), benchmark::DoNotOptimize(c1), benchmark::DoNotOptimize(c2);
    benchmark::DoNotOptimize(c3), benchmark::DoNotOptimize(c4), benchmark::DoNotOptimize(c5);
    benchmark::DoNotOptimize(c6), benchmark::DoNotOptimize(c7), benchmark::DoNotOptimize(c8);
    benchmark::DoNotOptimize(c9);
  }
  st.counters["GFLOP/s"] = benchmark::Counter(2.0 * 8 * kChains * kRounds * static_cast<double>(st.iterations()) / 1e9,
                                              benchmark::Counter::kIsRate);
#else
  st.SkipWithError("built without AVX2 and FMA (RLNAV_AVX2=OFF)");
  for (auto _ : st) {
  }
#endif
}
BENCHMARK(BM_FmaPeak)->Unit(benchmark::kMicrosecond);

// Multiply-adds of one DDPG update (DdpgLearner::update_on, no TD3) per sample, for an actor
// obs-h-h-act and a critic (obs+act)-h-h-1: target actor and critic forward (A + C), critic forward
// and backward with its weights' gradients (2C + h^2 + h), actor forward, critic forward, critic
// backward to its input (A + 2C), actor backward (A + h^2 + h act).
double ddpg_update_flops(int obs, int act, int h, int batch) {
  const double A = static_cast<double>(obs) * h + h * h + h * act, C = static_cast<double>(obs + act) * h + h * h + h;
  return 2.0 * batch * (3 * A + 5 * C + 2.0 * h * h + h + static_cast<double>(h) * act);
}

// One DDPG update of the shipped physics config's learner (hidden 64, batch 64, prioritized replay
// at its full capacity, the env's 37 observations and 2 actions): the batch's prioritized sample,
// the networks' update and the priorities' update. Counters: the networks' FLOPs per update, and
// those FLOPs over the measured time (Arg 0: sampling and priorities included; compare BM_FmaPeak).
// Arg 1: update_on alone, on one batch.
void BM_DdpgUpdateShipped(benchmark::State& st) {
  const exp::RunConfig cfg = exp::load_run_config(src("experiments/paper/physics_improved_ddpg.yaml"));
  const EnvSpec spec = exp::make_env(cfg)->spec();
  std::unique_ptr<agent::Learner> owner = exp::make_learner(cfg, spec);
  auto& l = dynamic_cast<agent::DdpgLearner&>(*owner);
  const int obs = spec.observation.size(), act = spec.action.size(), cap = l.replay().capacity();
  Rng rng(2);
  agent::Vec s(obs), a(act), s2(obs);
  for (int i = 0; i < cap; ++i) {
    for (int k = 0; k < obs; ++k) s[k] = static_cast<float>(rng.uniform(-1, 1)), s2[k] = static_cast<float>(rng.uniform(-1, 1));
    for (int k = 0; k < act; ++k) a[k] = static_cast<float>(rng.uniform(-1, 1));
    l.replay().add(s, a, static_cast<float>(rng.normal()), s2, i % 200 == 0, false);
  }
  agent::Batch batch;
  l.replay().sample(cfg.agent.ddpg.batch, rng, batch);
  const bool alone = st.range(0) == 1;
  st.SetLabel(alone ? "update_on" : "sample + update_on + priorities");
  for (auto _ : st) {
    if (alone) l.update_on(batch);
    else l.update();
  }
  const double flops = ddpg_update_flops(obs, act, cfg.agent.ddpg.hidden, cfg.agent.ddpg.batch);
  st.counters["MFLOP"] = flops / 1e6;
  st.counters["GFLOP/s"] = benchmark::Counter(flops / 1e9 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DdpgUpdateShipped)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// BM_EnvStep with the exploring actions of training (the untrained actor plus OU noise and random
// actions while the replay warms up), without storing transitions or updating: BM_TrainStep's env
// part, whose actions drive the robot into walls and the filter far more than greedy ones do.
void BM_EnvStepExplore(benchmark::State& st) {
  PhysicsAgent p;
  for (auto _ : st) {
    p.step(false, true);
    if (p.env->done()) {
      st.PauseTiming();
      p.reset_if_done();
      st.ResumeTiming();
    }
  }
  st.counters["steps/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EnvStepExplore)->Unit(benchmark::kMicrosecond);

// A full checkpoint of a learner whose prioritized replay is full of physics transitions (the
// shipped observation: 37 floats, 2 actions): header, loop state, networks, Adam moments,
// buffer and priorities, streamed to a temp file, fsync, rename. Wall time, the file's size.
// Arg: buffer size (the shipped physics configs hold 200000).
void BM_Checkpoint(benchmark::State& st) {
  agent::DdpgConfig c;
  c.prioritized = true;
  c.buffer = static_cast<int>(st.range(0));
  c.hidden = 256;
  const int obs = 37, act = 2;
  agent::DdpgLearner l(obs, act, c, 1);
  agent::Vec s = agent::Vec::Constant(obs, 0.5f), a = agent::Vec::Constant(act, 0.1f);
  for (int i = 0; i < c.buffer; ++i) {
    s[0] = static_cast<float>(i);
    l.replay().add(s, a, -0.1f, s, false, false);
  }
  const std::string file = (std::filesystem::temp_directory_path() / "rlnav_bench_checkpoint.bin").string();
  const exp::CheckpointSections sec{"config", std::string(1000, 'l'), "times"};
  std::uint64_t bytes = 0;
  for (auto _ : st) bytes = exp::write_checkpoint(file, sec, l).bytes;
  std::filesystem::remove(file);
  st.counters["MB"] = static_cast<double>(bytes) / 1e6;
  st.counters["MB/s"] = benchmark::Counter(static_cast<double>(bytes) / 1e6 * static_cast<double>(st.iterations()),
                                           benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Checkpoint)->Arg(200000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

// One top-down frame of paper30 with the Burger from its meshes, the moving obstacle and a trail,
// read back into an RGB image (what a video frame costs before encoding).
void BM_RenderFrame(benchmark::State& st) {
  const auto w = load_world(src("worlds/paper30.yaml"));
  RenderOptions ro;
  ro.width = static_cast<int>(st.range(0));
  ro.height = static_cast<int>(st.range(1));
  Renderer r(w, std::make_shared<const RobotModel>(load_robot(w->robot)), ro);
  Frame f;
  f.robot = {w->map.center_x(w->start.x), w->map.center_y(w->start.y), 0.3};
  f.obstacles = {{3.6, 5.5, 0.0}};
  for (int i = 0; i < 100; ++i) f.trail.emplace_back(f.robot.x + 0.01 * i, f.robot.y + 0.005 * i);
  f.text = "TRAIN 200  STEP 12/40  RETURN -1.30";
  std::size_t sum = 0;
  for (auto _ : st) {
    f.robot.yaw += 0.01;
    sum += r.render(f).rgb[0];
  }
  benchmark::DoNotOptimize(sum);
  st.counters["fps"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  st.SetLabel(r.gl_description() + ", robot " + std::to_string(r.robot_triangles()) + " triangles");
}
BENCHMARK(BM_RenderFrame)->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

// A recorded 400-step physics episode (40 s at 0.1 s) filmed top-down at 640x480 into an H.264
// MP4: rendering, the pipe and ffmpeg's encoding, wall time.
void BM_EpisodeToMp4(benchmark::State& st) {
  if (find_ffmpeg().empty()) {
    st.SkipWithError("no ffmpeg on PATH");
    return;
  }
  const auto rec = exp::drive_episode(src("worlds/paper30.yaml"), "", {}, 0.2, 0.1, 40.0, false);
  exp::FilmOptions o;
  o.mp4 = "/tmp/rlnav_bench_episode.mp4";
  int frames = 0;
  for (auto _ : st) frames = exp::film(rec, o).frames;
  st.counters["frames"] = frames;
  std::remove(o.mp4.c_str());
}
BENCHMARK(BM_EpisodeToMp4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
