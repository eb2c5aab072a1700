#include "sim/gen/mix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/text.hpp"

namespace rlnav {

namespace {

const GenParam* find_param(const std::vector<GenParam>& ps, const std::string& k) {
  const auto it = std::find_if(ps.begin(), ps.end(), [&](const GenParam& g) { return g.name == k; });
  return it == ps.end() ? nullptr : &*it;
}

// A number as world_yaml writes it and load_world reads it back.
double as_written(double v, const char* format) { return std::strtod(csv_number(v, format).c_str(), nullptr); }

std::string request_text(const GenRequest& r, std::uint64_t seed) {
  std::string s = "env.worlds.generate: " + r.kind + " --seed " + std::to_string(seed) + " --size " + std::to_string(r.width) +
                  "x" + std::to_string(r.height) + " --cell " + csv_number(r.cell_m);
  for (const auto& [k, v] : r.set) s += " " + k + "=" + csv_number(v, "%.17g");
  return s;
}

}  // namespace

void validate(const WorldMix& m, const std::string& where) {
  if (m.kinds.empty()) throw InputError(where + ": kinds: name at least one generator (rlnav worlds kinds lists them)");
  for (std::size_t i = 0; i < m.kinds.size(); ++i) {
    try {
      generator_params(m.kinds[i]);
    } catch (const InputError& e) {
      throw InputError(where + ": kinds[" + std::to_string(i) + "]: " + e.what());
    }
    for (std::size_t j = 0; j < i; ++j)
      if (m.kinds[j] == m.kinds[i]) throw InputError(where + ": kinds[" + std::to_string(i) + "]: " + m.kinds[i] + " is named twice");
  }
  if (m.count < 0 || m.count > kMaxMixCount)
    throw InputError(where + ": count: must be in 0.." + std::to_string(kMaxMixCount) + " (0: a fresh world every episode)");
  const Curriculum& c = m.curriculum;
  if (c.levels < 1 || c.levels > 100) throw InputError(where + ": curriculum.levels: must be in 1..100 (1: no curriculum)");
  if (!(c.promote_at > 0 && c.promote_at <= 1)) throw InputError(where + ": curriculum.promote_at: must be in (0, 1]");
  if (c.window < 1 || c.window > 100000) throw InputError(where + ": curriculum.window: must be in 1..100000 episodes");
  for (const auto& [kind, ranges] : m.params)
    if (std::find(m.kinds.begin(), m.kinds.end(), kind) == m.kinds.end())
      throw InputError(where + ": params." + kind + ": not one of the mix's kinds");
  // Both ends of every range must make a valid request (sizes, ranges, what the layout needs).
  for (const std::string& kind : m.kinds) {
    const auto it = m.params.find(kind);
    const std::vector<GenParam> ps = generator_params(kind);
    GenRequest lo, hi;
    lo.kind = hi.kind = kind;
    lo.width = hi.width = m.width;
    lo.height = hi.height = m.height;
    lo.cell_m = hi.cell_m = m.cell_m;
    if (it != m.params.end())
      for (const auto& [k, r] : it->second) {
        const std::string key = where + ": params." + kind + "." + k;
        if (!find_param(ps, k)) {
          std::vector<std::string> names;
          for (const GenParam& g : ps) names.push_back(g.name);
          const std::string near = closest_word(k, names);
          throw InputError(key + ": " + kind + " has no such parameter" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
        if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) throw InputError(key + ": the range's ends must be finite");
        lo.set[k] = r.lo;
        hi.set[k] = r.hi;
      }
    for (const GenRequest* q : {&lo, &hi}) {
      try {
        validate(*q);
      } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
      }
    }
  }
}

int curriculum_level(const Curriculum& c, const std::vector<bool>& successes, std::vector<int>* promoted_after) {
  int level = 0, since = 0, in_window = 0;
  std::vector<bool> ring(static_cast<std::size_t>(c.window), false);
  for (std::size_t e = 0; e < successes.size() && level < c.levels - 1; ++e) {
    const std::size_t at = static_cast<std::size_t>(since % c.window);
    in_window += static_cast<int>(successes[e]) - static_cast<int>(since >= c.window && ring[at]);
    ring[at] = successes[e];
    ++since;
    if (since >= c.window && in_window >= c.promote_at * c.window - 1e-9) {
      ++level;
      if (promoted_after) promoted_after->push_back(static_cast<int>(e) + 1);
      since = in_window = 0;
      std::fill(ring.begin(), ring.end(), false);
    }
  }
  return level;
}

MixPick pick_world(const WorldMix& m, std::uint64_t episode_seed, double inflate_m, double top_speed_mps, int level) {
  RLNAV_CHECK(!m.kinds.empty());
  Rng rng(episode_seed, "worlds.mix");
  MixPick p;
  std::size_t kind = 0;
  if (m.count > 0) {
    p.index = static_cast<long long>(rng.below(static_cast<std::uint64_t>(m.count)));
    p.seed = derive_seed(m.seed, "worlds.pool " + std::to_string(p.index)) | kMixSeedBit;
    kind = static_cast<std::size_t>(p.index) % m.kinds.size();
  } else {
    p.seed = derive_seed(m.seed, "worlds.fresh " + std::to_string(rng.next_u64())) | kMixSeedBit;
    kind = static_cast<std::size_t>(rng.below(m.kinds.size()));
  }
  GenRequest& r = p.request;
  r.kind = m.kinds[kind];
  r.width = m.width;
  r.height = m.height;
  r.cell_m = m.cell_m;
  r.inflate_m = inflate_m;
  r.top_speed_mps = top_speed_mps;
  // The world's own draws: its parameters are a function of its seed alone.
  Rng draw(p.seed, "worlds.params");
  const std::vector<GenParam> ps = generator_params(r.kind);
  const auto it = m.params.find(r.kind);
  const int levels = m.curriculum.levels;
  const double reach = level < 0 || level >= levels ? 1.0 : static_cast<double>(level + 1) / levels;
  if (it != m.params.end())
    for (const auto& [k, range] : it->second) {
      const double a = range.lo, b = range.lo + (range.hi - range.lo) * reach;
      double v = a == b ? a : draw.uniform(std::min(a, b), std::max(a, b));
      // Whole parameters: the nearest whole number in the drawn span (whose ends are whole at the
      // last level; a level's end may not be); a span without one keeps the easy end.
      if (find_param(ps, k)->integer) {
        const double wl = std::ceil(std::min(a, b) - 1e-9), wh = std::floor(std::max(a, b) + 1e-9);
        v = wl > wh ? a : std::clamp(std::round(v), wl, wh);
      }
      r.set[k] = v;
    }
  return p;
}

std::shared_ptr<const World> mix_world(const WorldMix& m, std::uint64_t episode_seed, double inflate_m,
                                       double top_speed_mps, const World& like, int level) {
  std::string last;
  for (int k = 0; k < 16; ++k) {
    const MixPick p = pick_world(m, k == 0 ? episode_seed : derive_seed(episode_seed, "worlds.retry " + std::to_string(k)),
                                 inflate_m, top_speed_mps, level);
    GeneratedWorld g;
    try {
      g = generate_world(p.request, p.seed);
    } catch (const InputError& e) {
      last = e.what();
      continue;
    }
    // As world_yaml writes the world and load_world reads it.
    auto w = std::make_shared<World>();
    w->generated = request_text(p.request, p.seed);
    w->file = p.request.kind + "_" + std::to_string(p.seed) + ".yaml";
    w->map_file = p.request.kind + "_" + std::to_string(p.seed) + ".txt";
    w->map = std::move(g.map);
    w->start = *w->map.start;
    w->goal = *w->map.goal;
    w->map.start.reset();  // an ASCII map without 'S' and 'G', as the world file gives them
    w->map.goal.reset();
    w->map.source = w->map_file;
    w->start_yaw = as_written(g.start_yaw, kGeneratedYawFormat);
    w->goal_radius = kGeneratedGoalRadiusM;
    w->max_steps = g.max_steps;
    w->time_limit_s = as_written(g.time_limit_s, kGeneratedNumberFormat);
    w->robot = like.robot;
    w->wall_height = like.wall_height;
    w->physics_dt = like.physics_dt;
    w->control_dt = like.control_dt;
    w->substeps = like.substeps;
    for (DynamicObstacleSpec d : g.moving) {
      d.radius = as_written(d.radius, kGeneratedNumberFormat);
      d.speed_ratio = as_written(d.speed_ratio, kGeneratedNumberFormat);
      w->dynamic_obstacles.push_back(std::move(d));
    }
    return w;
  }
  throw InputError("env.worlds.generate: episode seed " + std::to_string(episode_seed) +
                   ": 16 draws in a row had no navigable layout; the last: " + last);
}

}  // namespace rlnav
