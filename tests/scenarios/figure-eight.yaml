# HIL-style case: a control test manoeuvre written in the YAML plan format
# (ground/plans/control-test.yaml: hover, 4 m step, figure-eight, quarter turn
# of heading), flown in the straight tube, then home and land.
name: figure-eight
world: simulator/worlds/straight.yaml
plan: ground/plans/control-test.yaml
seed: 3
lockstep: true
sim_time_limit_s: 150       # 65 s of manoeuvre after take-off, then homing and landing
wall_time_limit_s: 600
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  max_collisions: 0
  max_final_distance_from_base_m: 1.5
  absent_events: [sample_rejected, fault_start]
  event_texts: ["trajectory flown: homing"]
