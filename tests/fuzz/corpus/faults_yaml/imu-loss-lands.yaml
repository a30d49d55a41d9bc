# HIL-style case: the IMU fails for good at 20 s in mid-flight (NaN samples
# from then on), with the vehicle cruising at ~0.85 m/s and rolling at ~1 rad/s.
# Every step from the failure is flown on the attitude and rate predicted from
# the vehicle model and the rotor commands (control::AttitudePredictor), tilt
# corrected by the navigation fixes' velocity, which keep coming. The supervisor
# sees a state estimate that is not whole: failsafe hold after 0.5 s, then
# (failsafe_estimate_land_after_s, 5 s) landing in place; the landed check is
# the fixes' vertical speed. No collision, landed, the flight writes its records.
name: imu-loss-lands
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: true
sim_time_limit_s: 120
wall_time_limit_s: 600
faults:
  - {kind: imu_failure, at_s: 20}
expect:
  outcome: landed
  phases: [explore, failsafe, landing, landed]
  events: [fault_start, imu_lost, mission_end]
  event_texts: ["flying on the attitude predicted", "state estimate lost", "landing in place"]
  absent_events: [collision, imu_restored]
  max_collisions: 0
  max_mission_time_s: 40
