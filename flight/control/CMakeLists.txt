# flight/control: NMPC (PANOC), attitude loop, yaw reference, mixer, potential field.
mcq_library(mcq_control
  SOURCES
    vehicle_config.cpp
    panoc.cpp
    nmpc_model.cpp
    nmpc_problem.cpp
    nmpc.cpp
    yaw_reference.cpp
    attitude_controller.cpp
    mixer.cpp
    potential_field.cpp
    flight_controller.cpp
  PUBLIC_LIBS Eigen3::Eigen)
