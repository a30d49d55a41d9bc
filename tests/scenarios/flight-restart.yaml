# HIL-style case: the flight computer restarts mid-exploration, in lockstep.
# The test bench kills mcq_flight (SIGKILL) at 15 s of mission time and
# mcq_scenario starts it again with --recover after 3 s of wall time. The
# simulator waits at the pending step and offers it again when the new
# flight's readers match; the restarted flight goes on from its last
# checkpoint (plan, phase, home, mission clock, energy estimate, map), holds
# where the vehicle is until its next plan, and the mission ends as the
# nominal one does: home, landed, no contact. Its statuses and events are
# numbered on (run_scenario_case checks status_log.csv and event_log.csv,
# and that telemetry.csv and events.csv hold everything the flight sent).
name: flight-restart
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
flight_restart: {at_s: 15, down_s: 3}
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  min_explored_m3: 200
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
  events: [flight_recovered]
  absent_events: [telemetry_gap, event_gap, checkpoint_failed, collision]
  event_texts: ["phase explore", "time budget of 40 s reached"]
