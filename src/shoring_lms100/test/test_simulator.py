"""The simulated scanner: its telegrams field by field against the LMS1xx listing, and its
server answering the driver's requests over a real loopback socket."""

import math
import socket
import time

import pytest
from shoring_lms100.simulator import (
    ScanConfig,
    SimulatedScanner,
    encode_scan_config,
    encode_scan_data,
    hex_float,
    hex_i32,
    ranges_to_mm,
    ring_pattern,
)


def test_numbers_in_cola_hex():
    assert hex_i32(-450000) == "FFF92230"
    assert hex_i32(2250000) == "225510"
    assert hex_float(1.0) == "3F800000"
    assert hex_float(2.0) == "40000000"


def test_scan_config_answer():
    assert encode_scan_config(ScanConfig()) == "sRA LMPscancfg 9C4 1 1388 FFF92230 225510"
    assert ScanConfig().readings == 541
    assert ScanConfig(5000, 2500).readings == 1081
    with pytest.raises(ValueError):
        ScanConfig(3000).check()


def test_scan_data_layout():
    config = ScanConfig()
    values = [500] * 540 + [0]
    f = encode_scan_data(
        config, values, telegram_counter=0x343, scan_counter=0x347, time_us=10
    ).split(" ")
    assert f[:2] == ["sSN", "LMDscandata"]
    assert f[2:4] == ["1", "1"]  # version, device number
    assert f[5:7] == ["0", "0"]  # device status
    assert f[7:9] == ["343", "347"]  # telegram and scan counter
    assert f[11:16] == ["0", "0", "0", "0", "0"]  # inputs, outputs, reserved
    assert f[16] == "9C4"  # 25 Hz
    assert f[17] == "B4"  # 18 kHz shots at 0.5 deg
    assert f[18:20] == ["0", "1"]  # no encoder, one 16-bit channel
    assert f[20:26] == ["DIST1", "3F800000", "00000000", "FFF92230", "1388", "21D"]
    assert f[26] == "1F4" and f[26 + 540] == "0"
    assert f[26 + 541 :] == ["0", "0", "0", "0", "0", "0"]  # no 8-bit channel, no optional block
    corrupt = encode_scan_data(
        config, values, telegram_counter=1, scan_counter=1, time_us=0, corrupt=True
    )
    assert corrupt.split(" ")[26] == "XYZ"
    with pytest.raises(ValueError):
        encode_scan_data(config, values[:-1], telegram_counter=1, scan_counter=1, time_us=0)


def test_ranges_resampled_with_no_return_as_zero():
    config = ScanConfig()
    # the simulator's scan: -135..135 deg in 0.5 deg, 541 beams
    ranges = [1.5] * 541
    ranges[0] = float("inf")
    ranges[1] = float("nan")
    ranges[540] = 70.0  # beyond what 16 bits of mm hold
    values = ranges_to_mm(ranges, math.radians(-135.0), math.radians(0.5), config)
    assert len(values) == 541
    assert values[0] == 0 and values[1] == 0 and values[540] == 0
    assert values[2] == 1500
    # a narrower scan: readings outside it have no return
    narrow = ranges_to_mm([2.0] * 11, math.radians(-2.5), math.radians(0.5), config)
    assert narrow[270] == 2000 and narrow[0] == 0
    with pytest.raises(ValueError):
        ranges_to_mm(ranges, float("nan"), 0.1, config)


def test_ring_pattern():
    values = ring_pattern(ScanConfig(), 2.0, 10.0)
    assert values[0] == 2000 and values[520] == 2000
    assert values[521:] == [0] * 20
    with pytest.raises(ValueError):
        ring_pattern(ScanConfig(), float("inf"))


class Client:
    def __init__(self, port):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=10)
        self.buffer = b""

    def read(self):
        while b"\x03" not in self.buffer:
            data = self.sock.recv(65536)
            if not data:
                raise ConnectionError("closed")
            self.buffer += data
        start = self.buffer.index(b"\x02")
        end = self.buffer.index(b"\x03")
        body, self.buffer = self.buffer[start + 1 : end].decode(), self.buffer[end + 1 :]
        return body

    def ask(self, body):
        self.sock.sendall(b"\x02" + body.encode() + b"\x03")
        return self.read()


@pytest.fixture
def scanner():
    s = SimulatedScanner(
        lambda: ring_pattern(ScanConfig()), ScanConfig(), port=0, ready_delay_s=0.05
    )
    yield s
    s.close()


def test_server_session(scanner):
    c = Client(scanner.port)
    assert c.ask("sMN LMCstartmeas") == "sFA 1"  # not logged in
    assert c.ask("sMN SetAccessMode 03 00000000") == "sAN SetAccessMode 0"
    assert c.ask("sMN SetAccessMode 03 F4724744") == "sAN SetAccessMode 1"
    assert c.ask("sRN LMPscancfg") == "sRA LMPscancfg 9C4 1 1388 FFF92230 225510"
    assert c.ask("sMN LMCstartmeas") == "sAN LMCstartmeas 0"
    deadline = time.monotonic() + 10
    while c.ask("sRN STlms").split(" ")[2] != "7":
        assert time.monotonic() < deadline
        time.sleep(0.02)
    assert c.ask("sMN Run") == "sAN Run 1"
    assert c.ask("sRN NoSuchVariable") == "sFA 2"
    assert c.ask("sEN LMDscandata 1") == "sEA LMDscandata 1"
    scan = c.read()
    assert scan.startswith("sSN LMDscandata ")
    assert len(scan.split(" ")) == 26 + 541 + 6
    scanner.send_malformed()
    telegrams = [c.read() for _ in range(3)]
    assert any(t.split(" ")[26] == "XYZ" for t in telegrams)
    assert scanner.drop_connection()
    with pytest.raises((ConnectionError, OSError)):
        for _ in range(100):
            c.read()
    # a new client is served
    c2 = Client(scanner.port)
    assert c2.ask("sMN SetAccessMode 03 F4724744") == "sAN SetAccessMode 1"
    assert scanner.clients_served == 2
