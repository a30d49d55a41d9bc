# The explore-stop-plan baseline in the default lava tube (ground/plans/stop-and-plan.yaml), seed 1, lockstep.
name: stop-and-plan
world: simulator/worlds/lava-tube.yaml
plan: ground/plans/stop-and-plan.yaml
seed: 1
lockstep: true
sim_time_limit_s: 1200
wall_time_limit_s: 3600
