# HIL-style case, real time: the IMU fails for 0.2 s in mid-flight (samples
# still come, with NaN). The flight rejects them; paced, the IMU samples drive
# the control steps, so after imu_predict_after_s (0.02 s) without one each new
# navigation fix drives a step on the attitude predicted from the vehicle model
# (docs/control.md, "Losing the IMU"); imu_lost would come after 0.3 s of the
# simulator's clock: a 0.2 s failure must pass with no imu_lost at all and no
# collision. The lockstep cases are tests/scenarios/imu-glitch, imu-failure
# (1 s) and imu-loss-lands (for good; its real-time twin is
# ground/scenarios/imu-loss-lands-realtime.yaml); this file stays out of
# tests/scenarios because a real-time run depends on the load.
#
# Measured on 2026-12-13: at load ~5, PASS (no imu_lost, no collision, landed
# 0.007 m from the start, longest control gap 0.205 s); at load ~15 the same
# run had 3 collisions with no imu_lost: the flight process was starved
# (control_gap_max_s in flight/summary.txt), not the IMU rule.
# With the attitude predictor (21:21 UTC, load ~10-12): the 39 steps without
# an IMU flown on the prediction, no imu_lost, landed 0.026 m from the start,
# but FAIL on one collision at 6.5 s, long before the fault, after control
# gaps of up to 0.395 s (13 over 50 ms): the starved flight process again.
# Again at 21:52 UTC (load ~7-10): FAIL, the vehicle flipped at 42 s (2
# collisions) with 127 control gaps over 50 ms (longest 0.495 s), and imu_lost
# at 85.7 s from the old watchdog (no sample nor fix for 0.33 s). 188 steps
# were flown on the prediction: the 39 of the fault and 149 where, under the
# load, the IMU samples came 0.02 s or more behind the fixes. Whether those
# had a part in the flip was not established (no per-step record of them).
# Since then late samples keep the held command (prediction only while the
# IMU's samples are rejected): at 21:59 UTC (load ~9-10) 32 predicted steps,
# the fault's only; FAIL on 2 collisions at 11-12 s, before the fault (100
# gaps over 50 ms, longest 0.3 s).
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
