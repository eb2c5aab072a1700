// Sweep specs (experiments/study/spec.*): load, expand, and the Slurm batch script built from them.
#include "experiments/study/manifest.hpp"
#include "experiments/study/slurm.hpp"
#include "experiments/study/spec.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The configs a spec may name (c.yaml, d.yaml beside it) exist; only the spec is read.
  static const bool once = (rlnav::fuzz::write("c.yaml", "x\n"), rlnav::fuzz::write("d.yaml", "x\n"), true);
  (void)once;
  const std::string file = rlnav::fuzz::write("spec.yaml", std::string(reinterpret_cast<const char*>(data), size));
  rlnav::fuzz::expect_clean([&] {
    const auto spec = rlnav::exp::load_sweep_spec(file);
    const auto trials = rlnav::exp::expand(spec);
    rlnav::exp::expanded_yaml(spec, trials);
    rlnav::exp::trials_hash(trials);
    const std::string out = (rlnav::fuzz::scratch() / "sweep").string();
    rlnav::exp::check_script_values(out, spec.slurm);
    rlnav::exp::SweepOptions o;
    o.out = out;
    o.backend = "slurm";
    o.slurm = spec.slurm;
    rlnav::exp::sbatch_script(out, spec.slurm, o, out + "/slurm/tasks.txt", trials.size(), "/usr/bin/rlnav");
  });
  return 0;
}
