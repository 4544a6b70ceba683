# Parameters of the executor (shoring_grounding) in sim.launch; see shoring_grounding/README.md.
global_frame: map
robot_base_frame: base_link
gripper_frame: gripper_tcp
geometric_check_action: geometric_check
plan_topic: planner/plan
plan_from_state_service: planner/plan_from_state
blocks_topic: sim/blocks
check_tower_service: shoring_sim/check_tower
max_replans: 8                 # navigation in tight spots sometimes gives up (oscillation); each is a replan
action_timeout_s: 900.0        # sim seconds for one action, the dispatcher's own limits inside
server_wait_s: 60.0
observe_settle_s: 0.5          # sim seconds between an action's end and the observation
observe_timeout_s: 10.0
check_tower_wait_s: 10.0
plan_wait_s: 600.0
tolerances:                    # observation -> abstract position (Grounding.locate_*)
  robot_m: 0.25
  robot_rad: 0.35
  block_m: 0.05
  block_rad: 0.2
  held_m: 0.08
