"""Temperature probe node: the cutter-body temperature as the rig's probe reports it.

Data-driven on `/rig/bearing/state`: readings fall on a fixed grid of rig time
(`sample_period_sec`), published as `sensor_msgs/Temperature` (°C, variance = noise²). A real
probe replaces this node by publishing the same type on the same topic. Rehearsed faults (its
``faults`` parameter, `nodes.fault_injection`) act on the readings: a silent probe publishes none.
"""

from __future__ import annotations

from rclpy.node import Node
from sensor_msgs.msg import Temperature
from tbm_rig_msgs.msg import BearingState

from tbm_rig_ros import contract
from tbm_rig_ros.nodes.fault_injection import FaultInjector
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import DATA_QOS
from tbm_rig_ros.nodes.publications import Publications
from tbm_rig_ros.nodes.runtime import ns_to_stamp, run_node, stamp_to_ns
from tbm_rig_ros.sensors import ThermoConfig, ThermoProbe

SPECS = [
    ParamSpec("sample_period_sec", 1.0, "reading period in rig time (s)", 0.01, 3600.0, read_only=True),
    ParamSpec("time_constant_sec", 8.0, "first-order lag of the probe (s)", 0.0, 3600.0, read_only=True),
    ParamSpec("noise_rms_c", 0.03, "white noise RMS (K)", 0.0, 5.0, read_only=True),
    ParamSpec("resolution_c", 0.1, "quantisation step (K); 0 = none", 0.0, 5.0, read_only=True),
    ParamSpec("seed", 0, "noise seed", 0, 2**31 - 1, read_only=True),
    ParamSpec("output_topic", "", "default /rig/sensors/<node name>/temperature", read_only=True),
]


class ThermoNode(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("thermo_body", cli_args=cli_args)
        p = self.params = Parameters(self, SPECS)
        self.publications = Publications(self)
        self.faults = FaultInjector(self, ("reading",))
        self.probe = ThermoProbe(ThermoConfig(
            sample_period_s=p["sample_period_sec"], time_constant_s=p["time_constant_sec"],
            noise_rms_c=p["noise_rms_c"], resolution_c=p["resolution_c"], seed=p["seed"]))
        self.variance = p["noise_rms_c"] ** 2
        topic = p["output_topic"] or contract.in_node_namespace(contract.temperature_topic(self.get_name()))
        self.pub = self.publications.counted(self.create_publisher(Temperature, topic, DATA_QOS))
        self.create_subscription(BearingState, contract.in_node_namespace(contract.BEARING_STATE), self._on_state,
                                 DATA_QOS)

    def _on_state(self, msg: BearingState) -> None:
        for stamp_ns, reading_c in self.probe.update(stamp_to_ns(msg.header.stamp),
                                                     msg.body_temperature_c):
            faulted = self.faults.reading("reading", stamp_ns, reading_c)
            if faulted is None:
                continue
            stamp_ns, reading_c = faulted
            out = Temperature()
            ns_to_stamp(stamp_ns, out.header.stamp)
            out.header.frame_id = "cutter_body"
            out.temperature = reading_c
            out.variance = self.variance
            self.pub.publish(out)


NODE_CLASS = ThermoNode  # a group's member (`nodes.group`): made with its own cli_args

def main(args: list[str] | None = None) -> int:
    return run_node(ThermoNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
