# A Unitree Go2 through libintentnav-dds (intentnav_unitree_create_from_file): the sport
# service on the robot's network (192.168.123.0/24; name the NIC of that port).
dds:
  domain_id: 0
  network_interface: eth0
unitree:
  robot: go2
  service: sport
  rate_hz: 20                   # Move is re-sent at this rate while moving
  watchdog_s: 0.3               # no command for this long: StopMove
  max_vx: 1.0
  max_vy: 0.5
  max_wz: 1.5
  require_matched_reader: true  # no robot on the network: error 3102, FAULT latched
  request_timeout: 1.0
