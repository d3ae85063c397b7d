"""The one translation between rclpy's QoS and ours (rosbag2's policy names, see `bag.qos`).

    rclpy_qos(contract.DATA_QOS)           contract.Qos / bag.QosProfile → rclpy QoSProfile
    bag_qos_profiles(publishers)           what the graph reports → bag.QosProfile records

`DATA_QOS`, `CLOCK_QOS`, `STATUS_QOS`, `REPORT_QOS` and `FAULT_QOS` are the contract's profiles (`tbm_rig_ros.contract`)
in rclpy's terms, for the nodes' publishers and subscriptions.
"""

from __future__ import annotations

from typing import Protocol

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from tbm_rig_ros import contract
from tbm_rig_ros.bag import DURATION_INFINITE_NS, QosProfile


class Policies(Protocol):
    """The four policies an endpoint is created with (`contract.Qos`, `bag.QosProfile`)."""

    @property
    def history(self) -> str: ...
    @property
    def depth(self) -> int: ...
    @property
    def reliability(self) -> str: ...
    @property
    def durability(self) -> str: ...


def rclpy_qos(qos: Policies) -> QoSProfile:
    """History, depth, reliability and durability as an rclpy `QoSProfile`; deadline, lifespan
    and liveliness stay at rclpy's defaults."""
    return QoSProfile(history=HistoryPolicy[qos.history.upper()], depth=qos.depth,
                      reliability=ReliabilityPolicy[qos.reliability.upper()],
                      durability=DurabilityPolicy[qos.durability.upper()])


def bag_qos_profile(qos) -> QosProfile:
    """One rclpy `QoSProfile` (as offered by a publisher, seen in the graph) → `QosProfile`."""
    return QosProfile(
        history=_name(qos.history), depth=int(qos.depth), reliability=_name(qos.reliability),
        durability=_name(qos.durability), deadline=_ns(qos.deadline), lifespan=_ns(qos.lifespan),
        liveliness=_name(qos.liveliness), liveliness_lease_duration=_ns(qos.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(qos.avoid_ros_namespace_conventions))


def bag_qos_profiles(publishers) -> list[QosProfile]:
    """The offered profiles of a topic's publishers (`get_publishers_info_by_topic`)."""
    return [bag_qos_profile(info.qos_profile) for info in publishers]


def _name(policy) -> str:
    return policy.name.lower()


def _ns(duration) -> int:
    ns = int(duration.nanoseconds)
    return DURATION_INFINITE_NS if ns < 0 or ns >= DURATION_INFINITE_NS else ns


DATA_QOS = rclpy_qos(contract.DATA_QOS)
CLOCK_QOS = rclpy_qos(contract.CLOCK_QOS)
STATUS_QOS = rclpy_qos(contract.STATUS_QOS)
REPORT_QOS = rclpy_qos(contract.REPORT_QOS)
FAULT_QOS = rclpy_qos(contract.FAULT_QOS)
