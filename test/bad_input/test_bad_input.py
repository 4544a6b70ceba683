"""The bad-input tier (issue 14): malformed input to every command-line tool and node start-up.

Each case is one row: the tool, its arguments (files made in a temporary directory), the
exit status it must give and a fragment its message must hold, naming the input. CLIs give
exit 2; nodes stop at start-up with a non-zero status. Nothing may crash, hang or print a
traceback. The node cases run against a rosmaster of their own on a free port.
"""

import os
import shutil
import signal
import socket
import subprocess
import time
import xmlrpc.client
from dataclasses import dataclass, field
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
TIMEOUT_S = 120  # a hang fails the case; generous for a loaded machine


def devel_lib():
    """The devel space's lib/ (the CMake target passes it; by hand: the sourced workspace)."""
    given = os.environ.get("SHORING_DEVEL_PREFIX")
    prefixes = [given] if given else os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep)
    for prefix in prefixes:
        if prefix and (Path(prefix) / "lib" / "shoring_nav" / "plan_path").exists():
            return Path(prefix) / "lib"
    pytest.skip("no devel space with the tools: source .catkin_ws/devel/setup.bash")


def tool(package, name):
    return str(devel_lib() / package / name)


# --- inputs -----------------------------------------------------------------------------------

PROBLEM = REPO / "shoring_task_planner/problems/shoring_table6_1_variant1.yaml"
WORLD = REPO / "shoring_grounding/config/thesis_example.yaml"
ROOM_MAP = REPO / "shoring_nav/test/data/room.yaml"
SCENARIO = REPO / "src/shoring_sim/scenarios/test_faults.yaml"
LWA4P_BUS = REPO / "shoring_can_driver/config/lwa4p_bus.yaml"
FORBOT_BUS = REPO / "shoring_can_driver/config/forbot_bus.yaml"


def edited(path, old, new):
    """A function making a copy of `path` in the case's directory with `old` replaced."""

    def make(tmp):
        text = Path(path).read_text()
        assert old in text, f"{old!r} not in {path}"
        out = tmp / Path(path).name
        out.write_text(text.replace(old, new, 1))
        return str(out)

    return make


def written(name, content):
    def make(tmp):
        out = tmp / name
        out.write_bytes(content if isinstance(content, bytes) else content.encode())
        return str(out)

    return make


def directory(tmp):
    return str(tmp)


def scenario(old, new):
    """The test scenario with absolute map and world paths, then `old` replaced."""

    def make(tmp):
        text = SCENARIO.read_text()
        scenarios = SCENARIO.parent
        text = text.replace("map: ../maps/", f"map: {scenarios.parent}/maps/")
        text = text.replace(
            "world: test_room_world.yaml", f"world: {scenarios}/test_room_world.yaml"
        )
        assert old in text, old
        out = tmp / "scenario.yaml"
        out.write_text(text.replace(old, new, 1))
        return str(out)

    return make


def map_with_image(yaml_extra, pgm):
    """A map description of image m.pgm (bytes `pgm`) with `yaml_extra` replacing nothing."""

    def make(tmp):
        (tmp / "m.pgm").write_bytes(pgm)
        out = tmp / "m.yaml"
        out.write_text(
            "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n" + yaml_extra
        )
        return str(out)

    return make


HUGE_PGM = b"P5\n50000 50000\n255\n" + bytes(1000)


@dataclass
class Case:
    name: str
    package: str
    program: str
    args: list  # strings, or functions of the case's directory returning a string
    status: int
    fragment: str
    params: dict = field(default_factory=dict)  # node cases: private parameters (any type)
    # CLI cases: "closed" runs the tool with standard output closed (`tool >&-`), "reader
    # leaves" with a reader that reads nothing and goes (`tool | head -c 0`)
    stdout: str = ""


POSITIONS = ["1", "1", "0", "2", "2", "0"]

CLI_CASES = [
    # plan: problem files and search bounds
    Case(
        "plan NaN height",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "height: 1", "height: .nan")],
        2,
        "tower.height",
    ),
    Case(
        "plan 1e8 robot positions",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "robot_positions: 4", "robot_positions: 100000000")],
        2,
        "tower.robot_positions",
    ),
    Case(
        "plan domain is a list",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "domain: shoring", "domain: [shoring]")],
        2,
        "'domain'",
    ),
    Case(
        "plan duplicate key",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "domain: shoring", "domain: shoring\ndomain: logistics")],
        2,
        "twice",
    ),
    Case(
        "plan typo",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "grab_positions: 1", "grab_positionz: 1")],
        2,
        "grab_positionz",
    ),
    Case(
        "plan not UTF-8",
        "shoring_task_planner",
        "plan",
        [written("p.yaml", b"name: \xff\n")],
        2,
        "not UTF-8",
    ),
    Case("plan directory", "shoring_task_planner", "plan", [directory], 2, "directory"),
    Case(
        "plan exploding aliases",
        "shoring_task_planner",
        "plan",
        [
            written(
                "p.yaml",
                "a: &a [1, 1]\n"
                + "".join(
                    f"{chr(98 + i)}: &{chr(98 + i)} [*{chr(97 + i)}, *{chr(97 + i)}]\n"
                    for i in range(20)
                ),
            )
        ],
        2,
        "p.yaml",
    ),
    Case(
        "plan deep nesting",
        "shoring_task_planner",
        "plan",
        [written("p.yaml", "a: " + "[" * 5000 + "]" * 5000 + "\n")],
        2,
        "p.yaml",
    ),
    Case(
        "plan --max-seconds nan",
        "shoring_task_planner",
        "plan",
        [str(PROBLEM), "--max-seconds", "nan"],
        2,
        "--max-seconds",
    ),
    Case(
        "plan --max-length abc",
        "shoring_task_planner",
        "plan",
        [str(PROBLEM), "--max-length", "abc"],
        2,
        "--max-length",
    ),
    # pose: world descriptions
    Case(
        "pose frame cycle",
        "shoring_grounding",
        "pose",
        [edited(WORLD, "  name: t1", "  name: tower_area"), "position(tower,n,1)"],
        2,
        "tower_area",
    ),
    Case(
        "pose name clash",
        "shoring_grounding",
        "pose",
        [edited(WORLD, "  name: h1", "  name: t1"), "position(tower,n,1)"],
        2,
        "heap.name",
    ),
    Case(
        "pose 1e8 levels",
        "shoring_grounding",
        "pose",
        [edited(WORLD, "max_levels: 4", "max_levels: 100000000"), "position(tower,n,1)"],
        2,
        "tower.max_levels",
    ),
    Case(
        "pose NaN standoff",
        "shoring_grounding",
        "pose",
        [edited(WORLD, "standoff_m: 0.9", "standoff_m: .nan"), "position(tower,n,1)"],
        2,
        "tower.standoff_m",
    ),
    Case(
        "pose infinite grasp offset",
        "shoring_grounding",
        "pose",
        [
            edited(WORLD, "grasp_height_offset_m: 0.0", "grasp_height_offset_m: .inf"),
            "position(tower,n,1)",
        ],
        2,
        "gripper.grasp_height_offset_m",
    ),
    # plan_path: maps and flags
    Case(
        "plan_path map is a directory",
        "shoring_nav",
        "plan_path",
        [directory, *POSITIONS],
        2,
        "not a regular file",
    ),
    Case(
        "plan_path PGM header 50000 x 50000 with 1 kB",
        "shoring_nav",
        "plan_path",
        [map_with_image("", HUGE_PGM), *POSITIONS],
        2,
        "50000 x 50000",
    ),
    Case(
        "plan_path resolution 1e-300",
        "shoring_nav",
        "plan_path",
        [edited(ROOM_MAP, "resolution: 0.05", "resolution: 1e-300"), *POSITIONS],
        2,
        "'resolution'",
    ),
    Case(
        "plan_path NaN origin",
        "shoring_nav",
        "plan_path",
        [edited(ROOM_MAP, "origin: [0.0, 0.0, 0.0]", "origin: [.nan, 0.0, 0.0]"), *POSITIONS],
        2,
        "'origin'",
    ),
    Case(
        "plan_path typo in the map",
        "shoring_nav",
        "plan_path",
        [edited(ROOM_MAP, "resolution:", "resolutoin:"), *POSITIONS],
        2,
        "'resolutoin'",
    ),
    Case(
        "plan_path --resolution 1e-5",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--resolution", "1e-5"],
        2,
        "--resolution",
    ),
    # a tolerance wider than the map is one (the search is bounded by the map), NaN is none
    Case(
        "plan_path --tolerance 1e300",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--tolerance", "1e300"],
        0,
        "path found",
    ),
    Case(
        "plan_path --tolerance nan",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--tolerance", "nan"],
        2,
        "--tolerance",
    ),
    Case(
        "plan_path --inflation-radius nan",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--inflation-radius", "nan"],
        2,
        "--inflation-radius",
    ),
    Case(
        "plan_path --inflation-radius 1e4",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--inflation-radius", "1e4"],
        2,
        "--inflation-radius",
    ),
    Case(
        "plan_path --cost-scaling-factor -1",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--cost-scaling-factor", "-1"],
        2,
        "--cost-scaling-factor",
    ),
    Case(
        "plan_path footprint of 1e6 m",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS, "--footprint", "[[1e6,0],[0,1e6],[-1e6,0]]"],
        2,
        "--footprint",
    ),
    Case(
        "plan_path NaN goal yaw",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), "1", "1", "0", "2", "2", "nan"],
        2,
        "GYAW",
    ),
    # plan_query: arm queries
    Case(
        "plan_query obstacle box of 1000 m",
        "shoring_arm",
        "plan_query",
        [
            "--pick",
            "0.5",
            "0",
            "0.1",
            "0",
            "--obstacle-box",
            "0.5",
            "0",
            "0.3",
            "1000",
            "1000",
            "1000",
        ],
        2,
        "octree cells",
    ),
    Case(
        "plan_query obstacle box of 1e8 m",
        "shoring_arm",
        "plan_query",
        ["--pick", "0.5", "0", "0.1", "0", "--obstacle-box", "0.5", "0", "0.3", "1e8", "1", "1"],
        2,
        "octree cells",
    ),
    Case(
        "plan_query --timeout nan",
        "shoring_arm",
        "plan_query",
        ["--pick", "0.5", "0", "0.1", "0", "--timeout", "nan"],
        2,
        "--timeout",
    ),
    Case(
        "plan_query --timeout 0",
        "shoring_arm",
        "plan_query",
        ["--pick", "0.5", "0", "0.1", "0", "--timeout", "0"],
        2,
        "--timeout",
    ),
    Case(
        "plan_query missing URDF",
        "shoring_arm",
        "plan_query",
        ["--pick", "0.5", "0", "0.1", "0", "--urdf", "/nonexistent/robot.urdf"],
        2,
        "/nonexistent/robot.urdf",
    ),
    # canopen_tool: bus URIs and numbers
    Case(
        "canopen_tool unknown bus scheme",
        "shoring_can_driver",
        "canopen_tool",
        ["bogus:x", "upload", "3", "0x1000", "0"],
        2,
        "BUS",
    ),
    Case(
        "canopen_tool node 300",
        "shoring_can_driver",
        "canopen_tool",
        ["virtual:x", "upload", "300", "0x1000", "0"],
        2,
        "NODE '300'",
    ),
    Case(
        "canopen_tool index 0x16040",
        "shoring_can_driver",
        "canopen_tool",
        ["virtual:x", "upload", "3", "0x16040", "0"],
        2,
        "INDEX '0x16040'",
    ),
    Case(
        "canopen_tool odd hex bytes",
        "shoring_can_driver",
        "canopen_tool",
        ["virtual:x", "download", "3", "0x1017", "0", "123"],
        2,
        "HEXBYTES",
    ),
    Case(
        "canopen_tool --timeout-ms -1",
        "shoring_can_driver",
        "canopen_tool",
        ["--timeout-ms", "-1", "virtual:x", "upload", "3", "0x1000", "0"],
        2,
        "--timeout-ms",
    ),
    Case(
        "canopen_tool replay of a directory",
        "shoring_can_driver",
        "canopen_tool",
        [lambda tmp: "replay:" + str(tmp), "nmt", "3", "start"],
        2,
        "not a regular file",
    ),
    Case(
        "canopen_tool replay of an empty log",
        "shoring_can_driver",
        "canopen_tool",
        [lambda tmp: "replay:" + written("empty.log", "")(tmp), "nmt", "3", "start"],
        2,
        "holds no frames",
    ),
    Case(
        "canopen_tool replay with NaN stamps",
        "shoring_can_driver",
        "canopen_tool",
        [
            lambda tmp: "replay:" + written("nan.log", "(nan) can0 123#00\n")(tmp),
            "nmt",
            "3",
            "start",
        ],
        2,
        "time stamp 'nan'",
    ),
    # check_scenario: scenario files
    Case(
        "check_scenario NaN robot start",
        "shoring_sim",
        "check_scenario",
        [scenario("x: 22.3", "x: .nan")],
        2,
        "robot_start",
    ),
    Case(
        "check_scenario typo",
        "shoring_sim",
        "check_scenario",
        [scenario("faults:", "faultz:")],
        2,
        "faultz",
    ),
    Case("check_scenario directory", "shoring_sim", "check_scenario", [directory], 2, "directory"),
    Case(
        "check_scenario closed stdout",
        "shoring_sim",
        "check_scenario",
        [str(SCENARIO)],
        2,
        "standard output is closed",
        stdout="closed",
    ),
    # the second sweep (issue 14): a start the problem does not have, a name that is no
    # text, output nobody can read, a picture under another name than the one given
    Case(
        "plan robot start 99 of 4",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "robot_start: position(tower,n,1)", "robot_start: position(tower,n,99)")],
        2,
        "tower.robot_start",
    ),
    Case(
        "plan name is a list",
        "shoring_task_planner",
        "plan",
        [edited(PROBLEM, "name: shoring_table6_1_variant1", "name: [1, 2]")],
        2,
        "'name'",
    ),
    Case(
        "plan closed stdout",
        "shoring_task_planner",
        "plan",
        [str(PROBLEM)],
        2,
        "standard output is closed",
        stdout="closed",
    ),
    Case(
        "make_problem closed stdout",
        "shoring_task_planner",
        "make_problem",
        ["--levels", "2", "-"],
        2,
        "standard output is closed",
        stdout="closed",
    ),
    Case(
        "make_problem reader leaves",
        "shoring_task_planner",
        "make_problem",
        ["--levels", "2", "-"],
        0,
        "",
        stdout="reader leaves",
    ),
    Case(
        "pose closed stdout",
        "shoring_grounding",
        "pose",
        [str(WORLD), "block(a,tower,1,1)"],
        2,
        "standard output is closed",
        stdout="closed",
    ),
    Case(
        "pose reader leaves",
        "shoring_grounding",
        "pose",
        [str(WORLD), "block(a,tower,1,1)", "--json"],
        0,
        "",
        stdout="reader leaves",
    ),
    Case(
        "draw_world into a directory",
        "shoring_grounding",
        "draw_world",
        [str(WORLD), directory],
        2,
        "give a file name ending in .png",
    ),
    Case(
        "plan_query configuration file a directory",
        "shoring_arm",
        "plan_query",
        ["--pick", "0.8", "0", "0.05", "0", "--config", directory],
        2,
        "not a regular file",
    ),
    Case(
        "plan_query block 1e300 m away",
        "shoring_arm",
        "plan_query",
        ["--pick", "1e300", "0", "0.05", "0"],
        2,
        "beyond",
    ),
    Case(
        "plan_query closed stdout",
        "shoring_arm",
        "plan_query",
        ["--pick", "0.8", "0", "0.05", "0", "--timeout", "0.5"],
        2,
        "standard output is closed",
        stdout="closed",
    ),
    Case(
        "plan_path closed stdout",
        "shoring_nav",
        "plan_path",
        [str(ROOM_MAP), *POSITIONS],
        2,
        "standard output is closed",
        stdout="closed",
    ),
    Case(
        "draw_world into an empty name",
        "shoring_grounding",
        "draw_world",
        [str(WORLD), ""],
        2,
        "give a file name ending in .png",
    ),
]


def run(argv, env=None):
    try:
        proc = subprocess.run(
            argv, capture_output=True, text=True, errors="replace", timeout=TIMEOUT_S, env=env
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"{argv[0]} hung (no exit within {TIMEOUT_S} s)")
    return proc.returncode, proc.stdout + proc.stderr


def resolve(args, tmp):
    return [a(tmp) if callable(a) else a for a in args]


@pytest.mark.parametrize("case", CLI_CASES, ids=[c.name for c in CLI_CASES])
def test_cli_refuses_bad_input(case, tmp_path):
    argv = [tool(case.package, case.program), *resolve(case.args, tmp_path)]
    if case.stdout == "closed":
        argv = ["sh", "-c", 'exec "$@" >&-', "sh", *argv]
    elif case.stdout == "reader leaves":
        # the tool's status, not head's; the tool's standard error is what is checked
        argv = ["bash", "-c", 'set -o pipefail; "$@" | head -c 0', "bash", *argv]
    status, output = run(argv)
    assert "Traceback" not in output, output
    assert status == case.status, f"exit {status}, expected {case.status}: {output}"
    assert case.fragment in output, f"{case.fragment!r} not in: {output}"


# --- node start-up ----------------------------------------------------------------------------


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def master(tmp_path_factory):
    """A rosmaster of our own; yields the environment for nodes that use it."""
    if not shutil.which("rosmaster"):
        pytest.skip("no rosmaster on PATH: source .catkin_ws/devel/setup.bash")
    port = free_port()
    env = dict(os.environ)
    env.update(
        ROS_MASTER_URI=f"http://127.0.0.1:{port}",
        ROS_IP="127.0.0.1",
        ROS_HOME=str(tmp_path_factory.mktemp("ros_home")),
    )
    proc = subprocess.Popen(
        ["rosmaster", "--core", "-p", str(port)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    proxy = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
    deadline = time.monotonic() + 60
    while True:
        try:
            proxy.getSystemState("/bad_input")
            break
        except OSError:
            if time.monotonic() > deadline or proc.poll() is not None:
                proc.kill()
                pytest.fail("rosmaster did not start")
            time.sleep(0.2)
    yield env, proxy
    os.killpg(proc.pid, signal.SIGTERM)
    proc.wait(timeout=30)


NODE_CASES = [
    Case(
        "arm_driver NaN velocity limit",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "max_velocity_rad_s",
        {
            "simulate": True,
            "bus_config": edited(LWA4P_BUS, "max_velocity_rad_s: 1.26", "max_velocity_rad_s: .nan"),
        },
    ),
    Case(
        "arm_driver NaN minimum position",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "min_position_rad",
        {
            "simulate": True,
            "bus_config": edited(
                LWA4P_BUS, "min_position_rad: -2.95, max", "min_position_rad: .nan, max"
            ),
        },
    ),
    Case(
        "arm_driver limits wider than the URDF",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "wider than",
        {
            "simulate": True,
            "bus_config": edited(
                LWA4P_BUS, "min_position_rad: -2.95, max", "min_position_rad: -4.0, max"
            ),
        },
    ),
    Case(
        "arm_driver speed above the URDF",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "is above",
        {
            "simulate": True,
            "bus_config": edited(LWA4P_BUS, "max_velocity_rad_s: 1.26", "max_velocity_rad_s: 12.5"),
        },
    ),
    Case(
        "arm_driver master id of a drive",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "master's",
        {
            "simulate": True,
            "bus_config": edited(LWA4P_BUS, "master_node_id: 127", "master_node_id: 5"),
        },
    ),
    Case(
        "arm_driver master id 259",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "master_node_id",
        {
            "simulate": True,
            "bus_config": edited(LWA4P_BUS, "master_node_id: 127", "master_node_id: 259"),
        },
    ),
    Case(
        "arm_driver typo in the bus configuration",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "sync_periode_ms",
        {
            "simulate": True,
            "bus_config": edited(LWA4P_BUS, "sync_period_ms: 50", "sync_periode_ms: 50"),
        },
    ),
    Case(
        "arm_driver NaN heartbeat factor parameter",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "heartbeat_timeout_factor",
        {"simulate": True, "heartbeat_timeout_factor": float("nan")},
    ),
    Case(
        "arm_driver NaN goal tolerance parameter",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "goal_tolerance_rad",
        {"simulate": True, "goal_tolerance_rad": float("nan")},
    ),
    Case(
        "arm_driver replay of a directory",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "not a regular file",
        {"bus": lambda tmp: "replay:" + str(tmp)},
    ),
    Case(
        "arm_driver replay of an empty log",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "holds no frames",
        {"bus": lambda tmp: "replay:" + written("e.log", "")(tmp)},
    ),
    Case(
        "arm_driver negative replay speed",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "replay_speed",
        {
            "bus": lambda tmp: "replay:" + written("o.log", "(1.0) can0 123#00\n")(tmp),
            "replay_speed": -1.0,
        },
    ),
    Case(
        "arm_driver replay speed below 0.001 on a simulated bus",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "replay_speed is 1e-04: give 0 (as fast as possible) or a speed factor in [0.001, 1e+06]",
        {"simulate": True, "replay_speed": 0.0001},
    ),
    Case(
        "arm_driver replay speed above 1e6",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "replay_speed is 1e+07",
        {
            "bus": lambda tmp: "replay:" + written("f.log", "(1.0) can0 123#00\n")(tmp),
            "replay_speed": 1e7,
        },
    ),
    Case(
        "base_driver wheel speed above the drives'",
        "shoring_can_driver",
        "base_driver",
        [],
        1,
        "max_wheel_speed_rad_s",
        {"simulate": True, "max_wheel_speed_rad_s": 1000.0},
    ),
    Case(
        "base_driver negative wheel radius",
        "shoring_can_driver",
        "base_driver",
        [],
        1,
        "wheel_radius_m",
        {"simulate": True, "wheel_radius_m": -0.1},
    ),
    Case(
        "base_driver infinite speed in the bus configuration",
        "shoring_can_driver",
        "base_driver",
        [],
        1,
        "max_velocity_rad_s",
        {
            "simulate": True,
            "bus_config": edited(
                FORBOT_BUS, "max_velocity_rad_s: 12.0", "max_velocity_rad_s: .inf"
            ),
        },
    ),
    Case(
        "map_server map is a directory",
        "shoring_nav",
        "map_server",
        [directory],
        1,
        "not a regular file",
    ),
    Case(
        "map_server PGM header 50000 x 50000",
        "shoring_nav",
        "map_server",
        [map_with_image("", HUGE_PGM)],
        1,
        "50000 x 50000",
    ),
    Case(
        "map_server frame a number",
        "shoring_nav",
        "map_server",
        [str(ROOM_MAP)],
        1,
        "frame_id must be a non-empty frame name",
        {"frame_id": 5},
    ),
    Case(
        "map_server NaN origin",
        "shoring_nav",
        "map_server",
        [edited(ROOM_MAP, "origin: [0.0, 0.0, 0.0]", "origin: [.nan, 0.0, 0.0]")],
        1,
        "'origin'",
    ),
    Case(
        "arm_planner missing URDF path",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "/nonexistent/robot.urdf",
        {"urdf_path": "/nonexistent/robot.urdf"},
    ),
    Case(
        "arm_planner URDF path a number",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "~urdf_path must be a file path",
        {"urdf_path": 5},
    ),
    Case(
        "arm_planner URDF path a directory",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "not a regular file",
        {"urdf_path": directory},
    ),
    Case(
        "arm_planner octree resolution 0",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "octree_resolution_m",
        {"octree_resolution_m": 0.0},
    ),
    Case(
        "arm_planner NaN octree resolution",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "octree_resolution_m",
        {"octree_resolution_m": float("nan")},
    ),
    Case(
        "arm_planner planning time 0",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "planning_timeout_s",
        {"planning_timeout_s": 0.0},
    ),
    Case(
        "arm_planner NaN planning time",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "planning_timeout_s",
        {"planning_timeout_s": float("nan")},
    ),
    Case(
        "arm_planner planning time a text",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "planning_timeout_s must be a number",
        {"planning_timeout_s": "long"},
    ),
    Case(
        "arm_planner gripper opening above 0.5 m",
        "shoring_arm",
        "arm_planner",
        [],
        2,
        "gripper_open_m is 2: give a finite number in [0.001, 0.5]",
        {"gripper_open_m": 2},
    ),
    # the second sweep (issue 14): parameters that were read late, silently or not at all
    Case(
        "planner_node NaN max_seconds",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~max_seconds",
        {"problem_file": str(PROBLEM), "max_seconds": float("nan")},
    ),
    Case(
        "planner_node max_length abc",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~max_length",
        {"problem_file": str(PROBLEM), "max_length": "abc"},
    ),
    Case(
        "planner_node without parameters",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~problem_file",
    ),
    Case(
        "planner_node problem_file a number",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~problem_file must be a file path",
        {"problem_file": 5},
    ),
    Case(
        "planner_node problem twice",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "both set",
        {"problem_file": str(PROBLEM), "problem": {"domain": "shoring"}},
    ),
    Case(
        "planner_node NaN answer timeout",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~answer_timeout_s",
        {
            "problem_file": str(PROBLEM),
            "geometric_check_action": "/nobody",
            "answer_timeout_s": float("nan"),
        },
    ),
    Case(
        "planner_node cache_checks a text",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~cache_checks",
        {"problem_file": str(PROBLEM), "cache_checks": "maybe"},
    ),
    Case(
        "planner_node pid with 0 workers",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~workers",
        {"problem_file": str(PROBLEM), "search": "pid", "workers": 0},
    ),
    Case(
        "planner_node workers for id",
        "shoring_task_planner",
        "planner_node",
        [],
        2,
        "~workers: applies to ~search pid",
        {"problem_file": str(PROBLEM), "search": "id", "workers": 2},
    ),
    Case(
        "executor shutdown_on_finish the text false",
        "shoring_grounding",
        "executor",
        [],
        2,
        "~shutdown_on_finish",
        {
            "world_file": str(REPO / "launch/config/mission_world.yaml"),
            "problem_file": str(
                REPO / "shoring_task_planner/problems/shoring_table6_1_variant4.yaml"
            ),
            "shutdown_on_finish": "false",
        },
    ),
    Case(
        "world_model publish rate 0",
        "shoring_grounding",
        "world_model",
        [],
        2,
        "~publish_rate_hz",
        {"world_file": str(WORLD), "publish_rate_hz": 0},
    ),
    Case(
        "world_model initial state a number",
        "shoring_grounding",
        "world_model",
        [],
        2,
        "~initial_state",
        {"world_file": str(WORLD), "initial_state": 5},
    ),
    Case(
        "dispatcher NaN plan tolerance",
        "shoring_grounding",
        "dispatcher",
        [],
        2,
        "~plan_tolerance_m",
        {"world_file": str(WORLD), "global_frame": "world", "plan_tolerance_m": float("nan")},
    ),
    Case(
        "dispatcher status timeout 0",
        "shoring_grounding",
        "dispatcher",
        [],
        2,
        "~status_timeout_s",
        {"world_file": str(WORLD), "global_frame": "world", "status_timeout_s": 0.0},
    ),
    Case(
        "dispatcher move timeout within move_base's recoveries",
        "shoring_grounding",
        "dispatcher",
        [],
        2,
        "~move_timeout_s 100 s would end a move while move_base",
        {"world_file": str(WORLD), "global_frame": "world", "move_timeout_s": 100.0},
    ),
    Case(
        "dispatcher NaN planner patience of move_base",
        "shoring_grounding",
        "dispatcher",
        [],
        2,
        "mb/planner_patience",
        {
            "world_file": str(WORLD),
            "global_frame": "world",
            "move_base_params": "~mb",
            "mb": {"planner_patience": float("nan")},
        },
    ),
    Case(
        "move_base NaN controller frequency",
        "shoring_nav",
        "move_base",
        [],
        1,
        "controller_frequency",
        {"controller_frequency": float("nan")},
    ),
    Case(
        "localization NaN odometry noise",
        "shoring_nav",
        "localization",
        [],
        1,
        "odom_alpha1",
        {"odom_alpha1": float("nan")},
    ),
    Case(
        "localization no particles",
        "shoring_nav",
        "localization",
        [],
        1,
        "min_particles",
        {"min_particles": 0},
    ),
    Case(
        "localization negative initial variance",
        "shoring_nav",
        "localization",
        [],
        1,
        "initial_cov_xx",
        {"initial_cov_xx": -1.0},
    ),
    Case(
        "localization particle count a text",
        "shoring_nav",
        "localization",
        [],
        1,
        "max_particles",
        {"max_particles": "many"},
    ),
    Case(
        "localization particle count a fraction",
        "shoring_nav",
        "localization",
        [],
        1,
        "min_particles is 10.5: give an integer in [1, 1000000]",
        {"min_particles": 10.5},
    ),
    Case(
        "localization frame a number",
        "shoring_nav",
        "localization",
        [],
        1,
        "global_frame_id must be a text",
        {"global_frame_id": 5},
    ),
    Case(
        "localization NaN transform tolerance",
        "shoring_nav",
        "localization",
        [],
        1,
        "transform_tolerance is nan: give a finite number in [0, 100]",
        {"transform_tolerance": float("nan")},
    ),
    Case(
        "base_driver NaN boot retry period",
        "shoring_can_driver",
        "base_driver",
        [],
        1,
        "init_retry_period_s",
        {"simulate": True, "init_retry_period_s": float("nan")},
    ),
    Case(
        "gripper_driver NaN force limit",
        "shoring_can_driver",
        "gripper_driver",
        [],
        1,
        "max_force_n",
        {"simulate": True, "max_force_n": float("nan")},
    ),
    Case(
        "gripper_driver publish rate 0",
        "shoring_can_driver",
        "gripper_driver",
        [],
        1,
        "publish_rate_hz",
        {"simulate": True, "publish_rate_hz": 0.0},
    ),
    Case(
        "gripper_driver CAN id beyond 11 bits",
        "shoring_can_driver",
        "gripper_driver",
        [],
        1,
        "command_can_id",
        {"simulate": True, "command_can_id": 0x800},
    ),
    Case(
        "gripper_driver negative homing retry",
        "shoring_can_driver",
        "gripper_driver",
        [],
        1,
        "home_retry_s",
        {"simulate": True, "home_retry_s": -1.0},
    ),
    Case(
        "device_simulator NaN speed factor",
        "shoring_can_driver",
        "device_simulator",
        [],
        1,
        "sim_speed_factor",
        {"bus": "udp:47999/bad_input", "sim_speed_factor": float("nan")},
    ),
    Case(
        "lms100_simulator address that does not resolve",
        "shoring_lms100",
        "lms100_simulator",
        [],
        1,
        "cannot listen on no.such.host.invalid",
        {"bind_address": "no.such.host.invalid", "port": 0},
    ),
    Case(
        "lms100_simulator fractional port",
        "shoring_lms100",
        "lms100_simulator",
        [],
        1,
        "give an integer",
        {"port": 2111.7},
    ),
    Case(
        "shoring_sim scenario a number",
        "shoring_sim",
        "sim_node",
        [],
        2,
        "a file path must be a text",
        {"scenario": 5},
    ),
    Case(
        "shoring_sim URDF a directory",
        "shoring_sim",
        "sim_node",
        [],
        2,
        "~urdf_file",
        {"scenario": str(SCENARIO), "urdf_file": directory},
    ),
    Case(
        "shoring_sim empty URDF",
        "shoring_sim",
        "sim_node",
        [],
        2,
        "Cannot load URDF file",
        {"scenario": str(SCENARIO), "urdf_file": written("empty.urdf", "")},
    ),
    Case(
        "lms100 port a text",
        "shoring_lms100",
        "lms100",
        [],
        1,
        "port must be a number",
        {"host": "127.0.0.1", "port": "http"},
    ),
    Case(
        "lms100 range a text",
        "shoring_lms100",
        "lms100",
        [],
        1,
        "range_max_m must be a number",
        {"host": "127.0.0.1", "range_max_m": "far"},
    ),
    # a parameter of the wrong type is refused by name, never read as its default
    Case(
        "arm_driver simulate a text",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "simulate must be true or false",
        {"simulate": "yes"},
    ),
    Case(
        "base_driver wheel joints a text",
        "shoring_can_driver",
        "base_driver",
        [],
        1,
        "left_wheel_joints must be a list of texts",
        {"simulate": True, "left_wheel_joints": "wheel_front_left_joint"},
    ),
    Case(
        "gripper_driver homing fault a number",
        "shoring_can_driver",
        "gripper_driver",
        [],
        1,
        "sim_homing_fault must be a text",
        {"simulate": True, "sim_homing_fault": 3},
    ),
    Case(
        "device_simulator bus configuration a number",
        "shoring_can_driver",
        "device_simulator",
        [],
        1,
        "bus_config must be a text",
        {"bus": lambda tmp: f"udp:{free_port()}/bad_input", "bus_config": 7},
    ),
    Case(
        "diff_drive_sim scan rate NaN",
        "shoring_nav",
        "diff_drive_sim",
        [],
        1,
        "scan_rate is",
        {"world": str(ROOM_MAP), "scan_rate": float("nan")},
    ),
    Case(
        "diff_drive_sim base frame a number",
        "shoring_nav",
        "diff_drive_sim",
        [],
        1,
        "base_frame must be a text",
        {"world": str(ROOM_MAP), "base_frame": 5},
    ),
    Case(
        "lms100 echo a number",
        "shoring_lms100",
        "lms100",
        [],
        1,
        "echo must be a text",
        {"host": "127.0.0.1", "echo": 2},
    ),
    Case(
        "lms100 frame_id a list",
        "shoring_lms100",
        "lms100",
        [],
        1,
        "frame_id must be a text",
        {"host": "127.0.0.1", "frame_id": ["laser_link"]},
    ),
    # whole numbers are whole before they are narrowed, never rounded or truncated
    Case(
        "lms100 fractional port",
        "shoring_lms100",
        "lms100",
        [],
        1,
        "port is 2111.7: give an integer in [1, 65535]",
        {"host": "127.0.0.1", "port": 2111.7},
    ),
    Case(
        "diff_drive_sim fractional beam count",
        "shoring_nav",
        "diff_drive_sim",
        [],
        1,
        "laser_beams is 540.5: give an integer",
        {"world": str(ROOM_MAP), "laser_beams": 540.5},
    ),
    Case(
        "diff_drive_sim box of texts",
        "shoring_nav",
        "diff_drive_sim",
        [],
        1,
        "boxes: give [[x, y, yaw, size_x, size_y], ...]; box 0 holds no number",
        {"world": str(ROOM_MAP), "boxes": [["left", 0.0, 0.0, 1.0, 1.0]]},
    ),
    Case(
        "diff_drive_sim NaN box",
        "shoring_nav",
        "diff_drive_sim",
        [],
        1,
        "box 0 is out of range or not finite",
        {"world": str(ROOM_MAP), "boxes": [[float("nan"), 0.0, 0.0, 1.0, 1.0]]},
    ),
    Case(
        "gripper_driver fractional homing failures",
        "shoring_can_driver",
        "gripper_driver",
        [],
        1,
        "sim_homing_failures is 1.5: give an integer",
        {"simulate": True, "sim_homing_failures": 1.5},
    ),
    Case(
        "device_simulator one CAN id for command and reply",
        "shoring_can_driver",
        "device_simulator",
        [],
        1,
        "must be two different identifiers",
        {
            "bus": lambda tmp: f"udp:{free_port()}/bad_input",
            "gripper_command_can_id": 0x300,
            "gripper_reply_can_id": 0x300,
        },
    ),
    Case(
        "arm_driver heartbeat factor a text",
        "shoring_can_driver",
        "arm_driver",
        [],
        1,
        "heartbeat_timeout_factor must be a number",
        {"simulate": True, "heartbeat_timeout_factor": "high"},
    ),
]


@pytest.mark.parametrize("case", NODE_CASES, ids=[c.name for c in NODE_CASES])
def test_node_stops_at_start_up_naming_the_parameter(case, master, tmp_path):
    env, proxy = master
    node = "bad_input_" + "".join(ch if ch.isalnum() else "_" for ch in case.name)
    proxy.deleteParam("/bad_input", "/" + node)  # nothing left from an earlier case
    for key, value in case.params.items():
        value = value(tmp_path) if callable(value) else value
        code, message, _ = proxy.setParam("/bad_input", f"/{node}/{key}", value)
        assert code == 1, message
    argv = [tool(case.package, case.program), *resolve(case.args, tmp_path), f"__name:={node}"]
    status, output = run(argv, env)
    assert "Traceback" not in output, output
    assert status != 0, f"{case.program} kept running or exited 0: {output}"
    assert status == case.status, f"exit {status}, expected {case.status}: {output}"
    assert case.fragment in output, f"{case.fragment!r} not in: {output}"


def test_canopen_tool_upload_with_stdout_closed_keeps_the_value_on_stderr(master):
    """A live upload from simulated drives (device_simulator on a bus shared by processes):
    with standard output closed the value is not lost at exit but printed on stderr, exit 2."""
    env, _ = master
    bus = f"udp:{free_port()}/bad_input_upload"
    simulator = subprocess.Popen(
        [
            tool("shoring_can_driver", "device_simulator"),
            "__name:=bad_input_upload_drives",
            f"_bus:={bus}",
            f"_bus_config:={LWA4P_BUS}",
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        upload = [tool("shoring_can_driver", "canopen_tool"), bus, "upload", "3", "0x1000", "0"]
        deadline = time.monotonic() + TIMEOUT_S
        while True:  # until the simulated drives answer
            status, output = run(upload)
            if status == 0 or time.monotonic() > deadline or simulator.poll() is not None:
                break
            time.sleep(0.5)
        assert status == 0, f"no upload from the simulated drive: {output}"
        value = output.strip()
        assert value.startswith("0x1000/0: 4 bytes: "), value
        status, output = run(["sh", "-c", 'exec "$@" >&-', "sh", *upload])
        assert status == 2, f"exit {status}: {output}"
        assert "standard output is closed" in output, output
        assert value in output, f"the uploaded value {value!r} is lost: {output}"
    finally:
        os.killpg(simulator.pid, signal.SIGTERM)
        simulator.wait(timeout=30)
