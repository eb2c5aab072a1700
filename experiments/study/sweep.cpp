#include "experiments/study/sweep.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/slurm.hpp"
#include "experiments/study/summary.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string tail_lines(const std::string& file, int n) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return "    (no log)\n";
  std::vector<std::string> lines;
  std::istringstream in(read_text_file(file));
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  std::string out;
  for (std::size_t k = lines.size() > static_cast<std::size_t>(n) ? lines.size() - static_cast<std::size_t>(n) : 0; k < lines.size(); ++k)
    out += "    " + lines[k] + "\n";
  return out;
}

}  // namespace

RunResult run_trial(const std::string& sweep_dir, const Trial& t, const volatile std::sig_atomic_t* stop) {
  const RunDir run(fs::path(sweep_dir) / t.dir);
  RunOptions o;
  o.quiet = true;
  o.stop = stop;
  o.out_dir = run.str();
  std::fprintf(stderr, "trial %d: %s\n", t.id, t.dir.c_str());
  if (run.state() != RunDir::State::Empty) return resume_training(run.str(), {}, o);
  run.move_aside_if_empty();
  std::error_code ec;
  fs::create_directories(run.path().parent_path(), ec);
  std::vector<std::string> ov = t.overrides;
  ov.push_back("seed=" + std::to_string(t.seed));
  return run_training(load_run_config(t.config, ov), o);
}

int run_sweep(const std::string& spec_file, const SweepOptions& o) { return run_sweep(load_sweep_spec(spec_file), o); }

int run_sweep(const SweepSpec& spec, const SweepOptions& o) {
  const std::string& spec_file = spec.file;
  const std::vector<Trial> trials = expand(spec);
  // Every configuration must load before anything runs: a bad key fails the sweep at once.
  std::set<std::string> checked;
  for (const Trial& t : trials) {
    if (!checked.insert(t.group).second) continue;
    std::vector<std::string> ov = t.overrides;
    ov.push_back("seed=" + std::to_string(t.seed));
    try {
      load_run_config(t.config, ov);
    } catch (const InputError& e) {
      throw InputError(spec_file + ": trial " + t.group + ": " + e.what());
    }
  }
  const std::string out = o.out.empty() ? "sweeps/" + fs::path(spec_file).stem().string() : o.out;
  if (o.backend == "slurm") check_script_values(fs::absolute(out).lexically_normal().string(), o.slurm_set ? o.slurm : spec.slurm);
  const std::uint64_t h = trials_hash(trials);
  std::error_code ec;
  Manifest m;
  const bool existing = fs::exists(fs::path(out) / "manifest.json", ec);
  if (existing) {
    m = read_manifest(out);
    if (m.spec_hash != h)
      throw InputError(out + ": holds another sweep (its manifest's trials differ from " + spec_file +
                       "'s); choose another --out (results are never deleted)");
    // Every trial as the spec expands it, folder included: an edited manifest never sends a trial
    // outside the sweep folder.
    if (m.entries.size() != trials.size()) throw InputError(out + "/manifest.json: holds another number of trials than " + spec_file);
    for (std::size_t k = 0; k < trials.size(); ++k) {
      const Trial& a = m.entries[k].t;
      const Trial& b = trials[k];
      if (a.id != b.id || a.group != b.group || a.config != b.config || a.overrides != b.overrides || a.seed != b.seed ||
          a.dir != b.dir)
        throw InputError(out + "/manifest.json: trial " + std::to_string(k) + " (" + a.dir + ") is not the spec's (" + b.dir +
                         "); the manifest was edited");
      // What only reports read (a variant's panels and description) follows the spec as it is now.
      m.entries[k].t.panel = b.panel;
      m.entries[k].t.what = b.what;
    }
  } else {
    if (fs::exists(out, ec) && !fs::is_empty(out, ec))
      throw InputError(out + ": exists and is not a sweep folder (no manifest.json); choose another --out");
    m.spec_hash = h;
    m.spec = fs::absolute(spec_file).lexically_normal().string();
    for (const Trial& t : trials) m.entries.push_back(Entry{t});
  }
  if (o.dry_run && o.backend == "slurm") {
    std::vector<int> todo;
    for (const Entry& e : m.entries)
      if (trial_status(out, e) != TrialStatus::Done) todo.push_back(e.t.id);
    const SlurmConfig& sc = o.slurm_set ? o.slurm : spec.slurm;
    std::printf("# %zu trials to run in %zu array tasks; the script sbatch would get:\n%s", todo.size(),
                (todo.size() + static_cast<std::size_t>(sc.pack) - 1) / static_cast<std::size_t>(sc.pack),
                sbatch_script(fs::absolute(out).string(), sc, o, "<tasks file>",
                              (todo.size() + static_cast<std::size_t>(sc.pack) - 1) / static_cast<std::size_t>(sc.pack),
                              fs::absolute(out).string() + "/slurm/rlnav-<content hash>")
                    .c_str());
    return 0;
  }
  if (o.dry_run) {
    std::printf("%zu trials (%zu configurations x %zu seeds) into %s\n", trials.size(), checked.size(), spec.seeds.size(),
                out.c_str());
    for (const Entry& e : m.entries) {
      std::string ov;
      for (const auto& x : e.t.overrides) ov += " --set " + x;
      std::printf("%4d  %-9s %s  seed %llu:%s\n", e.t.id, existing ? to_string(trial_status(out, e)) : "pending",
                  e.t.dir.c_str(), static_cast<unsigned long long>(e.t.seed), ov.c_str());
    }
    return 0;
  }
  fs::create_directories(fs::path(out) / "logs", ec);
  if (ec) throw InputError(out + ": cannot create (" + ec.message() + ")");
  const DirLock lock(out, ".rlnav-sweep.lock", "sweep folder");
  write_file_atomic(fs::path(out) / "spec.expanded.yaml", expanded_yaml(spec, trials));
  write_manifest(out, m);

  if (o.backend == "slurm") return submit_slurm(out, spec, m, o);
  std::vector<Job> jobs;
  std::vector<std::size_t> entry_of;
  const std::string sweep_dir = out;
  for (std::size_t k = 0; k < m.entries.size(); ++k) {
    Entry& e = m.entries[k];
    const TrialStatus st = trial_status(out, e);
    Job j;
    j.label = e.t.group;
    j.seed = e.t.seed;
    j.dir = (fs::path(out) / e.t.dir).string();
    j.log = (fs::path(out) / "logs" / (e.t.group + "__seed" + std::to_string(e.t.seed) + ".log")).string();
    if (st == TrialStatus::Done) {
      e.status = TrialStatus::Done;
      j.skip = true;
    } else if (st == TrialStatus::Failed && (!o.retry_failed || e.attempts >= spec.max_attempts)) {
      j.skip = true;
    } else {
      const Trial t = e.t;
      j.body = [sweep_dir, t](const volatile std::sig_atomic_t* stop) {
        const RunResult r = run_trial(sweep_dir, t, stop);
        if (r.interrupted) {
          std::fprintf(stderr, "trial %d: stopped at %s; checkpoint written\n", t.id, r.stopped_at.c_str());
          return 128 + r.interrupted;
        }
        std::printf("run folder: %s\nfinal_success %.3f  converged %s at episode %d\n", r.dir.c_str(),
                    r.metrics.final_success, r.metrics.converged ? "yes" : "no", r.metrics.episodes_to_converge);
        return 0;
      };
    }
    jobs.push_back(std::move(j));
    entry_of.push_back(k);
  }
  write_manifest(out, m);
  const int par = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  std::fprintf(stderr, "sweep: %zu trials, %d at a time, into %s\n", jobs.size(), par, out.c_str());
  run_jobs(jobs, par, "sweep", [&](const Job& j) {
    Entry& e = m.entries[entry_of[static_cast<std::size_t>(&j - jobs.data())]];
    if (j.running) {
      e.status = TrialStatus::Running;
      ++e.attempts;
    } else {
      e.exit_status = j.exit_status;
      // Killed or signalled (pre-emption, a node lost, SIGTERM at a time limit): interrupted,
      // resumed by the next --resume; an error exit is a failure, rerun only by --retry-failed.
      e.status = j.exit_status == 0 ? TrialStatus::Done : j.exit_status >= 128 ? TrialStatus::Interrupted : TrialStatus::Failed;
    }
    write_manifest(out, m);
  });
  summarize_sweep(out);
  std::vector<const Entry*> failed;
  for (const Entry& e : m.entries)
    if (e.status != TrialStatus::Done) failed.push_back(&e);
  if (failed.empty()) {
    std::printf("sweep: %zu trials done; summary in %s/summary.md\n", m.entries.size(), out.c_str());
    return 0;
  }
  std::fprintf(stderr, "sweep: %zu of %zu trials did not finish:\n", failed.size(), m.entries.size());
  for (const Entry* e : failed) {
    const std::string log = (fs::path(out) / "logs" / (e->t.group + "__seed" + std::to_string(e->t.seed) + ".log")).string();
    std::fprintf(stderr, "  %s seed %llu: %s (exit %d, %d attempts), log %s\n%s", e->t.group.c_str(),
                 static_cast<unsigned long long>(e->t.seed), to_string(e->status), e->exit_status, e->attempts, log.c_str(),
                 tail_lines(log, 5).c_str());
  }
  std::fprintf(stderr, "continue with --resume%s\n", o.retry_failed ? "" : " (failed trials: --retry-failed)");
  return 1;
}

}  // namespace rlnav::exp
