# HIL-style case: the lidar connector is pulled for 2 s in mid-flight. The
# supervisor must hold position (failsafe) once the scans are 0.5 s late, resume
# exploring when they return, and finish the mission normally.
name: lidar-dropout
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: lidar_dropout, at_s: 20, duration_s: 2}
expect:
  outcome: landed
  phases: [explore, failsafe, homing, landed]
  events: [fault_start, fault_end]
  event_texts: ["failsafe: lidar scans lost, holding position", "failsafe cleared"]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
