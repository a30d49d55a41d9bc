# HIL-style case, real time: the IMU fails for 0.2 s in mid-flight (samples
# still come, with NaN). The flight rejects them; paced, the IMU samples drive
# the control steps, so after imu_predict_after_s (0.02 s) without one each new
# navigation fix drives a step on the attitude predicted from the vehicle model
# (docs/control.md, "Losing the IMU"); imu_lost would come after 0.3 s of the
# simulator's clock: a 0.2 s failure must pass with no imu_lost at all and no
# collision. The lockstep cases are tests/scenarios/imu-glitch, imu-failure
# (1 s) and imu-loss-lands (for good; its real-time twin is
# ground/scenarios/imu-loss-lands-realtime.yaml); this file stays out of
# tests/scenarios because a real-time run depends on the flight process
# getting its CPU on time.
#
# Measured: PASS (no imu_lost, no collision, landed
# 0.007 m from the start, longest control gap 0.205 s). The case passes only
# on an unloaded machine: when the cores are busy the flight process is
# starved (control gaps of 0.3-0.5 s, control_gap_max_s in
# flight/summary.txt) and the run can collide before the fault, which is not
# the IMU rule. IMU samples that arrive late keep the held command; the
# attitude prediction is used only while the IMU's samples are rejected.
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
