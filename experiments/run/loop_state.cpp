#include "experiments/run/loop_state.hpp"

#include <sstream>

#include "core/error.hpp"
#include "core/serial.hpp"

namespace rlnav::exp {

namespace {
void put_actions(std::ostream& o, const std::vector<EnvAction>& actions) {
  put<std::uint64_t>(o, actions.size());
  for (const auto& a : actions) {
    put(o, a.index);
    put_vector(o, a.value);
  }
}
void get_actions(std::istream& i, std::vector<EnvAction>& actions) {
  const auto na = get<std::uint64_t>(i);
  if (na > 100000000) throw std::runtime_error("loop state has too many actions");
  actions.resize(na);
  for (auto& a : actions) {
    get(i, a.index);
    get_vector(i, a.value, 1024);
  }
}
}  // namespace

std::string encode_loop(const LoopState& L) {
  std::ostringstream o;
  put(o, L.slots.empty() ? kLoopMagic : kLoopMagicActors);
  put(o, L.episode);
  put(o, L.demos_done);
  put<std::uint8_t>(o, L.phase);
  put_actions(o, L.actions);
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
  if (!L.slots.empty()) {
    put<std::uint32_t>(o, static_cast<std::uint32_t>(L.slots.size()));
    for (const ActorSlot& a : L.slots) {
      put(o, a.episode);
      put(o, a.level);
      put_row(o, a.row);
      put_actions(o, a.actions);
    }
    put<std::uint64_t>(o, L.finished.size());
    for (const auto& r : L.finished) put_row(o, r);
    put(o, L.next_episode);
  }
  return o.str();
}

LoopState decode_loop(const std::string& s, const RunConfig& cfg) {
  std::istringstream i(s);
  LoopState L;
  const auto magic = get<std::uint32_t>(i);
  if (magic != kLoopMagic && magic != kLoopMagicActors) throw std::runtime_error("loop state has an unknown format");
  const int actors = magic == kLoopMagic ? 1 : 0;  // LOP5: read below
  get(i, L.episode);
  get(i, L.demos_done);
  const auto ph = get<std::uint8_t>(i);
  if (ph > LoopState::EvalDone) throw std::runtime_error("loop state has an unknown phase");
  L.phase = static_cast<LoopState::Phase>(ph);
  get_actions(i, L.actions);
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
  L.next_episode = L.episode;
  if (actors == 0) {
    const auto k = get<std::uint32_t>(i);
    if (k < 2 || k > 1024) throw std::runtime_error("loop state has " + std::to_string(k) + " actors");
    L.slots.resize(k);
    for (ActorSlot& a : L.slots) {
      get(i, a.episode);
      get(i, a.level);
      a.row = get_row(i);
      get_actions(i, a.actions);
    }
    const auto nf = get<std::uint64_t>(i);
    if (nf > k) throw std::runtime_error("loop state has more finished episodes than actors");
    for (std::uint64_t f = 0; f < nf; ++f) L.finished.push_back(get_row(i));
    get(i, L.next_episode);
    if (L.next_episode < L.episode || L.next_episode > cfg.train.episodes + 1 ||
        (L.phase != LoopState::Start && L.demos_done >= cfg.prior.demonstrations))
      throw std::runtime_error("loop state's parallel actors are inconsistent (next episode " + std::to_string(L.next_episode) + ")");
    for (const ActorSlot& a : L.slots)
      if (a.episode != 0 && (a.episode < L.episode || a.episode >= L.next_episode || a.row.episode != a.episode))
        throw std::runtime_error("loop state's actor episode " + std::to_string(a.episode) + " is out of range");
  }
  const int have = L.slots.empty() ? 1 : static_cast<int>(L.slots.size());
  if (have != cfg.train.actors)
    throw InputError(cfg.file + ": key 'train.actors': " + std::to_string(cfg.train.actors) + ", but the run was checkpointed with " +
                     std::to_string(have) + " (the actors' episodes in flight cannot be handed to another number of them)");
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
