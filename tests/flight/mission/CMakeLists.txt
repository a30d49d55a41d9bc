mcq_test(test_mission_energy SOURCES test_energy.cpp LIBS mcq_mission LABELS unit)
mcq_test(test_mission_supervisor SOURCES test_supervisor.cpp LIBS mcq_mission LABELS unit)

mcq_test(test_mission_trajectory SOURCES test_trajectory_plan.cpp LIBS mcq_mission LABELS unit)
mcq_test(test_mission_ground_link SOURCES test_ground_link.cpp LIBS mcq_mission LABELS unit)
