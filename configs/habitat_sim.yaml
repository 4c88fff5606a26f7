# Habitat ObjectNav profile (the paper's simulation setting): RGB-D camera 640x480,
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
