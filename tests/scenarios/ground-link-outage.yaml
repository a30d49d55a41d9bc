# HIL-style case: the ground link is cut for 12 s of the short straight
# mission. The flight reports the loss 5 s after the last status the ground
# echoed and explores on (the default tuning), reports the link's return, and
# the recorder fills the gap from the flight's store: telemetry.csv and
# events.csv hold everything the flight sent (run_scenario_case checks them
# against flight/status_log.csv and flight/events.csv).
name: ground-link-outage
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
ground_link:
  outages:
    - {at_s: 12, for_s: 12}
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  max_collisions: 0
  events: [ground_link_lost, ground_link_restored]
  absent_events: [telemetry_gap, event_gap, ground_link_home]
