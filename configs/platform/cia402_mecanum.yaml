# 4-wheel mecanum base on two ZLAC8015D-style CiA 402 dual-channel drives (front node 1,
# rear node 2), profile velocity mode, RPDO1 target velocity, TPDO1 actual velocity.
# Vendor details the manuals contradict (ramp sub-indices, 0x2000, PDO mapping) are options.
base:
  protocol: cia402
  transport: socketcan:can0
  slcan_bitrate: 500000
  limits: {max_vx: 0.5, max_vy: 0.3, max_wz: 1.0, max_ax: 1.0, max_ay: 1.0, max_aw: 2.0}
  command_rate: 50
  watchdog: {command_timeout: 0.3, pose_timeout: 0.3, feedback_timeout: 0.3}
  cia402:
    front_node: 1
    rear_node: 2
    front_left_channel: 1       # 0x60FF / 0x606C sub-index of each wheel on its drive
    front_right_channel: 2
    rear_left_channel: 1
    rear_right_channel: 2
    half_wheelbase: 0.25        # m, centre to axle (lx)
    half_track: 0.25            # m, centre to wheel contact line (ly)
    wheel_radius: 0.05          # m
    wheel_signs: [1, -1, 1, -1] # FL FR RL RR: right-side motors are mirror-mounted
    gear_ratio: 1.0             # hub motors
    max_rpm: 1000               # ZLAC limit
    ramp_subindices: [1, 2]     # 0x6083/0x6084 sub-indices: ZLAC one per channel; [0] for one object
    acceleration_ms: 200        # 0x6083
    deceleration_ms: 200        # 0x6084
    heartbeat_period_ms: 100    # 0x1017 on each drive; lost after 3 periods
    comm_loss_ms: 0             # ZLAC 0x2000 drive-side watchdog (0: leave as configured)
    velocity_path: rpdo         # rpdo | sdo
    configure_pdo_mapping: true
    tpdo_period_ms: 20
    feedback_timeout: 0.1       # s a drive's TPDO1 may stay silent before both stop (0: 5 x tpdo period)
    feedback_rpm_per_unit: 0.1  # 0x606C in 0.1 rpm
    auto_reenable: true         # re-run the enable chain on a drive that rebooted
