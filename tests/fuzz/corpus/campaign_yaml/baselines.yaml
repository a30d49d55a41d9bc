# The paper's method against the two baselines of docs/baselines.md on the
# default lava-tube mission (15 minutes, seed 1): same map, D*+, APF, NMPC,
# vehicle and simulator; only the choice of where to go differs.
campaign: baselines
description: incremental frontiers vs nearest frontier vs graph-based (default mission)
runs:
  - label: incremental-frontier
    scenario: ground/scenarios/default.yaml
  - label: nearest-frontier
    scenario: ground/scenarios/default.yaml
    strategy: nearest_frontier
  - label: graph-based
    scenario: ground/scenarios/default.yaml
    strategy: graph_based
