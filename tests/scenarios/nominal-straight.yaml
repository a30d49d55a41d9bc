# HIL-style case: nominal short mission, the reference the fault cases differ from.
name: nominal-straight
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  min_explored_m3: 200
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
  absent_events: [sample_rejected, fault_start]
  event_texts: ["time budget of 40 s reached"]
