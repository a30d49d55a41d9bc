# mcq_sim_faults: scheduled faults for hardware-in-the-loop style campaigns
# (sensor dropouts, a degraded rotor, a lost battery string), applied by the
# simulation engine on simulated time. Pure C++ + yaml-cpp for the schedule file.
mcq_library(mcq_sim_faults SOURCES fault_schedule.cpp fault_yaml.cpp PRIVATE_LIBS yaml-cpp)
