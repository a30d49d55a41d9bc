#include "map_core/key_set.hpp"

namespace mcq::map_core {

KeySet::KeySet(std::size_t initial_capacity) : table_(initial_capacity) {
  keys_.reserve(table_.capacity() / 2);
}

void KeySet::clear() {
  table_.clearKeys(keys_.begin(), keys_.end());
  keys_.clear();
}

}  // namespace mcq::map_core
