"""The simulated SICK LMS100 (CoLa-A over TCP on loopback); the driver itself is C++."""
