#pragma once
// Mesh files: loading OBJ / STL / PLY (via assimp) and writing OBJ (for viewing
// a generated world, and for tests).
#include <string>

#include "world/triangle_mesh.hpp"
#include "world/world_error.hpp"

namespace mcq::world {

// All meshes of the file, triangulated, in one mesh. Throws WorldError naming
// the file if it cannot be read or holds no triangles.
TriangleMesh loadMesh(const std::string& path);

// Wavefront OBJ (v / f lines). Throws WorldError if the file cannot be written.
void saveObj(const TriangleMesh& mesh, const std::string& path);

}  // namespace mcq::world
