mcq_test(test_autonomy_trajectory SOURCES test_trajectory.cpp LIBS mcq_autonomy LABELS unit)
