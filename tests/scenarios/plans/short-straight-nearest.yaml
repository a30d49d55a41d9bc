# short-straight.yaml flown by the nearest-frontier baseline (docs/baselines.md).
plan_id: hil-short-nearest
version: 1
world: simulator/worlds/straight.yaml
vehicle: mcq-baseline
time_budget_s: 40
max_speed_m_s: 1.0
takeoff_height_m: 1.5
battery_reserve_frac: 0.2
home_at_start: true
exploration:
  strategy: nearest_frontier
