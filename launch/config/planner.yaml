# Parameters of the planner node (shoring_task_planner) in sim.launch.
search: dfs
optimizations: length,toggle,action
geometric_check_action: /geometric_check
server_wait_s: 1200.0         # sim seconds: the dispatcher's 120 wall seconds at up to 8x, and more
answer_timeout_s: 60.0
cache_checks: true
plan_on_start: true
# The dispatcher takes goals once move_base and the arm planner are up (its ~startup_wait_s,
# 120 wall seconds): wait longer than that for it (server_wait_s runs in sim time). A fault of
# the geometric check ends the planning with its cause (~fault_retry_s 0).
