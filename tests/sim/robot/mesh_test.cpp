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

}  // namespace rlnav
