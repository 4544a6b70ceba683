# Parameters of the LMS100 driver (shoring_lms100's lms100 node) in robot.launch; the address
# and port come from robot.launch's laser_host and laser_port arguments. See
# src/shoring_lms100/README.md.
frame_id: laser_link           # shoring_description's laser
range_min_m: 0.05              # as the simulated laser; the data sheet specifies 0.5-20 m
range_max_m: 20.0              # 20 m at 18 % remission; beyond: +inf (REP 117)
echo: first
reconnect_delay_s: 1.0
connect_timeout_s: 3.0
reply_timeout_s: 2.0
scan_timeout_s: 1.0            # 25 scans at 25 Hz: no scan for this long ends the session
ready_timeout_s: 10.0
