# The soak's smoke in ctest (integration.soak_smoke): two of the soak's
# missions back to back, checked as the soak checks them.
campaign: soak-smoke
runs:
  - label: nominal-straight
    scenario: tests/scenarios/nominal-straight.yaml
  - label: ground-link-outage
    scenario: tests/scenarios/ground-link-outage.yaml
