/* A vendor's C program against the installed libintentnav-dds: the three DDS objects are
 * created from YAML on the loopback interface (no peer needed), their status read, and a
 * configuration error names its key. Prints "dds probe ok". */
#include <stdio.h>
#include <string.h>

#include "intentnav/intentnav_dds.h"

static const char* kYaml =
    "dds: {domain_id: 189, network_interface: lo, allow_multicast: false, peers: [127.0.0.1],\n"
    "      discovery_tag: intentnav-install-probe}\n"
    "ros2_waypoints: {frame_id: map}\n"
    "ros2_odometry: {topic: /state_estimation}\n"
    "unitree: {robot: g1, service: loco}\n";

int main(void) {
  intentnav_ros2_waypoints* w = NULL;
  intentnav_ros2_odometry* o = NULL;
  intentnav_unitree* u = NULL;
  intentnav_ros2_waypoints_status ws;
  intentnav_unitree_status us;
  int ok = 1;
  if (intentnav_ros2_waypoints_create_from_yaml(kYaml, INTENTNAV_API_VERSION, &w) != INTENTNAV_OK ||
      intentnav_ros2_odometry_create_from_yaml(kYaml, INTENTNAV_API_VERSION, &o) != INTENTNAV_OK ||
      intentnav_unitree_create_from_yaml(kYaml, INTENTNAV_API_VERSION, &u) != INTENTNAV_OK) {
    fprintf(stderr, "create: %s\n", intentnav_unitree_last_error(NULL));
    return 1;
  }
  memset(&ws, 0, sizeof ws);
  ws.struct_size = sizeof ws;
  memset(&us, 0, sizeof us);
  us.struct_size = sizeof us;
  ok = ok && intentnav_ros2_waypoints_get_status(w, &ws) == INTENTNAV_OK;
  ok = ok && intentnav_ros2_waypoints_publish(w, 1.0, 2.0, 0.0, 1.0) == INTENTNAV_OK;
  ok = ok && intentnav_unitree_get_status(u, &us) == INTENTNAV_OK &&
       us.state == INTENTNAV_UNITREE_NO_ROBOT;
  ok = ok &&
       intentnav_unitree_create_from_yaml("unitree: {rate: 1}\n", INTENTNAV_API_VERSION, &u) ==
           INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY &&
       strstr(intentnav_unitree_last_error(NULL), "'unitree.rate'") != NULL;
  intentnav_unitree_destroy(u);
  intentnav_ros2_odometry_destroy(o);
  intentnav_ros2_waypoints_destroy(w);
  if (!ok) {
    fprintf(stderr, "dds probe failed\n");
    return 1;
  }
  printf("dds probe ok\n");
  return 0;
}
