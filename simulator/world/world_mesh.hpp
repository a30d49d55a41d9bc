#pragma once
// Builds the triangle surface of a YAML world: each tube's wall (cylinder rows
// plus dome caps), the skylight shaft (open at the top) and the boulders. The
// parts of a piece inside another piece's air (or, for boulders, in the rock)
// are removed and triangles crossing the seam are clipped at it, so junctions
// are open and the union surface is closed (docs/world.md).
#include "world/cave_model.hpp"
#include "world/triangle_mesh.hpp"
#include "world/world_spec.hpp"

namespace mcq::world {

struct MeshConfig {
  double edge_length_m{0.35};    // target triangle edge along and around tubes
  int boulder_subdivisions{2};   // icosphere level: 2 -> 320 triangles a boulder
  CaveConfig cave;               // the analytic geometry the mesh follows
};

TriangleMesh buildWorldMesh(const WorldSpec& spec, const MeshConfig& config = {});
TriangleMesh buildWorldMesh(const CaveModel& model, const MeshConfig& config = {});

}  // namespace mcq::world
