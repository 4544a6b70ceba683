"""tf2 transforms and rviz markers of a grounded world (message construction, no rospy calls)."""

import numpy as np
from geometry_msgs.msg import Point, TransformStamped, Vector3
from geometry_msgs.msg import Pose as PoseMsg
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker

from ..transforms import quaternion_of

LEVEL_COLOURS = [(0.55, 0.34, 0.29), (0.74, 0.74, 0.13), (0.09, 0.75, 0.81), (0.89, 0.47, 0.76)]


def transform_msg(parent, child, matrix, stamp):
    msg = TransformStamped()
    msg.header.frame_id = parent
    msg.header.stamp = stamp
    msg.child_frame_id = child
    msg.transform.translation.x, msg.transform.translation.y, msg.transform.translation.z = (
        float(v) for v in matrix[:3, 3]
    )
    q = quaternion_of(matrix)
    msg.transform.rotation.x, msg.transform.rotation.y = q[0], q[1]
    msg.transform.rotation.z, msg.transform.rotation.w = q[2], q[3]
    return msg


def static_transforms(grounding, stamp):
    """Every fixed frame of the world: areas, t1, h1, tower slots, robot positions, heap slots."""
    return [
        transform_msg(parent, child, local, stamp)
        for child, (parent, local) in grounding.frames.items()
    ]


def block_transforms(grounding, grounded_state, stamp):
    """block_<name> frames: each under the slot (or gripper) frame it occupies."""
    return [
        transform_msg(placement.frame, grounding.block_frame(block), np.eye(4), stamp)
        for block, placement in sorted(grounded_state.blocks.items())
    ]


def pose_msg(pose, msg=None):
    """A grounding Pose as geometry_msgs/Pose (filling ``msg`` when given)."""
    msg = PoseMsg() if msg is None else msg
    msg.position.x, msg.position.y, msg.position.z = pose.position
    q = pose.quaternion
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = q
    return msg


def marker(kind, ns, marker_id, frame, stamp, pose=None):
    """A Marker to ADD; identity orientation unless ``pose`` is given."""
    result = Marker(type=kind, ns=ns, id=marker_id, action=Marker.ADD)
    result.header.frame_id = frame
    result.header.stamp = stamp
    result.pose.orientation.w = 1.0
    if pose is not None:
        pose_msg(pose, result.pose)
    return result


def markers(grounding, grounded_state, stamp):
    """Blocks (cubes), free tower slots (outlines), robot positions (arrows), labels, the pole."""
    world = grounding.world
    width, length, height = world.block_size_m
    fixed = world.frame
    result = []
    occupied = {p.frame for p in grounded_state.blocks.values()}
    clear = Marker(action=Marker.DELETEALL)  # slots come and go: start from an empty display
    clear.header.frame_id = fixed
    result.append(clear)
    for i, (block, placement) in enumerate(sorted(grounded_state.blocks.items())):
        if placement.pose is None:
            continue
        cube = marker(Marker.CUBE, "blocks", i, fixed, stamp, placement.pose)
        cube.scale = Vector3(width, length, height)
        level = max(1, int(round(placement.pose.z / height + 0.5)))
        r, g, b = (
            LEVEL_COLOURS[(level - 1) % len(LEVEL_COLOURS)]
            if placement.where == "tower"
            else (0.82, 0.71, 0.55)
        )
        cube.color = ColorRGBA(r, g, b, 1.0)
        result.append(cube)
        label = marker(Marker.TEXT_VIEW_FACING, "block_labels", i, fixed, stamp, placement.pose)
        label.pose.position.z += height
        label.scale.z = 0.08
        label.color = ColorRGBA(1.0, 1.0, 1.0, 1.0)
        label.text = block
        result.append(label)
    slot_id = 0
    for frame, (parent, _) in grounding.frames.items():
        if (
            parent != world.tower.name
            or not frame.startswith(f"{world.tower.name}_l")
            or frame in occupied
        ):
            continue
        outline = marker(Marker.LINE_STRIP, "tower_slots", slot_id, fixed, stamp)
        corners = [
            (-width / 2, -length / 2),
            (width / 2, -length / 2),
            (width / 2, length / 2),
            (-width / 2, length / 2),
            (-width / 2, -length / 2),
        ]
        matrix = grounding.world_matrix(frame)
        outline.points = [Point(*(matrix @ [u, v, -height / 2, 1.0])[:3]) for u, v in corners]
        outline.scale.x = 0.005
        east = "_east_" in frame
        outline.color = ColorRGBA(
            0.12 if east else 1.0, 0.47 if east else 0.5, 0.71 if east else 0.05, 0.5
        )
        result.append(outline)
        slot_id += 1
    robot_frames = [f for f in grounding.frames if f.startswith("mpos_")]
    for i, frame in enumerate(robot_frames):
        arrow = marker(Marker.ARROW, "robot_positions", i, fixed, stamp, grounding.pose(frame))
        arrow.scale = Vector3(0.3, 0.05, 0.05)
        arrow.color = ColorRGBA(0.17, 0.63, 0.17, 0.8)
        result.append(arrow)
    if world.tower.pole is not None:
        centre = grounding.pose(world.tower.name)
        pole = marker(Marker.CYLINDER, "pole", 0, fixed, stamp, centre)
        pole.pose.position.z = world.tower.pole.height_m / 2
        pole.scale = Vector3(
            2 * world.tower.pole.radius_m, 2 * world.tower.pole.radius_m, world.tower.pole.height_m
        )
        pole.color = ColorRGBA(0.3, 0.3, 0.3, 1.0)
        result.append(pole)
    return result
