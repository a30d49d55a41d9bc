# ./mcq study --quick: a subset of the paper study (ground/studies/study.yaml)
# that finishes within about 20 minutes on a 2-core machine: two worlds, one
# seed, the 10 minute budget, every strategy this build flies.
study: paper-study-quick
description: Two worlds, seed 1, 10 minutes; the full study is ./mcq study.
base_scenario: ground/scenarios/default.yaml
ours: incremental_frontier
strategies: [incremental_frontier, nearest_frontier, graph_based]
worlds:
  - {label: two-branch, world: simulator/worlds/two-branch.yaml}
  - {label: lava-tube, world: simulator/worlds/lava-tube.yaml}
seeds: [1]
budgets_s: [600]
map_snapshot_every_s: 60
truth_resolution_m: 0.2
return_allowance_s: 300
wall_time_limit_s: 1800
