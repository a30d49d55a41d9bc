# HIL-style case: the navigation estimate is lost for 15 s from 20 s, in
# lockstep. The vehicle holds on dead reckoning, and after 5 s in failsafe
# (failsafe_estimate_land_after_s: the hold drifts) lands where it is, on the
# IMU attitude and the dead-reckoned velocity. It is down before the estimate
# returns at 35 s and the mission ends there, so estimate_restored is not in
# the record (the 2 s case, state-dropout, checks it).
name: state-loss-lands
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: state_dropout, at_s: 20, duration_s: 15}
expect:
  outcome: landed
  phases: [explore, failsafe, landing, landed]
  events: [fault_start, estimate_lost]
  event_texts: ["state estimate lost for", "landing in place"]
  absent_events: [collision]
  max_collisions: 0
  max_mission_time_s: 35
