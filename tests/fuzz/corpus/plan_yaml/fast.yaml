# The paper's comparison runs at 1.5 m/s (paper Sec. "Lava Tube Simulated Exploration Mission", exploration metrics at 1.5 m/s), 15 minutes.
plan_id: fast
version: 1
world: simulator/worlds/lava-tube.yaml
vehicle: mcq-baseline
time_budget_s: 900
max_speed_m_s: 1.5
takeoff_height_m: 1.5
battery_reserve_frac: 0.2
home_at_start: true
exploration:
  n_neighbours: 3
  known_radius_m: 2.5        # look a little further ahead at the higher speed
  fov_h_deg: 90
  height_band_m: 1.5
  w_angle: 1.0
  w_height: 3.0
  w_distance: 0.1
