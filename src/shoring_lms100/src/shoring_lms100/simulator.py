"""A simulated SICK LMS100: a TCP server that answers the CoLa-A requests the driver sends and
streams sSN LMDscandata telegrams, as the LMS1xx telegram listing lays them out.

ROS-free: the scanner takes its readings from a callable (a fixed pattern, or the latest
LaserScan of a topic in the node ``lms100_simulator``). It binds to loopback unless told
otherwise and serves one client at a time (the real scanner accepts more; the driver needs one).
"""

from __future__ import annotations

import logging
import math
import socket
import struct
import threading
import time
from dataclasses import dataclass

LOG = logging.getLogger("shoring_lms100.simulator")

STX = b"\x02"
ETX = b"\x03"
PASSWORD = "F4724744"  # the "authorized client" level of SetAccessMode 03


@dataclass(frozen=True)
class ScanConfig:
    """sRA LMPscancfg: frequency in 1/100 Hz, angles in 1/10000 degree (scanner frame)."""

    frequency_centi_hz: int = 2500
    resolution_ten_mdeg: int = 5000
    start_angle_ten_mdeg: int = -450000
    stop_angle_ten_mdeg: int = 2250000

    def check(self):
        if self.frequency_centi_hz not in (2500, 5000):
            raise ValueError(
                f"frequency {self.frequency_centi_hz / 100} Hz: the LMS100 runs at 25 or 50 Hz"
            )
        if self.resolution_ten_mdeg not in (2500, 5000):
            raise ValueError(
                f"resolution {self.resolution_ten_mdeg / 10000} deg: the LMS100 has 0.25 or 0.5"
            )
        if not -450000 <= self.start_angle_ten_mdeg < self.stop_angle_ten_mdeg <= 2250000:
            raise ValueError("start and stop angles must satisfy -45 <= start < stop <= 225 deg")

    @property
    def readings(self):
        return (
            self.stop_angle_ten_mdeg - self.start_angle_ten_mdeg
        ) // self.resolution_ten_mdeg + 1

    def laser_angles_rad(self):
        """The readings' angles in the laser frame (0 straight ahead = the scanner's 90 deg)."""
        step = math.radians(self.resolution_ten_mdeg / 10000.0)
        start = math.radians((self.start_angle_ten_mdeg - 900000) / 10000.0)
        return [start + i * step for i in range(self.readings)]


def hex_i32(value: int) -> str:
    """A 32-bit two's complement number in CoLa-A hex (-45 deg -> FFF92230)."""
    return format(value & 0xFFFFFFFF, "X")


def hex_float(value: float) -> str:
    return format(struct.unpack(">I", struct.pack(">f", value))[0], "08X")


def encode_scan_config(config: ScanConfig) -> str:
    return (
        f"sRA LMPscancfg {config.frequency_centi_hz:X} 1 {config.resolution_ten_mdeg:X} "
        f"{hex_i32(config.start_angle_ten_mdeg)} {hex_i32(config.stop_angle_ten_mdeg)}"
    )


def encode_scan_data(
    config: ScanConfig,
    distances_mm,
    *,
    telegram_counter: int,
    scan_counter: int,
    time_us: int,
    rssi=None,
    serial: int = 0x1234567,
    corrupt: bool = False,
) -> str:
    """One sSN LMDscandata telegram body: DIST1 (16 bit, scale 1), RSSI1 (8 bit) if given.
    corrupt: the first reading is not hexadecimal (a telegram the driver must skip)."""
    n = config.readings
    if len(distances_mm) != n:
        raise ValueError(f"{len(distances_mm)} distances for {n} readings")
    shots = round(
        config.frequency_centi_hz / 100.0 * 360.0 / (config.resolution_ten_mdeg / 10000.0) / 100.0
    )
    fields = [
        "sSN LMDscandata 1 1",
        f"{serial:X}",
        "0 0",
        f"{telegram_counter & 0xFFFF:X}",
        f"{scan_counter & 0xFFFF:X}",
        f"{time_us & 0xFFFFFFFF:X}",
        f"{(time_us + 300) & 0xFFFFFFFF:X}",
        "0 0 0 0 0",
        f"{config.frequency_centi_hz:X}",
        f"{shots:X}",
        "0",  # encoders
        "1",  # 16-bit channels
        "DIST1",
        hex_float(1.0),
        hex_float(0.0),
        hex_i32(config.start_angle_ten_mdeg),
        f"{config.resolution_ten_mdeg:X}",
        f"{n:X}",
        " ".join(f"{min(max(int(d), 0), 0xFFFF):X}" for d in distances_mm),
    ]
    if corrupt:
        fields[-1] = "XYZ" + fields[-1][fields[-1].find(" ") :] if n > 1 else "XYZ"
    if rssi is None:
        fields.append("0")
    else:
        if len(rssi) != n:
            raise ValueError(f"{len(rssi)} intensities for {n} readings")
        fields += [
            "1 RSSI1",
            hex_float(1.0),
            hex_float(0.0),
            hex_i32(config.start_angle_ten_mdeg),
            f"{config.resolution_ten_mdeg:X}",
            f"{n:X}",
            " ".join(f"{min(max(int(v), 0), 0xFF):X}" for v in rssi),
        ]
    fields.append("0 0 0 0 0")  # no position, name, comment, time stamp or event
    return " ".join(fields)


def ranges_to_mm(ranges_m, angle_min_rad, angle_increment_rad, config: ScanConfig):
    """Resample a LaserScan's ranges to the scanner's readings (nearest beam); no return
    (inf, NaN, out of the scan) is 0, as the scanner reports it."""
    out = []
    count = len(ranges_m)
    if not (
        math.isfinite(angle_min_rad)
        and math.isfinite(angle_increment_rad)
        and angle_increment_rad > 0
    ):
        raise ValueError(
            "the LaserScan's angle_min and angle_increment must be finite, increment > 0"
        )
    for angle in config.laser_angles_rad():
        i = round((angle - angle_min_rad) / angle_increment_rad)
        r = ranges_m[i] if 0 <= i < count else float("inf")
        out.append(int(round(r * 1000.0)) if math.isfinite(r) and 0 < r < 65.535 else 0)
    return out


def ring_pattern(config: ScanConfig, range_m: float = 2.0, no_return_deg: float = 10.0):
    """Every reading at range_m, but the last no_return_deg of the scan without a return."""
    if not (math.isfinite(range_m) and 0 < range_m < 65.0):
        raise ValueError(f"pattern range {range_m} m must be finite in (0, 65)")
    blank = int(round(no_return_deg * 10000 / config.resolution_ten_mdeg))
    n = config.readings
    values = [int(round(range_m * 1000))] * n
    for i in range(max(0, n - blank), n):
        values[i] = 0
    return values


class SimulatedScanner:
    """The TCP server. readings() returns the DIST1 values (mm) of the next scan, or None to
    skip it. With stream_on_demand, scans go out only when publish_scan() is called (one per
    LaserScan of the topic); otherwise a thread streams them at the configured frequency."""

    def __init__(
        self,
        readings,
        config: ScanConfig = ScanConfig(),
        host="127.0.0.1",
        port=2111,
        stream_on_demand=False,
        ready_delay_s=0.2,
    ):
        config.check()
        self.config = config
        self._readings = readings
        self._ready_delay_s = ready_delay_s
        self._stream_on_demand = stream_on_demand
        self._server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._server.bind((host, port))
        self._server.listen(1)
        self.port = self._server.getsockname()[1]
        self._lock = threading.Lock()
        self._client = None
        self._streaming = False
        self._logged_in = False
        self._measuring_since = None
        self._malformed_pending = 0
        self._stop = threading.Event()
        self.clients_served = 0
        self.scans_sent = 0
        self.requests = []
        self._telegram_counter = 0
        self._scan_counter = 0
        self._t0 = time.monotonic()
        self._threads = [threading.Thread(target=self._accept_loop, daemon=True)]
        if not stream_on_demand:
            self._threads.append(threading.Thread(target=self._stream_loop, daemon=True))
        for t in self._threads:
            t.start()

    # --- control -------------------------------------------------------------------------------
    def close(self):
        self._stop.set()
        self.drop_connection()
        try:
            self._server.close()
        except OSError:
            pass

    def drop_connection(self):
        """Closes the client's connection, as a scanner losing power or its cable does."""
        with self._lock:
            client, self._client = self._client, None
            self._streaming = False
        if client is not None:
            try:
                client.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            client.close()
            return True
        return False

    def send_malformed(self, count=1):
        """The next count scans go out with a reading that is not hexadecimal."""
        with self._lock:
            self._malformed_pending += count

    @property
    def connected(self):
        with self._lock:
            return self._client is not None

    @property
    def streaming(self):
        with self._lock:
            return self._streaming

    def publish_scan(self):
        """Sends one scan now (stream_on_demand); False when no client streams."""
        values = self._readings()
        if values is None:
            return False
        return self._send_scan(values)

    # --- server --------------------------------------------------------------------------------
    def _accept_loop(self):
        self._server.settimeout(0.2)
        while not self._stop.is_set():
            try:
                client, _ = self._server.accept()
            except TimeoutError:
                continue
            except OSError:
                return
            client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            self.drop_connection()
            with self._lock:
                self._client = client
                self._streaming = False
                self._logged_in = False
                self._measuring_since = None
                self.clients_served += 1
            LOG.info("client %d connected", self.clients_served)
            threading.Thread(target=self._serve, args=(client,), daemon=True).start()

    def _serve(self, client):
        buffer = b""
        while not self._stop.is_set():
            try:
                data = client.recv(4096)
            except OSError:
                break
            if not data:
                break
            buffer += data
            while True:
                start = buffer.find(STX)
                if start < 0:
                    buffer = b""
                    break
                end = buffer.find(ETX, start)
                if end < 0:
                    buffer = buffer[start:]
                    break
                body = buffer[start + 1 : end].decode("ascii", "replace")
                buffer = buffer[end + 1 :]
                reply = self._answer(body)
                if reply is not None:
                    self._send(client, reply)
        with self._lock:
            if self._client is client:
                self._client = None
                self._streaming = False
        try:
            client.close()
        except OSError:
            pass

    def _answer(self, body):
        with self._lock:
            self.requests.append(body)
        fields = body.split(" ")
        command = " ".join(fields[:2])
        args = fields[2:]
        if command == "sMN SetAccessMode":
            ok = args == ["03", PASSWORD]
            with self._lock:
                self._logged_in = ok
            return f"sAN SetAccessMode {1 if ok else 0}"
        if command == "sRN LMPscancfg":
            return encode_scan_config(self.config)
        if command == "sMN LMCstartmeas":
            with self._lock:
                if not self._logged_in:
                    return "sFA 1"  # access denied
                self._measuring_since = time.monotonic()
            return "sAN LMCstartmeas 0"
        if command == "sMN LMCstopmeas":
            with self._lock:
                self._measuring_since = None
            return "sAN LMCstopmeas 0"
        if command == "sRN STlms":
            with self._lock:
                since = self._measuring_since
            ready = since is not None and time.monotonic() - since >= self._ready_delay_s
            return f"sRA STlms {7 if ready else 3} 0 8 00:00:00 8 01.01.2000 0 0 0"
        if command == "sMN Run":
            return "sAN Run 1"
        if command == "sEN LMDscandata" and args in (["1"], ["0"]):
            with self._lock:
                self._streaming = args == ["1"]
            return f"sEA LMDscandata {args[0]}"
        return "sFA 2"  # unknown method or variable

    def _send(self, client, body):
        try:
            client.sendall(STX + body.encode("ascii") + ETX)
            return True
        except OSError:
            return False

    def _send_scan(self, values):
        with self._lock:
            client = self._client if self._streaming else None
            if client is None:
                return False
            self._telegram_counter += 1
            self._scan_counter += 1
            malformed = self._malformed_pending > 0
            if malformed:
                self._malformed_pending -= 1
            tc, sc = self._telegram_counter, self._scan_counter
        body = encode_scan_data(
            self.config,
            values,
            telegram_counter=tc,
            scan_counter=sc,
            time_us=int((time.monotonic() - self._t0) * 1e6),
            corrupt=malformed,
        )
        sent = self._send(client, body)
        if sent:
            with self._lock:
                self.scans_sent += 1
        return sent

    def _stream_loop(self):
        period = 100.0 / self.config.frequency_centi_hz
        next_time = time.monotonic()
        while not self._stop.is_set():
            next_time += period
            values = self._readings()
            if values is not None:
                self._send_scan(values)
            delay = next_time - time.monotonic()
            if delay > 0:
                self._stop.wait(delay)
            else:
                next_time = time.monotonic()  # fell behind: do not burst
