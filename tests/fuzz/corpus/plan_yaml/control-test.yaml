# A control test manoeuvre (trajectory plan, docs/mission.md "Trajectory
# plans"; format docs/ground-station.md): in the straight test tube
# (simulator/worlds/straight.yaml, radius 3 m, the axis ~2.7 m above the
# landed vehicle), hover, a 4 m step along the tube, a figure-eight around the
# step's end, a quarter turn of heading in hover; then home and land.
# Flown by tests/scenarios/figure-eight.yaml.
plan_id: control-test
version: 1
world: simulator/worlds/straight.yaml   # informative
vehicle: mcq-baseline                   # informative
time_budget_s: 120          # the whole manoeuvre (65 s) must fit in it
max_speed_m_s: 1.0          # every timed segment, and the figure-eight's peak speed, stay below it
takeoff_height_m: 2.5       # near the tube's axis
geofence:                   # the manoeuvre is for known free space: keep it there
  enabled: true
  min_W: [0.5, -2.5, -4]     # the tube: x 0..40, radius 3 around z = 0
  max_W: [15, 2.5, 4]

# Pieces flown one after the other, each from where the previous one ended.
# Offsets are from the hover point (start + take-off height), world axes, m.
trajectory:
  - hover: {duration_s: 10}                  # settle at the hover point
  - step: {by_m: [4, 0, 0], hold_s: 15}      # the reference jumps 4 m; the controller flies it at <= max speed
  - figure_eight:                            # x = 3 sin(wt), y = 1.5 sin(2wt) around the step's end
      amplitude_x_m: 3
      amplitude_y_m: 1.5
      period_s: 30                           # peak speed 0.89 m/s through the centre
      cycles: 1
      sample_s: 0.25                         # chord error < 3 mm
  - hover: {duration_s: 10, yaw_deg: 90}     # quarter turn at the yaw rate limit (0.5 rad/s), then hold
