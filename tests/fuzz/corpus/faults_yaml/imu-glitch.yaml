# HIL-style case: a 0.2 s IMU glitch in mid-flight (NaN samples), shorter
# than the 0.3 s after which the IMU is declared lost (imu_lost). Each bad
# sample is rejected and its lockstep step flown on the attitude predicted
# from the vehicle model (control::AttitudePredictor); the attitude loop is
# back on the IMU at the next good sample and the mission goes on untouched.
name: imu-glitch
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: imu_failure, at_s: 20, duration_s: 0.2}
expect:
  outcome: landed
  phases: [explore, homing, landed]
  events: [fault_start, fault_end]
  absent_events: [imu_lost]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
