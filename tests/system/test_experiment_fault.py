"""An interlock during `tbm-rig experiment` ends the run: exit 1 naming the PLC's cause, the graph
stopped only after the PLC ramped the cutter down, and the bag holds the FAULT and the ramp."""

from __future__ import annotations

import os
from importlib import resources

import numpy as np
import pytest
import yaml
from conftest import unique_domain_id
from published_counts import assert_everything_published_is_recorded
from waiting import ChildProcess

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.plc import Mode

pytestmark = pytest.mark.system

LIMIT_C = 20.5  # the probe reads 20.0 °C at the start, 20.5 °C after ≈ 2 min of the default cut


def low_limit_graph(tmp_path):
    graph = yaml.safe_load((resources.files("tbm_rig_ros") / "graphs" / "rig.yaml").read_text())
    (plc,) = [n for n in graph["nodes"] if n["name"] == "plc"]
    plc.setdefault("parameters", {})["body_temperature_max_c"] = LIMIT_C
    path = tmp_path / "graph.yaml"
    path.write_text(yaml.safe_dump(graph))
    return path


@pytest.fixture(scope="module")
def over_temperature_run(tmp_path_factory):
    tmp_path = tmp_path_factory.mktemp("fault")
    env = dict(os.environ, ROS_DOMAIN_ID=str(unique_domain_id()),
               ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    out = tmp_path / "exp"
    with ChildProcess.python("-m", "tbm_rig_ros.cli", "experiment", "--out", str(out), "--graph",
                             str(low_limit_graph(tmp_path)), "--timeout-s", "120", env=env) as child:
        code = child.proc.wait(timeout=180)
        output = child.output()
    return code, output, out


@pytest.fixture(scope="module")
def over_temperature_bag(over_temperature_run):
    return over_temperature_run[2] / "bag"


def test_an_over_temperature_fault_ends_the_experiment_with_its_cause(over_temperature_run):
    code, output, out = over_temperature_run
    assert code == 1, output
    assert "FAILED: program" in output and "PLC FAULT: FAULT: over-temperature" in output, output
    assert f"the bag up to the failure: {out / 'bag'}" in output
    plc = load_run(out / "bag").plc
    mode = np.asarray(plc.values["mode"])
    thrust = np.asarray(plc.values["thrust_n"])
    first = int(np.argmax(mode == Mode.FAULT))
    assert mode[first] == Mode.FAULT and thrust[first] > 0  # faulted while cutting
    assert np.all(mode[first:] == Mode.FAULT)                # latched to the end of the bag
    assert thrust[-1] == 0.0 and np.asarray(plc.values["speed_rpm"])[-1] == 0.0
    assert np.all(np.diff(thrust[first:]) <= 0)              # ramped down, never up


def test_the_over_temperature_fault_acts_within_the_plcs_reaction_bound(over_temperature_bag):
    """The PLC ticks up to 32 simulator steps (of 50 ms) ahead; a reading over the limit stamped t
    faults it at its first tick not yet published: no later than t + (32 + 1) × 50 ms."""
    run = load_run(over_temperature_bag)
    probe = run.temperature[contract.temperature_topic(contract.BODY_PROBE)]
    over = np.flatnonzero(np.asarray(probe.values["temperature"]) > LIMIT_C)
    mode = np.asarray(run.plc.values["mode"])
    fault_s = run.plc.stamps_ns[int(np.argmax(mode == Mode.FAULT))] / 1e9
    reading_s = probe.stamps_ns[over[0]] / 1e9
    assert 0.0 <= fault_s - reading_s <= (32 + 1) * 0.05 + 1e-9, (reading_s, fault_s)


def test_a_run_aborted_on_a_fault_still_holds_every_message_published(over_temperature_run):
    _, output, out = over_temperature_run
    logged = assert_everything_published_is_recorded(out / "bag", output)
    assert set(logged) == set(load_run(out / "bag").stats), logged
