/* Prints sizeof and offsetof of the structs of intentnav_sim.h's episodes and of
 * intentnav_sim_dds.h, one line each, as dds_struct_layout.c does; test_sim_dds.py compares
 * them with intentnav.sim and intentnav.sim_dds. */
#include <stddef.h>
#include <stdio.h>
#include "intentnav/intentnav_sim_dds.h"

#define BEGIN(py, T) printf("%s %s %zu", py, #T, sizeof(T))
#define FIELD(T, f) printf(" %s=%zu", #f, offsetof(T, f))
#define END() printf("\n")

int main(void) {
  BEGIN("sim:_EpisodeConfig", intentnav_sim_episode_config);
  FIELD(intentnav_sim_episode_config, struct_size);
  FIELD(intentnav_sim_episode_config, split);
  FIELD(intentnav_sim_episode_config, house_index);
  FIELD(intentnav_sim_episode_config, episode_index);
  FIELD(intentnav_sim_episode_config, episodes_per_house);
  FIELD(intentnav_sim_episode_config, width);
  FIELD(intentnav_sim_episode_config, height);
  FIELD(intentnav_sim_episode_config, hfov);
  FIELD(intentnav_sim_episode_config, camera_height);
  FIELD(intentnav_sim_episode_config, motion_profile);
  FIELD(intentnav_sim_episode_config, seed);
  END();
  BEGIN("sim:_EpisodeInfo", intentnav_sim_episode_info);
  FIELD(intentnav_sim_episode_info, struct_size);
  FIELD(intentnav_sim_episode_info, episode_id);
  FIELD(intentnav_sim_episode_info, goal);
  FIELD(intentnav_sim_episode_info, house_seed);
  FIELD(intentnav_sim_episode_info, start_x);
  FIELD(intentnav_sim_episode_info, start_y);
  FIELD(intentnav_sim_episode_info, start_yaw);
  FIELD(intentnav_sim_episode_info, geodesic_distance);
  FIELD(intentnav_sim_episode_info, max_actions);
  FIELD(intentnav_sim_episode_info, width);
  FIELD(intentnav_sim_episode_info, height);
  FIELD(intentnav_sim_episode_info, fx);
  FIELD(intentnav_sim_episode_info, fy);
  FIELD(intentnav_sim_episode_info, cx);
  FIELD(intentnav_sim_episode_info, cy);
  FIELD(intentnav_sim_episode_info, camera_height);
  FIELD(intentnav_sim_episode_info, forward_step);
  FIELD(intentnav_sim_episode_info, turn_angle);
  FIELD(intentnav_sim_episode_info, step_seconds);
  END();
  BEGIN("sim:_State", intentnav_sim_state);
  FIELD(intentnav_sim_state, struct_size);
  FIELD(intentnav_sim_state, x);
  FIELD(intentnav_sim_state, y);
  FIELD(intentnav_sim_state, yaw);
  FIELD(intentnav_sim_state, time);
  FIELD(intentnav_sim_state, actions);
  FIELD(intentnav_sim_state, collisions);
  FIELD(intentnav_sim_state, collided);
  FIELD(intentnav_sim_state, done);
  END();
  BEGIN("sim:_Frame", intentnav_sim_frame);
  FIELD(intentnav_sim_frame, struct_size);
  FIELD(intentnav_sim_frame, depth);
  FIELD(intentnav_sim_frame, depth_size);
  FIELD(intentnav_sim_frame, rgb);
  FIELD(intentnav_sim_frame, rgb_size);
  FIELD(intentnav_sim_frame, camera_position);
  FIELD(intentnav_sim_frame, camera_orientation);
  FIELD(intentnav_sim_frame, stamp);
  FIELD(intentnav_sim_frame, detection_count);
  END();
  BEGIN("sim:_Metrics", intentnav_sim_metrics);
  FIELD(intentnav_sim_metrics, struct_size);
  FIELD(intentnav_sim_metrics, called_stop);
  FIELD(intentnav_sim_metrics, success);
  FIELD(intentnav_sim_metrics, spl);
  FIELD(intentnav_sim_metrics, soft_spl);
  FIELD(intentnav_sim_metrics, dtg);
  FIELD(intentnav_sim_metrics, geodesic_start);
  FIELD(intentnav_sim_metrics, path_length);
  FIELD(intentnav_sim_metrics, final_view_point_distance);
  FIELD(intentnav_sim_metrics, actions);
  FIELD(intentnav_sim_metrics, collisions);
  END();
  BEGIN("sim_dds:_Ros2RobotConfig", intentnav_sim_ros2_robot_config);
  FIELD(intentnav_sim_ros2_robot_config, struct_size);
  FIELD(intentnav_sim_ros2_robot_config, domain);
  FIELD(intentnav_sim_ros2_robot_config, waypoint_topic);
  FIELD(intentnav_sim_ros2_robot_config, target_reached_topic);
  FIELD(intentnav_sim_ros2_robot_config, odometry_topic);
  FIELD(intentnav_sim_ros2_robot_config, frame_id);
  FIELD(intentnav_sim_ros2_robot_config, child_frame_id);
  FIELD(intentnav_sim_ros2_robot_config, max_speed);
  FIELD(intentnav_sim_ros2_robot_config, max_turn_rate);
  FIELD(intentnav_sim_ros2_robot_config, lookahead);
  FIELD(intentnav_sim_ros2_robot_config, arrive_distance);
  FIELD(intentnav_sim_ros2_robot_config, spin_without_waypoint);
  END();
  BEGIN("sim_dds:_Ros2RobotStatus", intentnav_sim_ros2_robot_status);
  FIELD(intentnav_sim_ros2_robot_status, struct_size);
  FIELD(intentnav_sim_ros2_robot_status, waypoint_publishers);
  FIELD(intentnav_sim_ros2_robot_status, odometry_subscribers);
  FIELD(intentnav_sim_ros2_robot_status, waypoints_received);
  FIELD(intentnav_sim_ros2_robot_status, target_reached_received);
  FIELD(intentnav_sim_ros2_robot_status, odometry_published);
  FIELD(intentnav_sim_ros2_robot_status, unreachable_waypoints);
  FIELD(intentnav_sim_ros2_robot_status, has_waypoint);
  FIELD(intentnav_sim_ros2_robot_status, waypoint_x);
  FIELD(intentnav_sim_ros2_robot_status, waypoint_y);
  FIELD(intentnav_sim_ros2_robot_status, vx);
  FIELD(intentnav_sim_ros2_robot_status, wz);
  FIELD(intentnav_sim_ros2_robot_status, last_tick);
  END();
  BEGIN("sim_dds:_UnitreeRobotConfig", intentnav_sim_unitree_robot_config);
  FIELD(intentnav_sim_unitree_robot_config, struct_size);
  FIELD(intentnav_sim_unitree_robot_config, domain);
  FIELD(intentnav_sim_unitree_robot_config, robot);
  FIELD(intentnav_sim_unitree_robot_config, service);
  FIELD(intentnav_sim_unitree_robot_config, go2_move_hold);
  END();
  BEGIN("sim_dds:_UnitreeRobotStatus", intentnav_sim_unitree_robot_status);
  FIELD(intentnav_sim_unitree_robot_status, struct_size);
  FIELD(intentnav_sim_unitree_robot_status, requests);
  FIELD(intentnav_sim_unitree_robot_status, move_requests);
  FIELD(intentnav_sim_unitree_robot_status, stop_requests);
  FIELD(intentnav_sim_unitree_robot_status, malformed_requests);
  FIELD(intentnav_sim_unitree_robot_status, unknown_api_requests);
  FIELD(intentnav_sim_unitree_robot_status, replies_sent);
  FIELD(intentnav_sim_unitree_robot_status, vx);
  FIELD(intentnav_sim_unitree_robot_status, vy);
  FIELD(intentnav_sim_unitree_robot_status, wz);
  FIELD(intentnav_sim_unitree_robot_status, last_stop_time);
  FIELD(intentnav_sim_unitree_robot_status, mode);
  FIELD(intentnav_sim_unitree_robot_status, fsm_id);
  END();
  return 0;
}
