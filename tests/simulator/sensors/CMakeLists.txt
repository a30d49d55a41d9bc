mcq_test(test_sensors_lidar SOURCES test_sensors_lidar.cpp LIBS mcq_sensors mcq_world LABELS unit sensors)
mcq_test(test_sensors_imu SOURCES test_sensors_imu.cpp LIBS mcq_sensors LABELS unit sensors)
mcq_test(test_sensors_estimator SOURCES test_sensors_estimator.cpp LIBS mcq_sensors LABELS unit sensors)
mcq_bench(bench_lidar SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../../bench/bench_lidar.cpp LIBS mcq_sensors mcq_world)
