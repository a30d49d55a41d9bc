# A 30-minute exploration at 0.8 m/s: the paper's full mission (99 % of the
# tube in ~1700 s). Needs a vehicle with more energy than the baseline's
# 60 Wh (ground/scenarios/thirty-minutes.yaml flies the 120 Wh pack).
plan_id: thirty-minutes
version: 1
world: simulator/worlds/lava-tube.yaml
vehicle: mcq-120wh
time_budget_s: 1800
max_speed_m_s: 0.8
takeoff_height_m: 1.5
battery_reserve_frac: 0.2
home_at_start: true
