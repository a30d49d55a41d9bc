# HIL-style case: the IMU fails for 1 s in mid-flight (its samples still come
# every step, with NaN in them: a failed sensor behind a live driver). The
# flight rejects each sample; without an IMU the control loop cannot run, so
# each such step is answered with the held command, and after 0.3 s without a
# usable sample with the open-loop descent (the last resort). When the IMU is
# back the navigator restarts from the next fix and the mission goes on.
# In lockstep this also shows that rejected IMU samples never stall the run.
name: imu-failure
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: imu_failure, at_s: 20, duration_s: 1}
expect:
  outcome: landed
  phases: [explore, homing, landed]
  events: [fault_start, fault_end, imu_lost, imu_restored]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
