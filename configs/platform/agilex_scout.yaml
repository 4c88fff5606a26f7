# AgileX Scout 2.0 / Scout Mini (UGV protocol v2) on SocketCAN, 500 kbit/s.
# Used by samples/wheeled_can (simulation: the transport is replaced by loopback or slcan-pty).
base:
  protocol: agilex
  transport: socketcan:can0     # or slcan:/dev/ttyACM0 for a CANable / USBtin adapter
  slcan_bitrate: 500000
  limits: {max_vx: 0.5, max_vy: 0.0, max_wz: 1.0, max_ax: 1.0, max_ay: 1.0, max_aw: 2.0}
  command_rate: 50              # Hz; the base wants >= 50 Hz of 0x111
  watchdog:                     # s; below the base's own 0.5 s communication protection
    command_timeout: 0.3
    pose_timeout: 0.3
    feedback_timeout: 0.3
  agilex:
    omni: false                 # true for a Scout Mini omni (takes lateral velocity)
    lateral_sign: 1             # sign of 0x111 bytes 4-5: undocumented, check on the robot
    odometry_track_width: 0.5   # m, turns 0x311 wheel distances into a pose
    enable_retry_period: 0.1    # s between 0x421 while waiting for CAN mode
    latch_faults: true          # fault / e-stop / RC override hold until clear_fault
    # odometry_max_wheel_speed: m/s; a 0x311 step beyond it re-references odometry
    # (default: twice max_vx + max_wz * odometry_track_width / 2 from the limits above)
