# D*+ with the paper's risk term C_u/(d+1) within r (the default) against
# the same planner without it, on the 15 minute lava tube mission with two
# seeds: does the term change the flown paths beside the 1.3 m clearance?
# (docs/planner.md, "Differences from the paper"). Flight tunings: flight/config/.
#   build/bin/mcq_campaign ground/campaigns/risk-ablation.yaml --out runs/risk-ablation
campaign: risk-ablation
description: D*+ with and without the risk term
runs:
  - label: risk-seed-1
    scenario: ground/scenarios/default.yaml
    seed: 1
  - label: no-risk-seed-1
    scenario: ground/scenarios/default.yaml
    seed: 1
    flight_config: flight/config/no-risk-layer.yaml
  - label: risk-seed-2
    scenario: ground/scenarios/default.yaml
    seed: 2
  - label: no-risk-seed-2
    scenario: ground/scenarios/default.yaml
    seed: 2
    flight_config: flight/config/no-risk-layer.yaml
