#pragma once
// Binary state for checkpoints: little-endian PODs on std streams (every supported target is
// little-endian; the checkpoint header says so), and a fast 64-bit hash for their checksums.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace rlnav {

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
void get(std::istream& i, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  i.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!i) throw std::runtime_error("state truncated");
}

template <class T>
T get(std::istream& i) {
  T v{};
  get(i, v);
  return v;
}

inline void put_bytes(std::ostream& o, const void* p, std::size_t n) {
  o.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
}

inline void get_bytes(std::istream& i, void* p, std::size_t n) {
  i.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
  if (!i) throw std::runtime_error("state truncated");
}

inline void put_string(std::ostream& o, const std::string& s) {
  put<std::uint64_t>(o, s.size());
  put_bytes(o, s.data(), s.size());
}

// `max` bounds what a corrupted length may make us allocate.
inline std::string get_string(std::istream& i, std::size_t max = 1u << 26) {
  const auto n = get<std::uint64_t>(i);
  if (n > max) throw std::runtime_error("state has a string of " + std::to_string(n) + " bytes (corrupted)");
  std::string s(n, '\0');
  get_bytes(i, s.data(), n);
  return s;
}

template <class T>
void put_vector(std::ostream& o, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put<std::uint64_t>(o, v.size());
  put_bytes(o, v.data(), v.size() * sizeof(T));
}

template <class T>
void get_vector(std::istream& i, std::vector<T>& v, std::size_t max = std::size_t{1} << 34) {
  const auto n = get<std::uint64_t>(i);
  if (n > max / sizeof(T)) throw std::runtime_error("state has a vector of " + std::to_string(n) + " items (corrupted)");
  v.resize(n);
  get_bytes(i, v.data(), n * sizeof(T));
}

// A streaming 64-bit hash in the xxHash64 construction (Collet): four lanes over 32-byte
// stripes, then an avalanche. For detecting corruption, not for security.
class Hash64 {
 public:
  explicit Hash64(std::uint64_t seed = 0);
  void update(const void* data, std::size_t n);
  std::uint64_t digest() const;

 private:
  void stripe(const unsigned char* p);
  std::uint64_t lane_[4];
  std::uint64_t seed_, total_ = 0;
  unsigned char buf_[32];
  std::size_t buffered_ = 0;
};

std::uint64_t hash64(const void* data, std::size_t n, std::uint64_t seed = 0);
inline std::uint64_t hash64(const std::string& s) { return hash64(s.data(), s.size()); }

}  // namespace rlnav
