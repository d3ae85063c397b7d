"""System test: the PLC ticking ahead of the simulator (its lead) records the same bag as lockstep.

The same short programme runs twice through the real graph: with `--plc-lead-ticks 0` (one
PLC-simulator round trip per step) and with the default lead. Every message of every topic,
deserialised by rosbags (an independent reader), must be the same before the PLC's report that
the programme completed (stamped earlier: the vibration block stamped at that report is the step
after it, which the simulator may or may not take before the conductor's stop arrives). After it the conductor stops the simulator on the wall clock, so the
tails differ in length in either mode (and a leading PLC has published its lead beyond the end).
A /clock the simulator publishes again because the PLC had not answered it within 0.25 s of wall
time (`bearing_sim.CLOCK_REPEAT_SEC`, start-up under load) is a wall-clock artefact in either
mode: repeats of the same stamp are compared once.
"""

from __future__ import annotations

import pytest
from bag_payloads import completed_ns, payloads

from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.experiment.run import run_experiment
from tbm_rig_ros.plc import parse_program
from waiting import isolated_ros_env

pytestmark = pytest.mark.system

PROGRAM = parse_program({"name": "lead-equivalence", "interference_um": 30, "steps": [
    {"name": "run-up", "thrust_n": 0, "speed_rpm": 20, "duration_s": 1.5},
    {"name": "cut", "thrust_n": 5000, "speed_rpm": 20, "duration_s": 4},
    {"name": "unload", "thrust_n": 0, "speed_rpm": 0, "duration_s": 0.5}]})


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    out = tmp_path_factory.mktemp("lead")
    for ticks in (0, 32):
        with isolated_ros_env(), (out / f"graph{ticks}.log").open("w") as log:
            run_experiment(out / str(ticks), PROGRAM, sink=log, timeout_s=120.0, lead_ticks=ticks)
    return out / "0" / "bag", out / "32" / "bag"


def test_both_bags_are_complete(bags):
    for bag in bags:
        for topic, stats in load_run(bag).stats.items():
            assert stats.count > 0 and stats.sequence_gaps == 0 and stats.first_sequence == 1, (bag, topic, stats)


def test_lead_and_lockstep_record_the_same_payloads_up_to_the_programme_end(bags):
    lockstep, lead = (payloads(bag) for bag in bags)
    end_ns = completed_ns(bags[0])
    assert completed_ns(bags[1]) == end_ns > 6_000_000_000            # 1.5 + 4 + 0.5 s, then the ramp down
    assert set(lockstep) == set(lead)
    for topic in lockstep:
        a = [p for p in lockstep[topic] if p[0] < end_ns]
        b = [p for p in lead[topic] if p[0] < end_ns]
        assert len(a) > 0 and len(a) == len(b), (topic, len(a), len(b))
        first = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), None)
        assert first is None, f"{topic}: message {first} (stamp {a[first][0]} ns) differs"


def test_the_leading_plc_ran_ahead_of_the_simulator_and_the_lockstep_one_did_not(bags):
    lockstep, lead = (payloads(bag) for bag in bags)
    ahead_ns = [max(t for t, _ in run["/rig/plc/state"]) - max(t for t, _ in run["/clock"])
                for run in (lockstep, lead)]
    assert ahead_ns[0] <= 0 < ahead_ns[1] <= 32 * 50_000_000, ahead_ns
