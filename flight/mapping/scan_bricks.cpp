#include "mapping/scan_bricks.hpp"

#include <algorithm>
#include <cstring>

#include "mapping/key_utils.hpp"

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

ScanBricks::ScanBricks() {
  table_keys_.assign(1u << 12, kEmpty);
  table_slots_.assign(1u << 12, 0u);
  shift_ = 64u - 12u;
}

void ScanBricks::clear() {
  for (std::size_t i = 0; i < used_; ++i) {
    // Erase by key so the table is cleared in O(bricks), not O(capacity).
    std::size_t s = static_cast<std::size_t>((brick_keys_[i] * 0x9E3779B97F4A7C15ull) >> shift_);
    const std::size_t mask = table_keys_.size() - 1;
    while (table_keys_[s] != brick_keys_[i]) s = (s + 1) & mask;
    table_keys_[s] = kEmpty;
  }
  used_ = 0;
  last_key_ = kEmpty;
  sorted_.clear();
}

std::uint32_t ScanBricks::lookup(std::uint64_t bk) {
  std::size_t s = static_cast<std::size_t>((bk * 0x9E3779B97F4A7C15ull) >> shift_);
  const std::size_t mask = table_keys_.size() - 1;
  while (true) {
    const std::uint64_t v = table_keys_[s];
    if (v == bk) {
      last_key_ = bk;
      return last_slot_ = table_slots_[s];
    }
    if (v == kEmpty) break;
    s = (s + 1) & mask;
  }
  return insertSlow(bk);
}

std::uint32_t ScanBricks::insertSlow(std::uint64_t bk) {
  if ((used_ + 1) * 2 > table_keys_.size()) grow();
  const std::size_t mask = table_keys_.size() - 1;
  std::size_t s = static_cast<std::size_t>((bk * 0x9E3779B97F4A7C15ull) >> shift_);
  while (table_keys_[s] != kEmpty) s = (s + 1) & mask;
  const auto slot = static_cast<std::uint32_t>(used_++);
  table_keys_[s] = bk;
  table_slots_[s] = slot;
  if (slot == bricks_.size()) {
    bricks_.push_back(std::make_unique<Brick>());
    brick_keys_.push_back(bk);
  }
  brick_keys_[slot] = bk;
  std::memset(bricks_[slot].get(), 0, sizeof(Brick));
  last_key_ = bk;
  last_slot_ = slot;
  return slot;
}

void ScanBricks::grow() {
  const std::size_t cap = table_keys_.size() * 2;
  table_keys_.assign(cap, kEmpty);
  table_slots_.assign(cap, 0u);
  --shift_;
  for (std::size_t i = 0; i < used_; ++i) {
    std::size_t s = static_cast<std::size_t>((brick_keys_[i] * 0x9E3779B97F4A7C15ull) >> shift_);
    while (table_keys_[s] != kEmpty) s = (s + 1) & (cap - 1);
    table_keys_[s] = brick_keys_[i];
    table_slots_[s] = static_cast<std::uint32_t>(i);
  }
}

const ScanBricks::Brick* ScanBricks::find(std::uint64_t bk) const {
  std::size_t s = static_cast<std::size_t>((bk * 0x9E3779B97F4A7C15ull) >> shift_);
  const std::size_t mask = table_keys_.size() - 1;
  while (true) {
    const std::uint64_t v = table_keys_[s];
    if (v == bk) return bricks_[table_slots_[s]].get();
    if (v == kEmpty) return nullptr;
    s = (s + 1) & mask;
  }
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
  const std::uint64_t code = mortonCode(k);
  Brick& b = *bricks_[slotFor(brickCode(code))];
  const std::uint32_t bit = cellBit(code);
  std::uint64_t& w = b.occupied[bit >> 6];
  const std::uint64_t m = 1ull << (bit & 63u);
  if (w & m) return false;
  w |= m;
  return true;
}

void ScanBricks::setFree(const octomap::OcTreeKey& k) { set(mortonCode(k), false); }

std::size_t ScanBricks::finalize() {
  sorted_.clear();
  std::size_t free_cells = 0;
  for (std::size_t i = 0; i < used_; ++i) {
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
        Entry{brick_keys_[i], static_cast<std::uint32_t>(i), any_free != 0, any_occ != 0});
  }
  std::sort(sorted_.begin(), sorted_.end(),
            [](const Entry& a, const Entry& b) { return a.code < b.code; });
  return free_cells;
}

}  // namespace mcq::mapping
