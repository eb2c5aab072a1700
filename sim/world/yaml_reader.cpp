#include "sim/world/yaml_reader.hpp"

#include <cmath>
#include <map>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"

namespace rlnav {

namespace {

constexpr int kMaxYamlDepth = 64;

// yaml-cpp keeps every pair of a mapping and lookups take the first, so a repeated key would be
// silently ignored: refuse it, naming both lines.
void check_keys(const YAML::Node& n, const std::string& file, int depth) {
  if (depth > kMaxYamlDepth)
    throw InputError(file + ":" + std::to_string(n.Mark().line + 1) + ": nested deeper than " +
                     std::to_string(kMaxYamlDepth) + " levels");
  if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto& kv : n) {
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
        if (!fresh)
          throw InputError(file + ":" + std::to_string(kv.first.Mark().line + 1) + ": duplicate key '" + kv.first.Scalar() +
                           "' (first at line " + std::to_string(it->second) + ")");
      }
      check_keys(kv.second, file, depth + 1);
    }
  } else if (n.IsSequence()) {
    for (const auto& x : n) check_keys(x, file, depth + 1);
  }
}

}  // namespace

YAML::Node load_yaml_file(const std::string& file) {
  const std::string text = read_text_file(file);
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!n.IsDefined() || n.IsNull()) throw InputError(file + ": empty YAML document");
  check_keys(n, file, 0);
  return n;
}

YAML::Node load_yaml_text(const std::string& text, const std::string& where) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": cannot read value '" + text + "': " + e.msg);
  }
  check_keys(n, where, 0);
  return n;
}

static std::string line_of(const YAML::Node& n) {
  const auto m = n.Mark();
  if (m.line < 0) return "";
  return ":" + std::to_string(m.line + 1);
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string prefix)
    : YamlReader(std::move(node), std::move(file), std::move(prefix), nullptr) {}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string prefix, Overrides overrides)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)), overrides_(std::move(overrides)) {
  if (!node_.IsMap())
    throw InputError(place(prefix_, node_) + ": " + (prefix_.empty() ? "document" : "key '" + prefix_ + "'") +
                     ": expected a mapping of keys");
}

// "file:line", or the override a value came from.
std::string YamlReader::place(const std::string& full, const YAML::Node& n) const {
  if (overrides_)
    for (auto it = overrides_->rbegin(); it != overrides_->rend(); ++it) {  // the last override of a key wins
      const std::string& k = it->first;
      if (full == k || full.rfind(k + ".", 0) == 0 || full.rfind(k + "[", 0) == 0) return "--set " + it->second;
    }
  return file_ + line_of(n);
}

std::string YamlReader::where(const std::string& key) const {
  const std::string full = prefix_.empty() ? key : prefix_ + "." + key;
  const YAML::Node n = node_[key];
  return place(full, n.IsDefined() ? n : node_) + ": key '" + full + "'";
}

std::string YamlReader::where(const std::string& key, std::size_t index) const {
  const std::string full = (prefix_.empty() ? key : prefix_ + "." + key) + "[" + std::to_string(index) + "]";
  const YAML::Node n = node_[key];
  const YAML::Node e = n.IsDefined() && n.IsSequence() && index < n.size() ? n[index] : n;
  return place(full, e.IsDefined() ? e : node_) + ": key '" + full + "'";
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(where(key) + ": " + what);
}

bool YamlReader::has(const std::string& key) const {
  used_.insert(key);
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlReader::need(const std::string& key) const {
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing (required)");
  return n;
}

double YamlReader::as_double(const YAML::Node& n, const std::string& w) {
  if (!n.IsScalar()) throw InputError(w + ": expected a number");
  // Our parser, not yaml-cpp's stream: the same on every standard library, and a denormal is a
  // number, not "not a number".
  double v = 0;
  std::string why;
  if (!parse_double(n.Scalar(), v, why)) throw InputError(w + ": expected a finite number, got '" + n.Scalar() + "' (" + why + ")");
  return v;
}

long long YamlReader::as_int(const YAML::Node& n, const std::string& w) {
  if (!n.IsScalar()) throw InputError(w + ": expected an integer");
  // Decimal only, our own digits (yaml-cpp also reads 0x20, 0o17 and +5): the same on every library.
  const std::string& t = n.Scalar();
  const bool neg = !t.empty() && t[0] == '-';
  std::uint64_t v = 0;
  const std::string digits = neg ? t.substr(1) : t;
  const bool decimal = !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
  if (!decimal) throw InputError(w + ": expected a decimal integer, got '" + t + "'");
  const std::uint64_t limit = neg ? 9223372036854775808ULL : 9223372036854775807ULL;
  if (!parse_uint64(digits, v) || v > limit) throw InputError(w + ": integer '" + t + "' out of range");
  return neg ? static_cast<long long>(0ULL - v) : static_cast<long long>(v);
}

bool YamlReader::as_bool(const YAML::Node& n, const std::string& w) {
  if (!n.IsScalar()) throw InputError(w + ": expected true or false");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError(w + ": expected true or false, got '" + n.Scalar() + "'");
  }
}

double YamlReader::get_double(const std::string& key) const { return as_double(need(key), where(key)); }
double YamlReader::get_double(const std::string& key, double fallback) const {
  return has(key) ? get_double(key) : fallback;
}
double YamlReader::get_double_in(const std::string& key, double fallback, double lo, double hi, const char* unit) const {
  const double v = get_double(key, fallback);
  if (!(v >= lo && v <= hi))
    fail(key, "must be in [" + shortest_text(lo) + ", " + shortest_text(hi) + "]" + (*unit ? std::string(" ") + unit : "") +
                  ", got " + shortest_text(v));
  return v;
}
long long YamlReader::get_int(const std::string& key) const { return as_int(need(key), where(key)); }
std::uint64_t YamlReader::get_uint64(const std::string& key, std::uint64_t fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = need(key);
  std::uint64_t v = 0;
  if (!n.IsScalar() || !parse_uint64(n.Scalar(), v))
    fail(key, "expected an integer in 0..18446744073709551615, got '" + (n.IsScalar() ? n.Scalar() : std::string("a collection")) + "'");
  return v;
}

bool parse_uint64(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.size() > 20) return false;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - d) / 10) return false;
    v = v * 10 + d;
  }
  out = v;
  return true;
}
long long YamlReader::get_int(const std::string& key, long long fallback) const {
  return has(key) ? get_int(key) : fallback;
}
bool YamlReader::get_bool(const std::string& key) const { return as_bool(need(key), where(key)); }
bool YamlReader::get_bool(const std::string& key, bool fallback) const {
  return has(key) ? get_bool(key) : fallback;
}
std::string YamlReader::get_string(const std::string& key) const {
  const YAML::Node n = need(key);
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}
std::string YamlReader::get_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? get_string(key) : fallback;
}

std::vector<double> YamlReader::get_doubles(const std::string& key, std::size_t expect_len) const {
  const YAML::Node n = need(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  if (expect_len && n.size() != expect_len)
    fail(key, "expected " + std::to_string(expect_len) + " numbers, got " + std::to_string(n.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(as_double(n[i], where(key, i)));
  return out;
}

YamlReader YamlReader::child(const std::string& key) const {
  return YamlReader(need(key), file_, prefix_.empty() ? key : prefix_ + "." + key, overrides_);
}

std::vector<YamlReader> YamlReader::children(const std::string& key) const {
  const YAML::Node n = need(key);
  if (!n.IsSequence()) fail(key, "expected a list");
  std::vector<YamlReader> out;
  const std::string base = prefix_.empty() ? key : prefix_ + "." + key;
  for (std::size_t i = 0; i < n.size(); ++i) out.emplace_back(n[i], file_, base + "[" + std::to_string(i) + "]", overrides_);
  return out;
}

YAML::Node YamlReader::raw(const std::string& key) const { return need(key); }

void YamlReader::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!used_.count(k)) {
      const std::string full = prefix_.empty() ? k : prefix_ + "." + k;
      // The keys this section asked for are the ones it knows.
      const std::string near = closest_word(k, std::vector<std::string>(used_.begin(), used_.end()));
      throw InputError(place(full, it->first) + ": unknown key '" + full + "'" +
                       (near.empty() ? "" : " (did you mean '" + (prefix_.empty() ? near : prefix_ + "." + near) + "'?)"));
    }
  }
}

}  // namespace rlnav
