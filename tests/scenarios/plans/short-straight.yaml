# A short exploration of the straight test tube: take-off, explore for 40 s,
# home, land. The base plan of the hardware-in-the-loop style scenarios.
plan_id: hil-short
version: 1
world: simulator/worlds/straight.yaml
vehicle: mcq-baseline
time_budget_s: 40
max_speed_m_s: 1.0
takeoff_height_m: 1.5
battery_reserve_frac: 0.2
home_at_start: true
