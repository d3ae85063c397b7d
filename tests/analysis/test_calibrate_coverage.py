"""The stated 1-sigma of `tbm-rig calibrate thermal` covers the truth: over 20 synthetic histories
with perturbed parameters the truth lies within 2 sigma in at least 18 (90 %) for every fitted
parameter; the old sigma (the Jacobian's, `FittedValue.jacobian_sigma`) does not.

Each case is a rig with the heat scale and the two conductances to ambient drawn in 0.8-1.2 of the
physical values, stepped at the emulator's thermal-only simulator step (1 s,
`experiment.run.THERMAL_ONLY_STEP_S`) and read by the project's probe model (`sensors.ThermoProbe`:
8 s lag, 0.03 K noise, 0.1 K resolution, 1 Hz; the probe's seed is the case's), so the fit meets the
systematic errors of a real emulator bag: the probe holds each step's end temperature (half a step
of lead on the replay's linear lag), quantisation, noise. The programme is a shortened paper
temperature test (three loads; shorter holds and cool-downs so that 20 fits stay affordable). The
history goes to the fit as a `RecordedRun` built in memory (no bag, no ROS). The oracle is the drawn
parameters. Measured: 18, 18 and 19 of 20 covered (heat scale, hub, seat), 4, 7 and 8 with the
Jacobian's sigma; the three misses (seeds 3, 8, 13) are fits that stopped in a local minimum (the
seat's conductance on its bound or far off) and warn. About 85 s of CPU: 20 fits of ~4 s.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from analysis.paper_bag_factory import Step, plc_states
from analysis.test_calibrate import _changed
from tbm_rig_ros.analysis import calibrate as cal
from tbm_rig_ros.analysis.recorded import RecordedRun, Series
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.sensors import ThermoConfig, ThermoProbe

pytestmark = pytest.mark.slow   # 20 thermal fits: 45-130 s; the full run holds it, the fast tier leaves it

CASES = 20
SIM_STEP_S = 1.0
LOADS_N = (3000.0, 5000.0, 7000.0)
HOLD_S, COOL_S = 600.0, 900.0
PLC_FIELDS = ("thrust_n", "thrust_setpoint_n", "speed_rpm", "speed_setpoint_rpm", "interference_um", "program_step")


def _programme() -> list[Step]:
    steps = []
    for load in LOADS_N:
        steps += [Step(10, 0, 20), Step(HOLD_S, load, 20), Step(COOL_S, 0, 0)]
    return steps


def _truth(seed: int) -> dict[str, float]:
    factors = np.random.default_rng(1000 + seed).uniform(0.8, 1.2, size=3)
    return dict(zip(cal.FITTED_PARAMETERS, factors.tolist()))


def synthetic_run(seed: int) -> tuple[RecordedRun, RigParameters]:
    """A probe history of a rig with perturbed parameters (the module text), as a RecordedRun."""
    params = _changed(RigParameters(), _truth(seed))
    plc = plc_states(_programme(), SIM_STEP_S)
    model = RigModel(params, initial_temperature_c=20.0, vibration=False)
    probe = ThermoProbe(ThermoConfig(seed=seed))
    readings = probe.update(0, 20.0)
    for (t0, fields), (t1, _) in zip(plc, plc[1:]):
        op = OperatingPoint(radial_load_n=fields["thrust_n"], speed_rpm=fields["speed_rpm"],
                            interference_um=fields["interference_um"])
        model.step(op, (t1 - t0) / 1e9)
        readings += probe.update(t1, float(model.temperatures_c[params.thermal.probe_node]))
    plc_series = Series(np.array([t for t, _ in plc], dtype=np.int64),
                        {k: np.array([f[k] for _, f in plc], dtype=float) for k in PLC_FIELDS})
    probe_series = Series(np.array([t for t, _ in readings], dtype=np.int64),
                          {"temperature": np.array([v for _, v in readings])})
    run = RecordedRun(Path(f"synthetic-{seed}"), {}, plc_series, None,
                      temperature={"/rig/sensors/thermo_body/temperature": probe_series},
                      custom_data={"model_profile": "physical"})
    return run, params


def _true_values(params: RigParameters) -> dict[str, float]:
    return {"heat.heat_scale": params.heat.heat_scale,
            "thermal.hub_ambient_w_per_k": params.thermal.hub_ambient_w_per_k,
            "thermal.body_ambient_w_per_k": params.thermal.body_ambient_w_per_k}


def case_z_scores() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(new, old, flagged): (value - truth) / sigma, cases x fitted parameters, with the stated sigma
    and with the Jacobian's; whether the calibration warned (`ThermalCalibration.warnings`)."""
    new, old, flagged = [], [], []
    for seed in range(CASES):
        run, params = synthetic_run(seed)
        result = cal.calibrate_runs([run])
        truth = _true_values(params)
        new.append([(f.value - truth[f.path]) / f.sigma for f in result.fitted])
        old.append([(f.value - truth[f.path]) / f.jacobian_sigma for f in result.fitted])
        flagged.append(bool(result.warnings))
    return np.array(new), np.array(old), np.array(flagged)


@pytest.fixture(scope="module")
def z_scores() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return case_z_scores()


def test_the_stated_sigma_covers_the_truth_in_90_percent_of_cases(z_scores):
    # measured: 18, 18, 19 of 20 (heat scale, hub, seat); the misses are fits that stopped in a
    # local minimum (the seat's conductance on its bound, or poorly determined), which warn
    new, _, _ = z_scores
    covered = np.count_nonzero(np.abs(new) <= 2.0, axis=0)
    assert np.all(covered >= 18), (covered, np.round(new, 2))


def test_every_miss_is_a_fit_that_warned(z_scores):
    new, _, flagged = z_scores
    missed = np.any(np.abs(new) > 2.0, axis=1)
    assert not np.any(missed & ~flagged), (np.flatnonzero(missed), np.flatnonzero(flagged))


def test_the_jacobian_sigma_alone_does_not_cover_it(z_scores):
    # measured: 4, 7, 8 of 20 (the method before the bootstrap)
    _, old, _ = z_scores
    covered = np.count_nonzero(np.abs(old) <= 2.0, axis=0)
    assert np.all(covered < 18), (covered, np.round(old, 2))
