# HIL-style case, real time: the IMU fails for 0.2 s in mid-flight (samples
# still come, with NaN). The flight rejects them; the simulator holds the last
# command; the outage is measured on the simulator's clock, so the last-resort
# open-loop descent would start after 0.3 s: a 0.2 s failure must pass with
# no imu_lost at all and no collision. The lockstep case with a 1 s failure
# (which does reach the last resort) is tests/scenarios/imu-failure; this file
# stays out of tests/scenarios because a real-time run depends on the load.
#
# Measured on 2026-12-13: at load ~5, PASS (no imu_lost, no collision, landed
# 0.007 m from the start, longest control gap 0.205 s); at load ~15 the same
# run had 3 collisions with no imu_lost: the flight process was starved
# (control_gap_max_s in flight/summary.txt), not the IMU rule.
#   build/bin/mcq_scenario ground/scenarios/imu-failure-realtime.yaml
name: imu-failure-realtime
world: simulator/worlds/straight.yaml
plan: tests/scenarios/plans/short-straight.yaml
seed: 3
lockstep: false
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
