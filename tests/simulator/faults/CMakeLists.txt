mcq_test(test_sim_faults SOURCES test_fault_yaml.cpp test_fault_schedule.cpp LIBS mcq_sim_faults LABELS unit simulator)
