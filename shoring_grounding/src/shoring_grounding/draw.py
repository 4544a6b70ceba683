"""A top view of a world description: areas, tower slots, robot positions, heap, placed blocks."""

import matplotlib

matplotlib.use("Agg")  # no display needed

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from .grounding import DIRECTION_NAMES  # noqa: E402

DIRECTION_COLOURS = {1: "tab:blue", 2: "tab:orange"}
LEVEL_COLOURS = ["#8c564b", "#bcbd22", "#17becf", "#e377c2", "#7f7f7f", "#2ca02c"]


def _corners(matrix, size_x, size_y):
    half = [(-size_x / 2, -size_y / 2), (size_x / 2, -size_y / 2)]
    half += [(size_x / 2, size_y / 2), (-size_x / 2, size_y / 2)]
    return [tuple((matrix @ [u, v, 0.0, 1.0])[:2]) for u, v in half]


def _robot(ax, grounding, frame, label, colour):
    pose = grounding.pose(frame)
    ax.add_patch(
        Polygon(_corners(pose.matrix, 0.5, 0.35), closed=True, fill=False, ec=colour, lw=0.8)
    )
    tip = pose.matrix @ [0.35, 0.0, 0.0, 1.0]
    ax.annotate(
        "",
        xy=(tip[0], tip[1]),
        xytext=(pose.x, pose.y),
        arrowprops={"arrowstyle": "->", "color": colour, "lw": 1.0},
    )
    ax.text(pose.x, pose.y, label, fontsize=6, color=colour, ha="center", va="center")


def draw_world(grounding, out_path, state=None):
    """Save a top view of the whole world (left) and of the tower close up (right)."""
    fig, (whole, close) = plt.subplots(1, 2, figsize=(14, 6), gridspec_kw={"width_ratios": [3, 2]})
    for ax in (whole, close):
        _draw_scene(ax, grounding, state)
    centre, reach = (
        grounding.pose(grounding.world.tower.name),
        grounding.world.tower.standoff_m + 0.5,
    )
    close.set_xlim(centre.x - reach, centre.x + reach)
    close.set_ylim(centre.y - reach, centre.y + reach)
    whole.set_title(f"tower {grounding.world.tower.name} and heap {grounding.world.heap.name}")
    close.set_title(
        f"tower {grounding.world.tower.name}: slots of both directions, robot positions"
    )
    whole.legend(loc="upper left", fontsize=7)
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.09, top=0.93, wspace=0.15)
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def _draw_scene(ax, grounding, state):
    world = grounding.world
    width, length, _ = world.block_size_m
    for area in world.areas.values():
        corner = grounding.world_matrix(area.name)
        x, y = area.size_m
        points = [tuple((corner @ [u, v, 0, 1])[:2]) for u, v in [(0, 0), (x, 0), (x, y), (0, y)]]
        ax.add_patch(Polygon(points, closed=True, fill=False, ls="--", ec="grey"))
        ax.text(*points[3], f" {area.name}", fontsize=8, color="grey", va="top")
    tower = world.tower
    for direction in (1, 2):
        for n in range(1, tower.blocks_per_level + 1):
            matrix = grounding.world_matrix(grounding.tower_slot_frame(1, direction, n))
            ax.add_patch(
                Polygon(
                    _corners(matrix, width, length),
                    closed=True,
                    fill=False,
                    ec=DIRECTION_COLOURS[direction],
                    lw=0.8,
                    label=f"tower slots, {DIRECTION_NAMES[direction]}" if n == 1 else None,
                )
            )
    if tower.pole is not None:
        centre = grounding.pose(tower.name)
        ax.add_patch(Circle((centre.x, centre.y), tower.pole.radius_m, color="black"))
    for n in range(1, tower.robot_positions + 1):
        _robot(ax, grounding, grounding.tower_robot_frame(n), str(n), "tab:green")
    for index in range(1, len(world.heap.slots) + 1):
        matrix = grounding.world_matrix(grounding.heap_slot_frame(index))
        ax.add_patch(
            Polygon(
                _corners(matrix, width, length), closed=True, fill=False, ec="tab:brown", lw=0.8
            )
        )
    for block in world.blocks:
        for i in range(1, world.heap.grab_positions + 1):
            _robot(ax, grounding, grounding.heap_robot_frame(block, i), f"{block}{i}", "tab:purple")
    if state is not None:
        _draw_state(ax, grounding, state, width, length)
    else:
        for block in world.blocks:
            pose = grounding.pose(grounding.heap_slot_frame(world.heap_slot_of(block) + 1))
            ax.text(pose.x, pose.y, block, fontsize=8, ha="center", va="center")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel(f"x in {world.frame} [m]")
    ax.set_ylabel(f"y in {world.frame} [m]")
    ax.grid(True, lw=0.3)


def _draw_state(ax, grounding, state, width, length):
    for placement in state.blocks.values():
        if placement.pose is None:
            continue
        level = int(round(placement.pose.z / grounding.world.block_height_m + 0.5))
        colour = (
            LEVEL_COLOURS[(level - 1) % len(LEVEL_COLOURS)] if placement.where == "tower" else "tan"
        )
        ax.add_patch(
            Polygon(
                _corners(placement.pose.matrix, width, length),
                closed=True,
                fc=colour,
                ec="black",
                alpha=0.6,
                lw=0.8,
            )
        )
        label = f"{placement.block} L{level}" if placement.where == "tower" else placement.block
        ax.text(placement.pose.x, placement.pose.y, label, fontsize=7, ha="center", va="center")
    if state.robot is not None:
        ax.plot([state.robot.x], [state.robot.y], "o", ms=12, mfc="none", mec="red", label="robot")
