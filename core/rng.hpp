#pragma once
// Seeded random streams with our own distributions, so the same seed gives the same numbers
// with any standard library (std:: distributions are implementation-defined).
#include <cstdint>
#include <iosfwd>
#include <string_view>

namespace rlnav {

// SplitMix64 (Steele, Lea, Flood 2014): used to expand seeds.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Derives an independent stream seed from a run seed and a stream name ("env", "explore", ...).
std::uint64_t derive_seed(std::uint64_t run_seed, std::string_view stream);

// xoshiro256** (Blackman, Vigna 2018).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);
  Rng(std::uint64_t run_seed, std::string_view stream) : Rng(derive_seed(run_seed, stream)) {}

  std::uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), unbiased (Lemire 2019, with rejection).
  std::uint64_t below(std::uint64_t n);
  // Standard normal by the Marsaglia polar method; the spare value is cached.
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  bool bernoulli(double p) { return uniform() < p; }
  // The full state, the cached normal included, for checkpoints.
  void save(std::ostream& out) const;
  void load(std::istream& in);
  bool operator==(const Rng&) const = default;

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rlnav
