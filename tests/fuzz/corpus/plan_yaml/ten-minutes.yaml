# The paper's 10-minute mission (paper Sec. "Lava Tube Simulated Exploration Mission") at 0.8 m/s.
plan_id: ten-minutes
version: 1
world: simulator/worlds/lava-tube.yaml
vehicle: mcq-baseline
time_budget_s: 600
max_speed_m_s: 0.8
takeoff_height_m: 1.5
battery_reserve_frac: 0.2
home_at_start: true
exploration:
  n_neighbours: 3
  known_radius_m: 2.0
  fov_h_deg: 90
  height_band_m: 1.5
  w_angle: 1.0
  w_height: 3.0
  w_distance: 0.1
