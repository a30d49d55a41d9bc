mcq_test(test_autonomy_trajectory SOURCES test_trajectory.cpp LIBS mcq_autonomy LABELS unit)
mcq_test(test_autonomy_execution_gate SOURCES test_execution_gate.cpp LIBS mcq_autonomy LABELS unit)
