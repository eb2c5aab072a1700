#pragma once
// What we check and resolve in a URDF's text before urdfdom parses it: the xacro leftovers that
// published URDFs carry, the nesting depth (urdfdom's TinyXML recurses once per level), and the
// elements each link declares (urdfdom drops a malformed <collision> or <visual> without an error).
#include <map>
#include <string>

namespace rlnav {

// Deeper nesting is refused before parsing (a published robot nests 3-4 levels).
inline constexpr int kMaxUrdfDepth = 64;

// Resolves <xacro:arg name default>, <xacro:property name value> (literals, $(arg X) or ${...})
// and ${...} expressions: a property's text, or arithmetic over numbers, properties and pi with
// + - * /, unary minus and parentheses (xacro's Python evaluation, restricted to what published
// URDFs use). Comments are left as they are and their contents ignored. InputError naming the
// file and the expression otherwise.
std::string expand_xacro_leftovers(const std::string& xml, const std::string& file);

// InputError naming the file, line, column and byte where the text is not well-formed UTF-8:
// TinyXML, under urdfdom, skips a character by its lead byte and read past the end of a cut one.
void require_utf8(const std::string& xml, const std::string& file);

// The elements per link, counted in the text: "<link>/collision" and "<link>/visual" -> count.
// InputError naming the file when tags nest deeper than kMaxUrdfDepth or do not close, and when
// joints form a loop (a link its own parent, or a cycle): urdfdom would build it into shared
// pointers that hold each other and are never freed.
std::map<std::string, int> urdf_link_elements(const std::string& xml, const std::string& file);

}  // namespace rlnav
