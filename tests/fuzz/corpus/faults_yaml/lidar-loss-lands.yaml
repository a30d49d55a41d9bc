# HIL-style case: the lidar dies for good at 20 s. The vehicle holds, and after
# 10 s without scans lands where it is (it never flies on old data).
name: lidar-loss-lands
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: lidar_dropout, at_s: 20}
expect:
  outcome: landed
  phases: [explore, failsafe, landing, landed]
  event_texts: ["landing in place"]
  absent_events: [collision]
  max_mission_time_s: 45
