# One ground action of the task plan, e.g. moveTo(h1) or put(b1, t1, 0).
string name      # operator name, e.g. "moveTo", "grab", "put"
string[] args    # constant arguments in order, as in the operator's parameter list
