"""Command-line tools: ``pose`` (where is an abstract position) and ``draw_world`` (a picture).

Exit status: 0 success, 2 bad input (an unknown atom or frame, a bad world or state file).
"""

import argparse
import json
import math
import os
import sys

from shoring_common.cli_output import stdout_closed, write_stdout
from shoring_common.terms import TermSyntaxError, parse_atom
from shoring_common.yamldoc import YamlDocument, YamlFileError, read_text

from .grounding import Grounding, GroundingError
from .world import WorldFileError, load_world

EXIT_OK, EXIT_BAD_INPUT = 0, 2
DRAW_SUFFIXES = (".png", ".svg", ".pdf")


class StateFileError(YamlFileError):
    """A state file is malformed."""


def load_state_atoms(path):
    """Atoms of a state file: a mapping whose key ``state`` lists atoms, one per line."""
    doc = YamlDocument(read_text(path, StateFileError), path, StateFileError)
    doc.check_keys((), {"state"})
    items = doc.get(("state",))
    if not isinstance(items, list):
        raise doc.error(("state",), "must be a list of atoms such as block(a,tower,1,1)")
    atoms = []
    for i, text in enumerate(items):
        try:
            atoms.append(parse_atom(str(text)))
        except TermSyntaxError as error:
            raise doc.error(("state", i), str(error)) from None
    return atoms


def _fail(prog, error):
    print(f"{prog}: {error}", file=sys.stderr)
    return EXIT_BAD_INPUT


def pose_main(argv=None):
    parser = argparse.ArgumentParser(
        prog="pose",
        description="Print the pose of an abstract position, e.g. 'block(a,tower,1,1)', "
        "'position(tower,n,2)', 'tpos(t1,2,north,1)', 'mpos(t1,1)', 'hpos(h1,3)' or a frame.",
    )
    parser.add_argument("world", help="world description (YAML)")
    parser.add_argument("atom", help="the position (an atom or a frame name)")
    parser.add_argument("--in", dest="frame", help="express the pose in this frame (or atom)")
    parser.add_argument(
        "--state", help="state file (YAML, key state: atoms) giving level directions"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    try:
        grounding = Grounding(load_world(args.world))
        directions = {}
        if args.state:
            directions = grounding.ground_state(load_state_atoms(args.state)).directions
        target = grounding.resolve(args.atom, directions)
        reference = (
            grounding.resolve(args.frame, directions) if args.frame else grounding.world.frame
        )
        pose = grounding.pose(target, relative_to=reference)
    except (WorldFileError, StateFileError, GroundingError) as error:
        return _fail("pose", error)
    summary = {"atom": args.atom, "frame": target, "relative_to": reference, **pose.as_dict()}
    q = summary["quaternion"]
    text = (
        json.dumps(summary)
        if args.json
        else f"{args.atom} (frame {target}) in {reference}:\n"
        f"  x {pose.x:.4f} m  y {pose.y:.4f} m  z {pose.z:.4f} m  yaw {pose.yaw:.4f} rad"
        f" ({math.degrees(pose.yaw):.1f} deg)\n"
        f"  quaternion x {q['x']:.4f}  y {q['y']:.4f}  z {q['z']:.4f}  w {q['w']:.4f}"
    )
    return EXIT_OK if write_stdout(text + "\n") else stdout_closed("pose")


def draw_main(argv=None):
    parser = argparse.ArgumentParser(prog="draw_world", description="Draw a world description.")
    parser.add_argument("world", help="world description (YAML)")
    parser.add_argument("out", help="output image (PNG, SVG or PDF by its suffix)")
    parser.add_argument("--state", help="state file (YAML, key state: atoms): draw placed blocks")
    args = parser.parse_args(argv)
    # matplotlib would add ".png" to a name without a suffix (a directory, ""): another file
    suffix = os.path.splitext(args.out)[1].lower()
    if os.path.isdir(args.out) or suffix not in DRAW_SUFFIXES:
        return _fail(
            "draw_world",
            f"output {args.out!r}: give a file name ending in {', '.join(DRAW_SUFFIXES)}",
        )
    try:
        grounding = Grounding(load_world(args.world))
        state = grounding.ground_state(load_state_atoms(args.state)) if args.state else None
    except (WorldFileError, StateFileError, GroundingError) as error:
        return _fail("draw_world", error)
    from .draw import draw_world  # matplotlib only when drawing

    try:
        draw_world(grounding, args.out, state)
    except (OSError, ValueError) as error:
        return _fail("draw_world", f"cannot write {args.out}: {error}")
    # The picture is written; a closed standard output only loses this line.
    write_stdout(f"draw_world: wrote {args.out}\n")
    return EXIT_OK
