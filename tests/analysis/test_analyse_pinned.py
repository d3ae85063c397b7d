"""Regression pins of the single-bag analysis (`tbm-rig analyse BAG`) on the committed sample bag.

The literals were copied from the analyser's output before the layout redesign (issue 11) merged
its hold finders and model replays; any later shift of a number must show up here and be
explained beside the literal that moved. They are pins, not oracles: the oracles of the same code
are in test_paper_report.py (synthetic bags with known signals).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tbm_rig_ros.analysis import analyse_bag

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"
REL = 1e-9

WINDOW_NS = (7_550_000_000, 11_450_000_000)   # the 5000 N hold, minus 1 s settling
OPERATING_POINT = (5000.0, 20.0, 30.0)        # N, rpm, µm

# (quantity, unit, measured, model) in the analyser's row order
# Issue 26 re-recorded the sample bag (its model hash: the assembly options and the ranges are new fields) with
# the friction's axial load the pair's own: measured x RMS 1.2374 -> 1.2548, peak 5.0909 -> 4.6077, y RMS
# 0.35675 -> 0.34213, peak 1.6274 -> 1.4453 m/s² (a new recording; the topic order changed with it); model probe
# 20.05533 -> 20.05500 C (less friction heat), the model's accelerations unchanged to 7 digits.
# Issue 26 part 7 moved the model column (deliberately; the measured one is the bag's): a 6.5-inch disc (more CSM
# rock heat at the hub: probe 20.05126 -> 20.05533 C at t = 11 s), the path's phases drawn from the geometry seed
# and the cutterhead mode on the rock contact (14.6 Hz at 5 kN, was 18): x RMS 1.2298 -> 1.1332, peak 4.9424 ->
# 3.6116, y RMS 0.36465 -> 0.34310, peak 1.70644 -> 1.42726 m/s².
# Issue 25 re-recorded the sample bag with today's model (scripts/record_sample_bag.py): the measured column
# moved (x RMS 0.5138 -> 1.2374, peak 2.9938 -> 5.0909, y RMS 0.6215 -> 0.3568, peak 2.4648 -> 1.6274 m/s²;
# the probe still reads 20.0 °C; two recordings gave the same numbers) and the gap rows follow the new bag's
# topic order (the order the recorder discovered the topics in, which differs from one recording to the next);
# the model column, a replay of the same PLC history, did not move.
# Issue 13 moved the four accelerometer model values (deliberately): the modes became the rig structure of
# model/data/rig_structure.yaml (an 18 Hz cutterhead/frame mode that the chipping drives: X RMS 0.486 -> 1.230,
# peak 2.27 -> 4.94 m/s²), Y is driven by the rolling force and the lateral mode instead of a copy of the normal
# force (RMS 0.613 -> 0.365), and the DH5980 band is flat within ±5 % over 10-2000 Hz (corners 5.7 Hz / 2.64 kHz).
# Issue 12 moved the model column (deliberately): the probe reads the hub (the paper's tool body), which
# takes the rock heat directly (20.00140 -> 20.05126 C at t = 11 s); the friction follows the roller
# loads and the clearance the temperatures, which moves the replay's stiffness and so the RMS / peak
# (e.g. x RMS 0.48651 -> 0.48616; the contact-model changes of the same issue may share in that).
ROWS = [
    ("/rig/sensors/thermo_body/temperature at t=11 s", "°C", 20.0, 20.05499819623358),
    ("/rig/sensors/dh5980_y/accel RMS", "m/s²", 0.34213286686662076, 0.3431015544257554),
    ("/rig/sensors/dh5980_y/accel peak", "m/s²", 1.4452509880065918, 1.4272625550198752),
    ("/rig/sensors/dh5980_x/accel RMS", "m/s²", 1.2547679332226391, 1.1331723558452367),
    ("/rig/sensors/dh5980_x/accel peak", "m/s²", 4.607726097106934, 3.6115938444375),
] + [(f"{topic} sequence gaps", "msgs", 0.0, 0.0) for topic in (
    "/rig/sensors/dh5980_y/accel", "/rig/sensors/dh5980_x/accel", "/rig/sensors/thermo_body/temperature",
    "/clock", "/rig/bearing/state", "/rig/bearing/vibration", "/rig/plc/state")]

# issue 12: SKF friction, CSM rock heat at the hub, body = the probe's node (hub); was 33.828 / 24.222 C / 1246.8 s
# issue 26 part 7: the 6.5-inch disc's rock heat; was 24.73091579467568 / 24.46754272708421 / 1480.9388277829914
# issue 26: the friction's axial load the pair's own; was 24.936266492881096 / 24.732013233494914 / 1478.0985354513152
STEADY_ROLLER_C, STEADY_BODY_C, ROLLER_TIME_TO_95_S = 24.69014600622078, 24.60185482037082, 1486.7810244083296


@pytest.fixture(scope="module")
def analysis():
    return analyse_bag(SAMPLE_BAG)


def test_hold_window_and_operating_point(analysis):
    op = analysis.operating_point
    assert analysis.window_ns == WINDOW_NS
    assert (op.radial_load_n, op.speed_rpm, op.interference_um) == OPERATING_POINT


def test_row_names_and_units(analysis):
    assert [(r.quantity, r.unit) for r in analysis.rows] == [(q, u) for q, u, _, _ in ROWS]


@pytest.mark.parametrize(("quantity", "unit", "measured", "model"), ROWS, ids=[r[0] for r in ROWS])
def test_row_numbers(analysis, quantity, unit, measured, model):
    (row,) = [r for r in analysis.rows if r.quantity == quantity]
    assert row.measured == pytest.approx(measured, rel=REL, abs=1e-12)
    assert row.model == pytest.approx(model, rel=REL, abs=1e-12)


def test_steady_state_at_the_operating_point(analysis):
    steady = analysis.steady
    assert steady.snapshot.roller_temperature_c == pytest.approx(STEADY_ROLLER_C, rel=REL)
    assert steady.snapshot.body_temperature_c == pytest.approx(STEADY_BODY_C, rel=REL)
    assert steady.roller_time_to_95_percent_s == pytest.approx(ROLLER_TIME_TO_95_S, rel=REL)
