# A Unitree G1 through libintentnav-dds (intentnav_unitree_create_from_file): the loco
# service, "sport" on current firmware ("loco" on older firmware: a wrong name is error 3102).
dds:
  domain_id: 0
  network_interface: eth0
unitree:
  robot: g1
  service: sport
  rate_hz: 20
  watchdog_s: 0.3
  max_vx: 0.6
  max_vy: 0.3
  max_wz: 1.0
  g1_velocity_duration: 1.0     # s each SetVelocity holds on the robot
