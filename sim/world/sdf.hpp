#pragma once
// The static cylinders of a Gazebo SDF world, read by us from the model definitions (the text
// before the world's <state>, which repeats the poses): what BARN's worlds are made of
// (docs/worlds.md#barn). Not a general SDF reader: geometry other than cylinders and the ground
// plane, nested models and offset link or collision poses are refused by name.
#include <string>
#include <vector>

namespace rlnav {

struct SdfCylinder {
  std::string model;
  double x = 0, y = 0, z = 0;  // the model's pose, metres
  double radius = 0, length = 0;
  int line = 0;                // of the <model> tag
};

struct SdfWorld {
  std::vector<SdfCylinder> cylinders;  // in file order
  int planes = 0;                      // ground planes seen
};

// Tags nested deeper are refused (BARN's nest 9 levels).
inline constexpr int kMaxSdfDepth = 64;

// InputError naming `file`, the line and what is wrong: text that is not well-formed where it is
// read (a tag that does not close or closes another, an attribute without quotes, the file ending
// inside a tag), a pose that is not six numbers, a cylinder without a positive radius and length,
// a tilted cylinder, or a model whose geometry is not read.
SdfWorld parse_sdf_world(const std::string& text, const std::string& file);
SdfWorld load_sdf_world(const std::string& file);

}  // namespace rlnav
