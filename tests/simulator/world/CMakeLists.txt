mcq_test(test_world_spec SOURCES test_world_spec.cpp LIBS mcq_world LABELS unit world)
mcq_test(test_world_geometry SOURCES test_world_geometry.cpp LIBS mcq_world LABELS unit world)
mcq_test(test_world_truth SOURCES test_world_truth.cpp LIBS mcq_world mcq::octomap LABELS unit world)
mcq_test(test_world_leaks SOURCES test_world_leaks.cpp LIBS mcq_world LABELS unit world)
