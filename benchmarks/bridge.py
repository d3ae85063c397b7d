"""Live bridge rate: what a Foxglove-protocol client receives of the two 20 kHz accelerometers.

    .venv/bin/python benchmarks/bridge.py        (≈ 1–2 min; writes benchmarks/results/bridge.json)

Starts `graphs/rig_with_bridge.yaml` (recorder left out, bridge on a free port) twice: paced to
the wall clock as `tbm-rig up` runs it (real_time_factor 1), and flat out (real_time_factor 0:
the simulator as fast as the graph goes, unloaded, PLC idle). A client (websockets, subprotocol
foxglove.sdk.v1) subscribes to /rig/sensors/dh5980_{x,y}/accel and counts, for MEASURE_S of
wall time from WARMUP_S after the first block: messages/s, samples/s (from each block's own
sample count) and the blocks missing from the sequence numbers it saw (drop). Each payload is
decoded with the analyser's AccelBlock reader (`analysis.accel_store.parse_accel`, the bag's
layout reader on the message's schema).
"""

from __future__ import annotations

import json
import os
import re
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from domains import benchmark_domain_id  # noqa: E402

from tbm_rig_ros import contract  # noqa: E402
from tbm_rig_ros.analysis.accel_store import parse_accel  # noqa: E402
from tbm_rig_ros.launch import Launcher, load_graph  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
GRAPH = ROOT / "tbm_rig_ros" / "graphs" / "rig_with_bridge.yaml"
RESULTS = Path(__file__).parent / "results" / "bridge.json"
TOPICS = (contract.accel_topic("dh5980_x"), contract.accel_topic("dh5980_y"))
MEASURE_S = 10.0
WARMUP_S = 3.0  # after the first block: the paced simulator catches up on its start-up first
STARTUP_S = 90.0
URL_LINE = re.compile(r"on ws://127\.0\.0\.1:(\d+) ")


def _graph(real_time_factor: float, domain: int):
    graph = load_graph(GRAPH).without("recorder")
    graph = graph.with_parameters("bridge", {"port": 0})
    graph = graph.with_parameters("bearing_sim", {"real_time_factor": real_time_factor})
    import dataclasses
    return dataclasses.replace(graph, domain_id=domain, env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"})


def _url(launcher: Launcher) -> str:
    deadline = time.monotonic() + STARTUP_S
    while time.monotonic() < deadline:
        for line in launcher.output("bridge"):
            match = URL_LINE.search(line)
            if match:
                return f"ws://127.0.0.1:{match.group(1)}"
        time.sleep(0.1)
    raise SystemExit(f"no bridge URL within {STARTUP_S} s")


def _block(data: bytes) -> tuple[int, int]:
    """(sequence, number of samples) of an AccelBlock payload."""
    head = parse_accel(bytes(data))
    if head is None:
        raise SystemExit(f"a {len(data)}-byte payload is not an AccelBlock in little-endian CDR")
    return head.sequence, head.count


def _subscribe(ws) -> dict[int, str]:
    """Subscribe to TOPICS once advertised; subscription id → topic."""
    channels: dict[str, int] = {}
    deadline = time.monotonic() + STARTUP_S
    while not all(t in channels for t in TOPICS):
        if time.monotonic() > deadline:
            raise SystemExit(f"channels not advertised within {STARTUP_S} s: {sorted(channels)}")
        message = ws.recv(timeout=STARTUP_S)
        if isinstance(message, str) and json.loads(message).get("op") == "advertise":
            channels.update({c["topic"]: c["id"] for c in json.loads(message)["channels"]})
    ids = {i: topic for i, topic in enumerate(TOPICS, 1)}
    ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": i, "channelId": channels[t]}
                                                             for i, t in ids.items()]}))
    return ids


def _measure(url: str) -> dict[str, dict[str, float]]:
    from websockets.sync.client import connect
    seen: dict[str, list[tuple[int, int]]] = {t: [] for t in TOPICS}
    with connect(url, subprotocols=["foxglove.sdk.v1"], max_size=None) as ws:
        ids = _subscribe(ws)
        start = end = warm = None
        while end is None or time.monotonic() < end:
            message = ws.recv(timeout=STARTUP_S)
            if not isinstance(message, bytes) or message[0] != 1:
                continue
            now = time.monotonic()
            if start is None:
                warm, start = now + WARMUP_S, now + WARMUP_S
                end = start + MEASURE_S
            if now < warm:
                continue
            topic = ids[int.from_bytes(message[1:5], "little")]
            seen[topic].append(_block(message[13:]))
        elapsed = time.monotonic() - start
    return {topic: _rates(blocks, elapsed) for topic, blocks in seen.items()}


def _rates(blocks: list[tuple[int, int]], elapsed_s: float) -> dict[str, float]:
    sequences = [s for s, _ in blocks]
    expected = sequences[-1] - sequences[0] + 1 if sequences else 0
    return {"messages": len(blocks), "messages_per_s": round(len(blocks) / elapsed_s, 1),
            "samples_per_s": round(sum(n for _, n in blocks) / elapsed_s),
            "dropped": expected - len(set(sequences)),
            "out_of_order": sum(1 for a, b in zip(sequences, sequences[1:]) if b <= a)}


def run(real_time_factor: float) -> dict:
    graph = _graph(real_time_factor, benchmark_domain_id())
    with open(os.devnull, "w") as sink, Launcher(graph, sink=sink) as launcher:
        launcher.start()
        result = _measure(_url(launcher))
        launcher.shutdown()
    return {"real_time_factor": real_time_factor, "measure_s": MEASURE_S, "warmup_s": WARMUP_S, "topics": result}


def main() -> int:
    results = {"benchmark": "bridge", "when": time.strftime("%Y-%m-%d"), "cpus": os.cpu_count(),
               "wall_clock": run(1.0), "flat_out": run(0.0)}
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
