#include "experiments/run/run_dir.hpp"

#include <algorithm>
#include <cstdio>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/results.hpp"
#include "core/text.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

RunDir::State RunDir::state() const {
  std::error_code ec;
  if (fs::exists(summary(), ec)) return State::Finished;
  if (fs::exists(checkpoint(), ec)) return State::Started;
  return State::Empty;
}

const std::vector<std::string>& RunDir::run_files() {
  static const std::vector<std::string> f = {"episodes.csv", "train.csv", "eval.csv", "checkpoint.bin", "summary.json",
                                             "config.resolved.yaml"};
  return f;
}

std::string RunDir::held_run_file() const {
  std::error_code ec;
  for (const auto& f : run_files())
    if (fs::exists(dir_ / f, ec)) return f;
  return {};
}

std::filesystem::path RunDir::recording(const std::string& kind, long long episode) const {
  char b[64];
  std::snprintf(b, sizeof b, "%s_%06lld.json", kind.c_str(), episode);
  return recordings() / b;
}

std::string RunDir::test_recording_name(int i) {
  char b[64];
  std::snprintf(b, sizeof b, "test_%06d.json", i);
  return b;
}

std::vector<std::uint64_t> RunDir::recorded(const std::string& kind) const {
  std::vector<std::uint64_t> have;
  std::error_code ec;
  const std::string prefix = kind + "_";
  if (!fs::is_directory(recordings(), ec)) return have;
  for (const auto& e : fs::directory_iterator(recordings(), ec)) {
    const std::string n = e.path().filename().string();
    std::uint64_t k = 0;
    if (n.size() > prefix.size() + 5 && n.rfind(prefix, 0) == 0 && n.substr(n.size() - 5) == ".json" &&
        parse_uint64(n.substr(prefix.size(), n.size() - prefix.size() - 5), k))
      have.push_back(k);
  }
  std::sort(have.begin(), have.end());
  return have;
}

FinishedRun RunDir::read() const {
  if (state() != State::Finished) throw InputError(str() + ": unfinished (no summary.json)");
  FinishedRun r;
  try {
    r.summary = parse_json_input(read_text_file(summary().string()), summary().string(), "a run summary");
    r.rows = read_episodes(episodes().string());
    if (r.rows.empty()) throw InputError(episodes().string() + ": no episodes");
    r.metrics = compute_metrics(r.rows, r.summary.at("reference_length_m").get<double>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(summary().string() + ": " + e.what());
  }
  return r;
}

void RunDir::write_summary(const nlohmann::json& j) const { write_file_atomic(summary(), j.dump(2) + "\n"); }

void RunDir::move_aside_if_empty() const {
  std::error_code ec;
  if (!fs::exists(dir_, ec) || state() != State::Empty) return;
  fs::path aside = str() + ".incomplete";
  for (int k = 2; fs::exists(aside, ec); ++k) aside = str() + ".incomplete" + std::to_string(k);
  fs::rename(dir_, aside, ec);
  if (ec) throw std::runtime_error(str() + ": cannot move an unfinished start aside (" + ec.message() + ")");
}

}  // namespace rlnav::exp
