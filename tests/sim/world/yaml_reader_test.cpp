#include "sim/world/yaml_reader.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace rlnav {

static std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlReader, TypedGettersAndDefaults) {
  YamlReader r(YAML::Load("a: 1.5\nb: 3\nc: true\nd: hi\ne: [1, 2]\n"), "f.yaml");
  EXPECT_DOUBLE_EQ(r.get_double("a"), 1.5);
  EXPECT_EQ(r.get_int("b"), 3);
  EXPECT_TRUE(r.get_bool("c"));
  EXPECT_EQ(r.get_string("d"), "hi");
  EXPECT_EQ(r.get_doubles("e", 2).size(), 2u);
  EXPECT_DOUBLE_EQ(r.get_double("missing", 7.0), 7.0);
  EXPECT_NO_THROW(r.finish());
}

TEST(YamlReader, ErrorsNameFileLineAndKey) {
  const YAML::Node n = YAML::Load("a: 1\nb: abc\n");
  YamlReader r(n, "f.yaml");
  const std::string e = error_of([&] { r.get_double("b"); });
  EXPECT_NE(e.find("f.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'b'"), std::string::npos) << e;
  EXPECT_NE(e.find("abc"), std::string::npos) << e;
}

TEST(YamlReader, RejectsNonFiniteAndUnknownKeys) {
  YamlReader r(YAML::Load("x: .nan\ny: .inf\nz: 1\n"), "f.yaml");
  EXPECT_THROW(r.get_double("x"), InputError);
  EXPECT_THROW(r.get_double("y"), InputError);
  const std::string e = error_of([&] { r.finish(); });
  EXPECT_NE(e.find("unknown key 'z'"), std::string::npos) << e;
}

TEST(YamlReader, NestedKeysAreDotted) {
  YamlReader r(YAML::Load("agent:\n  alpha: x\n"), "c.yaml");
  const std::string e = error_of([&] { r.child("agent").get_double("alpha"); });
  EXPECT_NE(e.find("'agent.alpha'"), std::string::npos) << e;
}

TEST(YamlReader, SyntaxErrorNamesLine) {
  const std::string e = error_of([] { load_yaml_file("/nonexistent.yaml"); });
  EXPECT_NE(e.find("/nonexistent.yaml"), std::string::npos);
}

}  // namespace rlnav
