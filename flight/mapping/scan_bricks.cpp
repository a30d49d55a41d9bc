#include "mapping/scan_bricks.hpp"

#include <algorithm>
#include <cstring>

#include "map_core/keys.hpp"

namespace mcq::mapping {

namespace {
// Bits set in a word. Inline SWAR: without -mpopcnt (the build targets baseline
// x86-64) bitCount is a libgcc call, 2-3 % of a scan's instructions.
inline unsigned bitCount(std::uint64_t v) {
  v = v - ((v >> 1) & 0x5555555555555555ull);
  v = (v & 0x3333333333333333ull) + ((v >> 2) & 0x3333333333333333ull);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return static_cast<unsigned>((v * 0x0101010101010101ull) >> 56);
}
}  // namespace

ScanBricks::ScanBricks() = default;

void ScanBricks::clear() {
  index_.clear();
  last_key_ = kEmpty;
  sorted_.clear();
}

void ScanBricks::newBrick(std::uint32_t slot) {
  if (slot == bricks_.size()) bricks_.push_back(std::make_unique<Brick>());
  std::memset(bricks_[slot].get(), 0, sizeof(Brick));
}

const ScanBricks::Brick* ScanBricks::find(std::uint64_t bk) const {
  const std::uint32_t* slot = index_.find(bk);
  return slot != nullptr ? bricks_[*slot].get() : nullptr;
}

void ScanBricks::clear(std::uint64_t morton, bool occupied) {
  const Brick* b = find(brickCode(morton));
  if (b == nullptr) return;
  const std::uint32_t bit = cellBit(morton);
  Brick* w = const_cast<Brick*>(b);  // find() is const for the const callers
  (occupied ? w->occupied : w->free)[bit >> 6] &= ~(1ull << (bit & 63u));
}

std::size_t ScanBricks::removeKnown(const ScanBricks& known) {
  std::size_t removed = 0;
  std::size_t out = 0;
  for (std::size_t i = 0; i < sorted_.size(); ++i) {
    Entry e = sorted_[i];
    if (const Brick* k = known.find(e.code)) {
      Brick& b = *bricks_[e.slot];
      std::uint64_t any_free = 0, any_occ = 0;
      for (unsigned w = 0; w < kWords; ++w) {
        removed += static_cast<std::size_t>(bitCount(b.free[w] & k->free[w]) +
                                            bitCount(b.occupied[w] & k->occupied[w]));
        b.free[w] &= ~k->free[w];
        b.occupied[w] &= ~k->occupied[w];
        any_free |= b.free[w];
        any_occ |= b.occupied[w];
      }
      e.has_free = any_free != 0;
      e.has_occupied = any_occ != 0;
    }
    if (e.has_free || e.has_occupied) sorted_[out++] = e;
  }
  sorted_.resize(out);
  return removed;
}

bool ScanBricks::setOccupied(const octomap::OcTreeKey& k) {
  const std::uint64_t code = map_core::mortonCode(k);
  Brick& b = *bricks_[slotFor(brickCode(code))];
  const std::uint32_t bit = cellBit(code);
  std::uint64_t& w = b.occupied[bit >> 6];
  const std::uint64_t m = 1ull << (bit & 63u);
  if (w & m) return false;
  w |= m;
  return true;
}

void ScanBricks::setFree(const octomap::OcTreeKey& k) { set(map_core::mortonCode(k), false); }

std::size_t ScanBricks::finalize() {
  sorted_.clear();
  std::size_t free_cells = 0;
  for (std::size_t i = 0; i < index_.slots(); ++i) {
    Brick& b = *bricks_[i];
    std::uint64_t any_free = 0, any_occ = 0;
    for (unsigned w = 0; w < kWords; ++w) {
      b.free[w] &= ~b.occupied[w];
      any_free |= b.free[w];
      any_occ |= b.occupied[w];
      free_cells += static_cast<std::size_t>(bitCount(b.free[w]));
    }
    // A truncated ray's end brick may hold no cell (its end cell is not free).
    if (any_free == 0 && any_occ == 0) continue;
    sorted_.push_back(
        Entry{index_.keyOf(static_cast<std::uint32_t>(i)), static_cast<std::uint32_t>(i), any_free != 0, any_occ != 0});
  }
  std::sort(sorted_.begin(), sorted_.end(),
            [](const Entry& a, const Entry& b) { return a.code < b.code; });
  return free_cells;
}

}  // namespace mcq::mapping
