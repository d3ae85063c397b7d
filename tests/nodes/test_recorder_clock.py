"""The recorder's own rig clock, read from serialized /clock messages."""

from builtin_interfaces.msg import Time
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock

from tbm_rig_ros.nodes.recorder import clock_ns


def test_clock_ns_reads_sec_and_nanosec_of_a_serialized_clock():
    data = serialize_message(Clock(clock=Time(sec=55890, nanosec=123_456_789)))
    assert clock_ns(data) == 55_890_123_456_789
    assert clock_ns(serialize_message(Clock())) == 0
