# The three strategies of docs/baselines.md on the default lava-tube mission
# (15 minutes), four seeds each: twelve runs, and each strategy's mean and
# spread over its seeds on the comparison page and in campaign.json
# (docs/campaigns.md). On one machine: --jobs 2; on a cluster: --slurm.
campaign: strategies-seeds
description: three strategies x four seeds (default mission)
matrix:
  scenario: ground/scenarios/default.yaml
  strategies: [incremental_frontier, nearest_frontier, graph_based]
  seeds: [1, 2, 3, 4]
