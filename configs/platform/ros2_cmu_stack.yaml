# A ROS 2 robot running the CMU autonomy stack (local planner on /way_point, state estimation
# on /state_estimation), through libintentnav-dds: intentnav_ros2_waypoints_create_from_file
# and intentnav_ros2_odometry_create_from_file read this file (each its own section).
dds:
  domain_id: 0                  # ROS_DOMAIN_ID
  network_interface: ""         # e.g. eth0; "": Cyclone DDS chooses
  allow_multicast: true         # ROS 2's default discovery
ros2_waypoints:
  waypoint_topic: /way_point
  target_reached_topic: /vlm_target_reached
  target_reached_type: point_stamped   # or bool (std_msgs/Bool)
  frame_id: map
  depth: 10
ros2_odometry:
  topic: /state_estimation
  reliable: false               # best effort matches reliable and sensor-data publishers
  depth: 10
  quaternion_norm_tolerance: 0.001
