#include "sim/robot/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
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

namespace {

// Limits (docs/formats.md#limits): a robot part needs thousands of triangles, not millions.
constexpr int kMaxNodeDepth = 64;                    // COLLADA nodes can instance themselves
constexpr std::size_t kMaxMeshVertices = 4'000'000;  // after triangulation, all meshes of a file
constexpr int kLoadTimeoutS = 10;  // assimp has importers that loop on bad input; RLNAV_MESH_TIMEOUT_S overrides

int load_timeout_s() {
  const char* e = std::getenv("RLNAV_MESH_TIMEOUT_S");
  const int v = e ? std::atoi(e) : 0;
  return v > 0 ? v : kLoadTimeoutS;
}

void append(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, const Eigen::Vector3f& scale,
            TriMesh& out, int depth, const std::string& file) {
  if (depth > kMaxNodeDepth) throw InputError(file + ": mesh node hierarchy deeper than " + std::to_string(kMaxNodeDepth));
  const aiMatrix4x4 t = parent * node->mTransformation;
  aiMatrix3x3 rot(t);
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    if (!node->mMeshes || !scene->mMeshes || node->mMeshes[m] >= scene->mNumMeshes || !scene->mMeshes[node->mMeshes[m]])
      throw InputError(file + ": mesh node refers to a mesh that does not exist");
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    if (mesh->mNumVertices > 0 && !mesh->mVertices) throw InputError(file + ": mesh without vertex data");
    if (mesh->mNumFaces > 0 && !mesh->mFaces) throw InputError(file + ": mesh without face data");
    if (out.vertices.size() + mesh->mNumVertices > kMaxMeshVertices)
      throw InputError(file + ": mesh has more than " + std::to_string(kMaxMeshVertices) + " vertices (the limit)");
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D p = t * mesh->mVertices[i];
      out.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      aiVector3D n = mesh->HasNormals() ? rot * mesh->mNormals[i] : aiVector3D(0, 0, 1);
      // Normals transform with the inverse scale; renormalised below.
      Eigen::Vector3f nn(n.x / scale.x(), n.y / scale.y(), n.z / scale.z());
      const float len = nn.norm();
      out.normals.push_back(len > 0 && std::isfinite(len) ? Eigen::Vector3f(nn / len) : Eigen::Vector3f(0, 0, 1));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3 || !face.mIndices) continue;  // points and lines carry no surface
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) throw InputError(file + ": mesh face refers to a vertex that does not exist");
        out.indices.push_back(base + face.mIndices[k]);
      }
    }
  }
  if (node->mNumChildren > 0 && !node->mChildren) throw InputError(file + ": mesh node without its children");
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    if (!node->mChildren[c]) throw InputError(file + ": mesh node without its children");
    append(scene, node->mChildren[c], t, scale, out, depth + 1, file);
  }
}

TriMesh load_here(const std::string& file, const Eigen::Vector3f& scale) {
  Assimp::Importer imp;
  const aiScene* scene = imp.ReadFile(file, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                                aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                                                aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw InputError(file + ": cannot read mesh (" + imp.GetErrorString() + ")");
  return triangles_of(*scene, scale, file);
}

bool write_all(int fd, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t k = ::write(fd, c, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    c += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

// The child: load, then send 'K' + counts + arrays, or 'E' + the message.
[[noreturn]] void child(int fd, const std::string& file, const Eigen::Vector3f& scale) {
  if (std::getenv("RLNAV_FAULT_MESH_CRASH")) std::raise(SIGSEGV);  // fault injection for the tests
  std::string msg;
  try {
    const TriMesh m = load_here(file, scale);
    const std::uint64_t nv = m.vertices.size(), ni = m.indices.size();
    std::vector<float> f;
    f.reserve(6 * nv);
    for (const auto& v : m.vertices) f.insert(f.end(), {v.x(), v.y(), v.z()});
    for (const auto& v : m.normals) f.insert(f.end(), {v.x(), v.y(), v.z()});
    const bool ok = write_all(fd, "K", 1) && write_all(fd, &nv, 8) && write_all(fd, &ni, 8) &&
                    write_all(fd, f.data(), f.size() * sizeof(float)) && write_all(fd, m.indices.data(), ni * 4);
    ::_exit(ok ? 0 : 3);
  } catch (const std::exception& e) {
    msg = e.what();
  } catch (...) {
    msg = file + ": cannot read mesh";
  }
  write_all(fd, "E", 1);
  write_all(fd, msg.data(), msg.size());
  ::_exit(0);
}

}  // namespace

TriMesh triangles_of(const aiScene& scene, const Eigen::Vector3f& scale, const std::string& file) {
  if (!scene.mRootNode) throw InputError(file + ": mesh without a root node");
  TriMesh m;
  append(&scene, scene.mRootNode, aiMatrix4x4(), scale, m, 0, file);
  if (m.indices.empty()) throw InputError(file + ": mesh has no triangles");
  for (const auto& v : m.vertices)
    if (!v.allFinite()) throw InputError(file + ": mesh has non-finite vertices");
  return m;
}

TriMesh load_mesh(const std::string& file, const Eigen::Vector3f& scale) {
  if (!input_exists(file)) throw InputError(file + ": mesh file not found");
  require_regular_file(file);
  if (!(scale.array() > 0).all() || !scale.allFinite()) throw InputError(file + ": mesh scale must be positive");
  // assimp runs in a child process: a crash, a hang or a leak of its importers on a malformed
  // file (assimp has a long record of fuzzer-found ones) becomes an InputError here instead of
  // taking the tool down. The child is forked, so it needs no executable of its own.
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(file + ": pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(file + ": fork failed (" + std::strerror(errno) + ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], file, scale);
  }
  ::close(fds[1]);
  std::string data;
  char buf[65536];
  const int timeout_s = load_timeout_s();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw InputError(file + ": the mesh loader (assimp) did not finish in " + std::to_string(timeout_s) +
                     " s: the file is refused");
  if (WIFSIGNALED(st))
    throw InputError(file + ": the mesh loader (assimp) crashed on this file (signal " + std::to_string(WTERMSIG(st)) +
                     "): the file is refused");
  if (data.empty() || (data[0] != 'K' && data[0] != 'E'))
    throw InputError(file + ": the mesh loader (assimp) failed on this file (exit " +
                     std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : -1) + "): the file is refused");
  if (data[0] == 'E') throw InputError(data.substr(1));
  std::uint64_t nv = 0, ni = 0;
  if (data.size() < 17) throw InputError(file + ": the mesh loader's answer was cut off");
  std::memcpy(&nv, data.data() + 1, 8);
  std::memcpy(&ni, data.data() + 9, 8);
  if (nv > kMaxMeshVertices || ni > 64 * kMaxMeshVertices || data.size() != 17 + nv * 24 + ni * 4)
    throw InputError(file + ": the mesh loader's answer was cut off");
  TriMesh m;
  const char* f = data.data() + 17;
  m.vertices.resize(nv);
  m.normals.resize(nv);
  for (std::uint64_t i = 0; i < nv; ++i) std::memcpy(m.vertices[i].data(), f + 12 * i, 12);
  for (std::uint64_t i = 0; i < nv; ++i) std::memcpy(m.normals[i].data(), f + 12 * (nv + i), 12);
  m.indices.resize(ni);
  std::memcpy(m.indices.data(), f + 24 * nv, ni * 4);
  return m;
}

}  // namespace rlnav
