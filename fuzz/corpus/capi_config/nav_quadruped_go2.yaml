# Unitree Go2 with its head LiDAR, registered points from the SLAM stack.
map:
  robot_radius: 0.40
lidar:
  sector: 1.3788101   # 79 deg
  band_min: -0.4
  band_max: 1.2
  max_range: 10.0
  mount: {x: 0.28, y: 0.0, z: 0.0, roll: 0.0, pitch: 0.0, yaw: 0.0}
camera:
  mount: {x: 0.3, y: 0.0, z: 0.1, roll: 0.0, pitch: 0.0, yaw: 0.0}
planner:
  robot_radius: 0.40
  footprint: {shape: box, length: 0.70, width: 0.31, height: 0.40, margin: 0.05}
