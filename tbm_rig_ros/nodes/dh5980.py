"""DH5980 accelerometer node: true acceleration blocks in, measured blocks out.

Data-driven: one `AccelBlock` per `VibrationBlock` received, with the same sequence number, so a
block lost on the radio (or by DDS) leaves a visible gap. A real DH5980 bridge replaces this node
by publishing `tbm_rig_msgs/AccelBlock` on the same topic. Rehearsed faults (its ``faults``
parameter, `nodes.fault_injection`) act on the measured blocks: a dropout leaves a sequence gap.
"""

from __future__ import annotations

import array

import numpy as np
from rclpy.node import Node
from tbm_rig_msgs.msg import AccelBlock, VibrationBlock

from tbm_rig_ros import contract
from tbm_rig_ros.hil.faults import Block
from tbm_rig_ros.nodes.fault_injection import FaultInjector
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import DATA_QOS
from tbm_rig_ros.nodes.publications import Publications
from tbm_rig_ros.nodes.runtime import ns_to_stamp, run_node, stamp_to_ns
from tbm_rig_ros.sensors import Dh5980, Dh5980Config, SensorConfigError

CHANNELS = {"seat_x": "seat_x_mps2", "disc_y": "disc_y_mps2"}


def _check_channel(value: str) -> None:
    if value not in CHANNELS:
        raise ValueError(f"channel={value!r} refused: allowed {sorted(CHANNELS)}")


SPECS = [
    ParamSpec("channel", "seat_x", "mount point: seat_x (cutter seat, X) or disc_y (cutter disc, Y)",
              check=_check_channel, read_only=True),
    ParamSpec("serial", "DH5980-0001", "unit serial number (seeds its gain error)", read_only=True),
    ParamSpec("sample_rate_hz", 20000.0, "output sample rate (Hz), an integer divisor of the "
              "simulator's rate", 5000.0, 100000.0, read_only=True),
    ParamSpec("band_low_hz", 10.0, "lower edge of the flat band (Hz)", 0.1, 100.0, read_only=True),
    ParamSpec("band_high_hz", 2000.0, "upper edge of the flat band (Hz)", 100.0, 20000.0, read_only=True),
    ParamSpec("flatness", 0.05, "response within ±flatness inside the band (fraction)", 0.001, 0.29,
              read_only=True),
    ParamSpec("gain_error_limit", 0.05, "bound of the per-unit gain error (fraction)", 0.0, 0.5,
              read_only=True),
    ParamSpec("noise_rms_mps2", 0.002, "white noise RMS (m/s²)", 0.0, 10.0, read_only=True),
    ParamSpec("packet_loss", 0.0, "probability that a block is lost on the radio", 0.0, 0.5,
              read_only=True),
    ParamSpec("output_topic", "", "default /rig/sensors/<node name>/accel", read_only=True),
]


class Dh5980Node(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("dh5980", cli_args=cli_args)
        self.params = p = Parameters(self, SPECS)
        self.publications = Publications(self)
        self.faults = FaultInjector(self, ("samples",))
        self.field = CHANNELS[p["channel"]]
        self.sensor: Dh5980 | None = None
        topic = p["output_topic"] or contract.in_node_namespace(contract.accel_topic(self.get_name()))
        self.pub = self.publications.counted(self.create_publisher(AccelBlock, topic, DATA_QOS))
        self.create_subscription(VibrationBlock, contract.in_node_namespace(contract.VIBRATION), self._on_block,
                                 DATA_QOS)
        self.lost = 0

    def _sensor_for(self, source_rate_hz: float) -> Dh5980:
        if self.sensor is None or self.sensor.config.source_rate_hz != source_rate_hz:
            p = self.params
            self.sensor = Dh5980(Dh5980Config(
                serial=p["serial"], source_rate_hz=source_rate_hz, sample_rate_hz=p["sample_rate_hz"],
                band_low_hz=p["band_low_hz"], band_high_hz=p["band_high_hz"], flatness=p["flatness"],
                gain_error_limit=p["gain_error_limit"], noise_rms_mps2=p["noise_rms_mps2"],
                packet_loss=p["packet_loss"]))
            config = self.sensor.config
            self.get_logger().info(f"{p['serial']}: gain {self.sensor.gain:.4f}, "
                                   f"{source_rate_hz:g} Hz → {p['sample_rate_hz']:g} Hz, -3 dB corners "
                                   f"{config.highpass_corner_hz:.2f} Hz / {config.lowpass_corner_hz:.0f} Hz")
            if config.lowpass_clipped:
                self.get_logger().warning(f"{p['serial']}: the low-pass corner is held at 0.45 × "
                                          f"{p['sample_rate_hz']:g} Hz: the band above it is not flat")
        return self.sensor

    def _on_block(self, msg: VibrationBlock) -> None:
        try:
            sensor = self._sensor_for(msg.sample_rate_hz)
        except SensorConfigError as exc:
            self.get_logger().error(str(exc), throttle_duration_sec=5.0)
            return
        measured = sensor.measure(np.frombuffer(getattr(msg, self.field), dtype=np.float32))
        if measured is None:
            self.lost += 1
            return
        samples, first = measured
        stamp_ns = stamp_to_ns(msg.header.stamp) + round(first * 1e9 / msg.sample_rate_hz)
        faulted = self.faults.block("samples", Block(stamp_ns, samples, sensor.config.sample_rate_hz))
        if faulted is None:
            return
        out = AccelBlock()
        ns_to_stamp(faulted.stamp_ns, out.header.stamp)
        out.header.frame_id = self.params["channel"]
        out.sequence = msg.sequence
        out.sensor_id = self.params["serial"]
        out.sample_rate_hz = sensor.config.sample_rate_hz
        out.samples_mps2 = array.array("f", faulted.samples.astype(np.float32).tobytes())
        self.pub.publish(out)


NODE_CLASS = Dh5980Node  # a group's member (`nodes.group`): made with its own cli_args

def main(args: list[str] | None = None) -> int:
    return run_node(Dh5980Node, args)


if __name__ == "__main__":
    raise SystemExit(main())
