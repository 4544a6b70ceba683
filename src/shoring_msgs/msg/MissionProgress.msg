# Progress of the mission executor (shoring_grounding's executor, topic `executor/progress`):
# one message per executed action, and one when the mission ends.
Header header
string mission_state          # the executor's state: executing, observing, replanning, checking, succeeded, failed
uint32 action_index           # 0-based index of the action in the current plan
string action                 # the action as text, e.g. "moveTo(tower,n,1)"; empty for the final message
string outcome                # the dispatcher's outcome: "reached", "held", "released", or the named failure
float64 seconds               # execution time of the action (sim time)
bool matches_expected         # the observed state equals the state the plan expected
string[] differences          # what differed, e.g. "block(c,grab,0,0) expected, c not seen in the gripper"
uint32 replans                # replans so far
uint32 actions_done           # actions executed so far (all plans)
string[] plan                 # the current plan, one action per string
string message
