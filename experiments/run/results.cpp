#include "experiments/run/results.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <type_traits>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/serial.hpp"
#include "core/text.hpp"

namespace rlnav::exp {

namespace {

struct Names {
  std::vector<std::string> names;
  template <class T>
  void operator()(const char* n, const T&, unsigned flags) {
    if (!(flags & kBinaryOnly)) names.emplace_back(n);
  }
};

std::vector<std::string> with_schema(std::vector<std::string> v) {
  v.emplace_back("schema_version");
  return v;
}

std::string header_of(const std::vector<std::string>& names) {
  std::string h;
  for (const auto& c : names) h += (h.empty() ? "" : ",") + c;
  return h + "\n";
}

// One CSV line; `evaluated` false blanks the evaluation-only fields.
struct CsvLine {
  bool evaluated = true;
  std::string s;
  void add(const std::string& v) { s += (s.empty() ? "" : ",") + v; }
  template <class T>
  void operator()(const char*, const T& v, unsigned flags) {
    if (flags & kBinaryOnly) return;
    if ((flags & kEvalOnly) && !evaluated) return add("");
    if constexpr (std::is_same_v<T, bool>) add(v ? "1" : "0");
    else if constexpr (std::is_same_v<T, std::string>) add(v);
    else if constexpr (std::is_integral_v<T>) add(std::to_string(v));
    else add(csv_number(v));
  }
  std::string done() {
    add(std::to_string(kResultsSchema));
    return s + "\n";
  }
};

struct Put {
  std::ostream& o;
  template <class T>
  void operator()(const char*, const T& v, unsigned flags) {
    if (flags & kTiming) return;
    if constexpr (std::is_same_v<T, bool>) put<std::uint8_t>(o, v);
    else if constexpr (std::is_same_v<T, std::string>) put_string(o, v);
    else put(o, v);
  }
};

struct Get {
  std::istream& i;
  template <class T>
  void operator()(const char*, T& v, unsigned flags) {
    if (flags & kTiming) return;
    if constexpr (std::is_same_v<T, bool>) v = get<std::uint8_t>(i) != 0;
    else if constexpr (std::is_same_v<T, std::string>) v = get_string(i, 64);
    else get(i, v);
  }
};

struct Json {
  nlohmann::json& j;
  bool evaluated = true;
  template <class T>
  void operator()(const char* n, const T& v, unsigned flags) {
    if (flags & kBinaryOnly) return;
    if ((flags & kEvalOnly) && !evaluated) {
      j[n] = nullptr;
      return;
    }
    if constexpr (std::is_floating_point_v<T>) j[n] = finite_or_null(v);
    else j[n] = v;
  }
  void operator()(const char* n, double lo, double hi) { j[n] = {lo, hi}; }
};

struct FindTiming {
  const std::string& name;
  bool& timing;
  template <class T>
  void operator()(const char* n, const T&, unsigned flags) {
    if (name == n && (flags & kTiming)) timing = true;
  }
};

// One episodes.csv line into a row: `num` parses a column's number (0 when empty).
struct CsvRead {
  std::function<double(const char*)> num;
  const std::vector<std::string>& f;
  const std::map<std::string, std::size_t>& col;
  bool any_eval = false;
  template <class T>
  void operator()(const char* k, T& v, unsigned flags) {
    if (flags & kBinaryOnly) return;
    if ((flags & kEvalOnly) && !f[col.at(k)].empty()) any_eval = true;
    if constexpr (std::is_same_v<T, bool>) v = num(k) != 0;
    else if constexpr (std::is_same_v<T, std::string>) v = f[col.at(k)];
    else v = static_cast<T>(num(k));
  }
};

}  // namespace

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json parse_json_input(const std::string& text, const std::string& file, const char* what) {
  // A scan before the parser: brackets outside strings, so the depth is known before anything recurses.
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw InputError(file + ": not " + what + " (JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                         " levels at byte " + std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not " + what + " (" + e.what() + ")");
  }
}

const std::vector<std::string>& episode_columns() {
  static const std::vector<std::string> c = [] {
    Names n;
    const EpisodeRow r;
    visit_fields(n, r);
    return with_schema(n.names);
  }();
  return c;
}

bool is_timing_column(const std::string& name) {
  bool timing = false;
  FindTiming f{name, timing};
  const EpisodeRow r;
  visit_fields(f, r);
  return timing;
}

std::string csv_header() { return header_of(episode_columns()); }

std::string csv_row(const EpisodeRow& r) {
  CsvLine l;
  l.evaluated = r.evaluated;
  visit_fields(l, r);
  return l.done();
}

std::string train_csv_header() {
  Names n;
  const TrainRow r;
  visit_fields_train(n, r);
  return header_of(with_schema(n.names));
}

std::string csv_row(const TrainRow& r) {
  CsvLine l;
  visit_fields_train(l, r);
  return l.done();
}

std::string eval_csv_header() {
  Names n;
  const EvalRow r;
  visit_fields_eval(n, r);
  return header_of(with_schema(n.names));
}

std::string csv_row(const EvalRow& r) {
  CsvLine l;
  visit_fields_eval(l, r);
  return l.done();
}

std::vector<EpisodeRow> read_episodes(const std::string& file) {
  require_regular_file(file);  // a FIFO or device would block or never end
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  // Schema 1 had no schema_version column; its other columns are the same.
  std::vector<std::string> v1 = episode_columns();
  v1.pop_back();
  if (head != episode_columns() && head != v1)
    throw InputError(file + ": line 1: not the columns of an rlnav episodes.csv (schema_version 1 or " +
                     std::to_string(kResultsSchema) + ")");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  std::vector<EpisodeRow> rows;
  for (long long n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) f.push_back(c);
    while (f.size() < head.size()) f.emplace_back();
    auto num = [&](const char* k) {
      const std::string& v = f[col.at(k)];
      double x = 0;
      std::string why;
      if (!v.empty() && !parse_double(v, x, why))
        throw InputError(file + ": line " + std::to_string(n) + ": column " + k + ": '" + v + "' " + why);
      return x;
    };
    if (head.size() == episode_columns().size() && num("schema_version") != kResultsSchema)
      throw InputError(file + ": line " + std::to_string(n) + ": schema_version " + f[col.at("schema_version")] +
                       ", this rlnav reads " + std::to_string(kResultsSchema));
    EpisodeRow r;
    CsvRead rd{num, f, col};
    visit_fields(rd, r);
    r.evaluated = rd.any_eval;
    rows.push_back(r);
  }
  return rows;
}

void put_row(std::ostream& o, const EpisodeRow& r) {
  Put p{o};
  visit_fields(p, r);
}

EpisodeRow get_row(std::istream& i) {
  EpisodeRow r;
  Get g{i};
  visit_fields(g, r);
  return r;
}

nlohmann::json to_json(const EpisodeRow& r) {
  nlohmann::json j = nlohmann::json::object();
  Json w{j, r.evaluated};
  visit_fields(w, r);
  j["schema_version"] = kResultsSchema;
  return j;
}

nlohmann::json to_json(const EvalSummary& s) {
  nlohmann::json j = nlohmann::json::object();
  Json w{j};
  visit_fields_summary(w, s);
  return j;
}

}  // namespace rlnav::exp
