# 30 s of exploring in the straight test tube, then home and land: short,
# but the whole chain (plan, start, scans, control, homing, landing, map).
plan_id: containers
version: 1
world: simulator/worlds/straight.yaml   # informative
time_budget_s: 30
max_speed_m_s: 1.0
