# One ground atom of the abstract (symbolic) state, e.g. on(b1, b2) or robotAt(h1).
# It mirrors one Prolog term of the task planner: a predicate name and its arguments.
string name      # predicate name, e.g. "on", "clear", "holding"
string[] args    # constant arguments in order, e.g. ["b1", "b2"]; empty for 0-ary atoms
