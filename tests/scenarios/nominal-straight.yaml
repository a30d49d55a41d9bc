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
  # One re-position when the tube's end is reached; before the dead-end
  # confirmation (flight/autonomy/exploration_pipeline.cpp) this run counted
  # 20 as the phase flipped explore <-> reposition every few tenths of a second.
  max_repositions: 3
  max_final_distance_from_base_m: 1.5
  absent_events: [sample_rejected, fault_start]
  event_texts: ["time budget of 40 s reached"]
