"""Imports pybullet, from the workspace's virtual environment when ROS's Python lacks it.

pybullet comes from PyPI (deps/requirements.txt) into the repository's ``.venv``; nodes run
with Debian's /usr/bin/python3, which does not see the venv. When the plain import fails, the
venv's site-packages (``$SHORING_VENV`` or ``<repository>/.venv``) is added to sys.path.
"""

import glob
import os
import sys


def _venv_site_packages():
    roots = [os.environ.get("SHORING_VENV", "")]
    here = os.path.dirname(os.path.abspath(__file__))
    roots.append(os.path.join(here, "..", "..", "..", "..", ".venv"))  # source tree
    found = []
    for root in filter(None, roots):
        found += glob.glob(os.path.join(root, "lib", "python3*", "site-packages"))
    return [os.path.normpath(p) for p in found]


try:
    import pybullet
except ImportError:
    for path in _venv_site_packages():
        if os.path.isdir(os.path.join(path, "pybullet_utils")) and path not in sys.path:
            sys.path.append(path)
    try:
        import pybullet
    except ImportError:
        raise ImportError(
            "pybullet is not installed: run `make venv` (deps/requirements.txt pins "
            "pybullet==3.2.7) or set SHORING_VENV to a virtual environment that has it"
        ) from None

from pybullet_utils import bullet_client  # noqa: E402


class CachedBulletClient(bullet_client.BulletClient):
    """A BulletClient that wraps each pybullet function once: the original builds a new
    ``functools.partial`` on every attribute access (a few microseconds, about 1,300 times
    per simulated second in the mission). ``disconnect`` is not kept (it ends the client)."""

    def __getattr__(self, name):
        attribute = super().__getattr__(name)
        if name != "disconnect":
            self.__dict__[name] = attribute
        return attribute


__all__ = ["pybullet", "bullet_client", "CachedBulletClient"]
