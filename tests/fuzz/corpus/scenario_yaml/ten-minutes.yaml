# The paper's 10-minute mission in the lava tube at 0.8 m/s, seed 1, lockstep.
# Relative paths: from this file's folder first, then from the repository root.
name: ten-minutes
world: simulator/worlds/lava-tube.yaml
plan: ground/plans/ten-minutes.yaml
seed: 1
lockstep: true
sim_time_limit_s: 900       # 600 s budget + return and landing
wall_time_limit_s: 3600
