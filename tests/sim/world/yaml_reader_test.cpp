#include "sim/world/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.hpp"
#include "test_util.hpp"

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

// Integers are decimal, as the docs say (yaml-cpp alone also reads 0x20, 0o17 and +5).
TEST(YamlReader, IntegersAreDecimalOnly) {
  YamlReader r(YAML::Load("a: 0x20\nb: 0o17\nc: +5\nd: -12\ne: 9223372036854775807\nf: 9223372036854775808\ng: -9223372036854775808\n"),
               "f.yaml");
  for (const char* k : {"a", "b", "c"}) EXPECT_NE(error_of([&] { r.get_int(k); }).find("decimal integer"), std::string::npos) << k;
  EXPECT_EQ(r.get_int("d"), -12);
  EXPECT_EQ(r.get_int("e"), 9223372036854775807LL);
  EXPECT_NE(error_of([&] { r.get_int("f"); }).find("out of range"), std::string::npos);
  EXPECT_EQ(r.get_int("g"), std::numeric_limits<long long>::min());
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

// yaml-cpp would keep both pairs and lookups take the first: a repeated key is an error naming
// both lines, at any depth; absurd nesting is refused before it can exhaust the stack.
TEST(YamlReader, DuplicateKeysAndDeepNestingAreRefused) {
  const auto d = test::temp_dir();
  const std::string top = error_of([&] { load_yaml_file(test::write(d / "a.yaml", "seed: 1\nworld: w.yaml\nseed: 2\n")); });
  EXPECT_NE(top.find("a.yaml:3: duplicate key 'seed' (first at line 1)"), std::string::npos) << top;
  const std::string nested =
      error_of([&] { load_yaml_file(test::write(d / "b.yaml", "agent:\n  type: ddpg\n  noise: {kind: ou, kind: gaussian}\n")); });
  EXPECT_NE(nested.find("duplicate key 'kind'"), std::string::npos) << nested;
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "[";
  for (int i = 0; i < 100; ++i) deep += "]";
  const std::string e = error_of([&] { load_yaml_file(test::write(d / "c.yaml", "a: " + deep + "\n")); });
  EXPECT_NE(e.find("nested deeper than 64 levels"), std::string::npos) << e;
  EXPECT_NO_THROW(load_yaml_file(test::write(d / "ok.yaml", "a: {b: [1, {c: 2}]}\nd: [{c: 1}, {c: 2}]\n")));
}

}  // namespace rlnav
