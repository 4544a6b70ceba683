# Result of one task-planning run: the plan (if found) and statistics of the search.
std_msgs/Header header      # stamp: when planning finished; frame_id unused (empty)
bool found                  # true if a plan reaching the goal was found
AbstractAction[] actions    # the plan, first action first; empty if found is false
string[] action_strings     # the same actions as text, e.g. "moveTo(heap,a,1)", one per action
uint32 length               # number of actions in the plan
int32 length_bound          # literal length bound Max of the search (plans of up to Max+1 actions); -1 if none
uint64 planning_steps       # operator selections, counted as the thesis's tables do
uint64 geometric_checks     # candidate actions sent to the verifier (geometric check)
uint64 verifier_calls       # of those, the checks that reached the verifier (the rest: from its cache)
float64 seconds             # wall-clock planning time [s]
string search               # search strategy used, "dfs" or "id" (iterative deepening)
string[] optimizations      # optimizations enabled, e.g. ["length", "toggle", "action"]
string verifier             # geometric verifier used, "geometric_check" (a server), "thesis (offline)", "none (offline)"
string message              # human-readable outcome, e.g. why no plan was found
