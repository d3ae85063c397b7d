"""`tbm-rig hil check`'s rules: the project's own simulated devices pass every rule; each broken
stand-in fails exactly the rule for its fault, with one clear line, the others at most warning."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
import hil.streams as S

from tbm_rig_ros import contract
from tbm_rig_ros.hil.expectations import expectation
from tbm_rig_ros.hil.errors import HilInputError
from tbm_rig_ros.hil.observations import PublisherQos
from tbm_rig_ros.hil.report import exit_code, verdict_line, verdict_lines, verdicts_json
from tbm_rig_ros.hil.rules import (ACCEL_PEAK_MAX_MPS2, CELSIUS_TO_KELVIN, PROBE_MAX_C, PROBE_MIN_C,
                                   STANDARD_GRAVITY_MPS2, Level, judge)
from tbm_rig_ros.model import OperatingPoint, predict_steady


def _levels(exp, obs) -> dict[str, Level]:
    return {v.rule: v.level for v in judge(exp, obs)}


@pytest.mark.parametrize("observations, exp", [
    (lambda: S.good_accel(loaded=True), S.accel_expectation),
    (lambda: S.good_accel(loaded=False), S.accel_expectation),
    (S.good_probe, S.probe_expectation),
], ids=["dh5980-loaded", "dh5980-idle", "thermo_body"])
def test_the_simulated_device_passes_every_rule(observations, exp):
    verdicts = judge(exp(), observations())
    assert [verdict_line(v) for v in verdicts if v.level is not Level.PASS] == []
    assert exit_code(verdicts) == 0


def _best_effort():
    qos = PublisherQos("/dh5980_bridge", "best_effort", "volatile", "keep_last", 10)
    return S.observe(S.accel_raw(), S.accel_expectation(), publishers=(qos,))


def _sim_time():
    raws = S.accel_raw()
    return S.observe([replace(r, stamp_ns=r.stamp_ns - S.WALL_T0_NS) for r in raws], S.accel_expectation())


def _restarting_sequence():
    return S.observe([replace(r, sequence=i % 50) for i, r in enumerate(S.accel_raw())], S.accel_expectation())


def _samples_in_g(loaded: bool):
    raws = S.with_values(S.accel_raw(loaded=loaded), 1.0 / STANDARD_GRAVITY_MPS2)
    return S.observe(raws, S.accel_expectation(), rig=S.LOAD if loaded else S.IDLE)


def _wrong_sample_rate():
    return S.observe([replace(r, sample_rate_hz=10000.0) for r in S.accel_raw()], S.accel_expectation())


def _bursty(k: int = 8):
    raws = S.accel_raw()
    sent = [raws[min(len(raws) - 1, (i // k + 1) * k - 1)].arrival_ns for i in range(len(raws))]
    return S.observe([replace(r, arrival_ns=a) for r, a in zip(raws, sent)], S.accel_expectation())


def _probe_in_kelvin():
    return S.observe(S.with_values(S.probe_raw(), offset=CELSIUS_TO_KELVIN), S.probe_expectation(), rig=None)


STAND_INS = {
    "best-effort QoS": (_best_effort, S.accel_expectation, "qos", "best_effort"),
    "sim-time stamps": (_sim_time, S.accel_expectation, "stamp_clock", "sim time"),
    "restarting sequence": (_restarting_sequence, S.accel_expectation, "sequence", "restart"),
    "samples in g, loaded": (lambda: _samples_in_g(True), S.accel_expectation, "units", "reads like g"),
    "samples in g, idle": (lambda: _samples_in_g(False), S.accel_expectation, "units", "reads like g"),
    "wrong declared sample rate": (_wrong_sample_rate, S.accel_expectation, "sample_rate", "declared 10000 Hz"),
    "bursty rate": (_bursty, S.accel_expectation, "burstiness", "inter-arrival CV"),
    "probe in kelvin": (_probe_in_kelvin, S.probe_expectation, "units", "reads like kelvin"),
}


@pytest.mark.parametrize("name", STAND_INS)
def test_a_broken_stand_in_fails_exactly_its_rule(name):
    observations, exp, rule, words = STAND_INS[name]
    verdicts = judge(exp(), observations())
    failed = [v for v in verdicts if v.level is Level.FAIL]
    assert [v.rule for v in failed] == [rule], "\n".join(verdict_lines(exp(), verdicts))
    line = verdict_line(failed[0])
    assert line.startswith(f"FAIL {rule} ") and words in line and "\n" not in line
    assert exit_code(verdicts) == 1


def test_without_wall_clock_stamps_latency_is_not_judged():
    levels = _levels(S.accel_expectation(), _sim_time())
    assert levels["latency"] is Level.WARN and levels["stamp_spacing"] is Level.PASS


def test_a_loaded_rig_read_in_g_passes_when_the_operating_point_is_unknown():
    # The limit of a level check: without the PLC's operating point the loaded level in g (≈ 0.1 m/s²)
    # is one a quieter rig could give; the verdict says so.
    obs = replace(_samples_in_g(True), rig=None)
    units = next(v for v in judge(S.accel_expectation(), obs) if v.rule == "units")
    assert units.level is Level.PASS and "g not ruled out" in units.allowed


@pytest.mark.parametrize("qos, level", [
    (PublisherQos("/d", "reliable", "transient_local", "keep_last", 1000), Level.WARN),
    (PublisherQos("/d", "reliable", "volatile", "keep_last", 10), Level.WARN),
    (PublisherQos("/d", "reliable", "volatile", "keep_all", 0), Level.PASS),
    (PublisherQos("/d", "best_effort", "volatile", "keep_all", 0), Level.FAIL),
    (PublisherQos("/d", "reliable", "volatile", "unknown", 0), Level.PASS),     # another process's writer
    (PublisherQos("/d", "best_effort", "volatile", "unknown", 0), Level.FAIL),
])
def test_qos_grades_each_policy(qos, level):
    obs = S.observe(S.accel_raw(), S.accel_expectation(), publishers=(qos,))
    assert _levels(S.accel_expectation(), obs)["qos"] is level


def test_a_history_dds_does_not_carry_is_named_so():
    unseen = PublisherQos("/d", "reliable", "volatile", "unknown", 0)
    obs = S.observe(S.accel_raw(), S.accel_expectation(), publishers=(unseen,))
    verdict = next(v for v in judge(S.accel_expectation(), obs) if v.rule == "qos")
    assert verdict.measured == "/d offers reliable, volatile, history not visible over DDS"


def test_two_publishers_fail_naming_both():
    obs = S.observe(S.accel_raw(), S.accel_expectation(), publishers=(S.GOOD_QOS, replace(S.GOOD_QOS, node="/dh5980_x")))
    verdict = next(v for v in judge(S.accel_expectation(), obs) if v.rule == "publishers")
    assert verdict.level is Level.FAIL and "/dh5980_x" in verdict.measured and "still running" in verdict.measured


def test_a_wrong_type_fails():
    obs = S.observe(S.accel_raw(), S.accel_expectation(), type_names=("tbm_rig_msgs/msg/VibrationBlock",))
    assert _levels(S.accel_expectation(), obs)["type"] is Level.FAIL


def test_blocks_of_the_wrong_size_fail():
    raws = [replace(r, values=r.values[:500]) for r in S.accel_raw()]
    assert _levels(S.accel_expectation(), S.observe(raws, S.accel_expectation()))["samples_per_block"] is Level.FAIL


def test_a_lost_block_warns_and_is_counted():
    raws = [r for i, r in enumerate(S.accel_raw()) if i not in (50, 51, 120)]
    verdict = next(v for v in judge(S.accel_expectation(), S.observe(raws, S.accel_expectation())) if v.rule == "sequence")
    assert verdict.level is Level.WARN and "3 missing of 200" in verdict.measured


def test_stamps_that_jump_a_few_samples_warn_and_a_block_off_fails():
    raws = list(S.accel_raw())
    few = raws[:100] + [replace(r, stamp_ns=r.stamp_ns + 200_000) for r in raws[100:]]     # 4 samples
    far = raws[:100] + [replace(r, stamp_ns=r.stamp_ns + 50_000_000) for r in raws[100:]]  # a block
    assert _levels(S.accel_expectation(), S.observe(few, S.accel_expectation()))["stamp_spacing"] is Level.WARN
    assert _levels(S.accel_expectation(), S.observe(far, S.accel_expectation()))["stamp_spacing"] is Level.FAIL


def test_a_stamp_going_back_fails():
    raws = list(S.accel_raw())
    raws[60] = replace(raws[60], stamp_ns=raws[58].stamp_ns)
    assert _levels(S.accel_expectation(), S.observe(raws, S.accel_expectation()))["stamp_monotonic"] is Level.FAIL


@pytest.mark.parametrize("delay_ns, level", [(700_000_000, Level.WARN), (1_500_000_000, Level.FAIL)])
def test_late_arrivals_grade_latency(delay_ns, level):
    raws = [replace(r, arrival_ns=r.arrival_ns + delay_ns) for r in S.accel_raw()]
    assert _levels(S.accel_expectation(), S.observe(raws, S.accel_expectation()))["latency"] is level


def test_a_clock_ahead_of_the_host_fails():
    raws = [replace(r, stamp_ns=r.stamp_ns + 200_000_000) for r in S.accel_raw()]
    verdict = next(v for v in judge(S.accel_expectation(), S.observe(raws, S.accel_expectation()))
                   if v.rule == "stamp_clock")
    assert verdict.level is Level.FAIL and "ahead" in verdict.measured


def test_nan_samples_fail_finite():
    raws = list(S.accel_raw())
    raws[10] = replace(raws[10], values=np.where(np.arange(raws[10].values.size) < 3, np.nan, raws[10].values))
    verdict = next(v for v in judge(S.accel_expectation(), S.observe(raws, S.accel_expectation())) if v.rule == "finite")
    assert verdict.level is Level.FAIL and verdict.measured.startswith("3 NaN/inf")


def test_millimetres_per_second_squared_fail_units():
    raws = S.with_values(S.accel_raw(), 1000.0)
    assert _levels(S.accel_expectation(), S.observe(raws, S.accel_expectation()))["units"] is Level.FAIL


@pytest.mark.parametrize("every, level", [(2, Level.WARN), (4, Level.FAIL)])
def test_a_slow_probe_grades_against_the_plc_timeout(every, level):
    raws = S.probe_raw()[::every]
    levels = _levels(S.probe_expectation(), S.observe(raws, S.probe_expectation(), rig=None))
    assert levels["probe_timeout"] is level and levels["reading_period"] is Level.WARN


def test_only_the_body_probe_is_held_to_the_plc_timeout():
    exp = expectation("thermo_spare", contract.THERMO)
    assert exp.probe_timeout_ns is None
    assert "probe_timeout" not in _levels(exp, S.observe(S.probe_raw(), exp, rig=None))


def test_too_few_messages_fail_once_and_the_rest_are_not_judged():
    verdicts = judge(S.accel_expectation(), S.observe(S.accel_raw()[:3], S.accel_expectation()))
    assert [v.rule for v in verdicts if v.level is Level.FAIL] == ["messages"]
    assert next(v for v in verdicts if v.rule == "burstiness").measured == "not judged: 3 messages"


def test_the_json_form_holds_every_verdict_and_the_exit_code():
    verdicts = judge(S.accel_expectation(), _best_effort())
    document = json.loads(verdicts_json(S.accel_expectation(), verdicts))
    assert document["exit_code"] == 1 and document["topic"] == "/rig/sensors/dh5980_x/accel"
    assert [v["rule"] for v in document["verdicts"]] == [v.rule for v in verdicts]
    assert {"rule": "qos", "level": "fail"}.items() <= document["verdicts"][2].items()


def test_an_unknown_module_is_refused_naming_it():
    with pytest.raises(HilInputError, match=r"module='tbm_rig_ros.nodes.plc' refused: allowed a sensor module"):
        expectation("plc", contract.PLC)


def test_a_graphs_sample_rate_replaces_the_default():
    exp = expectation("dh5980_x", contract.DH5980, sample_rate_hz=5000.0)
    assert exp.sample_rate_hz == 5000.0 and exp.samples_per_block == 250


def test_the_accelerometer_peak_bound_is_ten_times_the_rigs_loudest_corner():
    corner = predict_steady(OperatingPoint(radial_load_n=8000.0, speed_rpm=40.0, interference_um=30.0),
                            vibration_duration_s=2.0)
    assert 10 * max(corner.seat_x_peak_mps2, corner.disc_y_peak_mps2) <= ACCEL_PEAK_MAX_MPS2 * 1.1


def test_the_probe_range_in_kelvin_lies_wholly_above_it_in_celsius():
    assert PROBE_MIN_C + CELSIUS_TO_KELVIN > PROBE_MAX_C
