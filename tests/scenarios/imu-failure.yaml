# HIL-style case: the IMU fails for 1 s in mid-flight (its samples still come
# every step, with NaN in them: a failed sensor behind a live driver). The
# flight rejects each sample; without an IMU the control loop cannot run, so
# each such step is answered with the held command, and after 0.3 s without a
# usable sample with the open-loop descent (the last resort). When the IMU is
# back the navigator restarts from the next fix and the mission goes on.
# In lockstep this also shows that rejected IMU samples never stall the run.
#
# No collision bound: the last resort is open loop (equal rotor speeds, no
# attitude feedback), so what it does depends on the motion at the failure.
# Measured: on the code where the case was written the vehicle was slow and
# level at 20 s and nothing was touched; since the direction-of-travel change
# of issue 4 it is cruising and rolling at ~1 rad/s there and touches the
# floor twice (2.9 m/s, then 0.5 m/s) before the attitude loop is back, then
# lands at home. A glitch shorter than 0.3 s never reaches the last resort:
# tests/scenarios/imu-glitch.yaml, which allows no collision.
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
  max_final_distance_from_base_m: 1.5
