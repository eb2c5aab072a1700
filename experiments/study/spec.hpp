#pragma once
// Sweep specs (docs/sweeps.md#specs): base configs, a grid of --set keys, named variants, random
// search and seeds, expanded into trials.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rlnav::exp {

// One random-search parameter: uniform, log-uniform (both [lo, hi]) or a choice of YAML values.
struct RandomParam {
  std::string key;
  enum class Kind { Uniform, LogUniform, Choice } kind = Kind::Uniform;
  double lo = 0, hi = 0;
  std::vector<std::string> choices;
};

// The Slurm backend's sbatch options (spec key `slurm:`; flags override them).
struct SlurmConfig {
  std::string time;          // --time, e.g. "02:00:00"; empty: the partition's default
  int cpus_per_task = 1;
  std::string mem;           // --mem, e.g. "2G"; empty: the default
  std::string partition, account, qos;
  std::vector<std::string> extra;  // more "#SBATCH ..." lines, verbatim
  int pack = 1;              // trials per array task, run one after another
  int signal_s = 120;        // SIGUSR1 this long before the time limit: checkpoint and requeue
};

// A named set of overrides. With its own config it is a configuration of its own (crossed with
// the grid, random samples and seeds, not with `configs`): how a comparison of algorithms that
// need different base configs is written. `what` and `panel` are for reports and figures.
struct Variant {
  std::string name;
  std::vector<std::string> overrides;  // "key=value"
  std::string config;                  // absolute, or empty: every config of `configs`
  std::string what;                    // one line saying what it is
  std::string panel;                   // curves of one panel are drawn together; several joined by "; "
};

// A variant's panels (`panel: NAME` or `panel: [A, B]`: the full method beside its ablations, say).
std::vector<std::string> split_panels(const std::string& panel);

struct SweepSpec {
  std::string file;                  // the spec as given
  std::vector<std::string> configs;  // absolute
  // key -> values as YAML text; the grid is their cartesian product.
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;
  std::vector<Variant> variants;
  std::vector<RandomParam> random;
  int random_samples = 0;
  std::uint64_t random_seed = 0;
  std::vector<std::uint64_t> seeds;
  int max_attempts = 3;              // --retry-failed reruns a failed trial up to this many attempts in all
  SlurmConfig slurm;
};

// The most points a grid may expand to (docs/formats.md#limits).
inline constexpr long long kMaxGridPoints = 100'000;
// InputError naming the spec file and key for anything malformed.
SweepSpec load_sweep_spec(const std::string& file);

// One configuration x one seed. `group` names the configuration (the trial without its seed);
// summaries aggregate over the seeds of a group.
struct Trial {
  int id = 0;
  std::string group;                   // readable, shortened with a stable hash when long
  std::string panel, what;             // from its variant
  std::string config;                  // absolute path of the base config
  std::vector<std::string> overrides;  // --set, in order: variant, grid, random
  std::uint64_t seed = 0;
  std::string dir;                     // relative to the sweep folder: trials/<group>/seed<N>
};

// configs x (variants, or none) x (grid product, or one empty point) x (random samples, or
// none), each with every seed; in that order, seeds innermost.
std::vector<Trial> expand(const SweepSpec& s);

// Folder-name friendly: letters, digits and ._-+= kept, anything else '_'.
std::string sanitize_name(const std::string& s);
// Whether s holds a byte below 0x20 or 0x7f (what may not reach a script's line).
bool has_control_character(const std::string& s);
// The low 32 bits of h as 8 hex digits.
std::string hex8(std::uint64_t h);

}  // namespace rlnav::exp
