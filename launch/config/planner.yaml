# Parameters of the planner node (shoring_task_planner) in sim.launch.
search: dfs
optimizations: length,toggle,action
geometric_check_action: /geometric_check
server_wait_s: 60.0
answer_timeout_s: 60.0
cache_checks: true
plan_on_start: true
