"""Tests import the libraries from the source trees, with or without a catkin build."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..", "..")
for src in (
    HERE,
    os.path.join(HERE, "..", "src"),
    os.path.join(ROOT, "src", "shoring_common", "src"),
    os.path.join(ROOT, "shoring_grounding", "src"),
    os.path.join(ROOT, "shoring_task_planner", "src"),
):
    if src not in sys.path:
        sys.path.insert(0, src)

PACKAGE = os.path.join(HERE, "..")
URDF = os.path.join(ROOT, "src", "shoring_description", "urdf", "shoring_robot.urdf")


def package_path(*parts):
    return os.path.join(PACKAGE, *parts)
