# simulator/dynamics: 6-DOF MCQ dynamics (CVODE), rotors, energy. See docs/dynamics.md.
# The vehicle's numbers and their file format are in the mission dictionary
# (idl/dictionary/dynamics), which the scenario loader shares.
mcq_library(mcq_dynamics
  SOURCES
    allocation.cpp
    rotor_model.cpp
    vehicle_simulator.cpp
  PUBLIC_LIBS
    mcq_dictionary
    Eigen3::Eigen
  PRIVATE_LIBS
    SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
)
