#include "coexplore/sim/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>

namespace coexplore {

namespace {

void append_mesh(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, double scale,
                 TriangleMesh& out) {
  const aiMatrix4x4 m = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = m * mesh->mVertices[v];
      out.vertices.emplace_back(static_cast<float>(p.x * scale), static_cast<float>(p.y * scale),
                                static_cast<float>(p.z * scale));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) append_mesh(scene, node->mChildren[c], m, scale, out);
}

// The triangles of an imported scene; `name` (the file, or "mesh") for messages.
TriangleMesh scene_to_mesh(const Assimp::Importer& importer, const aiScene* scene, const std::string& name,
                           double scale) {
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    for (char& c : why) if (c == '\n' || c == '\r') c = ' ';
    throw std::runtime_error(fmt::format("cannot read mesh '{}': {}", name, why));
  }
  TriangleMesh mesh;
  append_mesh(scene, scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.empty()) throw std::invalid_argument(fmt::format("mesh '{}' has no triangles", name));
  mesh.validate();
  return mesh;
}

constexpr unsigned kImportSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;

void check_scale(double scale) {
  if (!(scale > 0 && std::isfinite(scale))) {
    throw std::invalid_argument(fmt::format("mesh scale must be positive, got {}", scale));
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& path, double scale) {
  check_scale(scale);
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error(fmt::format("mesh file '{}' does not exist", path.string()));
  }
  Assimp::Importer importer;
  return scene_to_mesh(importer, importer.ReadFile(path.string(), kImportSteps), path.string(), scale);
}

TriangleMesh load_mesh_from_memory(std::string_view bytes, const std::string& format, double scale) {
  check_scale(scale);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportSteps, format.c_str());
  return scene_to_mesh(importer, scene, "mesh", scale);
}

std::string mesh_to_ply(const TriangleMesh& mesh) {
  static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment coexplore world mesh\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\nelement face {}\n"
      "property list uchar int vertex_indices\nend_header\n",
      mesh.vertices.size(), mesh.triangles.size());
  const size_t header = out.size();
  out.resize(header + mesh.vertices.size() * 12 + mesh.triangles.size() * 13);
  char* p = out.data() + header;
  for (const auto& v : mesh.vertices) {
    std::memcpy(p, v.data(), 12);  // x86-64 is little-endian
    p += 12;
  }
  for (const auto& t : mesh.triangles) {
    *p++ = 3;
    const int32_t idx[3] = {t[0], t[1], t[2]};
    std::memcpy(p, idx, 12);
    p += 12;
  }
  return out;
}

}  // namespace coexplore
