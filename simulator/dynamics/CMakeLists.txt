# simulator/dynamics: 6-DOF MCQ dynamics (CVODE), rotors, energy. See docs/dynamics.md.
# The vehicle's numbers and their file format alone (no CVODE), for the tools
# that check a vehicle file before a run (the scenario loader).
mcq_library(mcq_vehicle_params
  SOURCES
    vehicle_params.cpp
    params_yaml.cpp
  PUBLIC_LIBS
    Eigen3::Eigen
  PRIVATE_LIBS
    yaml-cpp
)
mcq_library(mcq_dynamics
  SOURCES
    allocation.cpp
    rotor_model.cpp
    vehicle_simulator.cpp
  PUBLIC_LIBS
    mcq_vehicle_params
    Eigen3::Eigen
  PRIVATE_LIBS
    SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
)
