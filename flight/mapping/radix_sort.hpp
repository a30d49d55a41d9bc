#pragma once
// LSD radix sort of 64-bit codes on their low 48 bits (a Morton code); the high
// bits ride along. Linear time, no allocation beyond the reused scratch buffer.
#include <array>
#include <cstdint>
#include <vector>

namespace mcq::mapping {

inline void radixSort48(std::vector<std::uint64_t>& v, std::vector<std::uint64_t>& scratch) {
  constexpr int kBits = 12;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  scratch.resize(v.size());
  std::array<std::uint32_t, kBuckets> count{};
  for (int pass = 0; pass < 48 / kBits; ++pass) {
    const int shift = pass * kBits;
    count.fill(0);
    for (std::uint64_t x : v) ++count[(x >> shift) & (kBuckets - 1)];
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t n = c;
      c = sum;
      sum += n;
    }
    for (std::uint64_t x : v) scratch[count[(x >> shift) & (kBuckets - 1)]++] = x;
    v.swap(scratch);
  }
}

}  // namespace mcq::mapping
