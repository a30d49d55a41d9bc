# mcq_flight's tuning: every key with its compiled default (flight/app/flight_tuning.*).
# mcq_flight --config FILE reads a file like this one; keys left out keep their default.
# A scenario names one with flight_config: (docs/scenarios.md). Regenerate this file with
#   build/bin/mcq_flight --print-tuning
# (test_flight_tuning checks that it equals the compiled defaults).
mapping:
  resolution_m: 0.2  # OctoMap cell edge, m
  max_range_m: 30  # sensor range R: longer rays only clear free space, m
  min_range_m: 0  # returns closer than this are the vehicle itself, m
  prob_hit: 0.7  # Bayes log-odds update of a hit (probability)
  prob_miss: 0.4  # ... and of a miss
  clamping_min: 0.1192  # occupancy clamping, lower (probability)
  clamping_max: 0.971  # occupancy clamping, upper (probability)
  voxel_filter_size_m: 0  # PCL voxel-grid leaf before insertion, m (0: off)
explorer:
  cluster_size_m: 2  # edge of the frontier clustering cube, m
  min_cluster_cells: 1  # smaller frontier clusters are not goals
  max_direct_distance_m: 0  # D only within this range, m (0: the sensor range R, mapping.max_range_m)
  view_point_max_shift_m: 1  # how far a view point may move off the walls, m
  unmark_after_changes: 10  # changed cells that make an inaccessible cluster eligible again
  dead_end_confirm_s: 1  # D empty this long before a re-position, s
  goal_change_m: 3  # a goal closer than this to the current one is the same goal, m
  reposition_reached_m: 1.5  # a re-position goal is reached this close, m
  geofence_margin_m: 1  # goals stay this far inside the plan's geofence, m
  stall_s: 8  # a goal not come closer to for this long is set aside, s (0: off)
  stall_progress_m: 0.5  # ... closer by this much, m
planner:
  resolution_m: 0.4  # D*+ cell edge: the map's cell times a power of two, m
  cost_unknown: 5  # C_u: cost of an unknown cell (free is 1)
  cost_occupied: 100  # C_o: cost of an occupied cell (>> C_u)
  risk_radius_vox: 5  # r: risk term C_u/(d+1) within this many cells of a wall
  vehicle_radius_m: 1.3  # clearance kept from walls (bounding sphere + margin), m
  snap_radius_m: 2  # start and goal move to a traversable cell within this, m
  max_expansions: 150000  # work bound of one search (goal set aside past it)
  forward_budget: 4096  # forward search from the vehicle in a repair (0: plain D* Lite)
  near_goal_fraction: 0.5  # a change this near the goal makes a fresh search (0: always repair)
apf:
  influence_radius_m: 3  # r_F: points farther away are ignored, m
  repulsive_gain: 0.08  # L: per-point gain of F_r
  max_repulsive_m: 3  # saturation of |F_r|, m
  max_attractive_m: 2  # saturation of |F_a|, m
  max_rate_m_s: 4  # saturation of |dF/dt|, m/s
  crop_m: 4  # scan points kept for the APF, around the sensor, m
  hold_at_equilibrium: true  # holds take F_r at p* = hold + F_r(p*), not at the vehicle (docs/control.md, Loop gain)
  from_sensor: false  # rho from the lidar (the paper's), not the body origin
nmpc:
  state_weights: [10, 10, 12, 4, 4, 4, 1, 1]  # W_x on [p, v, roll, pitch] errors (8 numbers)
  terminal_factor: 5  # W_x,N = factor * W_x
  input_weights: [1, 2, 2]  # W_u on (u - u_ref), u = [thrust, roll_ref, pitch_ref]
  input_rate_weights: [2, 10, 10]  # W_du on (u_k - u_k-1)
  thrust_min_m_s2: 0.5  # mass-normalised thrust bounds, m/s^2
  thrust_max_m_s2: 7
  roll_max_rad: 0.3  # attitude reference bounds, rad
  pitch_max_rad: 0.3
  droll_max_rad: 0.05  # attitude reference change per prediction step, rad (Eq. 5)
  dpitch_max_rad: 0.05
safety:
  scan_timeout_s: 0.6  # no scan this long: scans lost (hold, then land)
ground_link:
  lost_after_s: 5  # no heartbeat echoing a status this recent, s of mission time: ground_link_lost
  home_on_loss: false  # false: keep exploring when the link is lost; true: turn home home_after_s after the loss
  home_after_s: 30  # ... this long after the loss, s of mission time (unless the link returns first)
