// rlnav._core: the C++ environments, sensors and runs for Python (docs/python.md). The
// Gymnasium-facing classes are in rlnav/__init__.py; this file keeps the GIL-free hot paths.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/rng.hpp"
#include "core/thread_pool.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/report_json.hpp"
#include "experiments/run/run.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/fusion/pipeline.hpp"
#include "sim/physics/physics_sim.hpp"
#if RLNAV_HAVE_RENDER
#include "sim/render/renderer.hpp"
#endif
#include "sim/sensors/sensors.hpp"
#include "sim/world/world.hpp"

namespace py = pybind11;

namespace {

// SIGINT and SIGTERM during a training in Python: the run's stop flag, as the CLI's handler sets
// it; Python's own handlers are put back afterwards (then a KeyboardInterrupt is raised from the
// result, not by Python's handler, which never ran).
struct TrainingSignals {
  static inline volatile std::sig_atomic_t stop = 0;
  struct sigaction old_int {}, old_term {};
  TrainingSignals() {
    stop = 0;
    struct sigaction sa {};
    sa.sa_handler = [](int sig) { stop = sig; };
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int);
    ::sigaction(SIGTERM, &sa, &old_term);
  }
  ~TrainingSignals() {
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
  }
  TrainingSignals(const TrainingSignals&) = delete;
  TrainingSignals& operator=(const TrainingSignals&) = delete;
};

}  // namespace
namespace fs = std::filesystem;
using namespace rlnav;

namespace {

using F32 = py::array_t<float, py::array::c_style | py::array::forcecast>;

// The run config an env is made from: the config file (with overrides), or a minimal one for a
// world; `world` and `tier` given beside a config replace its own.
exp::RunConfig make_config(const std::string& world, const std::string& tier, const std::string& config,
                           std::vector<std::string> overrides) {
  Tier parsed;
  if (!tier.empty() && !parse_tier(tier, parsed)) throw InputError("tier '" + tier + "': expected grid or physics");
  if (config.empty()) {
    if (world.empty()) throw InputError("make: give a world file or a config");
    YAML::Node n;
    n["world"] = fs::absolute(world).lexically_normal().string();
    n["agent"]["type"] = "ddpg";
    n["env"]["tier"] = tier.empty() ? "grid" : tier;
    n["train"]["episodes"] = 1;
    for (const auto& o : overrides) exp::apply_override(n, o);
    return exp::parse_run_config(n, fs::absolute(world).lexically_normal().string());
  }
  if (!world.empty()) overrides.insert(overrides.begin(), "world=" + fs::absolute(world).lexically_normal().string());
  if (!tier.empty()) overrides.insert(overrides.begin(), "env.tier=" + tier);
  return exp::load_run_config(config, overrides);
}

// JSON as Python: objects as dicts, arrays of numbers as float64 arrays (null, JSON's spelling of
// a missing range, as +inf: no return), other arrays as lists.
py::object to_py(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_py(v);
      return d;
    }
    case nlohmann::json::value_t::array: {
      bool numeric = !j.empty();
      for (const auto& v : j) numeric &= v.is_number() || v.is_null();
      if (numeric) {
        py::array_t<double> a(static_cast<py::ssize_t>(j.size()));
        double* p = a.mutable_data();
        for (const auto& v : j) *p++ = v.is_null() ? std::numeric_limits<double>::infinity() : v.get<double>();
        return a;
      }
      py::list l;
      for (const auto& v : j) l.append(to_py(v));
      return l;
    }
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    default: return py::none();
  }
}

py::dict info_dict(const TimeStep& ts) {
  py::dict d;
  d["outcome"] = to_string(ts.info.outcome);
  d["illegal"] = ts.info.illegal;
  d["filtered"] = ts.info.filtered;
  d["steps"] = ts.info.steps;
  d["path_m"] = ts.info.path_m;
  d["time_s"] = ts.info.time_s;
  d["executed_action"] = py::array_t<float>(static_cast<py::ssize_t>(ts.info.executed.size()), ts.info.executed.data());
  if (ts.state >= 0) d["state"] = ts.state;
  return d;
}

py::array_t<float> to_array(const std::vector<float>& v) {
  return py::array_t<float>(static_cast<py::ssize_t>(v.size()), v.data());
}

// One environment: the C++ env plus the bookkeeping Python's API needs.
class CoreEnv {
 public:
  CoreEnv(const std::string& world, const std::string& tier, const std::string& config, const std::vector<std::string>& overrides)
      : cfg_(make_config(world, tier, config, overrides)), env_(exp::make_env(cfg_)) {}

  const EnvSpec& spec() const { return env_->spec(); }
  const exp::RunConfig& config() const { return cfg_; }
  CheckedEnv& env() { return *env_; }
  bool started() const { return started_; }
  bool done() const { return !started_ || env_->done(); }
  const TimeStep& last() const { return last_; }

  // Episode seeds form a stream: reset(seed) starts it, reset() takes its next seed (the first
  // stream, when never seeded, is seed 0).
  const TimeStep& reset_stream(std::optional<std::uint64_t> seed) {
    if (seed) stream_ = *seed;
    return reset(splitmix64(stream_));
  }

  const TimeStep& reset(std::uint64_t episode_seed) {
    last_ = env_->reset(episode_seed);
    started_ = true;
    trail_.clear();
    return last_;
  }

  // The CheckedEnv's checks, before stepping (a vector env checks every action first).
  void check_action(const EnvAction& a) const { env_->check_action(a); }

  // Unchecked: callers checked the action first (and may hold no GIL).
  const TimeStep& step_unchecked(const EnvAction& a) {
    last_ = env_->step(a);
    return last_;
  }

  py::array_t<std::uint8_t> render(int width, int height, const std::string& camera) {
#if !RLNAV_HAVE_RENDER
    (void)width, (void)height, (void)camera;
    throw InputError("render: this rlnav was built without rendering (-DRLNAV_RENDER=OFF)");
#else
    check_frame_size(width, height);
    if (camera != "top" && camera != "chase") throw InputError("camera '" + camera + "': expected top or chase");
    if (!started_) throw std::runtime_error("render before reset(): call reset() first");
    RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.camera = camera == "top" ? CameraKind::Top : CameraKind::Chase;
    if (!renderer_ || renderer_->width() != width || renderer_->height() != height || renderer_->options().camera != ro.camera) {
      const SceneInfo& info = env_->scene_info();
      renderer_ = std::make_unique<Renderer>(info.world, info.robot, ro);
    }
    SceneState sc;
    env_->scene(sc);
    trail_.emplace_back(sc.robot.x, sc.robot.y);
    Frame f;
    f.robot = sc.robot;
    f.obstacles = sc.obstacles;
    f.trail = trail_;
    const Image& img = renderer_->render(f);
    py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(img.height), static_cast<py::ssize_t>(img.width), py::ssize_t{3}});
    std::memcpy(out.mutable_data(), img.rgb.data(), img.rgb.size());
    return out;
#endif
  }

  RobotEnv& robot_env() {
    auto* r = dynamic_cast<RobotEnv*>(&env_->inner());
    if (!r) throw InputError("sensors are a physics-tier feature (make the env with tier='physics')");
    if (!started_) throw std::runtime_error("call reset() first");
    return *r;
  }

  const TimeStep& place(double x, double y, double yaw) {
    RobotEnv& r = robot_env();
    const GridMap& map = r.world().map;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) throw InputError("place: x, y and yaw must be finite");
    const CellXY c = map.cell_at(x, y);
    if (!map.in_bounds(c) || !map.free(c))
      throw InputError("place: (" + std::to_string(x) + ", " + std::to_string(y) + ") is not in a free cell of " + cfg_.world);
    last_ = r.place({x, y, yaw});
    trail_.clear();
    return last_;
  }

  py::object sense() {
    RobotEnv& r = robot_env();
    return to_py(exp::sensor_reading(r.sensors(), r.sim().pose(), r.perception()));
  }

 private:
  exp::RunConfig cfg_;
  std::unique_ptr<CheckedEnv> env_;
  TimeStep last_;
  bool started_ = false;
  std::uint64_t stream_ = 0;
#if RLNAV_HAVE_RENDER
  std::unique_ptr<Renderer> renderer_;
#endif
  std::vector<Eigen::Vector2d> trail_;
};

EnvAction action_from(const CoreEnv& e, const py::handle& a) {
  EnvAction ea;
  if (py::isinstance<py::int_>(a) && !py::isinstance<py::bool_>(a)) {
    ea.index = a.cast<int>();
    if (ea.index < 0) throw InputError("action " + std::to_string(ea.index) + " is negative");
    return ea;
  }
  const py::array arr = py::array::ensure(a);
  if (!arr) throw InputError("action: expected an int or an array of floats");
  if (e.spec().num_actions > 0 && arr.ndim() == 0 && (arr.dtype().kind() == 'i' || arr.dtype().kind() == 'u')) {
    ea.index = py::cast<int>(arr.attr("item")());
    if (ea.index < 0) throw InputError("action " + std::to_string(ea.index) + " is negative");
    return ea;
  }
  const F32 f = F32::ensure(arr);
  if (!f || f.ndim() != 1) throw InputError("action: expected shape (" + std::to_string(e.spec().action.size()) + ",)");
  ea.value.assign(f.data(), f.data() + f.size());
  return ea;
}

py::tuple step_tuple(const TimeStep& ts) {
  return py::make_tuple(to_array(*ts.obs), ts.reward, ts.terminated, ts.truncated, info_dict(ts));
}

int checked_threads(int threads) {
  if (threads < 0 || threads > 256) throw InputError("threads " + std::to_string(threads) + ": must be in 0..256 (0: one per core)");
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// N envs stepped together in C++ with the GIL released. Autoreset in the same step (the
// convention of Gymnasium < 1.0 and Stable-Baselines3): an env whose episode ended is reset at
// once; its last observation is in infos["final_observation"].
class CoreVectorEnv {
 public:
  CoreVectorEnv(const std::string& world, int n, const std::string& tier, const std::string& config,
                const std::vector<std::string>& overrides, int threads)
      : pool_(checked_threads(threads)) {
    if (n < 1 || n > 4096) throw InputError("num_envs " + std::to_string(n) + ": must be in 1..4096");
    for (int i = 0; i < n; ++i) envs_.push_back(std::make_unique<CoreEnv>(world, tier, config, overrides));
  }
  int num_envs() const { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_.threads(); }
  CoreEnv& env(int i) { return *envs_.at(static_cast<std::size_t>(i)); }

  // seeds: one per env, or empty to continue each env's stream.
  py::tuple reset(const std::vector<std::uint64_t>& seeds) {
    if (!seeds.empty() && seeds.size() != envs_.size())
      throw InputError("reset: " + std::to_string(seeds.size()) + " seeds for " + std::to_string(envs_.size()) + " envs");
    const int n = num_envs();
    const int dim = envs_[0]->spec().observation.size();
    py::array_t<float> obs({n, dim});
    float* o = obs.mutable_data();
    {
      py::gil_scoped_release nogil;
      pool_.run(n, [&](int i) {
        auto k = static_cast<std::size_t>(i);
        const TimeStep& ts = envs_[k]->reset_stream(seeds.empty() ? std::nullopt : std::optional<std::uint64_t>(seeds[k]));
        std::copy(ts.obs->begin(), ts.obs->end(), o + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim));
      });
    }
    py::dict info;
    return py::make_tuple(obs, info);
  }

  py::tuple step(const py::array& actions) {
    const int n = num_envs();
    const EnvSpec& s = envs_[0]->spec();
    const int dim = s.observation.size();
    std::vector<EnvAction> acts(static_cast<std::size_t>(n));
    if (s.num_actions > 0 && (actions.dtype().kind() == 'i' || actions.dtype().kind() == 'u')) {
      const auto a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(actions);
      if (a.ndim() != 1 || a.shape(0) != n) throw InputError("actions: expected shape (" + std::to_string(n) + ",) of ints");
      for (int i = 0; i < n; ++i) acts[static_cast<std::size_t>(i)].index = static_cast<int>(a.data()[i]);
    } else {
      const F32 a = F32::ensure(actions);
      if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != s.action.size())
        throw InputError("actions: expected shape (" + std::to_string(n) + ", " + std::to_string(s.action.size()) + ")");
      for (int i = 0; i < n; ++i) acts[static_cast<std::size_t>(i)].value.assign(a.data(i, 0), a.data(i, 0) + s.action.size());
    }
    for (int i = 0; i < n; ++i) {
      if (acts[static_cast<std::size_t>(i)].index < -1 || (acts[static_cast<std::size_t>(i)].index < 0 && s.num_actions > 0 && acts[static_cast<std::size_t>(i)].value.empty()))
        throw InputError("actions: env " + std::to_string(i) + " has a negative action");
      envs_[static_cast<std::size_t>(i)]->check_action(acts[static_cast<std::size_t>(i)]);
    }
    py::array_t<float> obs({n, dim}), final_obs({n, dim});
    py::array_t<double> reward(n), path(n), time(n);
    py::array_t<bool> term(n), trunc(n), ended(n), filtered(n);
    std::vector<Outcome> outcome(static_cast<std::size_t>(n), Outcome::None);
    float *o = obs.mutable_data(), *fo = final_obs.mutable_data();
    double *r = reward.mutable_data(), *pm = path.mutable_data(), *tm = time.mutable_data();
    bool *te = term.mutable_data(), *tr = trunc.mutable_data(), *en = ended.mutable_data(), *fi = filtered.mutable_data();
    {
      py::gil_scoped_release nogil;
      pool_.run(n, [&](int i) {
        const auto k = static_cast<std::size_t>(i);
        const std::size_t off = k * static_cast<std::size_t>(dim);
        CoreEnv& e = *envs_[k];
        const TimeStep& ts = e.step_unchecked(acts[k]);
        r[k] = ts.reward;
        te[k] = ts.terminated;
        tr[k] = ts.truncated;
        fi[k] = ts.info.filtered;
        pm[k] = ts.info.path_m;
        tm[k] = ts.info.time_s;
        en[k] = ts.terminated || ts.truncated;
        outcome[k] = ts.info.outcome;
        if (en[k]) {
          std::copy(ts.obs->begin(), ts.obs->end(), fo + off);
          const TimeStep& rs = e.reset_stream(std::nullopt);
          std::copy(rs.obs->begin(), rs.obs->end(), o + off);
        } else {
          std::fill(fo + off, fo + off + dim, 0.0f);
          std::copy(ts.obs->begin(), ts.obs->end(), o + off);
        }
      });
    }
    py::list out;
    for (Outcome oc : outcome) out.append(to_string(oc));
    py::dict info;
    info["final_observation"] = final_obs;
    info["_final_observation"] = ended;
    info["outcome"] = out;
    info["filtered"] = filtered;
    info["path_m"] = path;
    info["time_s"] = time;
    return py::make_tuple(obs, reward, term, trunc, info);
  }

 private:
  ThreadPool pool_;
  std::vector<std::unique_ptr<CoreEnv>> envs_;
};

py::dict spec_dict(const EnvSpec& s) {
  py::dict d;
  d["tier"] = to_string(s.tier);
  d["observation_names"] = s.observation.names;
  d["observation_low"] = to_array(s.observation.low);
  d["observation_high"] = to_array(s.observation.high);
  d["action_names"] = s.action.names;
  d["action_low"] = to_array(s.action.low);
  d["action_high"] = to_array(s.action.high);
  d["num_actions"] = s.num_actions;
  d["num_states"] = s.num_states;
  d["control_dt"] = s.control_dt;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "rlnav's C++ core: environments, sensors, runs";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NoAnswer> no_answer(m, "NoAnswer", PyExc_LookupError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const NoAnswer& e) {
      no_answer(e.what());
    }
  });

  py::class_<CoreEnv>(m, "Env")
      .def(py::init<const std::string&, const std::string&, const std::string&, const std::vector<std::string>&>(),
           py::arg("world"), py::arg("tier"), py::arg("config"), py::arg("overrides"))
      .def_property_readonly("spec", [](const CoreEnv& e) { return spec_dict(e.spec()); })
      .def_property_readonly("world", [](const CoreEnv& e) { return e.config().world; })
      .def_property_readonly("done", &CoreEnv::done)
      .def_property_readonly("reference_length_m", [](CoreEnv& e) { return e.env().reference_length_m(); })
      .def_property_readonly("reference_time_s", [](CoreEnv& e) { return e.env().reference_time_s(); })
      .def("reset",
           [](CoreEnv& e, std::optional<std::uint64_t> seed) {
             const TimeStep& ts = e.reset_stream(seed);
             return py::make_tuple(to_array(*ts.obs), info_dict(ts));
           }, py::arg("seed") = py::none())
      .def("step",
           [](CoreEnv& e, const py::handle& a) {
             const EnvAction ea = action_from(e, a);
             e.check_action(ea);
             return step_tuple(e.step_unchecked(ea));
           })
      // The same seed and actions entirely in C++: observations (T+1 x dim) and rewards (T).
      .def("rollout",
           [](CoreEnv& e, std::uint64_t seed, const std::vector<int>& actions) {
             const int dim = e.spec().observation.size();
             std::vector<float> obs;
             std::vector<double> rew;
             const TimeStep* ts = &e.reset_stream(seed);
             obs.insert(obs.end(), ts->obs->begin(), ts->obs->end());
             for (int a : actions) {
               if (ts->terminated || ts->truncated) break;
               EnvAction ea;
               ea.index = a;
               e.check_action(ea);
               ts = &e.step_unchecked(ea);
               obs.insert(obs.end(), ts->obs->begin(), ts->obs->end());
               rew.push_back(ts->reward);
             }
             py::array_t<float> o({static_cast<py::ssize_t>(obs.size() / static_cast<std::size_t>(dim)), static_cast<py::ssize_t>(dim)});
             std::copy(obs.begin(), obs.end(), o.mutable_data());
             return py::make_tuple(o, py::array_t<double>(static_cast<py::ssize_t>(rew.size()), rew.data()));
           })
      .def("render", &CoreEnv::render, py::arg("width") = 640, py::arg("height") = 480, py::arg("camera") = "top")
      .def("sense", &CoreEnv::sense)
      .def("place",
           [](CoreEnv& e, double x, double y, double yaw) {
             const TimeStep& ts = e.place(x, y, yaw);
             return py::make_tuple(to_array(*ts.obs), info_dict(ts));
           })
      .def("scene", [](CoreEnv& e) {
        SceneState s;
        e.env().scene(s);
        py::list obst;
        for (const auto& p : s.obstacles) obst.append(py::make_tuple(p.x, p.y, p.yaw));
        return py::make_tuple(py::make_tuple(s.robot.x, s.robot.y, s.robot.yaw), obst);
      });

  py::class_<CoreVectorEnv>(m, "VectorEnv")
      .def(py::init<const std::string&, int, const std::string&, const std::string&, const std::vector<std::string>&, int>(),
           py::arg("world"), py::arg("num_envs"), py::arg("tier"), py::arg("config"), py::arg("overrides"), py::arg("threads"))
      .def_property_readonly("num_envs", &CoreVectorEnv::num_envs)
      .def_property_readonly("threads", &CoreVectorEnv::threads)
      .def_property_readonly("spec", [](CoreVectorEnv& v) { return spec_dict(v.env(0).spec()); })
      .def("reset", &CoreVectorEnv::reset)
      .def("step", &CoreVectorEnv::step)
      .def("render", [](CoreVectorEnv& v, int i, int w, int h, const std::string& cam) { return v.env(i).render(w, h, cam); });

  // The run folder's layout and state, from RunDir (the only code that knows it).
  m.def(
      "run_dir",
      [](const std::string& dir) {
        const exp::RunDir r(dir);
        py::dict d;
        const exp::RunDir::State st = r.state();
        d["state"] = st == exp::RunDir::State::Finished ? "finished" : st == exp::RunDir::State::Started ? "started" : "empty";
        d["config"] = r.config().string();
        d["checkpoint"] = r.checkpoint().string();
        d["summary"] = r.summary().string();
        d["episodes"] = r.episodes().string();
        d["train"] = r.train().string();
        d["eval"] = r.evals().string();
        d["recordings"] = r.recordings().string();
        return d;
      },
      py::arg("dir"));

  // rlnav.run and rlnav.resume: training with the GIL released, stopped like the CLI by SIGINT or
  // SIGTERM (a checkpoint is written and the result says so: rlnav.run raises KeyboardInterrupt),
  // with a Python progress callback after each episode.
  m.def(
      "run",
      [](const std::string& config, const std::vector<std::string>& overrides, const std::string& out, bool quiet,
         const std::string& resume, bool allow_config_change, py::object progress) {
        exp::RunOptions o;
        o.out_dir = out;
        o.quiet = quiet;
        TrainingSignals signals;
        o.stop = &TrainingSignals::stop;
        std::exception_ptr callback_error;
        if (!progress.is_none())
          o.on_episode = [&](int ep, int total, const exp::ProgressStatus& st) {
            py::gil_scoped_acquire gil;
            try {
              py::dict d;
              d["episode"] = ep;
              d["episodes"] = total;
              d["success"] = st.success;
              d["evaluations"] = st.evaluations;
              d["kept_episode"] = st.kept_episode > 0 ? py::object(py::int_(st.kept_episode)) : py::object(py::none());
              d["kept_success"] = st.kept_episode > 0 ? py::object(py::float_(st.kept_success)) : py::object(py::none());
              progress(d);
            } catch (py::error_already_set&) {
              // The callback's exception stops the run (checkpoint written) and is raised after it.
              callback_error = std::current_exception();
              TrainingSignals::stop = SIGINT;
            }
          };
        exp::RunResult r;
        if (resume.empty()) {
          const exp::RunConfig cfg = exp::load_run_config(config, overrides);
          py::gil_scoped_release nogil;
          r = exp::run_training(cfg, o);
        } else {
          exp::ResumeOptions ro;
          ro.overrides = overrides;
          ro.allow_config_change = allow_config_change;
          py::gil_scoped_release nogil;
          r = exp::resume_training(resume, ro, o);
        }
        if (callback_error) std::rethrow_exception(callback_error);
        py::dict res;
        res["run_dir"] = r.dir;
        res["interrupted"] = r.interrupted;
        res["stopped_at"] = r.stopped_at;
        res["already_finished"] = r.already_finished;
        return res;
      },
      py::arg("config"), py::arg("overrides"), py::arg("out"), py::arg("quiet"), py::arg("resume") = "",
      py::arg("allow_config_change") = false, py::arg("progress") = py::none());

  m.def(
      "eval",
      [](const std::string& checkpoint, const std::vector<std::string>& worlds, int episodes, std::uint64_t seed,
         bool random_pairs, const std::vector<std::string>& perturb) {
        if (episodes < 1 || episodes > 1000000) throw InputError("episodes " + std::to_string(episodes) + ": must be in 1..1000000");
        Randomization pr;
        for (const auto& p : perturb) apply_perturbation(p, "perturb", pr);
        exp::CheckpointEval e;
        {
          py::gil_scoped_release nogil;
          e = exp::evaluate_checkpoint(checkpoint, worlds, episodes, seed, random_pairs, {}, 0, pr);
        }
        const py::object d = to_py(exp::eval_report(checkpoint, random_pairs, seed, e));
        return d;
      },
      py::arg("checkpoint"), py::arg("worlds"), py::arg("episodes"), py::arg("seed"), py::arg("random_pairs"),
      py::arg("perturb"));
}
