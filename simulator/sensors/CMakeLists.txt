# mcq_sensors: Embree lidar, the noisy state estimate and the accelerometer.
mcq_library(mcq_sensors
  SOURCES
    imu.cpp
    lidar.cpp
    state_estimator.cpp
  PUBLIC_LIBS mcq_world Eigen3::Eigen
  PRIVATE_LIBS embree)
