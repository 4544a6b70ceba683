"""Waiting for a condition that another thread makes true (a subscriber callback, a node).

ROS-free: the clock, the sleep and the "give up early" test are parameters, so rostests can
wait on wall time, ROS time or a shutdown flag with one helper.
"""

import math
import time


def wait_until(
    condition,
    timeout_s,
    poll_s=0.05,
    lock=None,
    clock=time.monotonic,
    sleep=time.sleep,
    stop=lambda: False,
):
    """The first truthy value of ``condition()``, or None after ``timeout_s`` or once ``stop()``.

    ``condition`` is called with ``lock`` held when one is given (the callbacks that feed it
    hold the same lock). It is always called at least once, also with a zero timeout.
    """
    for name, value in (("timeout_s", timeout_s), ("poll_s", poll_s)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
            raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    deadline = clock() + timeout_s
    while True:
        if lock is None:
            found = condition()
        else:
            with lock:
                found = condition()
        if found:
            return found
        if clock() >= deadline or stop():
            return None
        sleep(poll_s)
