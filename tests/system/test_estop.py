"""System test: an e-stop pressed during a cut ramps the thrust to zero at the e-stop rate, and
the bag records it (mode ESTOP, the latch, the ramp, the abandoned program)."""

from __future__ import annotations

import re


import numpy as np
import pytest
from graph_runs import cutting
from published_counts import assert_everything_published_is_recorded
from waiting import rig_s

from tbm_rig_ros.analysis import load_run  # noqa: E402
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH, prepare_graph  # noqa: E402
from tbm_rig_ros.launch import load_graph  # noqa: E402
from tbm_rig_ros.model import Profile  # noqa: E402
from tbm_rig_ros.plc import Mode, parse_program  # noqa: E402

pytestmark = pytest.mark.system

PROGRAM = parse_program("""
name: estop-test
interference_um: 30
sensors: [dh5980_x, thermo_body]
steps:
  - {name: run-up, thrust_n: 0, speed_rpm: 20, duration_s: 1.5}
  - {name: cut, thrust_n: 5000, speed_rpm: 20, duration_s: 60}
  - {name: unload, thrust_n: 0, speed_rpm: 0, duration_s: 1}
""")
ESTOP_RAMP_N_PER_S = 8000.0  # the PLC's default estop_thrust_ramp_n_per_s


@pytest.fixture(scope="module")
def estop_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("estop")
    graph = prepare_graph(load_graph(DEFAULT_GRAPH), out / "bag", PROGRAM, Profile.PHYSICAL)
    with cutting(graph, out, PROGRAM, 5000.0, 9.0) as run:
        plc = run.conductor
        pressed_at_s = rig_s(plc.plc)
        reply = plc.estop()
        plc.wait_for(lambda: plc.plc.mode == Mode.ESTOP and plc.plc.speed_rpm == 0.0
                     and rig_s(plc.plc) > pressed_at_s + 3.0, 60.0, "the e-stop ramp")
    assert run.exit_code == 0, (out / "graph.log").read_text()[-3000:]
    assert_everything_published_is_recorded(out / "bag", (out / "graph.log").read_text())
    return load_run(out / "bag"), pressed_at_s, reply


def test_the_bag_records_the_estop_latch_and_the_abandoned_program(estop_bag):
    run, pressed_at_s, _ = estop_bag
    t_s = run.plc.stamps_ns / 1e9
    mode = run.plc.values["mode"]
    first = int(np.argmax(mode == Mode.ESTOP))
    assert mode[first] == Mode.ESTOP and t_s[first] >= pressed_at_s
    assert np.all(mode[first:] == Mode.ESTOP)              # latched to the end
    assert np.all(np.isin(mode[:first], (Mode.IDLE, Mode.RUNNING))) and mode[first - 1] == Mode.RUNNING
    assert run.plc.values["thrust_setpoint_n"][first] == 0.0
    step = run.plc.values["program_step"]
    assert step[first - 1] == 1 and np.all(step[first:] == 0)   # the cut step, then no program


def test_thrust_ramps_to_zero_at_the_estop_rate(estop_bag):
    run, _, _ = estop_bag
    t_s = run.plc.stamps_ns / 1e9
    thrust = run.plc.values["thrust_n"]
    first = int(np.argmax(run.plc.values["mode"] == Mode.ESTOP))
    assert thrust[first - 1] == 5000.0
    falling = np.flatnonzero((t_s >= t_s[first]) & (thrust > 0.0))
    slope = np.diff(thrust[falling]) / np.diff(t_s[falling])
    assert np.allclose(slope, -ESTOP_RAMP_N_PER_S, rtol=1e-6)
    zero_at = t_s[falling[-1] + 1]
    assert zero_at - t_s[first - 1] == pytest.approx(5000.0 / ESTOP_RAMP_N_PER_S, abs=0.051)
    assert np.all(thrust[falling[-1] + 1:] == 0.0)
    # the simulator followed: the bearing's radial load fell with the PLC's thrust
    load = np.interp(t_s[falling[-1] + 2], run.bearing.stamps_ns / 1e9, run.bearing.values["radial_load_n"])
    assert load == 0.0


def test_the_estop_acts_within_the_plcs_reaction_bound(estop_bag):
    """The PLC's reply names the /clock it had seen and its first tick not yet published; the latch
    shows at exactly that tick, no later than the lead (32 steps of 50 ms) plus one step after it."""
    run, _, reply = estop_bag
    match = re.fullmatch(r"e-stop latched at /clock (\d+\.\d{3}) s; acts from tick (\d+\.\d{3}) s", reply)
    assert match, reply
    clock_s, tick_s = float(match[1]), float(match[2])
    first = int(np.argmax(run.plc.values["mode"] == Mode.ESTOP))
    assert run.plc.stamps_ns[first] / 1e9 == pytest.approx(tick_s, abs=5e-4)
    assert 0.0 < tick_s - clock_s <= (32 + 1) * 0.05 + 1e-9, (clock_s, tick_s)
