# flight/control: NMPC (PANOC), attitude loop, yaw reference, mixer, potential field,
# inertial navigation (dead reckoning on the IMU when the estimate is lost),
# attitude prediction from the vehicle model when the IMU is lost.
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
    inertial_navigator.cpp
    attitude_predictor.cpp
  PUBLIC_LIBS Eigen3::Eigen)
