// What load_mesh does with the scene assimp returns (triangles_of in sim/robot/mesh.*), in process:
// fuzz_mesh goes through assimp in a child process, whose coverage and sanitizer reports libFuzzer
// does not see. The input describes an aiScene: counts, pointers left null, indices out of range,
// non-finite vertices and transforms, node trees deeper than the limit.
#include <assimp/scene.h>

#include <cstring>

#include "fuzz_util.hpp"
#include "sim/robot/mesh.hpp"

namespace {

// Bytes as numbers; zeros once the input is used up.
struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() { return n ? (--n, *p++) : 0; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | byte();
    return v;
  }
  float real() {
    const std::uint32_t b = u32();
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
  }
  // Mostly small numbers (valid indices), sometimes any 32-bit value.
  std::uint32_t index(std::uint32_t bound) {
    const std::uint8_t b = byte();
    return b < 240 ? (bound ? b % (bound + 1) : b) : u32();
  }
};

int nodes_made = 0;

aiNode* make_node(Reader& r, unsigned meshes, int depth) {
  auto* node = new aiNode();
  ++nodes_made;
  const std::uint8_t flags = r.byte();
  if (flags & 1) {  // a transform other than the identity
    float* m = &node->mTransformation.a1;
    for (int k = 0; k < 16; ++k) m[k] = r.real();
  }
  node->mNumMeshes = r.byte() % 4;
  if (node->mNumMeshes && !(flags & 2)) {
    node->mMeshes = new unsigned[node->mNumMeshes];
    for (unsigned k = 0; k < node->mNumMeshes; ++k) node->mMeshes[k] = r.index(meshes);
  }
  // Chains deeper than the 64-level limit, bounded in all so one input stays small.
  const unsigned children = (flags & 4) ? 1 : r.byte() % 4;
  if (children && depth < 80 && nodes_made < 400 && !(flags & 8)) {
    node->mNumChildren = children;
    node->mChildren = new aiNode*[children]();
    for (unsigned c = 0; c < children; ++c)
      if (!(flags & 16) || c > 0) {
        node->mChildren[c] = make_node(r, meshes, depth + 1);
        node->mChildren[c]->mParent = node;
      }
  } else if (children && (flags & 8)) {
    node->mNumChildren = children;  // children promised, none given
  }
  return node;
}

aiMesh* make_mesh(Reader& r) {
  auto* mesh = new aiMesh();
  const std::uint8_t flags = r.byte();
  mesh->mNumVertices = r.byte() % 64;
  if (mesh->mNumVertices && !(flags & 1)) {
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      mesh->mVertices[v] = (flags & 4) ? aiVector3D(r.real(), r.real(), r.real())
                                       : aiVector3D(r.byte() * 0.01f, r.byte() * 0.01f, r.byte() * 0.01f);
    if (flags & 2) {
      mesh->mNormals = new aiVector3D[mesh->mNumVertices];
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) mesh->mNormals[v] = aiVector3D(r.real(), r.real(), r.real());
    }
  }
  mesh->mNumFaces = r.byte() % 32;
  if (mesh->mNumFaces && !(flags & 8)) {
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      aiFace& face = mesh->mFaces[f];
      face.mNumIndices = r.byte() % 5;
      if (face.mNumIndices && !(r.byte() & 0x80)) {
        face.mIndices = new unsigned[face.mNumIndices];
        for (unsigned k = 0; k < face.mNumIndices; ++k) face.mIndices[k] = r.index(mesh->mNumVertices);
      }
    }
  }
  return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  aiScene scene;
  const std::uint8_t flags = r.byte();
  scene.mNumMeshes = r.byte() % 6;
  if (scene.mNumMeshes && !(flags & 1)) {
    scene.mMeshes = new aiMesh*[scene.mNumMeshes]();
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
      if (!(flags & 2) || m > 0) scene.mMeshes[m] = make_mesh(r);
  }
  nodes_made = 0;
  if (!(flags & 4)) scene.mRootNode = make_node(r, scene.mNumMeshes, 0);
  Eigen::Vector3f scale(1, 1, 1);
  if (flags & 8) scale = Eigen::Vector3f(r.real(), r.real(), r.real());
  rlnav::fuzz::expect_clean([&] {
    const rlnav::TriMesh m = rlnav::triangles_of(scene, scale, "scene");
    // What the loader promises: finite vertices, a normal per vertex, whole triangles in range.
    if (m.normals.size() != m.vertices.size() || m.indices.empty() || m.indices.size() % 3 != 0) std::abort();
    for (const auto i : m.indices)
      if (i >= m.vertices.size()) std::abort();
    for (const auto& v : m.vertices)
      if (!v.allFinite()) std::abort();
  });
  return 0;
}
