#pragma once
// Strict YAML reading for user files: every value is type-checked, numbers must be finite, and
// keys that nobody read are an error. Messages name the file, the line and the dotted key.
#include <yaml-cpp/yaml.h>

#include <array>
#include <memory>
#include <utility>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace rlnav {

// Parses a YAML document from a file; InputError with the file and line on a syntax error.
YAML::Node load_yaml_file(const std::string& file);
// The same checks (duplicate keys, depth) for YAML given as text, a --set value say; `where`
// begins each message.
YAML::Node load_yaml_text(const std::string& text, const std::string& where);

// Decimal digits only, 0..18446744073709551615; false for anything else (signs, overflow).
bool parse_uint64(const std::string& text, std::uint64_t& out);

class YamlReader {
 public:
  // `prefix` is the dotted key of `node` within the file ("" for the root).
  YamlReader(YAML::Node node, std::string file, std::string prefix = "");
  // Dotted key -> "--set key=value": values from overrides are reported as the override, not as
  // a line of the file (which they are not on).
  using Overrides = std::shared_ptr<const std::vector<std::pair<std::string, std::string>>>;
  YamlReader(YAML::Node node, std::string file, std::string prefix, Overrides overrides);

  bool has(const std::string& key) const;
  double get_double(const std::string& key) const;
  double get_double(const std::string& key, double fallback) const;
  // A number in [lo, hi] (`unit` follows the range in the message, "metres" say): every key is
  // bounded so that what is accepted cannot overflow what is computed from it.
  double get_double_in(const std::string& key, double fallback, double lo, double hi, const char* unit = "") const;
  long long get_int(const std::string& key) const;
  long long get_int(const std::string& key, long long fallback) const;
  // The whole range of a seed, 0..2^64-1 (get_int stops at 2^63-1).
  std::uint64_t get_uint64(const std::string& key, std::uint64_t fallback) const;
  bool get_bool(const std::string& key) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  std::vector<double> get_doubles(const std::string& key, std::size_t expect_len = 0) const;
  YamlReader child(const std::string& key) const;  // a required map
  std::vector<YamlReader> children(const std::string& key) const;  // a required sequence of maps
  YAML::Node raw(const std::string& key) const;

  // Throws on keys that were never asked for. Call once all keys are read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string where(const std::string& key) const;
  std::string where(const std::string& key, std::size_t index) const;  // key[index]
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

  // Value-level helpers, usable on any node.
  static double as_double(const YAML::Node& n, const std::string& where);
  static long long as_int(const YAML::Node& n, const std::string& where);
  static bool as_bool(const YAML::Node& n, const std::string& where);

 private:
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  mutable std::set<std::string> used_;
  Overrides overrides_;
  std::string place(const std::string& full, const YAML::Node& n) const;
  YAML::Node need(const std::string& key) const;
};

}  // namespace rlnav
