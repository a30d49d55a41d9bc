# The simulation step (physics, sensors, battery, contact): pure C++,
# wired to DDS by simulator/app.
mcq_library(mcq_sim_engine SOURCES simulation.cpp
  PUBLIC_LIBS mcq_dynamics mcq_world mcq_sensors mcq_dictionary Eigen3::Eigen)
