# Parameters of the dispatcher (shoring_grounding) in sim.launch; see shoring_grounding/README.md.
global_frame: map
robot_base_frame: base_link
server_wait_s: 30.0            # move_base and the arm planner start together with the dispatcher
startup_wait_s: 120.0          # take goals only once they are up (wall seconds, then a warning)
arm_timeout_s: 30.0            # longest wait for an arm plan (check)
# move_timeout_s unset: move_base's recoveries (up to 365 s with move_base_mission.yaml's
# patiences, oscillation timeout and back-outs) + move_drive_allowance_s; a value given must
# exceed the recoveries (checked at start-up).
move_drive_allowance_s: 120.0  # sim seconds of driving on top of the recoveries
arm_execute_timeout_s: 300.0   # longest wait for an executed pick or place (sim seconds)
known_objects_settle_s: 0.2
arm_start_pick: home           # named configurations of the arm planner (check mode)
arm_start_place: transport
named_configurations_param: /arm_planner/named_configurations
# The arm folds into this named configuration before every drive: `home` (straight up) keeps
# the gripper clear of the tower whichever way the base turns.
arm_travel_configuration: home
