# The soak: ten missions back to back, each with a fault of the test bench
# (tests/scenarios): a flight computer killed and restarted, a ground-link
# outage, sensor, battery and rotor faults; checked run by run for a failed
# verdict, a failed or crashed process and a lost telemetry row
# (docs/campaigns.md "Soak"):
#   ./mcq soak [--out DIR]
#   build/bin/mcq_campaign ground/campaigns/soak.yaml --out DIR --soak
campaign: soak
description: ten fault missions back to back, no row lost, nothing crashed
runs:
  - label: flight-restart
    scenario: tests/scenarios/flight-restart.yaml
  - label: ground-link-outage
    scenario: tests/scenarios/ground-link-outage.yaml
  - label: imu-glitch
    scenario: tests/scenarios/imu-glitch.yaml
  - label: imu-failure
    scenario: tests/scenarios/imu-failure.yaml
  - label: lidar-dropout
    scenario: tests/scenarios/lidar-dropout.yaml
  - label: state-dropout
    scenario: tests/scenarios/state-dropout.yaml
  - label: battery-cell-loss
    scenario: tests/scenarios/battery-cell-loss.yaml
  - label: rotor-degradation
    scenario: tests/scenarios/rotor-degradation.yaml
  - label: lidar-loss-lands
    scenario: tests/scenarios/lidar-loss-lands.yaml
  - label: state-loss-lands
    scenario: tests/scenarios/state-loss-lands.yaml
