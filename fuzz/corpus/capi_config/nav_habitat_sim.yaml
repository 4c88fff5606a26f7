# Habitat ObjectNav profile (the paper's simulation setting): RGB-D camera 640x480,
# HFOV 79 deg, 0.88 m above the floor, agent radius 0.18 m. Angles are radians.
map:
  resolution: 0.05
  local_window: 448       # 22.4 m policy crop
  global_window: 1344     # 67.2 m global frontier window
  robot_radius: 0.18
  floor_height: 0.0
  floor_band: 0.2
  obstacle_top: 1.5
depth:
  min_range: 0.51
  max_range: 4.9
  max_hole_px: 4
  column_completion: true
  completion_min_foreground: 0.58
  completion_min_jump: 0.08
  near_field: true
  near_field_bin: 0.0523599   # 3 deg
  near_field_range: 2.0
camera:
  mount: {x: 0.0, y: 0.0, z: 0.88, roll: 0.0, pitch: 0.0, yaw: 0.0}
frontier:
  window: global
  obstacle_dilation: 0.10
  min_cells: 8
  min_robot_distance: 0.7
  merge_distance: 1.0
  max_count: 32
selection:
  selector: nearest        # random | nearest | heading (a plug-in or learned model replaces it)
  sweep_angle: 6.2831853   # 12-step panoramic start (12 x 30 deg)
scheduler:
  reach_distance: 0.5      # frontier waypoint reached -> new decision
  period: 5.0              # s between decisions otherwise
  stop_distance: 0.25      # verified target reached -> STOP
target:
  detection_threshold: 0.3
  acceptance_threshold: 0.4
  buffer_frames: 3
  min_positives: 2
  max_shift: 1.0
  category_max_shift: {toilet: 1.5, plant: 2.0, tv_monitor: 2.0}
  aliases: {sofa: [couch], plant: [potted_plant], tv_monitor: [tv]}
  n_miss: 5
planner:
  robot_radius: 0.18
  # FCL check of the final path: the A* inflation already keeps the 0.18 m disc clear of
  # occupied cell centres; the footprint (slightly smaller, so grazing diagonals pass) catches
  # what the inflation approximates away (cell corners).
  footprint: {shape: cylinder, radius: 0.17, height: 0.88}
