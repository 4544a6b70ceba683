# CAN bus of the Schunk LWA4P arm: six PowerBall joints (CiA 301/402 drives), node ids 3-8,
# 500 kbit/s, SYNC every 50 ms, heartbeat every 100 ms (thesis 5.5-5.6).
# Positions are counted in milli-degrees; set-points are streamed in interpolated position
# mode, one per SYNC.
bus:
  name: arm
  bitrate: 500000
  sync_period_ms: 50
  heartbeat_producer_ms: 100
  heartbeat_timeout_factor: 3      # a joint is lost after 300 ms without a heartbeat
  master_node_id: 127              # the driver's own heartbeat, watched by the joints (0x1016):
  master_heartbeat_ms: 100         # they fault (EMCY 0x8130) 300 ms after the driver is gone
  boot_timeout_ms: 2000
  sdo_timeout_ms: 200
  state_timeout_ms: 1000

drive_defaults:
  mode: interpolated_position
  position_unit: millidegree
  max_velocity_rad_s: 1.26
  quick_stop_option_code: 6        # stop on the quick stop ramp, stay in Quick stop active
  rpdo:                            # set-point and controlword, applied at each SYNC
    - number: 1
      transmission_type: 1
      mapping:
        - {index: 0x6040, sub: 0, bits: 16}   # controlword
        - {index: 0x60C1, sub: 1, bits: 32}   # interpolation data record: position (mdeg)
  tpdo:                            # sent by each joint after every SYNC
    - number: 1
      transmission_type: 1
      mapping:
        - {index: 0x6041, sub: 0, bits: 16}   # statusword
        - {index: 0x6064, sub: 0, bits: 32}   # position actual value (mdeg)
    - number: 2
      transmission_type: 1
      mapping:
        - {index: 0x606C, sub: 0, bits: 32}   # velocity actual value (mdeg/s)

# Joint limits and speed: those of the URDF (src/shoring_description), which the arm planner
# plans with; shoring_tests checks that the two agree.
drives:
  - {name: arm_1_joint, node_id: 3, min_position_rad: -2.95, max_position_rad: 2.95}
  - {name: arm_2_joint, node_id: 4, min_position_rad: -2.95, max_position_rad: 2.95}
  - {name: arm_3_joint, node_id: 5, min_position_rad: -2.69, max_position_rad: 2.69}
  - {name: arm_4_joint, node_id: 6, min_position_rad: -2.95, max_position_rad: 2.95}
  - {name: arm_5_joint, node_id: 7, min_position_rad: -2.95, max_position_rad: 2.95}
  - {name: arm_6_joint, node_id: 8, min_position_rad: -2.95, max_position_rad: 2.95}
