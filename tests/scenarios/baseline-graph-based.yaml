# The graph-based baseline (after GBPlanner, Dang et al. 2020;
# docs/baselines.md) flies the short straight-tube mission to landing
# without contact: local random geometric graphs, volumetric gain, D*+ to
# the end of each best path.
name: baseline-graph-based
world: simulator/worlds/straight.yaml
plan: plans/short-straight-graph.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 900
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  min_explored_m3: 1000
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
  absent_events: [sample_rejected, fault_start]
  event_texts: ["time budget of 40 s reached"]
