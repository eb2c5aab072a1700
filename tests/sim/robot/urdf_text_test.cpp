#include "sim/robot/urdf_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.hpp"

namespace rlnav {
namespace {

std::string expand(const std::string& xml) { return expand_xacro_leftovers(xml, "r.urdf"); }
// What follows the property definitions (which are expanded too; urdfdom ignores them).
std::string tail(const std::string& xml, const std::string& from) { return xml.substr(xml.find(from)); }

std::string error_of(const std::string& xml) {
  try {
    expand(xml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kProps = "<xacro:property name=\"px\" value=\"0.005\"/><xacro:property name=\"py\" value=\"0.018\"/>"
                           "<xacro:property name=\"off\" value=\"0.01\"/><xacro:property name=\"two\" value=\"${1 + 1}\"/>"
                           "<xacro:arg name=\"ns\" default=\"\"/><xacro:property name=\"namespace\" value=\"$(arg ns)\"/>";

}  // namespace

TEST(Xacro, ArithmeticOverNumbersPropertiesAndPi) {
  // The shortest text that reads back as the double, as xacro's Python prints it.
  EXPECT_EQ(tail(expand(kProps + "<o xyz=\"${px} ${py + off} ${-px*2}\"/>"), "<o"), "<o xyz=\"0.005 0.027999999999999997 -0.01\"/>");
  EXPECT_EQ(tail(expand(kProps + "<o a=\"${(1 + two) * 3 / 4}\"/>"), "<o"), "<o a=\"2.25\"/>");
  EXPECT_EQ(expand("<o rpy=\"${pi/2} ${-pi}\"/>"), "<o rpy=\"1.5707963267948966 -3.141592653589793\"/>");
  EXPECT_EQ(tail(expand(kProps + "<link name=\"${namespace}base\"/>"), "<link"), "<link name=\"base\"/>");
  EXPECT_EQ(expand("<o a=\"${1e-3 * 2.5}\"/>"), "<o a=\"0.0025\"/>");
}

// The ROBOTIS Waffle keeps its camera properties and the expressions using them in comments.
TEST(Xacro, CommentsAreLeftAloneAndTheirPropertiesIgnored) {
  const std::string c = "<!-- <xacro:property name=\"hidden\" value=\"1\"/> <o a=\"${hidden + 1}\"/> -->";
  EXPECT_EQ(expand(c + "<o/>"), c + "<o/>");
  EXPECT_NE(error_of(c + "<o a=\"${hidden}\"/>").find("'hidden' cannot be resolved"), std::string::npos);
}

TEST(Xacro, BadExpressionsNameTheExpression) {
  EXPECT_NE(error_of("<o a=\"${1 +}\"/>").find("'${1 +}': ends early"), std::string::npos);
  EXPECT_NE(error_of("<o a=\"${(1 + 2}\"/>").find("not closed"), std::string::npos);
  EXPECT_NE(error_of("<o a=\"${1 / 0}\"/>").find("division by zero"), std::string::npos);
  EXPECT_NE(error_of("<o a=\"${1e308 * 10}\"/>").find("not finite"), std::string::npos);
  EXPECT_NE(error_of("<o a=\"${2 ^ 3}\"/>").find("unexpected '^'"), std::string::npos);
  EXPECT_NE(error_of(kProps + "<o a=\"${namespace + 1}\"/>").find("property 'namespace' is not a number"), std::string::npos);
  EXPECT_NE(error_of("<o a=\"${1 + 2").find("unterminated"), std::string::npos);
  EXPECT_NE(error_of("<xacro:property name=\"a\" value=\"${b}\"/><xacro:property name=\"b\" value=\"${a}\"/><o x=\"${a}\"/>")
                .find("cycle"),
            std::string::npos);
  EXPECT_NE(error_of("<o a=\"${" + std::string(200, '(') + "1" + std::string(200, ')') + "}\"/>").find("nested too deeply"),
            std::string::npos);
  EXPECT_NE(error_of("<o a=\"${" + std::string(200, '-') + "1}\"/>").find("nested too deeply"), std::string::npos);
}

// Found by a probe: properties that each use the one before twice were expanded again at every
// use (24 levels 34 s, 40 never finished), and a deep expression was quoted whole.
TEST(Xacro, DoublingPropertiesAreExpandedOnceAndBounded) {
  auto chain = [](int levels) {
    std::string x = "<xacro:property name=\"p0\" value=\"1\"/>";
    for (int k = 1; k <= levels; ++k)
      x += "<xacro:property name=\"p" + std::to_string(k) + "\" value=\"${p" + std::to_string(k - 1) + "} ${p" +
           std::to_string(k - 1) + "}\"/>";
    return x + "<o a=\"${p" + std::to_string(levels) + "}\"/>";
  };
  // 18 levels: 2^18 ones, about 0.5 MB of text, expanded once per property.
  const std::string t = tail(expand(chain(18)), "<o");
  EXPECT_EQ(std::count(t.begin(), t.end(), '1'), 1 << 18);
  EXPECT_NE(error_of(chain(40)).find("expand to more than"), std::string::npos);
  const std::string deep = error_of("<o a=\"${" + std::string(100000, '(') + "1" + std::string(100000, ')') + "}\"/>");
  EXPECT_LT(deep.size(), 300u) << deep.size();
  EXPECT_NE(deep.find("..."), std::string::npos);
}

TEST(UrdfText, CountsEachLinksCollisionsAndVisuals) {
  const auto n = urdf_link_elements(
      "<?xml version=\"1.0\"?><robot name=\"r\"><!-- <link name=\"c\"><collision/></link> -->"
      "<link name=\"a\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual>"
      "<collision><geometry><box size=\"nan 1 1\"/></geometry></collision><collision name=\"x > y\"/></link>"
      "<link name=\"b\"/><gazebo reference=\"a\"><collision/></gazebo></robot>",
      "r.urdf");
  const std::map<std::string, int> want{{"a/collision", 2}, {"a/visual", 1}};
  EXPECT_EQ(n, want);
}

TEST(UrdfText, NestingIsBoundedBeforeParsing) {
  std::string deep = "<robot name=\"r\">";
  for (int i = 0; i < 10000; ++i) deep += "<a>";
  try {
    urdf_link_elements(deep, "r.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.urdf: elements nest deeper than 64 levels"), std::string::npos) << e.what();
  }
  std::string ok = "<robot name=\"r\">";
  for (int i = 0; i < 10000; ++i) ok += "<a/>";
  EXPECT_NO_THROW(urdf_link_elements(ok + "</robot>", "r.urdf"));
}

}  // namespace rlnav
