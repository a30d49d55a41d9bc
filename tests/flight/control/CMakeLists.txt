# Tests of flight/control (mcq_control). Ipopt is used here only, as a reference solver.
add_library(mcq_control_ipopt_reference STATIC ipopt_reference.cpp)
target_link_libraries(mcq_control_ipopt_reference PUBLIC mcq_control PkgConfig::IPOPT)
target_include_directories(mcq_control_ipopt_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

mcq_test(test_control_panoc SOURCES test_panoc.cpp LIBS mcq_control LABELS unit control)
mcq_test(test_control_nmpc SOURCES test_nmpc.cpp LIBS mcq_control_ipopt_reference LABELS unit control)
mcq_test(test_control_mixer SOURCES test_mixer.cpp LIBS mcq_control LABELS unit control)
mcq_test(test_control_potential_field SOURCES test_potential_field.cpp LIBS mcq_control LABELS unit control)
mcq_test(test_control_attitude SOURCES test_attitude.cpp LIBS mcq_control LABELS unit control)

# Tests that fly the simulator's dynamics (mcq_dynamics, simulator/dynamics).
if(TARGET mcq_dynamics)
  mcq_test(test_control_identification SOURCES test_identification.cpp
           LIBS mcq_control mcq_dynamics LABELS closed-loop control)
endif()
if(TARGET mcq_dynamics)
  mcq_test(test_control_closed_loop SOURCES test_closed_loop.cpp
           LIBS mcq_control mcq_dynamics LABELS closed-loop control)
endif()
if(TARGET mcq_dynamics)
  mcq_bench(bench_nmpc SOURCES ../../bench/bench_nmpc.cpp
            LIBS mcq_control_ipopt_reference mcq_dynamics)
  target_include_directories(bench_nmpc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
mcq_test(test_control_flight_controller SOURCES test_flight_controller.cpp LIBS mcq_control LABELS unit control)
mcq_test(test_control_inertial_navigator SOURCES test_inertial_navigator.cpp LIBS mcq_control LABELS unit control)
# Dead reckoning against the simulator's model (engine: dynamics, noise models).
if(TARGET mcq_sim_engine)
  mcq_test(test_control_inertial_navigator_sim SOURCES test_inertial_navigator_sim.cpp
           LIBS mcq_control mcq_sim_engine LABELS closed-loop control)
endif()
# The IMU-loss attitude predictor against the simulator's model.
if(TARGET mcq_sim_engine)
  mcq_test(test_control_attitude_predictor_sim SOURCES test_attitude_predictor_sim.cpp
           LIBS mcq_control mcq_sim_engine LABELS closed-loop control)
endif()
# The APF's evaluations on simulated scans (the simulator's world and lidar for the cloud).
if(TARGET mcq_sim_engine)
  mcq_bench(bench_potential_field SOURCES ../../bench/bench_potential_field.cpp LIBS mcq_control mcq_sim_engine)
endif()
