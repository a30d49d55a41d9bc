# The ground link at 5 s one-way delay and 5 % loss each way (docs/ground-link.md):
# the ground's processes in a network namespace of their own behind a veth
# pair that delays and drops. The plan is uploaded and accepted, the start
# acknowledged, the mission lands, the map comes down, and the record is
# complete after store and forward (test_ground_link_delay.sh checks the rest).
name: ground-link-delay
world: simulator/worlds/straight.yaml
plan: ground-link-delay-plan.yaml
flight_config: ground-link-delay-tuning.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 400
ground_link:
  delay_s: 5
  loss: 0.05
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  max_collisions: 0
  absent_events: [telemetry_gap, event_gap, ground_link_lost, ground_link_home]
