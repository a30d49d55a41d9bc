# The short straight-tube exploration (tests/scenarios/plans/short-straight.yaml)
# with half its time budget: the link-delay test's mission (20 s of exploring,
# then home and land).
plan_id: hil-link-delay
version: 1
world: simulator/worlds/straight.yaml
vehicle: mcq-baseline
time_budget_s: 20
max_speed_m_s: 1.0
takeoff_height_m: 1.5
battery_reserve_frac: 0.2
home_at_start: true
