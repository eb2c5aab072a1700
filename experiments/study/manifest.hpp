#pragma once
// A sweep folder's manifest (docs/sweeps.md#folders): the expanded trials with what the driver
// knows of each, and a trial's state told from its run folder and the Slurm tasks' status files.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/study/spec.hpp"

namespace rlnav::exp {

enum class TrialStatus { Pending, Running, Done, Failed, Interrupted };
const char* to_string(TrialStatus s);  // pending, running, done, failed, interrupted
// false when `s` names no status.
bool parse_trial_status(const std::string& s, TrialStatus& out);

struct Entry {
  Trial t;
  TrialStatus status = TrialStatus::Pending;
  int attempts = 0;
  int exit_status = -1;
};

struct Manifest {
  std::uint64_t spec_hash = 0;
  std::string spec;
  std::vector<Entry> entries;
};

// InputError naming the file when it is not a manifest.
Manifest read_manifest(const std::string& dir);
void write_manifest(const std::string& dir, const Manifest& m);
// What identifies a sweep: the expanded trials (not the spec's wording).
std::string expanded_yaml(const SweepSpec& s, const std::vector<Trial>& trials);
std::uint64_t trials_hash(const std::vector<Trial>& trials);

// A Slurm array task's record of one trial (status/ID.json): one file per trial, so no two
// tasks write one file on a cluster.
std::string status_file(const std::string& dir, int id);
nlohmann::json read_status(const std::string& dir, int id);

// The trial's state: its run folder's (finished, started) first, then the manifest's and the
// status file's word.
TrialStatus trial_status(const std::string& dir, const Entry& e);

// What a Slurm task recorded of the trial (its status file) taken into the entry: the larger
// attempt count, the exit status, and a failure.
void merge_status(const std::string& dir, Entry& e);

// The manifest brought up to date with what the Slurm tasks recorded (status/ID.json: attempts,
// status, exit status) and the folders' states, written back: after a Slurm sweep it said every
// trial was pending with 0 attempts.
Manifest refresh_manifest(const std::string& dir);

// The trials of a sweep folder, from its manifest.
std::vector<Trial> read_sweep_trials(const std::string& dir);

}  // namespace rlnav::exp
