# HIL-style case: the IMU fails for 1 s in mid-flight (its samples still come
# every step, with NaN in them: a failed sensor behind a live driver), with
# the vehicle cruising at ~0.85 m/s and rolling at ~1 rad/s. The flight
# rejects each sample and flies each such step on the attitude and rate
# predicted from the vehicle model and the rotor commands
# (control::AttitudePredictor, tilt corrected by the navigation fixes'
# velocity); imu_lost after 0.3 s, the failsafe hold after 0.5 s. When the IMU
# is back the navigator restarts from the next fix, the failsafe clears and the
# mission goes on. In lockstep this also shows that rejected IMU samples never
# stall the run.
#
# Before the predictor the last resort was an open-loop descent, which from
# this motion touched the floor twice (2.9 m/s, then 0.5 m/s): this case bound
# no collisions then; it does now (docs/control.md, "Losing the IMU").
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
  event_texts: ["flying on the attitude predicted"]
  absent_events: [collision]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
