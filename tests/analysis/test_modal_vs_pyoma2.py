"""analysis.modal checked against pyOMA2 (PyPI pyoma-2 1.4.3, requirements.txt), a maintained OMA library, on the
same records (issue 26, part 10).

pyOMA2 runs without plots or GUI: `SingleSetup` + `FDD`/`EFDD`/`SSI`, `run_all()`, then `mpe(sel_freq=...)`
at given frequencies (its peak picking is otherwise interactive). Its FDD, EFDD, SSI paths import no matplotlib;
its INFO logger and tqdm bars are silenced around each call (`_quiet`).

Two kinds of record:

* synthetic, built here with scipy only (not the project's ModeFilter): three channels, two modes (20 Hz zeta 0.02,
  45 Hz zeta 0.03, shapes SHAPE_20/SHAPE_45), each the accelerance of a unit-mass SDOF (cont2discrete, first-order
  hold) driven by its own white force, plus 2 % white sensor noise, 300 s at 250 Hz. The oracle is those numbers.
* the emulator's: `RigModel` (the light "excitation" vibration model: the chipping force on the default structure's
  modes, 18 / 24 / 180 / 320 Hz) at 5 kN, 20 rpm, 30 um, 120 s at 2 kHz. The oracle is the structure's modes and
  pyOMA2's SSI. (The dynamics model, the node's default, gave the same identification to three digits, seed 0, but
  costs an 11 s numba compile on a cold cache.)

Tolerances, from ten seeds of the synthetic record and four of the emulator's (seed 0 is the one tested):

* frequency: synthetic, every estimate within 0.8 % of the truth (ours and pyOMA2's SSI 0.3 %, its EFDD 0.8 %);
  emulator, ours within 0.9 % of the structure and 1.1 % of pyOMA2's SSI (the 320 Hz mode, seed 1; seed 0 0.4 %),
  its SSI within 0.5 %: 1 %. pyOMA2's
  EFDD on the emulator's records: within 4 % of the structure: 5 % for it;
* mode shapes: MAC >= 0.9998 between ours, pyOMA2's FDD, its SSI and the truth (synthetic; the emulator's 18 and
  180 Hz modes >= 0.999): > 0.99;
* damping: synthetic, ours -9 % .. +14 % of the truth, pyOMA2's SSI (covariance-driven, `cov_R`) -9 % .. +8 %,
  ours against its SSI -13 % .. +8 %; emulator, ours against its SSI -10 % .. +7 % (18, 24 and 180 Hz) and
  +10 % .. +15 % (320 Hz; +52 .. +60 % before the decay fit skipped the first extrema), its SSI against
  the structure -11 % .. +15 %: 20 % for each. pyOMA2's EFDD as shipped reads +69 % .. +101 % of the synthetic
  truth: its bell is the square root of the first singular value (`SD_svalsvec` returns sqrt(S)), whose inverse
  transform decays faster than the mode (about as exp(-zeta w t) / sqrt(t)), so the agreement with it is a strict
  xfail. Given G^H G instead of G (the same singular vectors, singular values s1^2: its bell is then s1 itself,
  Brincker's) the same EFDD code reads -2 % .. +17 % of the synthetic truth, -7 % .. +1 % of ours there and
  -17 % .. +13 % of ours on the emulator: 25 %, what pyOMA2's own EFDD achieves, for it.
"""

from __future__ import annotations

import contextlib
import functools
import io
import logging
from dataclasses import dataclass
from typing import Iterator

import numpy as np
import pytest
import scipy.signal
from pyoma2.algorithms import EFDD, FDD, SSI
from pyoma2.functions import fdd as pyoma2_fdd
from pyoma2.setup import SingleSetup

from tbm_rig_ros.analysis import modal
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.model.structure import default_structure

FREQUENCY_TOLERANCE = 0.01
EFDD_FREQUENCY_TOLERANCE = 0.05
DAMPING_TOLERANCE = 0.20
EFDD_DAMPING_TOLERANCE = 0.25
MIN_MAC = 0.99
RESOLUTION_HZ = modal.DEFAULT_RESOLUTION_HZ
FDD_SEARCH_HZ = 0.5          # pyOMA2's DF / DF1: half-width (Hz) of its peak search around each selected frequency


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """pyOMA2's logger to WARNING and its tqdm bars (stderr) into a buffer, for one call."""
    logger = logging.getLogger("pyoma2")
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        with contextlib.redirect_stderr(io.StringIO()):
            yield
    finally:
        logger.setLevel(level)


def mac(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


# --- pyOMA2 ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Pyoma2Modes:
    """pyOMA2's estimates at the selected frequencies, one entry per frequency (shapes as columns)."""

    fdd_hz: np.ndarray
    fdd_shapes: np.ndarray
    efdd_s1_hz: np.ndarray       # pyOMA2's EFDD code on G^H G (bell s1)
    efdd_s1_zeta: np.ndarray
    ssi_hz: np.ndarray
    ssi_zeta: np.ndarray
    ssi_shapes: np.ndarray


def _setup(data: np.ndarray, fs_hz: float, decimate: int) -> SingleSetup:
    setup = SingleSetup(np.ascontiguousarray(data.T), fs_hz)
    if decimate > 1:
        setup.decimate_data(decimate)
    return setup


def _nxseg(setup: SingleSetup) -> int:
    return int(round(setup.fs / RESOLUTION_HZ))


def _efdd_on_s1(fdd: FDD, fs_hz: float, selected_hz: float, bell_hz: float) -> tuple[float, float]:
    """pyOMA2's EFDD_mpe given G^H G: its singular values are s1^2, so its bell sqrt(.) is s1."""
    sy = fdd.result.Sy
    squared = np.einsum("jif,jkf->ikf", np.conj(sy), sy)
    fn, xi, _, _ = pyoma2_fdd.EFDD_mpe(squared, fdd.result.freq, 1.0 / fs_hz, [selected_hz], "per", method="EFDD",
                                       DF1=FDD_SEARCH_HZ, DF2=bell_hz)
    return float(np.ravel(fn)[0]), float(np.ravel(xi)[0])


def run_pyoma2(data: np.ndarray, fs_hz: float, selected_hz: list[float], bell_hz: list[float], decimate: int,
               block_rows: int, order: int) -> Pyoma2Modes:
    """pyOMA2 on ``data`` (channels, samples) at ``selected_hz``: FDD, its EFDD on s1 (one mode per call: the
    bell's search half-width DF2 is per mode), SSI-cov (``cov_R``: the correlations' Toeplitz matrix)."""
    with _quiet():
        setup = _setup(data, fs_hz, decimate)
        fdd = FDD(name="FDD", nxseg=_nxseg(setup), method_SD="per", pov=0.5)
        ssi = SSI(name="SSI", method="cov_R", br=block_rows, ordmax=order)
        setup.add_algorithms(fdd, ssi)
        setup.run_all()
        fdd.mpe(sel_freq=selected_hz, DF=FDD_SEARCH_HZ)
        ssi.mpe(sel_freq=selected_hz, order_in=order, rtol=0.05)
        efdd = np.array([_efdd_on_s1(fdd, setup.fs, f, df2) for f, df2 in zip(selected_hz, bell_hz)])
    return Pyoma2Modes(np.asarray(fdd.result.Fn), np.asarray(fdd.result.Phi), efdd[:, 0], efdd[:, 1],
                       np.asarray(ssi.result.Fn), np.asarray(ssi.result.Xi), np.asarray(ssi.result.Phi))


def run_pyoma2_efdd(data: np.ndarray, fs_hz: float, selected_hz: list[float], bell_hz: float) -> np.ndarray:
    """pyOMA2's EFDD as shipped (bell sqrt(s1)): (frequencies Hz, damping ratios)."""
    with _quiet():
        setup = _setup(data, fs_hz, 1)
        efdd = EFDD(name="EFDD", nxseg=_nxseg(setup), method_SD="per", pov=0.5)
        setup.add_algorithms(efdd)
        setup.run_all()
        efdd.mpe(sel_freq=selected_hz, DF1=FDD_SEARCH_HZ, DF2=bell_hz)
    return np.vstack([efdd.result.Fn, efdd.result.Xi])


# --- synthetic record ------------------------------------------------------------------------------

SYNTHETIC_RATE_HZ, SYNTHETIC_S = 250.0, 300.0
SHAPE_20, SHAPE_45 = (1.0, 0.6, -0.4), (0.3, -0.8, 1.0)
SYNTHETIC_MODES = ((20.0, 0.02, SHAPE_20), (45.0, 0.03, SHAPE_45))   # (Hz, damping ratio, shape)
SYNTHETIC_BELL_HZ = 5.0      # pyOMA2's DF2: +-5 Hz, 12 and 4 half-power half-widths


@functools.lru_cache(maxsize=None)
def synthetic_record(seed: int = 0) -> np.ndarray:
    """(3, samples) accelerations: each mode a unit-mass SDOF accelerance on its own white force."""
    rng = np.random.default_rng(seed)
    n = int(SYNTHETIC_S * SYNTHETIC_RATE_HZ)
    y = np.zeros((3, n))
    for f_hz, zeta, shape in SYNTHETIC_MODES:
        w = 2 * np.pi * f_hz
        num, den, _ = scipy.signal.cont2discrete(([1.0, 0.0, 0.0], [1.0, 2 * zeta * w, w * w]),
                                                 1.0 / SYNTHETIC_RATE_HZ, method="foh")
        y += np.outer(shape, scipy.signal.lfilter(np.ravel(num), den, rng.normal(0.0, 1.0, n)))
    y += rng.normal(0.0, 0.02 * y.std(), y.shape)
    y.flags.writeable = False
    return y


@pytest.fixture(scope="module")
def synthetic():
    y = synthetic_record()
    ours = modal.identify_modes({f"ch{i}": y[i] for i in range(3)}, SYNTHETIC_RATE_HZ, band_hz=(5.0, 100.0))
    selected = [m.frequency_hz for m in ours.modes]
    # SSI, chosen: 30 block rows = 0.12 s, 2.4 periods of the 20 Hz mode; order 20, 5x the two modes' 4 states
    theirs = run_pyoma2(y, SYNTHETIC_RATE_HZ, selected, [SYNTHETIC_BELL_HZ] * len(selected), decimate=1,
                        block_rows=30, order=20)
    return ours, theirs, run_pyoma2_efdd(y, SYNTHETIC_RATE_HZ, selected, SYNTHETIC_BELL_HZ)


def _relative(a: float, b: float) -> float:
    return a / b - 1.0


def test_synthetic_frequencies_agree_with_the_truth_and_with_pyoma2(synthetic):
    ours, theirs, shipped = synthetic
    assert [round(m.frequency_hz) for m in ours.modes] == [20, 45], [m.frequency_hz for m in ours.modes]
    for k, (f_hz, _, _) in enumerate(SYNTHETIC_MODES):
        estimates = {"ours": ours.modes[k].frequency_hz, "pyOMA2 FDD": theirs.fdd_hz[k],
                     "pyOMA2 SSI": theirs.ssi_hz[k], "pyOMA2 EFDD": shipped[0, k],
                     "pyOMA2 EFDD on s1": theirs.efdd_s1_hz[k]}
        for name, value in estimates.items():
            assert abs(_relative(value, f_hz)) < FREQUENCY_TOLERANCE, (name, f_hz, value)
        assert abs(_relative(ours.modes[k].frequency_hz, theirs.ssi_hz[k])) < FREQUENCY_TOLERANCE


def test_synthetic_mode_shapes_agree_with_the_truth_and_with_pyoma2(synthetic):
    ours, theirs, _ = synthetic
    for k, (_, _, shape) in enumerate(SYNTHETIC_MODES):
        shapes = {"ours": ours.modes[k].shape, "pyOMA2 FDD": theirs.fdd_shapes[:, k],
                  "pyOMA2 SSI": theirs.ssi_shapes[:, k]}
        for name, found in shapes.items():
            assert mac(found, shape) > MIN_MAC, (name, shape, found)
        assert mac(ours.modes[k].shape, theirs.fdd_shapes[:, k]) > MIN_MAC


def test_synthetic_damping_agrees_with_the_truth_and_with_pyoma2_ssi(synthetic):
    ours, theirs, _ = synthetic
    for k, (f_hz, zeta, _) in enumerate(SYNTHETIC_MODES):
        found = ours.modes[k].damping_ratio
        assert abs(_relative(found, zeta)) < DAMPING_TOLERANCE, (f_hz, zeta, found)
        assert abs(_relative(theirs.ssi_zeta[k], zeta)) < DAMPING_TOLERANCE, (f_hz, zeta, theirs.ssi_zeta[k])
        assert abs(_relative(found, theirs.ssi_zeta[k])) < DAMPING_TOLERANCE, (f_hz, found, theirs.ssi_zeta[k])


def test_synthetic_damping_agrees_with_pyoma2_efdd_on_the_first_singular_value(synthetic):
    ours, theirs, _ = synthetic
    for k, (f_hz, zeta, _) in enumerate(SYNTHETIC_MODES):
        efdd = theirs.efdd_s1_zeta[k]
        assert abs(_relative(efdd, zeta)) < EFDD_DAMPING_TOLERANCE, (f_hz, zeta, efdd)
        assert abs(_relative(ours.modes[k].damping_ratio, efdd)) < EFDD_DAMPING_TOLERANCE, (f_hz, efdd)


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="pyOMA2 1.4.3's EFDD takes sqrt(s1) for the SDOF bell: seed 0 reads zeta 0.040 and 0.051 "
                          "for 0.02 and 0.03 (ten seeds: +69 % .. +101 %); ours 0.0230 and 0.0289")
def test_synthetic_damping_agrees_with_pyoma2_efdd_as_shipped(synthetic):
    ours, theirs, shipped = synthetic
    for k, (f_hz, zeta, _) in enumerate(SYNTHETIC_MODES):
        assert abs(_relative(shipped[1, k], zeta)) < EFDD_DAMPING_TOLERANCE, (f_hz, zeta, shipped[1, k])
        assert abs(_relative(ours.modes[k].damping_ratio, shipped[1, k])) < EFDD_DAMPING_TOLERANCE


# --- the emulator's record -------------------------------------------------------------------------

EMULATOR_RATE_HZ, EMULATOR_S = 2000.0, 120.0   # choice: 5x the band's 400 Hz edge (the simulator's is 20 kHz)
EMULATOR_BAND_HZ = (3.0, 400.0)
EMULATOR_POINT = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0)
BELL_FRACTION = 0.25         # pyOMA2's DF2 = 0.25 f: +-5 half-power half-widths at zeta 0.05
STRUCTURE = default_structure()
LOWER_MODES = {"cutterhead_frame_x", "cutter_seat_x"}   # the modes we identify in s1 below 300 Hz (18, 180 Hz)
MASKED_MODE = "frame_lateral_y"   # 24 Hz: masked in s1 by the 18 Hz mode, found as a peak of s2


@functools.lru_cache(maxsize=None)
def emulator_record(seed: int = 0) -> np.ndarray:
    """(seat X, disc Y) of the emulator's light vibration model, no ROS."""
    result = RigModel(RigParameters(sample_rate_hz=EMULATOR_RATE_HZ, seed=seed)).step(EMULATOR_POINT, EMULATOR_S)
    y = np.vstack([result.seat_x_mps2, result.disc_y_mps2])
    y.flags.writeable = False
    return y


@pytest.fixture(scope="module")
def emulator():
    y = emulator_record()
    ours = modal.identify_modes({"seat_x": y[0], "disc_y": y[1]}, EMULATOR_RATE_HZ, band_hz=EMULATOR_BAND_HZ)
    selected = [m.natural_frequency_hz for m in STRUCTURE.modes]
    # pyOMA2 at 1 kHz (2.5x the band's edge); SSI, chosen: 60 block rows = 60 ms, 1.1 periods of the 18 Hz mode;
    # order 30, about 4x the four modes' 8 states
    theirs = run_pyoma2(y, EMULATOR_RATE_HZ, selected, [BELL_FRACTION * f for f in selected], decimate=2,
                        block_rows=60, order=30)
    return ours, theirs


def _pairs(ours: modal.ModalIdentification) -> list[tuple[int, modal.IdentifiedMode]]:
    """(index of the structure's mode, our mode) for each mode we identified, the nearest in frequency."""
    return [(int(np.argmin([abs(np.log(m.frequency_hz / b.natural_frequency_hz)) for b in STRUCTURE.modes])), m)
            for m in ours.modes]


def test_emulator_frequencies_agree_with_the_structure_and_with_pyoma2(emulator):
    ours, theirs = emulator
    for j, base in enumerate(STRUCTURE.modes):
        assert abs(_relative(theirs.ssi_hz[j], base.natural_frequency_hz)) < FREQUENCY_TOLERANCE, (base.name,
                                                                                                  theirs.ssi_hz[j])
        assert abs(_relative(theirs.efdd_s1_hz[j], base.natural_frequency_hz)) < EFDD_FREQUENCY_TOLERANCE
    for j, found in _pairs(ours):
        true_hz = STRUCTURE.modes[j].natural_frequency_hz
        assert abs(_relative(found.frequency_hz, true_hz)) < FREQUENCY_TOLERANCE, (true_hz, found.frequency_hz)
        assert abs(_relative(found.frequency_hz, theirs.ssi_hz[j])) < FREQUENCY_TOLERANCE, (true_hz, theirs.ssi_hz[j])


def _shape_macs(ours, theirs, names) -> list[tuple[str, float, float, float]]:
    """(mode, MAC of ours with the structure's sensor coefficients, with pyOMA2's SSI, with its FDD) of each named
    mode."""
    return [(STRUCTURE.modes[j].name, mac(m.shape, (STRUCTURE.modes[j].seat_x, STRUCTURE.modes[j].disc_y)),
             mac(m.shape, theirs.ssi_shapes[:, j]), mac(m.shape, theirs.fdd_shapes[:, j]))
            for j, m in _pairs(ours) if STRUCTURE.modes[j].name in names]


def test_emulator_mode_shapes_agree_with_the_structure_and_with_pyoma2_below_300_hz(emulator):
    ours, theirs = emulator
    macs = _shape_macs(ours, theirs, LOWER_MODES)
    assert {name for name, *_ in macs} == LOWER_MODES and all(min(row[1:]) > MIN_MAC for row in macs), macs


def test_emulator_mode_shapes_agree_with_pyoma2_fdd(emulator):
    ours, theirs = emulator
    macs = _shape_macs(ours, theirs, {b.name for b in STRUCTURE.modes} - {MASKED_MODE})
    assert len(macs) == len(ours.modes) - 1 and all(fdd > MIN_MAC for *_, fdd in macs), macs


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="the 24 Hz frame_lateral_y shape, read on the spectrum with the 18 Hz mode filtered out "
                          "(two channels: orthogonal to the 18 Hz shape): MAC 0.856 with the structure's (0.2, 1.0), "
                          "0.879 with pyOMA2's SSI; pyOMA2's FDD reads u1 at 24 Hz, the two modes mixed (MAC 0.25)")
def test_emulator_mode_shape_of_the_masked_mode_agrees_with_the_structure(emulator):
    ours, theirs = emulator
    macs = _shape_macs(ours, theirs, {MASKED_MODE})
    assert len(macs) == 1 and min(macs[0][1:3]) > MIN_MAC, macs


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="the 320 Hz cutter_disc_y shape at the FDD peak: MAC 0.927 with the structure's (0.2, 1.0) "
                          "and 0.928 with pyOMA2's SSI (SSI with the structure: 0.9998); pyOMA2's FDD reads the same "
                          "complex shape as ours (MAC 0.9999): the 180 Hz mode's tail in the seat channel")
def test_emulator_mode_shape_of_the_disc_mode_agrees_with_the_structure(emulator):
    ours, theirs = emulator
    macs = _shape_macs(ours, theirs, {"cutter_disc_y"})
    assert len(macs) == 1 and min(macs[0][1:]) > MIN_MAC, macs


def _damping_disagreements(ours, theirs, names) -> list[tuple[str, float, float, float, float]]:
    """(mode, ours, pyOMA2 SSI, pyOMA2 EFDD on s1, structure) of each named mode out of tolerance."""
    bad = []
    for j, found in _pairs(ours):
        base = STRUCTURE.modes[j]
        if base.name not in names:
            continue
        row = (base.name, found.damping_ratio, float(theirs.ssi_zeta[j]), float(theirs.efdd_s1_zeta[j]),
               base.damping_ratio)
        if (abs(_relative(row[1], row[2])) >= DAMPING_TOLERANCE or abs(_relative(row[2], row[4])) >= DAMPING_TOLERANCE
                or abs(_relative(row[1], row[3])) >= EFDD_DAMPING_TOLERANCE):
            bad.append(row)
    return bad


def test_emulator_damping_agrees_with_pyoma2_below_300_hz(emulator):
    ours, theirs = emulator
    assert {STRUCTURE.modes[j].name for j, _ in _pairs(ours)} >= LOWER_MODES
    assert _damping_disagreements(ours, theirs, LOWER_MODES) == []


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "on this record (the cutterhead mode on the rock contact at 14.6 Hz, issue 26) pyOMA2's SSI reads the 320 Hz "
    "mode's damping as 0.0106, a quarter of the structure's 0.04; ours 0.0432 and pyOMA2's EFDD on the singular "
    "value 0.0388 agree with it: the reference, not ours, is off"))
def test_emulator_damping_of_the_disc_mode_agrees_with_pyoma2(emulator):
    ours, theirs = emulator
    assert "cutter_disc_y" in {STRUCTURE.modes[j].name for j, _ in _pairs(ours)}
    assert _damping_disagreements(ours, theirs, {"cutter_disc_y"}) == []


def test_emulator_every_mode_pyoma2_ssi_finds_is_identified(emulator):
    ours, theirs = emulator
    assert sorted(j for j, _ in _pairs(ours)) == list(range(len(STRUCTURE.modes))), \
        ([m.frequency_hz for m in ours.modes], list(theirs.ssi_hz))
