# HIL-style case: the navigation estimate (VehicleState: position, velocity)
# is withheld for 2 s in mid-flight, in lockstep (the clock says the state is
# missing, so the flight answers those steps on the IMU sample alone). The
# attitude loop keeps running on the IMU, position and velocity are
# dead-reckoned; the supervisor holds position once the fix is 0.5 s old,
# resumes exploring when it returns, and the mission finishes normally.
name: state-dropout
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: state_dropout, at_s: 20, duration_s: 2}
expect:
  outcome: landed
  phases: [explore, failsafe, homing, landed]
  events: [fault_start, fault_end, estimate_lost, estimate_restored]
  event_texts: ["failsafe: state estimate lost, holding position", "failsafe cleared"]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
