# D*+ with the forward search from the vehicle (this project's default,
# docs/planner.md) against the plain D* Lite repair of the paper, on the
# 15 minute lava tube mission with two seeds: does the repair's tie-breaking
# change how the mission goes? Flight tunings: flight/config/.
#   build/bin/mcq_campaign ground/campaigns/planner-ablation.yaml --out runs/planner-ablation
campaign: planner-ablation
description: D*+ forward search vs plain D* Lite repair
runs:
  - label: forward-seed-1
    scenario: ground/scenarios/default.yaml
    seed: 1
  - label: plain-seed-1
    scenario: ground/scenarios/default.yaml
    seed: 1
    flight_config: flight/config/plain-dstar-lite.yaml
  - label: forward-seed-2
    scenario: ground/scenarios/default.yaml
    seed: 2
  - label: plain-seed-2
    scenario: ground/scenarios/default.yaml
    seed: 2
    flight_config: flight/config/plain-dstar-lite.yaml
