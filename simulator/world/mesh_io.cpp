#include "world/mesh_io.hpp"

#include <cstdio>
#include <memory>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace mcq::world {

TriangleMesh loadMesh(const std::string& path) {
  Assimp::Importer importer;
  // JoinIdenticalVertices makes shared edges watertight for ray parity;
  // no node transforms are applied beyond what PreTransformVertices bakes in.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr) throw WorldError(path + ": cannot load mesh: " + importer.GetErrorString());
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v)
      mesh.vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) throw WorldError(path + ": mesh file holds no triangles");
  return mesh;
}

void saveObj(const TriangleMesh& mesh, const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw WorldError(path + ": cannot write OBJ file");
  for (const auto& v : mesh.vertices) std::fprintf(f.get(), "v %.4f %.4f %.4f\n", v.x(), v.y(), v.z());
  for (const auto& t : mesh.triangles) std::fprintf(f.get(), "f %d %d %d\n", t.x() + 1, t.y() + 1, t.z() + 1);
  if (std::ferror(f.get())) throw WorldError(path + ": error while writing OBJ file");
}

}  // namespace mcq::world
