# flight/mission: the mission plan model, its validation, the operator
# commands and the mission supervisor (state machine). Eigen only: it is the
# "flight dictionary" shared by the flight stack and the ground station.
mcq_library(mcq_mission
  SOURCES
    plan.cpp
    validate.cpp
    command.cpp
    energy.cpp
    supervisor.cpp
  PUBLIC_LIBS Eigen3::Eigen)
