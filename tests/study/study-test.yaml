# The test-sized study (ctest label study): the straight test tube, two
# strategies, one seed, a 40 s budget. Checks that the results folder is
# complete and its numbers consistent, not what they are.
study: study-test
description: Test-sized study in the straight tube.
base_scenario: ../scenarios/nominal-straight.yaml
ours: incremental_frontier
strategies: [incremental_frontier, nearest_frontier]
worlds:
  - {label: straight, world: simulator/worlds/straight.yaml}
seeds: [3]
budgets_s: [40]
map_snapshot_every_s: 10
truth_resolution_m: 0.2
return_allowance_s: 80
wall_time_limit_s: 600
