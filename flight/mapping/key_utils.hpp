#pragma once
// Small helpers to pack OcTree keys into integers: a packed key is a cheap hash-set
// entry, a Morton code sorts keys in the octree's own child order so a sorted batch of
// updates can be applied in one depth-first descent.
#include <cstdint>

#include <octomap/OcTreeKey.h>

namespace mcq::mapping {

/// k0 | k1 << 16 | k2 << 32 (48 bits used, so ~0 is never a valid packed key).
inline std::uint64_t packKey(const octomap::OcTreeKey& k) {
  return static_cast<std::uint64_t>(k[0]) | (static_cast<std::uint64_t>(k[1]) << 16) |
         (static_cast<std::uint64_t>(k[2]) << 32);
}

inline octomap::OcTreeKey unpackKey(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p & 0xFFFFu),
                            static_cast<octomap::key_type>((p >> 16) & 0xFFFFu),
                            static_cast<octomap::key_type>((p >> 32) & 0xFFFFu));
}

namespace detail {
// Spread the 16 bits of v so that bit i lands at bit 3*i.
inline std::uint64_t spreadBits3(std::uint64_t v) {
  v &= 0xFFFFu;
  v = (v | (v << 32)) & 0x001F00000000FFFFull;
  v = (v | (v << 16)) & 0x001F0000FF0000FFull;
  v = (v | (v << 8)) & 0x100F00F00F00F00Full;
  v = (v | (v << 4)) & 0x10C30C30C30C30C3ull;
  v = (v | (v << 2)) & 0x1249249249249249ull;
  return v;
}
}  // namespace detail

/// Morton code whose 3-bit group at level b is OcTree's computeChildIdx(key, b):
/// bit 0 from k0, bit 1 from k1, bit 2 from k2. Ascending order = depth-first order.
inline std::uint64_t mortonCode(const octomap::OcTreeKey& k) {
  return detail::spreadBits3(k[0]) | (detail::spreadBits3(k[1]) << 1) |
         (detail::spreadBits3(k[2]) << 2);
}

}  // namespace mcq::mapping

namespace mcq::mapping {

namespace detail {
inline std::uint64_t compactBits3(std::uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v ^ (v >> 2)) & 0x10C30C30C30C30C3ull;
  v = (v ^ (v >> 4)) & 0x100F00F00F00F00Full;
  v = (v ^ (v >> 8)) & 0x001F0000FF0000FFull;
  v = (v ^ (v >> 16)) & 0x001F00000000FFFFull;
  v = (v ^ (v >> 32)) & 0xFFFFull;
  return v;
}
}  // namespace detail

/// Inverse of mortonCode (the low 48 bits are used).
inline octomap::OcTreeKey keyFromMorton(std::uint64_t m) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(detail::compactBits3(m)),
                            static_cast<octomap::key_type>(detail::compactBits3(m >> 1)),
                            static_cast<octomap::key_type>(detail::compactBits3(m >> 2)));
}

/// Morton code from a packed key.
inline std::uint64_t mortonFromPacked(std::uint64_t p) {
  return detail::spreadBits3(p & 0xFFFFu) | (detail::spreadBits3((p >> 16) & 0xFFFFu) << 1) |
         (detail::spreadBits3((p >> 32) & 0xFFFFu) << 2);
}

}  // namespace mcq::mapping
