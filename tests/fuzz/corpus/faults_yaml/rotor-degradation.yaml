# HIL-style case: one motor (rotor 3, an upper rotor) reaches only 85 % of its
# commanded speed from 12 s on (72 % of its thrust). The attitude loop and the
# NMPC must absorb the torque and thrust imbalance and finish the mission.
name: rotor-degradation
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: rotor_degradation, at_s: 12, rotor: 3, speed_factor: 0.85}
expect:
  outcome: landed
  phases: [explore, homing, landed]
  events: [fault_start]
  max_collisions: 0
  min_explored_m3: 150
  max_final_distance_from_base_m: 1.5
