#pragma once
// Reading meshes with Assimp and writing them (and other files) atomically.

#include <filesystem>
#include <string>
#include <string_view>

#include "coexplore/sim/triangle_mesh.h"

namespace coexplore {

/// Reads every mesh of a file Assimp understands (OBJ, PLY, STL, glTF, ...),
/// node transforms applied, polygons triangulated, scaled by `scale`. Throws
/// std::runtime_error naming the file if it cannot be read, and
/// std::invalid_argument if it holds no triangles.
TriangleMesh load_mesh(const std::filesystem::path& path, double scale = 1.0);

/// load_mesh on a file's bytes in memory; `format` is the extension Assimp
/// would go by ("obj", "ply", "stl", ...). Errors name the mesh as 'mesh'.
TriangleMesh load_mesh_from_memory(std::string_view bytes, const std::string& format, double scale = 1.0);

/// The mesh as a binary little-endian PLY (float vertices, int face lists).
std::string mesh_to_ply(const TriangleMesh& mesh);

}  // namespace coexplore
