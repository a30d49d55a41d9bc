# flight/mission: the mission supervisor (state machine) and the energy-to-home
# model, on the mission dictionary (idl/dictionary: plan, validation,
# commands, phases).
mcq_library(mcq_mission
  SOURCES
    energy.cpp
    supervisor.cpp
    ground_link.cpp
  PUBLIC_LIBS mcq_dictionary Eigen3::Eigen)
