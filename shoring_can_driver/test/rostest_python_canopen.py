#!/usr/bin/python3
"""python-canopen, an independent CANopen stack, against shoring_can_driver on a `udp:` bus:
as the master of device_simulator's drives (SDO expedited, segmented, both ways, aborts, NMT,
heartbeat, boot-up, CiA 402 statusword), and as a device (LocalNode) that our master's SDO
client (canopen_tool) reads and writes."""

import glob
import os
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
try:
    import canopen
except ImportError as missing:
    # rostest starts this script with ROS's /usr/bin/python3; python-canopen is in the
    # workspace's virtual environment (deps/requirements.txt), beside the source space.
    sites = glob.glob(os.path.join(HERE, "../../.venv/lib/python3*/site-packages"))
    if not sites:
        raise ImportError(
            "python-canopen not found: run `make venv` (deps/requirements.txt)"
        ) from missing
    sys.path.append(os.path.abspath(sites[0]))
    import canopen
from canopen import objectdictionary as odict  # noqa: E402
from udp_can_bus import UdpCanBus  # noqa: E402


def variable(index, sub, name, data_type, access="rw"):
    v = odict.ODVariable(name, index, sub)
    v.data_type = data_type
    v.access_type = access
    return v


def drive_dictionary():
    """What python-canopen needs to know of a simulated PowerBall joint (CiA 301/402)."""
    od = odict.ObjectDictionary()
    od.add_object(variable(0x1000, 0, "Device type", odict.UNSIGNED32, "ro"))
    od.add_object(variable(0x1008, 0, "Manufacturer device name", odict.VISIBLE_STRING, "ro"))
    od.add_object(variable(0x1017, 0, "Producer heartbeat time", odict.UNSIGNED16))
    identity = odict.ODRecord("Identity object", 0x1018)
    for sub, name in enumerate(["Vendor-ID", "Product code", "Revision", "Serial"], 1):
        identity.add_member(variable(0x1018, sub, name, odict.UNSIGNED32, "ro"))
    od.add_object(identity)
    od.add_object(variable(0x6040, 0, "Controlword", odict.UNSIGNED16))
    od.add_object(variable(0x6041, 0, "Statusword", odict.UNSIGNED16, "ro"))
    od.add_object(variable(0x6060, 0, "Modes of operation", odict.INTEGER8))
    return od


class PythonCanopenTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_python_canopen")
        port, _, name = rospy.get_param("~bus").partition(":")[2].partition("/")
        rospy.wait_for_service("/device_simulator/sim/arm_1_joint/reboot", 30)
        cls.network = canopen.Network(UdpCanBus(int(port), name))
        cls.network.connect()
        cls.node = cls.network.add_node(3, drive_dictionary())  # arm_1_joint
        cls.node.sdo.RESPONSE_TIMEOUT = 2.0  # a loaded machine

    @classmethod
    def tearDownClass(cls):
        cls.network.disconnect()

    def test_1_expedited_and_segmented_uploads(self):
        self.assertEqual(self.node.sdo["Device type"].raw, 0x00020192)  # CiA 402 drive
        self.assertEqual(self.node.sdo["Device type"].raw & 0xFFFF, 402)
        # 27 bytes: a segmented upload, python-canopen's segments and toggles.
        self.assertEqual(
            self.node.sdo["Manufacturer device name"].raw, "simulated drive arm_1_joint"
        )
        self.assertEqual(self.node.sdo[0x1018][4].raw, 1003)  # serial 1000 + node id

    def test_2_expedited_and_segmented_downloads(self):
        self.node.sdo["Producer heartbeat time"].raw = 40
        self.assertEqual(self.node.sdo["Producer heartbeat time"].raw, 40)
        self.node.sdo.download(0x1017, 0, (60).to_bytes(2, "little"), force_segment=True)
        self.assertEqual(self.node.sdo.upload(0x1017, 0), (60).to_bytes(2, "little"))
        self.node.sdo["Producer heartbeat time"].raw = 0

    def test_3_aborts_carry_the_standards_codes(self):
        with self.assertRaises(canopen.SdoAbortedError) as no_object:
            self.node.sdo.upload(0x3000, 0)
        self.assertEqual(no_object.exception.code, 0x06020000)
        with self.assertRaises(canopen.SdoAbortedError) as read_only:
            self.node.sdo.download(0x1000, 0, b"\0\0\0\0")
        self.assertEqual(read_only.exception.code, 0x06010002)
        with self.assertRaises(canopen.SdoAbortedError) as value_range:
            self.node.sdo["Modes of operation"].raw = 9
        self.assertEqual(value_range.exception.code, 0x06090030)

    def test_4_nmt_heartbeat_and_boot_up(self):
        self.node.sdo["Producer heartbeat time"].raw = 50
        self.assertEqual(self.node.nmt.wait_for_heartbeat(timeout=5), "PRE-OPERATIONAL")
        self.node.nmt.state = "OPERATIONAL"
        deadline = time.monotonic() + 5
        while self.node.nmt.wait_for_heartbeat(timeout=5) != "OPERATIONAL":
            self.assertLess(time.monotonic(), deadline, "never operational")
        # The boot-up can come before wait_for_bootup() would start to listen: catch it with
        # a heartbeat callback that is in place before the reset is sent.
        booted = threading.Event()
        self.node.nmt.add_heartbeat_callback(lambda state: state == 0 and booted.set())
        self.node.nmt.state = "RESET"
        self.assertTrue(booted.wait(10), "no boot-up message after NMT reset node")
        # The reset restored the default heartbeat time (0): no more heartbeats.
        self.assertEqual(self.node.sdo["Producer heartbeat time"].raw, 0)

    def test_5_cia402_statusword_through_the_enable_sequence(self):
        def state_bits():
            return self.node.sdo["Statusword"].raw & 0x6F

        self.assertEqual(state_bits() & 0x4F, 0x40)  # Switch on disabled
        self.node.sdo["Controlword"].raw = 0x06
        self.assertEqual(state_bits(), 0x21)  # Ready to switch on
        self.node.sdo["Controlword"].raw = 0x07
        self.assertEqual(state_bits(), 0x23)  # Switched on
        self.node.sdo["Controlword"].raw = 0x00
        self.assertEqual(state_bits() & 0x4F, 0x40)


class OurMasterAgainstPythonCanopenDevice(unittest.TestCase):
    """canopen_tool (our CanopenMaster's SDO client) against python-canopen's SDO server."""

    @classmethod
    def setUpClass(cls):
        if not rospy.core.is_initialized():
            rospy.init_node("rostest_python_canopen")
        cls.bus = rospy.get_param("~bus")
        port, _, name = cls.bus.partition(":")[2].partition("/")
        cls.network = canopen.Network(UdpCanBus(int(port), name))
        cls.network.connect()
        od = odict.ObjectDictionary()
        od.add_object(variable(0x1000, 0, "Device type", odict.UNSIGNED32, "ro"))
        od["Device type"].default = 0x00020192
        od.add_object(variable(0x1008, 0, "Manufacturer device name", odict.VISIBLE_STRING, "ro"))
        od["Manufacturer device name"].default = "python-canopen local node"
        od.add_object(variable(0x1017, 0, "Producer heartbeat time", odict.UNSIGNED16))
        od["Producer heartbeat time"].default = 0
        od.add_object(variable(0x2000, 0, "User data", odict.DOMAIN))
        cls.device = canopen.LocalNode(42, od)  # no node of the simulated arm (3..8)
        cls.network.add_node(cls.device)
        found = subprocess.run(
            ["catkin_find", "--without-underlays", "shoring_can_driver", "canopen_tool"],
            capture_output=True,
            text=True,
        ).stdout.split()
        cls.tool = found[0] if found else "canopen_tool"

    @classmethod
    def tearDownClass(cls):
        cls.network.disconnect()

    def run_tool(self, *args):
        return subprocess.run(
            [self.tool, "--timeout-ms", "3000", self.bus, *args],
            capture_output=True,
            text=True,
            timeout=60,
        )

    def upload(self, index, sub):
        done = self.run_tool("upload", "42", hex(index), str(sub))
        self.assertEqual(done.returncode, 0, done.stderr)
        return bytes.fromhex(done.stdout.strip().rpartition(" ")[2])

    def test_1_expedited_upload(self):
        self.assertEqual(self.upload(0x1000, 0), (0x00020192).to_bytes(4, "little"))

    def test_2_segmented_upload(self):
        self.assertEqual(self.upload(0x1008, 0), b"python-canopen local node")

    def test_3_expedited_download(self):
        done = self.run_tool("download", "42", "0x1017", "0", "6400")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(self.device.sdo["Producer heartbeat time"].raw, 100)
        self.device.sdo["Producer heartbeat time"].raw = 0

    def test_4_segmented_download(self):
        payload = bytes(range(20))
        done = self.run_tool("download", "42", "0x2000", "0", payload.hex())
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(self.device.get_data(0x2000, 0), payload)
        self.assertEqual(self.upload(0x2000, 0), payload)

    def test_5_abort_from_the_device(self):
        done = self.run_tool("upload", "42", "0x3000", "0")
        self.assertEqual(done.returncode, 1)
        self.assertIn("0x06020000", done.stderr)


def both_directions():
    """python-canopen as master, then as device."""
    loader = unittest.TestLoader()
    suite = unittest.TestSuite()
    suite.addTests(loader.loadTestsFromTestCase(PythonCanopenTest))
    suite.addTests(loader.loadTestsFromTestCase(OurMasterAgainstPythonCanopenDevice))
    return suite


if __name__ == "__main__":
    rostest.rosrun(
        "shoring_can_driver",
        "python_canopen_against_the_simulated_drives",
        "__main__.both_directions",
    )
