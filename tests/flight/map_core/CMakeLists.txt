mcq_test(test_map_core SOURCES test_keys.cpp test_hash_map.cpp test_block_index.cpp LIBS mcq_map_core
  LABELS unit)
