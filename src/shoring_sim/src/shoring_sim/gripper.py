"""Which block the gripper holds: both fingers must press the same block with the grip force.

The rule of the simulated WSG gripper: a block is held (a fixed constraint keeps it in the
hand) only when the left and the right finger both touch it and each presses it with at least
``min_fraction`` of the commanded grip force. One finger alone, or two fingers on two
different bodies, hold nothing.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class GripperLimits:
    open_width_m: float = 0.110  # gripper_driver.launch: open_width_mm 110
    closed_width_m: float = 0.050  # gripper_driver.launch: closed_width_mm 50
    speed_m_s: float = 0.050  # WSG GripperLimits speed_mm_s 50 (per the whole stroke)
    grip_force_n: float = 60.0  # gripper_driver.launch: max_force_n 60 (thesis 5.3.3)
    min_fraction: float = 0.5  # of the grip force each finger must press with

    def check(self):
        for name, value in vars(self).items():
            if not value > 0 or value != value or value == float("inf"):
                raise ValueError(f"gripper limit {name} must be finite and > 0, got {value!r}")
        if not self.closed_width_m < self.open_width_m:
            raise ValueError("gripper closed_width_m must be below open_width_m")
        if self.min_fraction > 1:
            raise ValueError("gripper min_fraction must be at most 1")


def finger_forces(contacts):
    """Summed normal force per touched body of one finger's contact list [(body, force_n)]."""
    forces = {}
    for body, force in contacts:
        forces[body] = forces.get(body, 0.0) + force
    return forces


def held_block(left_contacts, right_contacts, grip_force_n, min_fraction=0.5, candidates=None):
    """The body both fingers press with at least min_fraction * grip_force_n, or None.

    ``left_contacts`` / ``right_contacts``: [(body, normal force in N)] of each finger.
    ``candidates``: the bodies that can be held (blocks); None: any body.
    """
    need = grip_force_n * min_fraction
    left, right = finger_forces(left_contacts), finger_forces(right_contacts)
    best, best_force = None, 0.0
    for body, force in left.items():
        if candidates is not None and body not in candidates:
            continue
        both = min(force, right.get(body, 0.0))
        if both >= need and both > best_force:
            best, best_force = body, both
    return best
