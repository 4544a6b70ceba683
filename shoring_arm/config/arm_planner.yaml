# Parameters of the arm_planner node (shoring_arm). Units in the names.
planner: RRTConnect              # OMPL planner: RRTConnect, RRT, BiTRRT, PRM, LazyPRM, KPIECE1,
                                 # BKPIECE1, LBKPIECE1, EST, BiEST, SBL
planning_timeout_s: 1.0
motion_resolution_rad: 0.02      # largest joint step between two checked states
acceleration_limit_rad_s2: 1.5   # the URDF holds only velocity limits
approach_distance_m: 0.10        # pre-grasp / pre-place height above the block
retreat_distance_m: 0.10         # lift / retreat height
gripper_open_m: 0.110            # WSG 50, as in the thesis
gripper_closed_m: 0.050
grasp_height_offset_m: 0.0
block_size_m: [0.10, 0.60, 0.10]
octree_resolution_m: 0.02
tf_timeout_s: 0.5                # tf of the block and the boxes at the time of the request
cloud_timeout_s: 5.0            # a cloud on `cloud` older than this is not used
cloud_self_filter_m: 0.03       # cloud points this close to the arm (at the latest joint_states) are dropped
controller_action: arm_driver/follow_joint_trajectory   # arm_driver and shoring_sim serve it
controller_wait_s: 2.0
gripper_open_service: gripper_driver/open    # std_srvs/Trigger: before a pick, after a place's descent
gripper_grasp_service: gripper_driver/grasp  # std_srvs/Trigger: after a pick's approach (fails: no part)
gripper_wait_s: 2.0             # a gripper service missing this long: gripper_unavailable
joint_states_timeout_s: 2.0     # no start given: wait this long for joint_states
joint_states_max_age_s: 0.5     # ... younger than this (0: any age)
named_configurations:
  home: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  transport: [0.0, -0.3, 2.0, 0.0, 1.44, 0.0]
