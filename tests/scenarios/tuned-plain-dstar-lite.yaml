# HIL-style case: the nominal short mission flown with a flight tuning file
# (flight_config:, flight/config/plain-dstar-lite.yaml: D*+ as plain D* Lite).
# The runner checks the file with mcq_flight's own parser before anything
# starts; run_scenario_case then checks that the flight recorded flying
# exactly that tuning (flight/tuning.yaml against inputs/flight-tuning-effective.yaml).
name: tuned-plain-dstar-lite
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
flight_config: flight/config/plain-dstar-lite.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  min_explored_m3: 200
  max_collisions: 0
  max_repositions: 3
  max_final_distance_from_base_m: 1.5
  absent_events: [sample_rejected, fault_start]
