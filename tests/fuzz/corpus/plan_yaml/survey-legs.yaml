# A trajectory plan written as points: a rectangle of survey legs in a CSV
# file (survey-legs.csv, next to this file: paths are relative to the plan
# file), between explicit points that climb and come back. Format:
# docs/ground.md "Trajectory plans".
plan_id: survey-legs
version: 1
world: simulator/worlds/straight.yaml
time_budget_s: 200
max_speed_m_s: 0.8
takeoff_height_m: 2.0
trajectory:
  - points:                                  # t_s from the piece's start
      - {t_s: 0, p_H: [0, 0, 0]}
      - {t_s: 5, p_H: [0, 0, 0]}
      - {t_s: 7, p_H: [0, 0, 0.5]}           # 0.25 m/s climb
  - csv: survey-legs.csv                     # t_s,x_m,y_m,z_m[,yaw_deg]
  - points:
      - {t_s: 4, p_H: [0, 0, 0], yaw_deg: 0}   # back down, heading 270 -> 360 the shorter way
