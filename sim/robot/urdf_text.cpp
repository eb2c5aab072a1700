#include "sim/robot/urdf_text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "core/text.hpp"

namespace rlnav {

namespace {

// The value of attribute `name` inside one XML tag, or nullopt.
std::optional<std::string> attribute(const std::string& tag, const std::string& name) {
  const std::string key = name + "=\"";
  for (std::size_t p = tag.find(key); p != std::string::npos; p = tag.find(key, p + 1)) {
    if (p > 0 && !std::isspace(static_cast<unsigned char>(tag[p - 1]))) continue;
    const auto b = p + key.size(), e = tag.find('"', b);
    if (e == std::string::npos) return std::nullopt;
    return tag.substr(b, e - b);
  }
  return std::nullopt;
}

// Where the comment starting at p ends (past "-->"); npos when it never does.
std::size_t comment_end(const std::string& xml, std::size_t p) {
  const auto e = xml.find("-->", p + 4);
  return e == std::string::npos ? e : e + 3;
}

// Every <prefix ...> tag outside comments.
std::vector<std::string> tags(const std::string& xml, const std::string& prefix) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while ((p = xml.find('<', p)) != std::string::npos) {
    if (xml.compare(p, 4, "<!--") == 0) {
      p = comment_end(xml, p);
      if (p == std::string::npos) break;
      continue;
    }
    if (xml.compare(p, prefix.size(), prefix) == 0) {
      const auto e = xml.find('>', p);
      if (e == std::string::npos) break;
      out.push_back(xml.substr(p, e - p));
    }
    ++p;
  }
  return out;
}

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

class Xacro {
 public:
  Xacro(const std::string& file, std::map<std::string, std::string> props) : file_(file), props_(std::move(props)) {}
  static constexpr std::size_t kMaxExpandedBytes = 16u << 20;  // well above any real URDF

  // The text of ${expr}.
  std::string expression(const std::string& expr, int depth = 0) {
    const std::string e = trim(expr);
    if (depth > 32) fail(e, "properties refer to each other in a cycle");
    if (!e.empty() && name_start(e[0])) {
      std::size_t k = 1;
      while (k < e.size() && name_char(e[k])) ++k;
      if (k == e.size() && props_.count(e)) return property_text(e, e, depth);  // a property's text
    }
    Parser p{this, e, 0, depth};
    const double v = p.sum();
    p.skip();
    if (p.i != e.size()) fail(e, "unexpected '" + e.substr(p.i, 1) + "'");
    if (!std::isfinite(v)) fail(e, "the result is not finite");
    return shortest_text(v);
  }

  // Text with every ${...} outside comments replaced.
  std::string expand(const std::string& xml, int depth = 0) {
    std::string out;
    std::size_t pos = 0;
    for (;;) {
      const auto s = xml.find("${", pos), c = xml.find("<!--", pos);
      if (c != std::string::npos && (s == std::string::npos || c < s)) {
        const auto ce = comment_end(xml, c);
        if (ce == std::string::npos) break;
        out += xml.substr(pos, ce - pos);
        pos = ce;
        continue;
      }
      if (s == std::string::npos) break;
      const auto e = xml.find('}', s);
      if (e == std::string::npos) throw InputError(file_ + ": unterminated '${' expression");
      out += xml.substr(pos, s - pos) + expression(xml.substr(s + 2, e - s - 2), depth);
      pos = e + 1;
    }
    out += xml.substr(pos);
    if (out.size() > kMaxExpandedBytes)
      throw InputError(file_ + ": xacro properties expand to more than " + std::to_string(kMaxExpandedBytes >> 20) +
                       " MiB (each doubling the one before?)");
    return out;
  }

 private:
  // The expansion of a property, once: properties that each use the one before twice were
  // expanded again at every use (24 levels took 34 s; 40 never finished).
  const std::string& property_text(const std::string& name, const std::string& expr, int depth) {
    const auto it = done_.find(name);
    if (it != done_.end()) return it->second;
    if (depth > 32) fail(expr, "properties refer to each other in a cycle");
    std::string t = expand(props_.at(name), depth + 1);
    return done_.emplace(name, std::move(t)).first->second;
  }
  [[noreturn]] void fail(const std::string& expr, const std::string& what) const {
    // Quoted up to 80 characters: an expression 100,000 parentheses deep made a 200 KB message.
    const std::string q = expr.size() > 80 ? expr.substr(0, 77) + "..." : expr;
    throw InputError(file_ + ": xacro expression '${" + q + "}': " + what + " (run xacro on this file first)");
  }

  double number_of(const std::string& name, const std::string& expr, int depth) {
    if (!props_.count(name)) {
      if (name == "pi") return std::numbers::pi;
      fail(expr, "'" + name + "' cannot be resolved");
    }
    const std::string t = trim(property_text(name, expr, depth));
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail(expr, "property '" + name + "' is not a number ('" + t + "')");
    return v;
  }

  struct Parser {
    Xacro* x;
    const std::string& s;
    std::size_t i;
    int depth;
    int nesting = 0;
    void skip() {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    }
    double sum() {
      double v = product();
      for (;;) {
        skip();
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
          const char op = s[i++];
          const double r = product();
          v = op == '+' ? v + r : v - r;
        } else {
          return v;
        }
      }
    }
    double product() {
      double v = unary();
      for (;;) {
        skip();
        if (i < s.size() && (s[i] == '*' || s[i] == '/')) {
          const char op = s[i++];
          const double r = unary();
          if (op == '/' && r == 0) x->fail(s, "division by zero");
          v = op == '*' ? v * r : v / r;
        } else {
          return v;
        }
      }
    }
    double unary() {
      skip();
      if (i < s.size() && (s[i] == '-' || s[i] == '+')) {
        const char op = s[i++];
        if (++nesting > 64) x->fail(s, "nested too deeply");
        const double v = unary();
        --nesting;
        return op == '-' ? -v : v;
      }
      return primary();
    }
    double primary() {
      skip();
      if (i >= s.size()) x->fail(s, "ends early");
      if (s[i] == '(') {
        ++i;
        if (++nesting > 64) x->fail(s, "nested too deeply");
        const double v = sum();
        --nesting;
        skip();
        if (i >= s.size() || s[i] != ')') x->fail(s, "a '(' is not closed");
        ++i;
        return v;
      }
      if (name_start(s[i])) {
        const std::size_t b = i;
        while (i < s.size() && name_char(s[i])) ++i;
        return x->number_of(s.substr(b, i - b), s, depth);
      }
      double v = 0;
      const auto r = std::from_chars(s.data() + i, s.data() + s.size(), v);
      if (r.ec != std::errc()) x->fail(s, "expected a number, a property or '(' at '" + s.substr(i, 1) + "'");
      i = static_cast<std::size_t>(r.ptr - s.data());
      return v;
    }
  };

  std::string file_;
  std::map<std::string, std::string> props_;
  std::map<std::string, std::string> done_;  // expanded property texts
};

}  // namespace

std::string expand_xacro_leftovers(const std::string& xml, const std::string& file) {
  std::map<std::string, std::string> args, props;
  for (const auto& t : tags(xml, "<xacro:arg ")) {
    const auto n = attribute(t, "name"), d = attribute(t, "default");
    if (n && d) args[*n] = *d;
  }
  for (const auto& t : tags(xml, "<xacro:property ")) {
    const auto n = attribute(t, "name");
    auto v = attribute(t, "value");
    if (!n || !v) continue;
    if (v->rfind("$(arg ", 0) == 0 && v->back() == ')') {
      const std::string a = trim(v->substr(6, v->size() - 7));
      if (!args.count(a)) throw InputError(file + ": xacro property '" + *n + "' uses unknown arg '" + a + "'");
      v = args[a];
    }
    props[*n] = *v;
  }
  return Xacro(file, std::move(props)).expand(xml);
}

namespace {

struct JointLinks {
  std::string name, parent, child;
};

// A joint whose child is its parent, or joints that lead back to a link, are refused before
// urdfdom links them: its tree of shared pointers would hold itself and never be freed (found by
// tests/fuzz/fuzz_urdf), and the kinematic tree a URDF describes has no loops.
void check_no_loops(const std::vector<JointLinks>& joints, const std::string& file) {
  std::map<std::string, std::vector<std::string>> children;
  std::map<std::string, int> parents;
  for (const auto& j : joints) {
    if (j.parent.empty() || j.child.empty()) continue;  // urdfdom names the missing one
    if (j.parent == j.child)
      throw InputError(file + ": joint '" + j.name + "': its parent and child are the same link '" + j.child + "'");
    children[j.parent].push_back(j.child);
    parents.try_emplace(j.parent, 0);
    ++parents[j.child];
  }
  // Kahn's order: the links left when no parentless link remains lie on or below a loop.
  std::vector<std::string> ready;
  for (const auto& [l, n] : parents)
    if (n == 0) ready.push_back(l);
  std::size_t done = 0;
  while (!ready.empty()) {
    const std::string l = ready.back();
    ready.pop_back();
    ++done;
    for (const auto& c : children[l])
      if (--parents[c] == 0) ready.push_back(c);
  }
  if (done == parents.size()) return;
  for (const auto& [l, n] : parents)
    if (n > 0) throw InputError(file + ": joints form a loop through link '" + l + "' (a URDF's links form a tree)");
}

}  // namespace

void require_utf8(const std::string& xml, const std::string& file) {
  const std::size_t at = invalid_utf8_at(xml);
  if (at == std::string::npos) return;
  const std::size_t nl = at == 0 ? std::string::npos : xml.rfind('\n', at - 1);
  const std::size_t column = at - (nl == std::string::npos ? 0 : nl + 1) + 1;
  const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(xml[at]));
  throw InputError(file + ":" + std::to_string(line) + ": not UTF-8 text (byte " + byte + " at column " +
                   std::to_string(column) + "); a URDF is read as UTF-8");
}

std::map<std::string, int> urdf_link_elements(const std::string& xml, const std::string& file) {
  std::map<std::string, int> out;
  std::vector<JointLinks> joints;
  std::vector<std::string> open;  // element names from the root down
  std::string link;               // the name of the <link> open at depth 2
  std::size_t p = 0;
  while ((p = xml.find('<', p)) != std::string::npos) {
    if (xml.compare(p, 4, "<!--") == 0) {
      p = comment_end(xml, p);
      if (p == std::string::npos) break;
      continue;
    }
    if (xml.compare(p, 9, "<![CDATA[") == 0) {
      p = xml.find("]]>", p);
      if (p == std::string::npos) break;
      continue;
    }
    if (xml.compare(p, 2, "<?") == 0 || xml.compare(p, 2, "<!") == 0) {
      p = xml.find('>', p);
      if (p == std::string::npos) break;
      continue;
    }
    // The tag's end, past quoted attribute values (which may hold '>').
    std::size_t e = p + 1;
    char quote = 0;
    while (e < xml.size() && (quote || xml[e] != '>')) {
      if (quote && xml[e] == quote) quote = 0;
      else if (!quote && (xml[e] == '"' || xml[e] == '\'')) quote = xml[e];
      ++e;
    }
    if (e >= xml.size()) break;  // urdfdom reports the broken tag
    const std::string tag = xml.substr(p, e - p);
    p = e + 1;
    if (tag.size() > 1 && tag[1] == '/') {
      if (!open.empty()) open.pop_back();
      continue;
    }
    std::size_t k = 1;
    while (k < tag.size() && !std::isspace(static_cast<unsigned char>(tag[k])) && tag[k] != '/') ++k;
    const std::string name = tag.substr(1, k - 1);
    const bool closed = tag.back() == '/';
    if (open.size() == 1 && name == "link") link = attribute(tag, "name").value_or("");
    if (open.size() == 2 && open[1] == "link" && (name == "collision" || name == "visual")) ++out[link + "/" + name];
    if (open.size() == 1 && name == "joint") joints.push_back({attribute(tag, "name").value_or(""), "", ""});
    if (open.size() == 2 && open[1] == "joint" && !joints.empty() && (name == "parent" || name == "child"))
      (name == "parent" ? joints.back().parent : joints.back().child) = attribute(tag, "link").value_or("");
    if (closed) continue;
    open.push_back(name);
    if (static_cast<int>(open.size()) > kMaxUrdfDepth)
      throw InputError(file + ": elements nest deeper than " + std::to_string(kMaxUrdfDepth) + " levels (a URDF needs 4)");
  }
  check_no_loops(joints, file);
  return out;
}

}  // namespace rlnav
