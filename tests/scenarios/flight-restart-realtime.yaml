# HIL-style case: the flight computer restarts mid-exploration, in real time.
# The simulation does not wait: while mcq_flight is down (0.5 s, and the new
# process's start and DDS discovery on top) the rotors hold the last command,
# as ESCs do, and nothing controls the vehicle. The simulator reports the gap
# (rotor_commands_stale, rotor_commands_resumed). Cruising at ~0.85 m/s with
# the usual body-rate wobble, the vehicle tilts away within a second: in the
# runs measured it touched the tube's wall once at 3.4 m/s before the
# restarted flight had it again (docs/restart.md), so contact is not bounded
# here. What is checked: the restarted flight re-joins the running
# simulation, goes on from its checkpoint, and brings the vehicle home and
# down, with its statuses and events numbered on.
name: flight-restart-realtime
world: simulator/worlds/straight.yaml
plan: plans/short-straight.yaml
seed: 3
lockstep: false
sim_time_limit_s: 120
wall_time_limit_s: 600
flight_restart: {at_s: 15, down_s: 0.5}
expect:
  outcome: landed
  phases: [takeoff, explore, homing, landing, landed]
  max_final_distance_from_base_m: 1.5
  events: [rotor_commands_stale, rotor_commands_resumed, flight_recovered]
  absent_events: [telemetry_gap, event_gap, checkpoint_failed]
