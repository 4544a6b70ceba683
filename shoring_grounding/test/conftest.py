"""Tests import the libraries from the source trees, with or without a catkin build."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
for src in (
    os.path.join(HERE, "..", "src"),
    os.path.join(HERE, "..", "..", "shoring_task_planner", "src"),
):
    if src not in sys.path:
        sys.path.insert(0, src)

CONFIG = os.path.join(HERE, "..", "config")


def config_path(name):
    return os.path.join(CONFIG, name)
