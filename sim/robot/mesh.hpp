#pragma once
// Triangle meshes read with assimp (STL, OBJ, COLLADA, ...), the one loader that physics and
// rendering share.
#include <Eigen/Core>
#include <string>
#include <vector>

struct aiScene;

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

// The triangles of a scene assimp returned, as load_mesh's child takes them: every pointer, count
// and index checked, nodes at most 64 deep, at most 4,000,000 vertices, all finite; InputError
// naming `file` otherwise. In the header for tests/fuzz/fuzz_mesh_scene, which fuzzes it in
// process (a bug here would otherwise be hidden as a crash of the child).
TriMesh triangles_of(const aiScene& scene, const Eigen::Vector3f& scale, const std::string& file);

}  // namespace rlnav
