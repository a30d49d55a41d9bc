# Default demo: the lava tube, the 15-minute plan, seed 1, lockstep.
# Relative paths: from this file's folder first, then from the repository root.
name: default
world: simulator/worlds/lava-tube.yaml
plan: ground/plans/default.yaml
seed: 1
lockstep: true
sim_time_limit_s: 1200      # 900 s budget + return and landing
wall_time_limit_s: 3600
