# The nearest-frontier baseline (Yamauchi 1997; docs/baselines.md) flies the
# short straight-tube mission to landing without contact. In 40 s it maps
# less than the paper's method (nominal-straight: 1433 m^3): the nearest
# frontiers are those of the lidar's vertical blind zone around the start.
name: baseline-nearest-frontier
world: simulator/worlds/straight.yaml
plan: plans/short-straight-nearest.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
expect:
  outcome: landed
  phases: [takeoff, reposition, homing, landing, landed]
  min_explored_m3: 1000
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
  absent_events: [sample_rejected, fault_start]
  event_texts: ["time budget of 40 s reached"]
