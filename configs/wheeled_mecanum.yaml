# Wheeled mecanum base with a SLAM-registered LiDAR (paper appendix D). The body frame is
# the odometry frame of the CMU autonomy stack (/state_estimation), about 0.5 m above the
# floor, so the robot-relative obstacle band [-0.4, 1.2] m excludes the floor.
# The base itself (protocol, transport, limits) has its own file: configs/platform/cia402_mecanum.yaml.
map:
  robot_radius: 0.35
lidar:
  sector: 1.3788101   # 79 deg camera-facing sector
  sector_yaw_offset: 0.0
  band_min: -0.4
  band_max: 1.2
  min_range: 0.1
  max_range: 10.0
  speckle_voxel: 0.10
  speckle_min_points: 2
  mount: {x: 0.0, y: 0.0, z: 0.0, roll: 0.0, pitch: 0.0, yaw: 0.0}
camera:
  mount: {x: 0.1, y: 0.0, z: 0.45, roll: 0.0, pitch: 0.0, yaw: 0.0}
frontier:
  window: global
pose_history:
  capacity: 512
  max_extrapolation: 0.1
planner:
  robot_radius: 0.35
  footprint: {shape: box, length: 0.62, width: 0.56, height: 0.5, margin: 0.03}
