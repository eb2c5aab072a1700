#include "experiments/run/loop_state.hpp"

#include <sstream>

#include "core/error.hpp"
#include "core/serial.hpp"

namespace rlnav::exp {

std::string encode_loop(const LoopState& L) {
  std::ostringstream o;
  put(o, kLoopMagic);
  put(o, L.episode);
  put(o, L.demos_done);
  put<std::uint8_t>(o, L.phase);
  put<std::uint64_t>(o, L.actions.size());
  for (const auto& a : L.actions) {
    put(o, a.index);
    put_vector(o, a.value);
  }
  put_row(o, L.row);
  put(o, L.recent);
  put(o, L.recent_sum);
  put(o, L.total_steps);
  put(o, L.env_steps_all);
  put(o, L.demo_steps);
  put(o, L.test_steps);
  put<std::uint64_t>(o, L.rows.size());
  for (const auto& r : L.rows) put_row(o, r);
  put_string(o, L.best_policy);
  put(o, L.best_episode);
  put(o, L.best_success);
  put(o, L.best_spl);
  return o.str();
}

LoopState decode_loop(const std::string& s, const RunConfig& cfg) {
  std::istringstream i(s);
  LoopState L;
  if (get<std::uint32_t>(i) != kLoopMagic) throw std::runtime_error("loop state has an unknown format");
  get(i, L.episode);
  get(i, L.demos_done);
  const auto ph = get<std::uint8_t>(i);
  if (ph > LoopState::EvalDone) throw std::runtime_error("loop state has an unknown phase");
  L.phase = static_cast<LoopState::Phase>(ph);
  const auto na = get<std::uint64_t>(i);
  if (na > 100000000) throw std::runtime_error("loop state has too many actions");
  L.actions.resize(na);
  for (auto& a : L.actions) {
    get(i, a.index);
    get_vector(i, a.value, 1024);
  }
  L.row = get_row(i);
  get(i, L.recent);
  get(i, L.recent_sum);
  get(i, L.total_steps);
  get(i, L.env_steps_all);
  get(i, L.demo_steps);
  get(i, L.test_steps);
  const auto nr = get<std::uint64_t>(i);
  if (nr > static_cast<std::uint64_t>(cfg.train.episodes))
    // The config's budget is below what the run has done: the config's fault, not the checkpoint's.
    throw InputError(cfg.file + ": key 'train.episodes': " + std::to_string(cfg.train.episodes) + " is fewer than the " +
                     std::to_string(nr) + " episodes this run has done (a run is continued, never shortened)");
  for (std::uint64_t k = 0; k < nr; ++k) L.rows.push_back(get_row(i));
  L.best_policy = get_string(i, 1ull << 32);
  get(i, L.best_episode);
  get(i, L.best_success);
  get(i, L.best_spl);
  if (L.best_episode < 0 || L.best_episode >= L.episode + 1 || (L.best_episode > 0) != !L.best_policy.empty())
    throw std::runtime_error("loop state has an inconsistent kept policy");
  if (L.episode < 1 || L.episode > cfg.train.episodes + 1 || L.rows.size() != static_cast<std::size_t>(L.episode - 1) ||
      L.demos_done < 0 || L.demos_done > cfg.prior.demonstrations)
    throw std::runtime_error("loop state is inconsistent with the config (episode " + std::to_string(L.episode) + ")");
  return L;
}

std::string encode_times(const Times& t) {
  std::ostringstream o;
  put(o, t.wall_s);
  put(o, t.cpu_s);
  put(o, t.bytes);
  put_vector(o, t.row_wall);
  put_vector(o, t.row_cpu);
  return o.str();
}

Times decode_times(const std::string& s) {
  std::istringstream i(s);
  Times t;
  get(i, t.wall_s);
  get(i, t.cpu_s);
  get(i, t.bytes);
  get_vector(i, t.row_wall);
  get_vector(i, t.row_cpu);
  return t;
}

}  // namespace rlnav::exp
