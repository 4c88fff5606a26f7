# Unitree G1 humanoid with its head LiDAR and head camera; slower, so a longer pose
# history covers the same time span.
map:
  robot_radius: 0.30
lidar:
  sector: 1.3788101   # 79 deg
  band_min: -0.4
  band_max: 1.2
  max_range: 10.0
  mount: {x: 0.0, y: 0.0, z: 0.45, roll: 0.0, pitch: 0.0, yaw: 0.0}
camera:
  mount: {x: 0.05, y: 0.0, z: 0.5, roll: 0.0, pitch: 0.0, yaw: 0.0}
pose_history:
  capacity: 1024
planner:
  robot_radius: 0.30
  footprint: {shape: cylinder, radius: 0.25, height: 1.32, margin: 0.03}
