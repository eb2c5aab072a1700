#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"
#include "core/text.hpp"
#include "experiments/paper/reproduce.hpp"
#include "experiments/study/slurm.hpp"
#include "experiments/study/sweep.hpp"

namespace rlnav::exp {

static std::string fixed_format(int prec) {
  char f[16];
  std::snprintf(f, sizeof f, "%%.%df", prec);
  return f;
}
std::string md_fixed(double v, int prec) { return md_number(v, fixed_format(prec).c_str()); }
std::string csv_fixed(double v, int prec) { return csv_number(v, fixed_format(prec).c_str()); }

Comparison load_comparison(const std::string& spec_file, const ReproduceOptions& o) {
  Comparison cmp;
  SweepSpec& spec = cmp.spec;
  spec = load_sweep_spec(spec_file);
  for (const Variant& v : spec.variants)
    if (v.config.empty()) throw InputError(spec_file + ": variant " + v.name + ": a comparison's variants name their configs");
  if (spec.variants.empty() || !spec.configs.empty() || !spec.grid.empty() || spec.random_samples > 0)
    throw InputError(spec_file + ": a comparison is a list of variants, each with its config (no configs, grid or random)");
  if (!o.only.empty()) {
    std::string known;
    for (const Variant& v : spec.variants) known += (known.empty() ? "" : ", ") + v.name;
    for (const auto& n : o.only) {
      bool ok = false;
      for (const Variant& v : spec.variants) ok |= v.name == n;
      if (!ok) throw InputError("--only " + n + ": unknown algorithm (" + known + ")");
    }
    std::vector<Variant> keep;
    for (const Variant& v : spec.variants)
      if (std::find(o.only.begin(), o.only.end(), v.name) != o.only.end()) keep.push_back(v);
    spec.variants = keep;
  }
  if (o.seeds > 0) {
    spec.seeds.clear();
    for (int k = 0; k < o.seeds; ++k) spec.seeds.push_back(static_cast<std::uint64_t>(k));
  }
  if (o.episodes > 0)
    for (Variant& v : spec.variants) v.overrides.push_back("train.episodes=" + std::to_string(o.episodes));
  for (const Variant& v : spec.variants) {
    try {
      cmp.cfgs.emplace(v.name, load_run_config(v.config, v.overrides));
    } catch (const InputError& e) {
      throw InputError(spec_file + ": " + v.name + ": " + e.what());
    }
  }
  return cmp;
}

void run_comparison(const Comparison& cmp, const ReproduceOptions& o) {
  SweepOptions so;
  so.out = o.out;
  so.jobs = o.jobs;
  so.backend = o.backend;
  so.rlnav_exe = o.rlnav_exe;
  const int rc = run_sweep(cmp.spec, so);
  if (o.backend == "slurm") {
    if (!wait_for_slurm(o.out, 5.0, o.stop))
      throw std::runtime_error("stopped waiting for the Slurm jobs (they go on); run the same command again to wait "
                               "for them and write the report");
  } else if (rc != 0) {
    throw std::runtime_error("some runs did not finish (listed above); run the same command again to continue them");
  }
}

}  // namespace rlnav::exp
