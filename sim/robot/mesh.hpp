#pragma once
// Triangle meshes read with assimp (STL, OBJ, COLLADA, ...), the one loader that physics and
// rendering share.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace rlnav {

struct TriMesh {
  std::vector<Eigen::Vector3f> vertices;  // metres, in the geometry's frame, scale applied
  std::vector<Eigen::Vector3f> normals;   // per vertex
  std::vector<std::uint32_t> indices;     // three per triangle
  Eigen::Vector3f min() const;
  Eigen::Vector3f max() const;
};

// InputError naming the file when it cannot be read or holds no triangles, or when assimp crashes
// or hangs on it: assimp runs in a forked child process (mesh.cpp says why).
TriMesh load_mesh(const std::string& file, const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());

}  // namespace rlnav
