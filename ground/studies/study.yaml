# The paper's comparison as a campaign matrix (./mcq study; docs/study.md):
# 3 strategies x 5 worlds x 4 seeds x the paper's 10 and 15 minute budgets =
# 120 missions. Ours is the paper's incremental frontier exploration; the
# baselines differ only in where they choose to go.
study: paper-study
description: >-
  Incremental frontier exploration (ours, the paper's) against nearest-frontier
  and graph-based exploration on the same map, planner, controller, vehicle and
  simulator, in five lava-tube worlds, over four seeds, at 10 and 15 minutes.
base_scenario: ground/scenarios/default.yaml   # plan (0.8 m/s), lockstep; budget set per run
ours: incremental_frontier
strategies: [incremental_frontier, nearest_frontier, graph_based]
worlds:
  - {label: lava-tube, world: simulator/worlds/lava-tube.yaml}
  - {label: two-branch, world: simulator/worlds/two-branch.yaml}
  - {label: long-tube, world: simulator/worlds/long-tube.yaml}
  - {label: loop, world: simulator/worlds/loop.yaml}
  - {label: descent, world: simulator/worlds/descent.yaml}
seeds: [1, 2, 3, 4]
budgets_s: [600, 900]
map_snapshot_every_s: 30      # coverage over time every 30 s of mission time
truth_resolution_m: 0.2       # the flight map's resolution
return_allowance_s: 300       # simulated time after the budget for homing and landing
wall_time_limit_s: 3600       # per run
