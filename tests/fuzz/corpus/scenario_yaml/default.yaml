# Default demo: the lava tube, the 15-minute plan, seed 1, lockstep.
# Relative paths: from this file's folder first, then from the repository root.
name: default
world: simulator/worlds/lava-tube.yaml
plan: ground/plans/default.yaml
seed: 1
lockstep: true
sim_time_limit_s: 1200      # 900 s budget + return and landing
wall_time_limit_s: 3600
# What the demo must show (measured on this code: docs/performance.md, README):
# the energy-aware return brings it home with the 20 % reserve, it lands over
# the take-off point and touches nothing.
expect:
  outcome: landed
  phases: [explore, homing, landed]
  max_collisions: 0
  min_explored_m3: 30000
  min_final_soc: 0.2
  max_final_distance_from_base_m: 0.5
