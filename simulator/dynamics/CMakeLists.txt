# simulator/dynamics: 6-DOF MCQ dynamics (CVODE), rotors, energy. See docs/dynamics.md.
mcq_library(mcq_dynamics
  SOURCES
    vehicle_params.cpp
    params_yaml.cpp
    allocation.cpp
    rotor_model.cpp
    vehicle_simulator.cpp
  PUBLIC_LIBS
    Eigen3::Eigen
  PRIVATE_LIBS
    yaml-cpp
    SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
)
