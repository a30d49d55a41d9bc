mcq_test(test_gbplanner SOURCES test_gbplanner.cpp LIBS mcq_gbplanner LABELS unit)
