# CAN bus of the Forbot base (thesis 5.6: a bus of its own). Its motor controller is modelled
# as two CiA 402 drives in profile velocity mode, one per side (the three wheels of a side are
# driven together). Wheel angles in encoder counts.
bus:
  name: base
  bitrate: 500000
  sync_period_ms: 20
  heartbeat_producer_ms: 100
  heartbeat_timeout_factor: 3
  master_node_id: 127             # the driver's own heartbeat, watched by the drives (0x1016):
  master_heartbeat_ms: 100        # they fault (EMCY 0x8130) 300 ms after the driver is gone

drive_defaults:
  mode: profile_velocity
  position_unit: counts
  counts_per_rad: 651.9         # 4096 counts per wheel turn
  min_position_rad: -1.0e6      # wheels turn without limit
  max_position_rad: 1.0e6
  max_velocity_rad_s: 12.0
  quick_stop_option_code: 6
  rpdo:
    - number: 1
      transmission_type: 1
      mapping:
        - {index: 0x6040, sub: 0, bits: 16}   # controlword
        - {index: 0x60FF, sub: 0, bits: 32}   # target velocity (counts/s)
  tpdo:
    - number: 1
      transmission_type: 1
      mapping:
        - {index: 0x6041, sub: 0, bits: 16}   # statusword
        - {index: 0x6064, sub: 0, bits: 32}   # wheel angle (counts)
    - number: 2
      transmission_type: 1
      mapping:
        - {index: 0x606C, sub: 0, bits: 32}   # wheel speed (counts/s)

drives:
  - {name: left_wheels, node_id: 1}
  - {name: right_wheels, node_id: 2}
