# mcq_sensors: Embree lidar and the noisy state estimate.
mcq_library(mcq_sensors
  SOURCES
    lidar.cpp
    state_estimator.cpp
  PUBLIC_LIBS mcq_world Eigen3::Eigen
  PRIVATE_LIBS embree)
