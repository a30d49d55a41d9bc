name: ground-link-conditions
world: simulator/worlds/straight.yaml
plan: plans/default.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
ground_link:
  delay_s: 5
  loss: 0.05
  outages:
    - {at_s: 12, for_s: 12}
expect:
  outcome: landed
  absent_events: [ground_link_lost, telemetry_gap]
