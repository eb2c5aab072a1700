// URDFs through urdfdom and our validation (sim/robot/robot_model.*); package:// resolves to the
// source tree's robots/ (meshes are not loaded: fuzz_mesh does those).
#include "fuzz_util.hpp"
#include "sim/robot/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = rlnav::fuzz::write("r.urdf", std::string(reinterpret_cast<const char*>(data), size));
  rlnav::RobotLoadOptions o;
  o.package_path = {rlnav::fuzz::source_dir() + "/robots"};
  o.load_meshes = false;
  rlnav::fuzz::expect_clean([&] { rlnav::load_robot(file, o); });
  return 0;
}
