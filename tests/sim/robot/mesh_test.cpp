#include "sim/robot/mesh.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {

TEST(Mesh, ObjWithScale) {
  const std::string f = test::source_dir() + "/robots/turtlebot3_burger/meshes/wheel.obj";
  const TriMesh m = load_mesh(f);
  EXPECT_EQ(m.indices.size() % 3, 0u);
  EXPECT_NEAR(m.max().x(), 0.033, 1e-6);
  EXPECT_NEAR(m.max().z() - m.min().z(), 0.018, 1e-6);
  const TriMesh s = load_mesh(f, Eigen::Vector3f(2, 2, 1));
  EXPECT_NEAR(s.max().x(), 0.066, 1e-6);
  ASSERT_EQ(s.normals.size(), s.vertices.size());
  EXPECT_NEAR(s.normals[0].norm(), 1.0f, 1e-5f);
}

TEST(Mesh, RealBinaryStl) {
  const std::string f = test::testdata_dir() + "/turtlebot3/turtlebot3_description/meshes/wheels/left_tire.stl";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  const TriMesh m = load_mesh(f, Eigen::Vector3f::Constant(0.001f));
  const Eigen::Vector3f ext = m.max() - m.min();
  EXPECT_NEAR(ext.maxCoeff(), 0.066, 0.006);  // a 33 mm radius tire, in metres
  EXPECT_GT(m.indices.size(), 300u);
}

TEST(Mesh, BadFiles) {
  EXPECT_THROW(load_mesh("/nonexistent/m.stl"), InputError);
  const auto d = test::temp_dir();
  EXPECT_THROW(load_mesh(test::write(d / "junk.stl", "this is not a mesh")), InputError);
  EXPECT_THROW(load_mesh(test::source_dir() + "/robots/turtlebot3_burger/meshes/wheel.obj", Eigen::Vector3f(1, 0, 1)),
               InputError);
}

static std::string error_of(const std::string& file) {
  try {
    load_mesh(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Found by tests/fuzz/fuzz_mesh: an ASCII PLY on which assimp's importer never returns, and an
// STL on whose error path it leaks. assimp runs in a child process, so the first is refused after
// the time limit and the second leaks nothing here; a crash of the child is refused too.
TEST(Mesh, AssimpHangsCrashesAndLeaksAreRefusedNotFatal) {
  const std::string reg = test::source_dir() + "/tests/fuzz/regressions/";
  ::setenv("RLNAV_MESH_TIMEOUT_S", "2", 1);
  EXPECT_NE(error_of(reg + "mesh_hang.ply").find("did not finish in 2 s"), std::string::npos) << error_of(reg + "mesh_hang.ply");
  ::unsetenv("RLNAV_MESH_TIMEOUT_S");
  EXPECT_NE(error_of(reg + "mesh_leak.stl").find("mesh_leak.stl"), std::string::npos);
  ::setenv("RLNAV_FAULT_MESH_CRASH", "1", 1);
  const std::string crash = error_of(test::source_dir() + "/robots/turtlebot3_burger/meshes/wheel.obj");
  ::unsetenv("RLNAV_FAULT_MESH_CRASH");
  EXPECT_NE(crash.find("crashed on this file (signal "), std::string::npos) << crash;  // 11, or 6 under ASan
  // Indices and hierarchy are checked on what assimp returns: a face past the vertices is refused.
  const auto d = test::temp_dir();
  const std::string ply = test::write(d / "bad_index.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_NE(error_of(ply), "");
}

}  // namespace rlnav
