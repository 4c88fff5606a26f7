/* Prints sizeof and offsetof of every public struct of intentnav_dds.h, one line each, as
 * struct_layout.c does for intentnav.h; test_dds.py compares them with intentnav.dds. */
#include <stddef.h>
#include <stdio.h>
#include "intentnav/intentnav_dds.h"

#define BEGIN(py, T) printf("%s %s %zu", py, #T, sizeof(T))
#define FIELD(T, f) printf(" %s=%zu", #f, offsetof(T, f))
#define END() printf("\n")

int main(void) {
  BEGIN("_Domain", intentnav_dds_domain);
  FIELD(intentnav_dds_domain, domain_id);
  FIELD(intentnav_dds_domain, network_interface);
  FIELD(intentnav_dds_domain, allow_multicast);
  FIELD(intentnav_dds_domain, peers);
  FIELD(intentnav_dds_domain, discovery_tag);
  END();
  BEGIN("_WaypointsConfig", intentnav_ros2_waypoints_config);
  FIELD(intentnav_ros2_waypoints_config, struct_size);
  FIELD(intentnav_ros2_waypoints_config, domain);
  FIELD(intentnav_ros2_waypoints_config, waypoint_topic);
  FIELD(intentnav_ros2_waypoints_config, target_reached_topic);
  FIELD(intentnav_ros2_waypoints_config, frame_id);
  FIELD(intentnav_ros2_waypoints_config, target_reached_type);
  FIELD(intentnav_ros2_waypoints_config, depth);
  END();
  BEGIN("_WaypointsStatus", intentnav_ros2_waypoints_status);
  FIELD(intentnav_ros2_waypoints_status, struct_size);
  FIELD(intentnav_ros2_waypoints_status, waypoint_subscribers);
  FIELD(intentnav_ros2_waypoints_status, target_reached_subscribers);
  FIELD(intentnav_ros2_waypoints_status, waypoints_published);
  FIELD(intentnav_ros2_waypoints_status, target_reached_published);
  FIELD(intentnav_ros2_waypoints_status, last_x);
  FIELD(intentnav_ros2_waypoints_status, last_y);
  FIELD(intentnav_ros2_waypoints_status, last_z);
  FIELD(intentnav_ros2_waypoints_status, last_stamp);
  END();
  BEGIN("_OdometryConfig", intentnav_ros2_odometry_config);
  FIELD(intentnav_ros2_odometry_config, struct_size);
  FIELD(intentnav_ros2_odometry_config, domain);
  FIELD(intentnav_ros2_odometry_config, topic);
  FIELD(intentnav_ros2_odometry_config, reliable);
  FIELD(intentnav_ros2_odometry_config, depth);
  FIELD(intentnav_ros2_odometry_config, quaternion_norm_tolerance);
  END();
  BEGIN("_OdometrySample", intentnav_ros2_odometry_sample);
  FIELD(intentnav_ros2_odometry_sample, struct_size);
  FIELD(intentnav_ros2_odometry_sample, stamp);
  FIELD(intentnav_ros2_odometry_sample, frame_id);
  FIELD(intentnav_ros2_odometry_sample, child_frame_id);
  FIELD(intentnav_ros2_odometry_sample, position);
  FIELD(intentnav_ros2_odometry_sample, orientation);
  FIELD(intentnav_ros2_odometry_sample, yaw);
  FIELD(intentnav_ros2_odometry_sample, linear);
  FIELD(intentnav_ros2_odometry_sample, angular);
  END();
  BEGIN("_OdometryStatus", intentnav_ros2_odometry_status);
  FIELD(intentnav_ros2_odometry_status, struct_size);
  FIELD(intentnav_ros2_odometry_status, publishers);
  FIELD(intentnav_ros2_odometry_status, has_sample);
  FIELD(intentnav_ros2_odometry_status, received);
  FIELD(intentnav_ros2_odometry_status, accepted);
  FIELD(intentnav_ros2_odometry_status, rejected_non_finite);
  FIELD(intentnav_ros2_odometry_status, rejected_quaternion);
  FIELD(intentnav_ros2_odometry_status, rejected_time_backwards);
  FIELD(intentnav_ros2_odometry_status, unmatched_publications);
  FIELD(intentnav_ros2_odometry_status, last_rejection);
  FIELD(intentnav_ros2_odometry_status, last_stamp);
  FIELD(intentnav_ros2_odometry_status, poses_pushed);
  END();
  BEGIN("_UnitreeConfig", intentnav_unitree_config);
  FIELD(intentnav_unitree_config, struct_size);
  FIELD(intentnav_unitree_config, domain);
  FIELD(intentnav_unitree_config, robot);
  FIELD(intentnav_unitree_config, service);
  FIELD(intentnav_unitree_config, rate_hz);
  FIELD(intentnav_unitree_config, watchdog_s);
  FIELD(intentnav_unitree_config, max_vx);
  FIELD(intentnav_unitree_config, max_vy);
  FIELD(intentnav_unitree_config, max_wz);
  FIELD(intentnav_unitree_config, require_matched_reader);
  FIELD(intentnav_unitree_config, request_timeout);
  FIELD(intentnav_unitree_config, g1_velocity_duration);
  END();
  BEGIN("_UnitreeStatus", intentnav_unitree_status);
  FIELD(intentnav_unitree_status, struct_size);
  FIELD(intentnav_unitree_status, state);
  FIELD(intentnav_unitree_status, stop);
  FIELD(intentnav_unitree_status, fault_code);
  FIELD(intentnav_unitree_status, fault);
  FIELD(intentnav_unitree_status, robot_readers);
  FIELD(intentnav_unitree_status, commanded_vx);
  FIELD(intentnav_unitree_status, commanded_vy);
  FIELD(intentnav_unitree_status, commanded_wz);
  FIELD(intentnav_unitree_status, velocity_sent);
  FIELD(intentnav_unitree_status, stops_sent);
  FIELD(intentnav_unitree_status, send_errors);
  FIELD(intentnav_unitree_status, watchdog_trips);
  FIELD(intentnav_unitree_status, last_command_time);
  FIELD(intentnav_unitree_status, last_stop_time);
  FIELD(intentnav_unitree_status, last_trip_time);
  END();
  return 0;
}
