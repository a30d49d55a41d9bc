# The paper's comparison speed, 1.5 m/s, 15-minute budget, lava tube, seed 1, lockstep.
name: fast
world: simulator/worlds/lava-tube.yaml
plan: ground/plans/fast.yaml
seed: 1
lockstep: true
sim_time_limit_s: 1200
wall_time_limit_s: 3600
