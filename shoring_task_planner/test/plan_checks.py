"""An independent replay of a plan with set semantics, to check what a search returns."""

from shoring_task_planner.matching import reference_bindings, substitute


def replay(problem, plan):
    """Apply ``plan`` with set semantics; returns the final state as a set, or raises."""
    state = list(problem.init)
    for step, action in enumerate(plan, start=1):
        op = next(o for o in problem.domain.operators if o.name == action[0])
        for binding in reference_bindings(op.positive, op.negative, state):
            if substitute(op.head, binding) == action:
                deleted = {substitute(p, binding) for p in op.delete}
                added = [substitute(p, binding) for p in op.add]
                state = added + [a for a in state if a not in deleted]
                break
        else:
            raise AssertionError(f"step {step}: {action} is not applicable")
    return set(state)


def reaches_goal(problem, plan):
    final = replay(problem, plan)
    return all(g in final for g in problem.goal) and not any(
        g in final for g in problem.goal_negative
    )
