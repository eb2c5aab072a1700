#include "sim/world/sdf.hpp"

#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"

namespace rlnav {
namespace {

struct Open {
  std::string name;
  int line;
};

bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == ':' || c == '-' ||
         c == '.';
}

class Reader {
 public:
  Reader(const std::string& s, const std::string& file) : s_(s), file_(file) {}

  SdfWorld read() {
    while (i_ < s_.size()) {
      if (s_[i_] != '<') {
        text_char();
        continue;
      }
      if (starts("<!--")) skip_past("-->", "a comment");
      else if (starts("<?")) skip_past("?>", "a processing instruction");
      else if (starts("<![CDATA[")) cdata();
      else if (starts("<!")) skip_past(">", "a declaration");
      else if (starts("</")) close_tag();
      else if (open_tag()) return std::move(out_);  // the world's <state>: the definitions are over
    }
    if (!stack_.empty())
      fail(line_, "the file ends inside <" + stack_.back().name + "> (opened at line " + std::to_string(stack_.back().line) + ")");
    if (!seen_world_) fail(line_, "no <sdf><world> element");
    return std::move(out_);
  }

 private:
  struct Model {
    std::string name;
    int line = 0;
    bool has_pose = false;
    double pose[6] = {0, 0, 0, 0, 0, 0};
    std::vector<std::pair<double, double>> cylinders;  // radius, length
    int planes = 0;
  };

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(file_ + ": line " + std::to_string(line) + ": " + what);
  }
  bool starts(const char* p) const { return s_.compare(i_, std::strlen(p), p) == 0; }
  void advance(std::size_t to) {
    for (; i_ < to; ++i_)
      if (s_[i_] == '\n') ++line_;
  }
  void skip_past(const char* end, const char* what) {
    const std::size_t at = s_.find(end, i_);
    if (at == std::string::npos) fail(line_, std::string(what) + " does not close");
    advance(at + std::strlen(end));
  }
  void cdata() {
    const int l = line_;
    const std::size_t at = s_.find("]]>", i_);
    if (at == std::string::npos) fail(l, "a CDATA section does not close");
    const std::size_t from = i_ + 9;
    if (capture_) text_.append(s_, from, at - from);
    advance(at + 3);
  }
  void text_char() {
    if (capture_) text_ += s_[i_];
    advance(i_ + 1);
  }
  std::string path(std::size_t depth) const { return depth < stack_.size() ? stack_[depth].name : ""; }
  bool in_model() const { return model_depth_ > 0; }

  // Returns true at the world's <state>.
  bool open_tag() {
    const int l = line_;
    std::size_t j = i_ + 1;
    while (j < s_.size() && name_char(s_[j])) ++j;
    if (j == i_ + 1) fail(l, "'<' that starts no tag");
    const std::string name = s_.substr(i_ + 1, j - i_ - 1);
    std::string model_name;
    // Attributes up to '>' or '/>'; quoted values may hold either.
    bool self_close = false;
    while (true) {
      while (j < s_.size() && std::isspace(static_cast<unsigned char>(s_[j]))) ++j;
      if (j >= s_.size()) fail(l, "the file ends inside <" + name + ">");
      if (s_[j] == '>') break;
      if (s_[j] == '/') {
        if (j + 1 >= s_.size() || s_[j + 1] != '>') fail(l, "'/' inside <" + name + "> that does not end it");
        self_close = true;
        ++j;
        break;
      }
      const std::size_t a0 = j;
      while (j < s_.size() && name_char(s_[j])) ++j;
      if (j == a0) fail(l, "unexpected '" + std::string(1, s_[j]) + "' inside <" + name + ">");
      const std::string attr = s_.substr(a0, j - a0);
      while (j < s_.size() && std::isspace(static_cast<unsigned char>(s_[j]))) ++j;
      if (j >= s_.size() || s_[j] != '=') fail(l, "attribute '" + attr + "' of <" + name + "> has no value");
      ++j;
      while (j < s_.size() && std::isspace(static_cast<unsigned char>(s_[j]))) ++j;
      if (j >= s_.size() || (s_[j] != '\'' && s_[j] != '"')) fail(l, "attribute '" + attr + "' of <" + name + "> is not quoted");
      const char q = s_[j];
      const std::size_t v0 = ++j;
      while (j < s_.size() && s_[j] != q) ++j;
      if (j >= s_.size()) fail(l, "attribute '" + attr + "' of <" + name + "> does not close");
      if (attr == "name") model_name = s_.substr(v0, j - v0);
      ++j;
    }
    advance(j + 1);
    const std::size_t depth = stack_.size();
    if (depth == 0 && name != "sdf") fail(l, "<" + name + "> where <sdf> should be the root");
    if (depth == 1 && name == "world") seen_world_ = true;
    if (depth == 2 && path(1) == "world" && name == "state") return true;
    if (!self_close) {
      if (static_cast<int>(depth) >= kMaxSdfDepth) fail(l, "tags nest deeper than " + std::to_string(kMaxSdfDepth) + " levels");
      stack_.push_back({name, l});
    }
    const std::size_t d = depth;  // the new element's index in the stack
    if (name == "model") {
      if (in_model()) fail(l, "model '" + model_name + "' inside model '" + model_.name + "': nested models are not read");
      if (!(d == 2 && path(1) == "world")) fail(l, "<model> outside <world>");
      model_ = Model{};
      model_.name = model_name;
      model_.line = l;
      model_depth_ = d + 1;
      if (self_close) end_model();
      return false;
    }
    if (!in_model()) return false;
    const std::string parent = d > 0 ? path(d - 1) : "";
    const std::string grand = d > 1 ? path(d - 2) : "";
    capture_ = false;
    if (name == "pose") {
      if (parent == "model") capture_ = !self_close, pose_owner_ = "model";
      else if (parent == "link" || parent == "collision") capture_ = !self_close, pose_owner_ = parent;
      text_.clear();
    } else if ((name == "radius" || name == "length") && parent == "cylinder" && path(d - 2) == "geometry" &&
               d >= 3 && path(d - 3) == "collision") {
      capture_ = !self_close;
      text_.clear();
    } else if (parent == "geometry" && grand == "collision") {
      if (name == "cylinder") {
        model_.cylinders.push_back({0, 0});
        if (self_close) fail(l, "model '" + model_.name + "': a <cylinder> without radius and length");
      } else if (name == "plane") {
        ++model_.planes;
      } else {
        fail(l, "model '" + model_.name + "': <" + name + "> collision geometry is not read (only cylinders and planes)");
      }
    }
    return false;
  }

  void close_tag() {
    const int l = line_;
    std::size_t j = i_ + 2;
    while (j < s_.size() && name_char(s_[j])) ++j;
    const std::string name = s_.substr(i_ + 2, j - i_ - 2);
    while (j < s_.size() && std::isspace(static_cast<unsigned char>(s_[j]))) ++j;
    if (j >= s_.size() || s_[j] != '>') fail(l, "</" + name + " does not end with '>'");
    advance(j + 1);
    if (stack_.empty()) fail(l, "</" + name + "> closes nothing");
    if (stack_.back().name != name)
      fail(l, "</" + name + "> closes <" + stack_.back().name + "> (opened at line " + std::to_string(stack_.back().line) + ")");
    const std::size_t d = stack_.size() - 1;
    stack_.pop_back();
    if (!in_model()) return;
    if (capture_) {
      capture_ = false;
      if (name == "pose") take_pose(l);
      else take_dimension(name, l);
    }
    if (name == "model" && d + 1 == model_depth_) end_model();
  }

  double number(const std::string& what, const std::string& t, int l) const {
    double v = 0;
    std::string why;
    if (!parse_double(t, v, why)) fail(l, "model '" + model_.name + "': " + what + " '" + t + "' is " + why);
    return v;
  }

  void take_pose(int l) {
    std::istringstream in(text_);
    std::string tok;
    std::vector<double> v;
    while (in >> tok) {
      if (v.size() == 6) fail(l, "model '" + model_.name + "': a <pose> of more than six numbers");
      v.push_back(number("pose value", tok, l));
    }
    if (v.size() != 6) fail(l, "model '" + model_.name + "': a <pose> needs six numbers (x y z roll pitch yaw), got " + std::to_string(v.size()));
    if (pose_owner_ == "model") {
      if (model_.has_pose) fail(l, "model '" + model_.name + "' has two poses");
      model_.has_pose = true;
      for (int k = 0; k < 6; ++k) model_.pose[k] = v[static_cast<std::size_t>(k)];
    } else {
      for (double x : v)
        if (x != 0) fail(l, "model '" + model_.name + "': a " + pose_owner_ + " pose off the model's is not read");
    }
  }

  void take_dimension(const std::string& name, int l) {
    std::string t = text_;
    const auto a = t.find_first_not_of(" \t\r\n"), b = t.find_last_not_of(" \t\r\n");
    t = a == std::string::npos ? "" : t.substr(a, b - a + 1);
    const double v = number("cylinder " + name, t, l);
    if (!(v > 0 && v <= 1e6)) fail(l, "model '" + model_.name + "': cylinder " + name + " must be in (0, 1e6] metres, got " + t);
    auto& c = model_.cylinders.back();
    (name == "radius" ? c.first : c.second) = v;
  }

  void end_model() {
    const int l = model_.line;
    model_depth_ = 0;
    capture_ = false;
    out_.planes += model_.planes;
    if (model_.cylinders.empty()) return;
    if (!model_.has_pose) fail(l, "model '" + model_.name + "' has a cylinder but no <pose>");
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(model_.pose[k]) || std::abs(model_.pose[k]) > 1e6)
        fail(l, "model '" + model_.name + "': its pose is not within 1e6 of the origin");
    if (std::abs(model_.pose[3]) > 1e-9 || std::abs(model_.pose[4]) > 1e-9)
      fail(l, "model '" + model_.name + "': a tilted cylinder (roll or pitch not 0) is not read");
    for (const auto& [r, len] : model_.cylinders) {
      if (r == 0 || len == 0) fail(l, "model '" + model_.name + "': a cylinder needs a <radius> and a <length>");
      out_.cylinders.push_back({model_.name, model_.pose[0], model_.pose[1], model_.pose[2], r, len, l});
    }
  }

  const std::string& s_;
  const std::string& file_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::vector<Open> stack_;
  bool seen_world_ = false;
  Model model_;
  std::size_t model_depth_ = 0;  // the stack's size inside the model; 0 outside
  bool capture_ = false;
  std::string text_, pose_owner_;
  SdfWorld out_;
};

}  // namespace

SdfWorld parse_sdf_world(const std::string& text, const std::string& file) {
  const std::size_t bad = invalid_utf8_at(text);
  if (bad != std::string::npos) throw InputError(file + ": byte " + std::to_string(bad) + ": not UTF-8 text");
  return Reader(text, file).read();
}

SdfWorld load_sdf_world(const std::string& file) { return parse_sdf_world(read_text_file(file), file); }

}  // namespace rlnav
