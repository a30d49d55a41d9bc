#include "app/map_export.hpp"

#include <cstdio>
#include <fstream>

#include <octomap/OcTree.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace mcq::ground::app {

MapExportResult exportOccupied(const std::string& bt_path, const std::string& pcd_path,
                               const std::string& xyz_path) {
  MapExportResult r;
  std::ifstream in(bt_path, std::ios::binary);
  if (!in) {
    r.error = "cannot open map file " + bt_path;
    return r;
  }
  octomap::OcTree tree(0.1);
  // readBinary checks the header itself and returns false on junk.
  if (!tree.readBinary(in)) {
    r.error = "map file " + bt_path + " is not a valid OctoMap binary (.bt)";
    return r;
  }
  r.resolution_m = tree.getResolution();

  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const auto c = it.getCoordinate();
    cloud.push_back(pcl::PointXYZ(c.x(), c.y(), c.z()));
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  r.occupied = cloud.size();

  if (!pcd_path.empty()) {
    // An empty cloud is still a valid PCD (POINTS 0); PCL refuses to write it.
    if (cloud.empty()) {
      std::ofstream out(pcd_path);
      out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
             "TYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\n"
             "DATA ascii\n";
      if (!out) {
        r.error = "cannot write " + pcd_path;
        return r;
      }
    } else if (pcl::io::savePCDFileBinary(pcd_path, cloud) != 0) {
      r.error = "cannot write " + pcd_path;
      return r;
    }
  }
  if (!xyz_path.empty()) {
    std::FILE* f = std::fopen(xyz_path.c_str(), "w");
    if (!f) {
      r.error = "cannot write " + xyz_path;
      return r;
    }
    for (const auto& p : cloud) std::fprintf(f, "%.4f %.4f %.4f\n", p.x, p.y, p.z);
    if (std::fclose(f) != 0) {
      r.error = "cannot write " + xyz_path;
      return r;
    }
  }
  r.ok = true;
  return r;
}

}  // namespace mcq::ground::app
