# HIL-style case, real time: the navigation estimate (VehicleState) stops for
# 1 s in mid-flight; the IMU samples go on. The flight keeps its attitude loop
# on the IMU and dead-reckons position and velocity (estimate_lost 0.05 s after
# the last fix), holds position from 0.5 s (failsafe), and resumes exploring
# when the estimate returns (estimate_restored, the dead-reckoning error faded
# out over 1 s). The same fault in lockstep is tests/scenarios/state-dropout
# (2 s) and state-loss-lands (15 s); this file stays out of tests/scenarios
# because the outcome of a real-time run depends on the flight process getting
# its CPU on time.
#
# Measured: PASS, landed 0.71 m from the start, no collision; dead-reckoning
# error at the return 0.05 m.
#   build/bin/mcq_scenario ground/scenarios/state-dropout-realtime.yaml
name: state-dropout-realtime
world: simulator/worlds/straight.yaml
plan: tests/scenarios/plans/short-straight.yaml
seed: 3
lockstep: false
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: state_dropout, at_s: 20, duration_s: 1}
expect:
  outcome: landed
  phases: [explore, failsafe, homing, landed]
  events: [fault_start, fault_end, estimate_lost, estimate_restored]
  event_texts: ["failsafe: state estimate lost, holding position", "failsafe cleared"]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
