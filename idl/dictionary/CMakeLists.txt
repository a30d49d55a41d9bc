# mcq_dictionary: what the three processes must agree on beside the messages,
# the way a flight dictionary is shared by the flight software and the ground
# (F Prime): the mission plan model and its validation, the operator commands
# and mission phases (mission/), and the test bench's fault schema with its
# schedule (faults/), and the vehicle's numbers with their file format
# (dynamics/vehicle_params.hpp: the simulator flies them, the ground checks a
# scenario's vehicle file with the same parser). Eigen and yaml-cpp only; it
# uses nothing above idl/. Headers are included as "mission/plan.hpp",
# "faults/fault_yaml.hpp", "dynamics/vehicle_params.hpp".
add_library(mcq_dictionary STATIC
  mission/plan.cpp
  mission/validate.cpp
  mission/command.cpp
  mission/command_gate.cpp
  faults/fault_schedule.cpp
  faults/fault_yaml.cpp
  dynamics/vehicle_params.cpp
  dynamics/params_yaml.cpp)
target_include_directories(mcq_dictionary PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcq_dictionary PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_options(mcq_dictionary PRIVATE ${MCQ_WARNINGS})
