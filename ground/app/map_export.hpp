#pragma once
// Exports of a received OctoMap binary (.bt): the occupied voxel centres as a
// binary PCD (PCL) and/or as "x y z" text (map.xyz, read by the report).
// OctoMap and PCL stay inside map_export.cpp.
#include <cstddef>
#include <string>

namespace mcq::ground::app {

struct MapExportResult {
  bool ok = false;
  std::string error;           // names the file and the problem
  std::size_t occupied = 0;    // occupied leaves written
  double resolution_m = 0.0;
};

// Empty pcd_path / xyz_path: that output is skipped.
MapExportResult exportOccupied(const std::string& bt_path, const std::string& pcd_path,
                               const std::string& xyz_path);

}  // namespace mcq::ground::app
