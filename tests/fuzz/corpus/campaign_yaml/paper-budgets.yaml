# The paper's simulation study (Sec. "Lava Tube Simulated Exploration Mission"):
# 10 and 15 minute missions in the lava tube at 0.8 m/s, and the 15 minute
# mission at the comparison speed of 1.5 m/s, compared on explored volume,
# distance from base and forward-velocity / acceleration samples.
#   build/bin/mcq_campaign ground/campaigns/paper-budgets.yaml --out runs/paper-budgets
# (a few minutes of wall time per run). To set another
# planner against these runs, add its exported run under `baselines:`
# (the CSV columns are in docs/comparison.md), e.g.
#   baselines:
#     - label: gbplanner-15min
#       run: /data/gbplanner/run3.csv
campaign: paper-budgets
runs:
  - label: mcq-10min
    scenario: ground/scenarios/ten-minutes.yaml
  - label: mcq-15min
    scenario: ground/scenarios/default.yaml
  - label: mcq-15min-1.5mps
    scenario: ground/scenarios/fast.yaml
