# The paper's repeatability figure (four runs with the same configuration):
# the 15 minute mission with four seeds (sensor noise, estimator noise).
#   build/bin/mcq_campaign ground/campaigns/seeds.yaml --out runs/seeds
campaign: seeds
runs:
  - label: seed-1
    scenario: ground/scenarios/default.yaml
    seed: 1
  - label: seed-2
    scenario: ground/scenarios/default.yaml
    seed: 2
  - label: seed-3
    scenario: ground/scenarios/default.yaml
    seed: 3
  - label: seed-4
    scenario: ground/scenarios/default.yaml
    seed: 4
