#pragma once
// Eigen vectors to and from the IDL's Vec3, for every process's convert.hpp.
#include <Eigen/Core>

#include "mcq_common.h"

namespace mcq::dds {

inline msg::Vec3 vec3ToMsg(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline Eigen::Vector3d vec3FromMsg(const msg::Vec3& m) { return {m.x(), m.y(), m.z()}; }

}  // namespace mcq::dds
