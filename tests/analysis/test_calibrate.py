"""`tbm-rig calibrate thermal` on synthetic bags recorded with deliberately changed parameters.

The bag's probe history comes from a `RigModel` stepped directly here (not through the replay under
test) with the heat scale ×1.2 and the hub's conductance to ambient ×0.8, read by the project's
probe model (`sensors.ThermoProbe`: 8 s lag, 0.03 K noise, 0.1 K resolution, 1 Hz). The oracle is
the changed parameters themselves.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis import AnalysisError, load_run
from tbm_rig_ros.analysis import calibrate as cal
from tbm_rig_ros.analysis import replay as rp
from tbm_rig_ros.analysis.recorded import Series
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.model.profile_file import load_profile_file, write_profile_file
from tbm_rig_ros.sensors import ThermoConfig, ThermoProbe

PLC_PERIOD_S = 0.5
TRUE_FACTORS = {"heat.heat_scale": 1.2, "thermal.hub_ambient_w_per_k": 0.8, "thermal.body_ambient_w_per_k": 1.0}
STEPS = [Step(10, 0, 20), Step(1800, 3000, 20), Step(2400, 0, 0), Step(10, 0, 20), Step(1800, 6000, 20),
         Step(3600, 0, 0)]


def _changed(params: RigParameters, factors: dict[str, float]) -> RigParameters:
    heat = dataclasses.replace(params.heat, heat_scale=params.heat.heat_scale * factors["heat.heat_scale"])
    thermal = dataclasses.replace(
        params.thermal,
        hub_ambient_w_per_k=params.thermal.hub_ambient_w_per_k * factors["thermal.hub_ambient_w_per_k"],
        body_ambient_w_per_k=params.thermal.body_ambient_w_per_k * factors["thermal.body_ambient_w_per_k"])
    return dataclasses.replace(params, heat=heat, thermal=thermal)


def recorded_probe(plc: list[tuple[int, dict]], params: RigParameters, seed: int = 7) -> list[tuple[int, float]]:
    """The probe readings of a rig with `params` under the PLC history `plc` (RigModel stepped here)."""
    model = RigModel(params, initial_temperature_c=20.0, vibration=False)
    probe = ThermoProbe(ThermoConfig(seed=seed))
    readings = probe.update(0, 20.0)
    for (t0, fields), (t1, _) in zip(plc, plc[1:]):
        op = OperatingPoint(radial_load_n=fields["thrust_n"], speed_rpm=fields["speed_rpm"], interference_um=fields["interference_um"])
        model.step(op, (t1 - t0) / 1e9)
        readings += probe.update(t1, float(model.temperatures_c[params.thermal.probe_node]))
    return readings


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    plc = plc_states(STEPS, PLC_PERIOD_S)
    truth = _changed(RigParameters(), TRUE_FACTORS)
    bag = write_bag(tmp_path_factory.mktemp("cal") / "bag", BagSpec(plc=plc, probe=recorded_probe(plc, truth)))
    return bag, cal.calibrate_thermal([bag])


def test_the_synthetic_history_has_rises_and_cool_downs(synthetic):
    bag, result = synthetic
    kinds = [s.kind for s in result.bags[0].segments if s.usable]
    assert kinds == ["hold", "cool-down", "hold", "cool-down"]
    readings = result.bags[0].readings_c
    assert readings.max() - readings.min() > 3.0     # the probe really moved


def test_calibration_recovers_the_changed_parameters(synthetic):
    _, result = synthetic
    base = RigParameters()
    truth = {"heat.heat_scale": base.heat.heat_scale * 1.2,
             "thermal.hub_ambient_w_per_k": base.thermal.hub_ambient_w_per_k * 0.8,
             "thermal.body_ambient_w_per_k": base.thermal.body_ambient_w_per_k}
    assert [f.path for f in result.fitted] == list(cal.FITTED_PARAMETERS)
    for f in result.fitted:
        assert f.value == pytest.approx(truth[f.path], rel=0.03), f
        assert abs(f.value - truth[f.path]) <= 2.0 * f.sigma, f      # the 1-sigma uncertainty covers it
        # the Jacobian's sigma was 0.05-0.9 %; the stated one (bootstrap over 4 segments, probe-lag
        # term) is larger, up to 4.4 % for the seat's conductance
        assert f.jacobian_sigma <= f.sigma and 0.0 < f.relative_sigma < 0.06, f
    assert not result.warnings
    # the probe's own noise and quantisation: sqrt(0.03^2 + 0.1^2 / 12) = 0.042 K
    assert result.rms_residual_c == pytest.approx(math.hypot(0.03, 0.1 / math.sqrt(12)), rel=0.15)


def test_a_profile_file_round_trips_into_the_analysers_replay(synthetic, tmp_path):
    bag, result = synthetic
    path = write_profile_file(result.profile_file(), tmp_path / "rig.yaml")
    loaded = load_profile_file(path)
    assert loaded.provenance == f"fitted on {bag} by tbm-rig calibrate thermal"
    assert [o.path for o in loaded.overrides] == list(cal.FITTED_PARAMETERS)
    assert all(o.uncertainty is not None and o.uncertainty > 0 for o in loaded.overrides)
    run = load_run(bag)
    probe = next(iter(run.temperature.values()))
    params = rp.run_parameters(run, profile_file=loaded)
    replayed = rp.replay(run, params, int(run.plc.stamps_ns[-1]), vibration=False)
    model = replayed.temperature_at(rp.PROBE, probe.stamps_ns)
    measured = probe.values["temperature"]
    calibrated_rms = float(np.sqrt(np.mean((model - measured) ** 2)))
    physical = rp.replay(run, rp.run_parameters(run), int(run.plc.stamps_ns[-1]), vibration=False)
    physical_rms = float(np.sqrt(np.mean((physical.temperature_at(rp.PROBE, probe.stamps_ns) - measured) ** 2)))
    # the replay has no probe lag: the calibrated model is within ~0.1 K (lag ~8 s x rate), the base
    # one far off
    assert calibrated_rms < 0.1 < 0.5 < physical_rms


def test_a_bag_without_a_usable_hold_or_cool_down_is_refused(tmp_path):
    steps = [Step(10, 0, 20), Step(60, 3000, 20), Step(60, 0, 0)]     # 60 s each: too short
    plc = plc_states(steps, PLC_PERIOD_S)
    bag = write_bag(tmp_path / "short", BagSpec(plc=plc, probe=recorded_probe(plc, RigParameters())))
    with pytest.raises(AnalysisError, match=r"no usable hold or cool-down.*at least 120 s.*found: hold 10-70 s"):
        cal.calibrate_thermal([bag])


def test_a_bag_without_a_probe_is_refused(tmp_path):
    bag = write_bag(tmp_path / "noprobe", BagSpec(plc=plc_states(STEPS[:3], PLC_PERIOD_S)))
    with pytest.raises(AnalysisError, match="no probe readings"):
        cal.calibrate_thermal([bag])


def test_a_cool_down_alone_cannot_give_the_heat_scale(tmp_path):
    steps = [Step(10, 0, 20), Step(60, 8000, 20), Step(900, 0, 0)]   # a usable cool-down, no usable hold
    plc = plc_states(steps, PLC_PERIOD_S)
    bag = write_bag(tmp_path / "cool", BagSpec(plc=plc, probe=recorded_probe(plc, RigParameters())))
    with pytest.raises(AnalysisError, match="no usable hold in any bag: a cool-down alone cannot tell the heat"):
        cal.calibrate_thermal([bag])


def test_a_bag_without_any_hold_is_refused(tmp_path):
    plc = plc_states([Step(600, 0, 0)], PLC_PERIOD_S)
    bag = write_bag(tmp_path / "idle", BagSpec(plc=plc, probe=[(t * 10**9, 20.0) for t in range(600)]))
    with pytest.raises(AnalysisError, match="no usable hold or cool-down.*found: none"):
        cal.calibrate_thermal([bag])


def test_thinned_history_keeps_every_change_and_the_held_values():
    plc = plc_states([Step(3, 1000, 20), Step(2.5, 0, 0)], 0.05)
    stamps = np.array([t for t, _ in plc], dtype=np.int64)
    values = {k: np.array([f[k] for _, f in plc], dtype=float) for k in ("thrust_n", "speed_rpm", "interference_um")}
    thin = cal.thinned_history(Series(stamps, values), step_s=1.0)
    assert list(thin.stamps_ns) == [0, 10**9, 2 * 10**9, 3 * 10**9, 4 * 10**9, 5 * 10**9, stamps[-1]]
    assert list(thin.values["thrust_n"]) == [1000, 1000, 1000, 0, 0, 0, 0]


def test_probe_lag_matches_the_first_order_solution():
    t = np.linspace(0.0, 60.0, 61)
    ramp = 0.5 * t                        # a ramp into a lag tau: p = u - a tau (1 - exp(-t / tau))
    tau = 8.0
    expected = ramp - 0.5 * tau * (1.0 - np.exp(-t / tau))
    assert cal.probe_lag(t, ramp, tau) == pytest.approx(expected, abs=1e-9)


def test_a_history_too_short_to_tell_the_conductances_is_reported_ill_conditioned(tmp_path):
    # one 200 s rise and no cool-down: far from steady state, so the conductances to ambient barely
    # show (the heat scale still does, from the initial slope)
    plc = plc_states([Step(10, 0, 20), Step(200, 4000, 20)], 1.0)
    bag = write_bag(tmp_path / "short", BagSpec(plc=plc, probe=recorded_probe(plc, RigParameters())))
    result = cal.calibrate_thermal([bag])
    assert result.ill_conditioned
    assert any(w.startswith("poorly determined: thermal.body_ambient_w_per_k") for w in result.warnings)
    assert result.profile_file().fit["warnings"] == list(result.warnings)


def test_segments_are_the_holds_and_the_unloaded_stretches_after_them():
    steps = [Step(10, 0, 20), Step(200, 3000, 20), Step(200, 5000, 20), Step(300, 0, 0), Step(150, 2000, 20)]
    plc = plc_states(steps, 1.0)
    stamps = np.array([t for t, _ in plc], dtype=np.int64)
    values = {k: np.array([f[k] for _, f in plc], dtype=float)
              for k in ("thrust_n", "speed_rpm", "interference_um", "thrust_setpoint_n", "speed_setpoint_rpm",
                        "program_step")}
    segments = cal.segments_of(Series(stamps, values), np.arange(0, 861) * 10**9)
    s = 10**9
    # no cool-down between the 3000 N and 5000 N holds (the thrust never went off), none after the last
    assert [(x.kind, x.start_ns // s, x.end_ns // s, x.readings) for x in segments] == [
        ("hold", 10, 209, 200), ("hold", 210, 409, 200), ("cool-down", 410, 709, 300), ("hold", 710, 859, 150)]
    assert [x.usable for x in segments] == [True, True, True, True]


def test_the_text_and_the_fit_record_say_how_sigma_was_made(synthetic):
    _, result = synthetic
    text = cal.calibration_text(result)
    assert ("σ: block bootstrap over 4 segments (2 holds, 2 cool-downs), 2000 resamples (one Gauss-Newton "
            "refit each), at least the Jacobian's, with probe lag ± 0.5 s in quadrature") in text
    record = result.profile_file().fit["sigma"]
    assert (record["blocks"], record["resamples"], record["probe_lag_sigma_s"]) == (4, 2000, 0.5)
    for f in result.fitted:     # the written uncertainty is the stated sigma, its parts combine into it
        parts = record["parts"][f.path]
        assert parts["jacobian"] == f.jacobian_sigma and parts["bootstrap"] == f.bootstrap_sigma
        assert f.sigma == pytest.approx(math.hypot(max(parts["jacobian"], parts["bootstrap"]), parts["probe_lag"]))
    assert [o.uncertainty for o in result.profile_file().overrides] == [f.sigma for f in result.fitted]


def test_reading_blocks_start_at_each_usable_segment():
    s = 10**9
    segments = (cal.Segment("hold", 10 * s, 209 * s, 200), cal.Segment("cool-down", 210 * s, 250 * s, 41),
                cal.Segment("hold", 260 * s, 500 * s, 241))      # the cool-down is too short: no block
    stamps = np.arange(0, 600) * s
    bag = cal.BagData(None, "probe", stamps, np.zeros(600), 20.0, segments)  # type: ignore[arg-type]
    blocks = cal.reading_blocks([bag, bag])
    assert list(np.bincount(blocks)) == [260, 340, 260, 340]


def test_the_block_bootstrap_matches_the_cluster_robust_covariance_of_a_linear_fit():
    # a straight line through 40 blocks of 50 points whose errors share a block offset: the sd of the
    # one-step refits is the cluster-robust sandwich (X'X)^-1 (sum_k g_k g_k') (X'X)^-1 (its
    # textbook form, computed here), far above the white-residual sd
    rng = np.random.default_rng(3)
    blocks = np.repeat(np.arange(40), 50)
    x = np.column_stack([np.ones(blocks.size), rng.uniform(-1, 1, blocks.size) + 0.5 * np.sin(blocks)])
    r = rng.normal(0, 0.2, 40)[blocks] + rng.normal(0, 0.05, blocks.size)
    r -= x @ np.linalg.lstsq(x, r, rcond=None)[0]          # the residuals at the optimum
    shifts = cal.bootstrap_shifts(x, r, blocks, 4000)
    inv = np.linalg.inv(x.T @ x)
    g = np.array([x[blocks == k].T @ r[blocks == k] for k in range(40)])
    sandwich = np.sqrt(np.diag(inv @ (g.T @ g) @ inv))
    white = np.sqrt(np.diag(inv) * (r @ r) / (r.size - 2))
    assert shifts.std(axis=0) == pytest.approx(sandwich, rel=0.1)
    assert np.all(sandwich > 3 * white)
