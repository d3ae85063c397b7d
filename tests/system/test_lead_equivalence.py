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
from bag_payloads import assert_same_payloads_to_the_programme_end, payloads, short_cut

from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.experiment.run import run_experiment
from waiting import isolated_ros_env

pytestmark = pytest.mark.system

PROGRAM = short_cut("lead-equivalence")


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
    assert_same_payloads_to_the_programme_end(*bags)


def test_the_leading_plc_ran_ahead_of_the_simulator_and_the_lockstep_one_did_not(bags):
    lockstep, lead = (payloads(bag) for bag in bags)
    ahead_ns = [max(t for t, _ in run["/rig/plc/state"]) - max(t for t, _ in run["/clock"])
                for run in (lockstep, lead)]
    assert ahead_ns[0] <= 0 < ahead_ns[1] <= 32 * 50_000_000, ahead_ns
