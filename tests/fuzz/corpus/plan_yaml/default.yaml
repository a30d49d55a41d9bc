# Default exploration mission: 15 minutes at 0.8 m/s (paper Sec. "Lava Tube Simulated Exploration Mission", 15-minute mission).
# Format: docs/ground.md. Every key except plan_id and version is optional
# (the default is the value shown); unknown keys are errors.
plan_id: default
version: 1
world: simulator/worlds/lava-tube.yaml   # informative
vehicle: mcq-baseline                    # informative

time_budget_s: 900          # exploration time, then homing (paper: homing as soon as it is exceeded)
max_speed_m_s: 0.8          # speed limit, m/s
takeoff_height_m: 1.5       # above the start point, m
battery_reserve_frac: 0.2   # energy kept on arrival home, fraction of capacity

home_at_start: true         # home = where the start command found the vehicle
home_W: [0.0, 0.0, 0.0]     # used only when home_at_start is false, m

geofence:
  enabled: false
  min_W: [-1000.0, -1000.0, -100.0]
  max_W: [1000.0, 1000.0, 100.0]

exploration:                # paper Algorithms 1-2 and Eq. 3
  n_neighbours: 3           # n: unknown neighbours a frontier needs (1..26)
  known_radius_m: 2.0       # r: sphere around the vehicle counted as known, m
  fov_h_deg: 90             # theta (or fov_h_rad), horizontal FOV of the direct set D
  height_band_m: 1.5        # h_r, m
  w_angle: 1.0              # W_alpha, 1/rad
  w_height: 3.0             # W_h, 1/m
  w_distance: 0.1           # W_d, 1/m
  execution: plan_while_flying   # the paper's; stop_and_plan: the explore-stop-plan baseline
  stop_planning_s: 2.0      # stop_and_plan only: time stopped before the next plan is taken, s
  stop_segment_m: 5.0       # stop_and_plan only: path flown per plan, m
