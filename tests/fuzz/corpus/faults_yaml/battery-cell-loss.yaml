# HIL-style case: a battery string fails at 10 s and takes 97 % of the pack
# with it. The energy-aware return must send the vehicle home at once (long
# before the 40 s budget) and it must land at the start with charge left.
name: battery-cell-loss
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: battery_cell_loss, at_s: 10, capacity_fraction: 0.97}
expect:
  outcome: landed
  phases: [explore, homing, landed]
  event_texts: ["energy: "]
  max_mission_time_s: 30
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
  min_final_soc: 0.05
