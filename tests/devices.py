"""Device stand-ins for `tbm-rig hil check`: a DH5980 bridge or a body probe as a separate process
(only rclpy and the message packages), well behaved by default, each defect switched on by one
setting. An accelerometer stand-in also publishes a PLC state at a loaded operating point (the
rig running at `LOAD`), so that the units rule compares its level with the model's."""

from __future__ import annotations

import json
import math

from waiting import ChildProcess

from tbm_rig_ros.hil.rules import CELSIUS_TO_KELVIN, STANDARD_GRAVITY_MPS2
from tbm_rig_ros.model import OperatingPoint, predict_steady

LOAD = {"thrust_n": 5000.0, "speed_rpm": 20.0, "interference_um": 30.0}
RATE_HZ = 20000.0
BLOCK_SAMPLES = 1000          # 50 ms per block, like the simulated sensor
PROBE_PERIOD_S = 1.0          # the simulated probe's
PROBE_C = 35.0


def seat_amplitude_mps2() -> float:
    """A sine's amplitude with the model's RMS at the seat at `LOAD`."""
    op = OperatingPoint(radial_load_n=LOAD["thrust_n"], speed_rpm=LOAD["speed_rpm"],
                        interference_um=LOAD["interference_um"])
    return math.sqrt(2.0) * predict_steady(op, vibration_duration_s=2.0).seat_x_rms_mps2


DEFECTS = {
    "good": {},
    "best_effort": {"reliability": "best_effort"},
    "sim_time": {"clock": "sim"},
    "restarting_sequence": {"restart_every": 15},
    "in_g": {"scale": 1.0 / STANDARD_GRAVITY_MPS2},
    "declared_rate": {"declared_rate_hz": 25600.0},
    "bursty": {"burst": 3},
    "kelvin": {"offset": CELSIUS_TO_KELVIN},
}
"""Each stand-in's one defect (settings of SCRIPT)."""

SCRIPT = r'''
import array, json, math, signal, sys, threading, time
import numpy as np
import rclpy
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import Temperature
from tbm_rig_msgs.msg import AccelBlock, PlcState

kind, topic, s = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
stop = threading.Event()
for sig in (signal.SIGINT, signal.SIGTERM):
    signal.signal(sig, lambda *_: stop.set())
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = rclpy.create_node("device_stand_in")
qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy[s.get("reliability", "reliable").upper()],
                 durability=DurabilityPolicy.VOLATILE)
pub = node.create_publisher(AccelBlock if kind == "accel" else Temperature, topic, qos)
plc = node.create_publisher(PlcState, "/rig/plc/state", 1000) if kind == "accel" else None
print("ready", flush=True)
while pub.get_subscription_count() == 0 and not stop.wait(0.02):
    pass
print("matched: publishing", flush=True)
rate_hz, block, period_ns = s["rate_hz"], s["block"], s["period_ns"]
start_ns = time.time_ns()
origin_ns = 0 if s.get("clock") == "sim" else start_ns
burst, sent = s.get("burst", 1), 0
def message(k):
    stamp_ns = origin_ns + k * period_ns
    if kind == "accel":
        n = np.arange(k * block, (k + 1) * block)
        samples = s["scale"] * s["amplitude"] * np.sin(2 * np.pi * 250.0 * n / rate_hz)
        msg = AccelBlock(sequence=(k % s["restart_every"] if s.get("restart_every") else k) + 1, sensor_id="STAND-IN",
                         sample_rate_hz=s.get("declared_rate_hz", rate_hz))
        msg.samples_mps2 = array.array("f", samples.astype(np.float32).tobytes())
        msg.header.frame_id = "seat_x"
    else:
        msg = Temperature(temperature=s["celsius"] + s.get("offset", 0.0) + 0.05 * math.sin(k), variance=0.0009)
        msg.header.frame_id = "cutter_body"
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    return msg
while not stop.is_set():
    # a block is sent once its last sample (of the burst's last block) is taken, a reading at once
    due_ns = start_ns + (sent + burst if kind == "accel" else sent) * period_ns
    if stop.wait(max(0, due_ns - time.time_ns()) / 1e9):
        break
    for k in range(sent, sent + burst):
        pub.publish(message(k))
    sent += burst
    if plc is not None:
        state = PlcState(mode=1, **s["plc"])
        state.header.stamp.sec, state.header.stamp.nanosec = divmod(time.time_ns(), 1_000_000_000)
        plc.publish(state)
print(f"published {sent}", flush=True)
node.destroy_node()
rclpy.shutdown()
'''


def settings(kind: str, defect: str, amplitude_mps2: float = 1.0) -> dict:
    """The stand-in's settings: the contract's rate and period, `LOAD`, and the defect's."""
    base = {"rate_hz": RATE_HZ, "block": BLOCK_SAMPLES, "amplitude": amplitude_mps2, "scale": 1.0,
            "plc": LOAD, "celsius": PROBE_C}
    period_s = BLOCK_SAMPLES / RATE_HZ if kind == "accel" else PROBE_PERIOD_S
    return {**base, "period_ns": round(period_s * 1e9), **DEFECTS[defect]}


def stand_in(kind: str, topic: str, defect: str, env, amplitude_mps2: float = 1.0) -> ChildProcess:
    """A stand-in device publishing `topic` with `defect` ("accel" or "probe")."""
    return ChildProcess.python("-c", SCRIPT, kind, topic, json.dumps(settings(kind, defect, amplitude_mps2)), env=env)
