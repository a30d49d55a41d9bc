# Plan while flying (the paper) against the explore-stop-plan baseline, same
# world, plan and seed otherwise: the paper's claim that planning on the move
# explores more in the same time and spends less of it hovering.
#   build/bin/mcq_campaign ground/campaigns/execution.yaml --out runs/execution
campaign: execution
description: plan while flying vs explore-stop-plan
runs:
  - label: plan-while-flying
    scenario: ground/scenarios/default.yaml
  - label: stop-and-plan
    scenario: ground/scenarios/stop-and-plan.yaml
