# HIL-style case, real time: the state estimate stops for 1 s in mid-flight.
# The flight never flies on old data: 0.3 s without an estimate it commands an
# open-loop descent (all rotors a little below hover), and closed-loop control
# resumes when the estimate returns. Real time only: in lockstep the flight
# cannot answer a step without its state.
#
# KNOWN FAILURE (not in tests/scenarios for that reason): measured on
# 2026-12-13, the verdict is FAIL on max_collisions. VehicleState carries the
# attitude and body rates too, so losing it leaves no attitude loop: in the
# open-loop second the vehicle drifts to 1.5 m/s sideways and 1.1 m/s down,
# and after the estimate returns it still hits the floor at 4 m/s. A
# position-only loss (attitude from an IMU kept) and a controller restart
# after a gap are the work left (issue 3).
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
  events: [fault_start, fault_end, estimate_lost, estimate_restored]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
