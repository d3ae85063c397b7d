"""Is a lost tail Fast DDS's doing? Two plain rclpy processes, nothing of this project's.

A reliable writer (std_msgs/UInt64, keep-last 1000) publishes N numbered messages at a rate,
then its process exits at once: the node destroyed, the context shut down, with or without
`wait_for_all_acked` first. The reader, in this process, does not take a single message until
the writer's process has gone (it "takes late"), then drains its history. If Fast DDS removed
the samples of a deleted writer from the reader's history, the reader would get fewer than N.

    .venv/bin/python scripts/repro_lost_tail.py [--messages 2000] [--rate-hz 1000] [--runs 4]

Measured on this machine (README, "Every message published is in the bag"): every run received
every message, so the losses the project saw were its own (the recorder subscribing after the
first messages, and closing before the publishers' last ones), not Fast DDS's.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

QOS_DEPTH = 1000
WRITER = r"""
import sys, time, rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import UInt64
n, rate_hz, ack = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3] == "1"
rclpy.init()
node = rclpy.create_node("tail_writer")
pub = node.create_publisher(UInt64, "/tail", QoSProfile(depth=%d, reliability=ReliabilityPolicy.RELIABLE))
deadline = time.monotonic() + 30
while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
    time.sleep(0.01)
for i in range(1, n + 1):
    pub.publish(UInt64(data=i))
    time.sleep(1.0 / rate_hz)
if ack:
    pub.wait_for_all_acked(Duration(seconds=1))
node.destroy_node()
rclpy.shutdown()
""" % QOS_DEPTH


def one_run(messages: int, rate_hz: float, ack: bool) -> tuple[int, int, int]:
    """(messages received, the lowest and the highest number received) by a reader that takes
    only after the writer's process has exited."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import UInt64
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("tail_reader", context=context)
        got: list[int] = []
        node.create_subscription(UInt64, "/tail", lambda m: got.append(m.data),
                                 QoSProfile(depth=QOS_DEPTH, reliability=ReliabilityPolicy.RELIABLE))
        writer = subprocess.run([sys.executable, "-c", WRITER, str(messages), str(rate_hz), "1" if ack else "0"],
                                timeout=120, check=True)
        assert writer.returncode == 0
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + 5
        while len(got) < messages and time.monotonic() < deadline:   # the writer is gone: take late
            executor.spin_once(timeout_sec=0.05)
        executor.shutdown()
        node.destroy_node()
        return len(got), min(got, default=0), max(got, default=0)
    finally:
        rclpy.try_shutdown(context=context)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--messages", type=int, default=2000, help=f"at most the depth, {QOS_DEPTH}, is kept "
                        "by a reader that takes late; more tests keep-last, not the writer's exit")
    parser.add_argument("--rate-hz", type=float, default=1000.0)
    parser.add_argument("--runs", type=int, default=4)
    args = parser.parse_args(argv)
    expected = min(args.messages, QOS_DEPTH)
    whole = 0
    for i in range(args.runs):
        ack = i % 2 == 1
        received, lowest, highest = one_run(args.messages, args.rate_hz, ack)
        ok = received == expected and (lowest, highest) == (args.messages - expected + 1, args.messages)
        whole += ok
        print(f"run {i + 1}: writer exited {'after' if ack else 'without'} an acknowledgement wait; "
              f"the late reader took {received} (numbers {lowest}–{highest}; the last {expected} "
              f"of {args.messages} expected): {'whole' if ok else 'TAIL LOST'}", flush=True)
    print(f"{whole} of {args.runs} runs whole")
    return 0 if whole == args.runs else 1


if __name__ == "__main__":
    raise SystemExit(main())
