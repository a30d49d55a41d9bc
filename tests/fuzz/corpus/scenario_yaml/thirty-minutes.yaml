# The paper's full mission: 30 minutes in the lava tube at 0.8 m/s with the
# 120 Wh vehicle, seed 1, lockstep, map snapshots every 60 s for coverage over
# time (mcq_ground coverage RUN --truth TRUTH.bt).
name: thirty-minutes
world: simulator/worlds/lava-tube.yaml
plan: ground/plans/thirty-minutes.yaml
vehicle: simulator/dynamics/params/mcq-120wh.yaml
map_snapshot_every_s: 60
seed: 1
lockstep: true
sim_time_limit_s: 2400      # 1800 s budget + return and landing
wall_time_limit_s: 5400
expect:
  outcome: landed
  max_collisions: 0
