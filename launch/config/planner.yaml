# Parameters of the planner node (shoring_task_planner) in sim.launch.
search: dfs
optimizations: length,toggle,action
geometric_check_action: /geometric_check
server_wait_s: 60.0
answer_timeout_s: 60.0
cache_checks: true
plan_on_start: true
# A check lost at start-up (the dispatcher's server seen up but the first goal left PENDING,
# seen once in about twenty mission starts) or aborted while move_base is still coming up is
# asked again for up to 180 s instead of ending the mission's planning; a geometric layer
# that stays down still ends it, with the cause.
fault_retry_s: 180.0
