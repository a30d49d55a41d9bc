# HIL-style case, real time: the IMU fails for good at 20 s (NaN samples from
# then on), as tests/scenarios/imu-loss-lands.yaml does in lockstep. Paced, the
# IMU samples drive the control steps; without usable ones each new navigation
# fix drives a step on the attitude predicted from the vehicle model
# (control::AttitudePredictor, docs/control.md "Losing the IMU"): failsafe
# hold, landing in place, landed on the fixes' vertical speed, no collision.
# Kept out of tests/scenarios because a real-time run depends on the flight
# process getting its CPU on time.
# Measured: PASS; imu_lost at 20.295 s, failsafe at
# 20.515 s, landing in place at 25.52 s, landed at 31.485 s, no collision,
# 2,047 steps flown on the prediction, longest control gap 0.095 s. The case
# passes only on an unloaded machine: with the cores busy, control gaps of up
# to 0.6 s cause collisions before the fault.
#   build/bin/mcq_scenario ground/scenarios/imu-loss-lands-realtime.yaml
name: imu-loss-lands-realtime
world: simulator/worlds/straight.yaml
plan: tests/scenarios/plans/short-straight.yaml
seed: 3
lockstep: false
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: imu_failure, at_s: 20}
expect:
  outcome: landed
  phases: [explore, failsafe, landing, landed]
  events: [fault_start, imu_lost, mission_end]
  event_texts: ["flying on the attitude predicted", "state estimate lost", "landing in place"]
  absent_events: [collision, imu_restored]
  max_collisions: 0
  max_mission_time_s: 40
