mcq_test(test_foxglove SOURCES test_protocol.cpp test_scene.cpp test_view_channels.cpp LIBS mcq_foxglove LABELS unit)
