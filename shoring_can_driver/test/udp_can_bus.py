"""A python-can bus on shoring_can_driver's `udp:PORT/NAME` bus, for tests.

It speaks the datagram format of udp_bus_transport.cpp (magic "SCDU", version 1, FNV-1a hash
of the bus name, sender id, flags, CAN id, dlc, 8 data bytes; broadcast on 127.255.255.255), so
that python-can users such as python-canopen join a bus of the simulated devices.
"""

import os
import random
import select
import socket
import struct

import can

MAGIC = b"SCDU"
VERSION = 1
DATAGRAM = struct.Struct("<4sBQQBIB8s")  # 35 bytes


def fnv1a(text):
    h = 1469598103934665603
    for byte in text.encode():
        h = ((h ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


class UdpCanBus(can.BusABC):
    """python-can bus for `udp:PORT/NAME` (loopback only, like the C++ transport)."""

    def __init__(self, port, name="", **kwargs):
        if not 1024 <= int(port) <= 65535:
            raise ValueError(f"udp bus port {port} is outside 1024..65535")
        self._port = int(port)
        self._hash = fnv1a(name)
        self._sender = random.getrandbits(48) << 16 | (os.getpid() & 0xFFFF)
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
        self._sock.bind(("", self._port))
        self.channel_info = f"udp:{port}/{name}"
        super().__init__(channel=self.channel_info, **kwargs)

    def send(self, msg, timeout=None):
        flags = (1 if msg.is_extended_id else 0) | (2 if msg.is_remote_frame else 0)
        data = bytes(msg.data).ljust(8, b"\0")
        datagram = DATAGRAM.pack(
            MAGIC, VERSION, self._hash, self._sender, flags, msg.arbitration_id, msg.dlc, data
        )
        self._sock.sendto(datagram, ("127.255.255.255", self._port))

    def _recv_internal(self, timeout):
        while True:
            ready, _, _ = select.select([self._sock], [], [], timeout)
            if not ready:
                return None, False
            datagram, (host, _) = self._sock.recvfrom(64)
            if len(datagram) != DATAGRAM.size or not host.startswith("127."):
                continue
            magic, version, bus, sender, flags, can_id, dlc, data = DATAGRAM.unpack(datagram)
            if magic != MAGIC or version != VERSION or bus != self._hash or sender == self._sender:
                continue
            if flags & 4 or dlc > 8:  # error frames are not passed on
                continue
            msg = can.Message(
                arbitration_id=can_id,
                is_extended_id=bool(flags & 1),
                is_remote_frame=bool(flags & 2),
                dlc=dlc,
                data=b"" if flags & 2 else data[:dlc],
            )
            return msg, False

    def shutdown(self):
        super().shutdown()
        self._sock.close()
