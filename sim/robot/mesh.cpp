#include "sim/robot/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>

#include "core/error.hpp"
#include "core/fs.hpp"

namespace rlnav {

Eigen::Vector3f TriMesh::min() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(INFINITY);
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector3f TriMesh::max() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(-INFINITY);
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

static void append(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, const Eigen::Vector3f& scale,
                   TriMesh& out) {
  const aiMatrix4x4 t = parent * node->mTransformation;
  aiMatrix3x3 rot(t);
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D p = t * mesh->mVertices[i];
      out.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      aiVector3D n = mesh->HasNormals() ? rot * mesh->mNormals[i] : aiVector3D(0, 0, 1);
      // Normals transform with the inverse scale; renormalised below.
      Eigen::Vector3f nn(n.x / scale.x(), n.y / scale.y(), n.z / scale.z());
      const float len = nn.norm();
      out.normals.push_back(len > 0 ? Eigen::Vector3f(nn / len) : Eigen::Vector3f(0, 0, 1));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (int k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) append(scene, node->mChildren[c], t, scale, out);
}

TriMesh load_mesh(const std::string& file, const Eigen::Vector3f& scale) {
  if (!std::filesystem::exists(file)) throw InputError(file + ": mesh file not found");
  require_regular_file(file);
  if (!(scale.array() > 0).all() || !scale.allFinite()) throw InputError(file + ": mesh scale must be positive");
  Assimp::Importer imp;
  const aiScene* scene = imp.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                aiProcess_GenSmoothNormals | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw InputError(file + ": cannot read mesh (" + imp.GetErrorString() + ")");
  TriMesh m;
  append(scene, scene->mRootNode, aiMatrix4x4(), scale, m);
  if (m.indices.empty()) throw InputError(file + ": mesh has no triangles");
  for (const auto& v : m.vertices)
    if (!v.allFinite()) throw InputError(file + ": mesh has non-finite vertices");
  return m;
}

}  // namespace rlnav
