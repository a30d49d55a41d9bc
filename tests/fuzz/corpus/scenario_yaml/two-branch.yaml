# Two branches: a dead end forces a global re-position (paper: global re-positioning at a dead end).
name: two-branch
world: simulator/worlds/two-branch.yaml
plan: ground/plans/default.yaml
seed: 1
lockstep: true
sim_time_limit_s: 1200
wall_time_limit_s: 3600
