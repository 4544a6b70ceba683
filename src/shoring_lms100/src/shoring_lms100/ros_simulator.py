"""ROS glue of lms100_simulator: parameters, the scan_in subscription, fault services."""

import math
import threading

from shoring_lms100.simulator import ScanConfig, SimulatedScanner, ranges_to_mm, ring_pattern

FREQUENCIES = {25.0: 2500, 50.0: 5000}
RESOLUTIONS = {0.25: 2500, 0.5: 5000}


def _number(rospy, name, default, choices=None, low=None, high=None):
    value = rospy.get_param(name, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{rospy.resolve_name(name)} is {value!r}: give a finite number")
    if choices is not None and float(value) not in choices:
        raise ValueError(f"{rospy.resolve_name(name)} is {value}: give one of {sorted(choices)}")
    if (low is not None and value < low) or (high is not None and value > high):
        raise ValueError(f"{rospy.resolve_name(name)} is {value}: give {low}..{high}")
    return float(value)


class SimulatorNode:
    def __init__(self, rospy, laser_scan_type, trigger_type, trigger_response):
        self._rospy = rospy
        self._response = trigger_response
        bind = rospy.get_param("~bind_address", "127.0.0.1")
        if not isinstance(bind, str) or not bind:
            raise ValueError(f"{rospy.resolve_name('~bind_address')} is {bind!r}: give an address")
        port_value = _number(rospy, "~port", 2111, low=0, high=65535)
        port = int(port_value)
        if port != port_value:
            raise ValueError(f"{rospy.resolve_name('~port')} is {port_value}: give an integer")
        freq = _number(rospy, "~frequency_hz", 25.0, choices=FREQUENCIES)
        res = _number(rospy, "~resolution_deg", 0.5, choices=RESOLUTIONS)
        self.config = ScanConfig(FREQUENCIES[freq], RESOLUTIONS[res])
        source = rospy.get_param("~source", "pattern")
        self._lock = threading.Lock()
        self._latest = None
        if source == "pattern":
            values = ring_pattern(
                self.config,
                _number(rospy, "~pattern_range_m", 2.0, low=0.01, high=65.0),
                _number(rospy, "~pattern_no_return_deg", 10.0, low=0.0, high=360.0),
            )
            readings, on_demand = (lambda: values), False
        elif source == "topic":
            readings, on_demand = self._latest_values, True
        else:
            raise ValueError(
                f"{rospy.resolve_name('~source')} is {source!r}: give 'pattern' or 'topic'"
            )
        try:
            self.scanner = SimulatedScanner(
                readings, self.config, bind, port, stream_on_demand=on_demand
            )
        except OSError as error:  # the port in use, an address that does not resolve
            raise ValueError(
                f"cannot listen on {bind}:{port} (~bind_address, ~port): {error.strerror or error}"
            ) from None
        if source == "topic":
            self._sub = rospy.Subscriber("scan_in", laser_scan_type, self._on_scan, queue_size=2)
        # the port really bound (~port 0: any free one), for lms100's ~port_param
        rospy.set_param("~bound_port", self.scanner.port)
        self._services = [
            rospy.Service("~drop_connection", trigger_type, self._drop),
            rospy.Service("~send_malformed", trigger_type, self._malformed),
        ]
        rospy.loginfo(
            "lms100_simulator: CoLa-A on %s:%d, %s Hz, %s deg, readings from %s",
            bind,
            self.scanner.port,
            freq,
            res,
            source,
        )

    def _latest_values(self):
        with self._lock:
            return self._latest

    def _on_scan(self, msg):
        try:
            values = ranges_to_mm(msg.ranges, msg.angle_min, msg.angle_increment, self.config)
        except ValueError as e:
            self._rospy.logwarn_throttle(5.0, "lms100_simulator: scan_in skipped: %s", e)
            return
        with self._lock:
            self._latest = values
        self.scanner.publish_scan()

    def _drop(self, _request):
        dropped = self.scanner.drop_connection()
        return self._response(
            success=dropped, message="dropped" if dropped else "no client connected"
        )

    def _malformed(self, _request):
        self.scanner.send_malformed()
        return self._response(success=True, message="the next scan telegram is malformed")

    def close(self):
        self.scanner.close()
