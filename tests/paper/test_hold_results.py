"""A hold's numbers streamed over chunks (a hold longer than the memory budget) against the whole
signal in memory (issue 17): the same peak, RMS and order amplitudes, the bounded part said."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import tbm_rig_ros.analysis.hold_signals as hs
import tbm_rig_ros.analysis.spectra as spectra
import tbm_rig_ros.analysis.replay as rp
from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis.recorded import load_run
from tbm_rig_ros.analysis.streaming import MemoryBudget
from tbm_rig_ros.paper.hold_results import cut_note, of_signal, streamed_chunk, summarise
from tbm_rig_ros.paper.replays import HoldReplay, StreamedHolds, job, run_replays

FS = 5000.0
X_TOPIC = "/rig/sensors/dh5980_x/accel"
STEPS = [Step(1, 0, 20, 30), Step(9, 5000, 20, 30), Step(1, 0, 0, 30)]
BASES = hs.DEFAULT_ORDER_BASES
STREAMED_TO_IN_MEMORY_REL = 1e-9
"""Sums over chunks and a direct DFT instead of one FFT: equal to rounding."""


@dataclass(frozen=True)
class SmallChunks(MemoryBudget):
    """A budget whose chunks are a few thousand samples: a short hold takes the streamed path."""

    @property
    def chunk_samples(self) -> int:
        return 7001


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    n = int(sum(s.duration_s for s in STEPS) * FS)
    t = np.arange(n) / FS
    f3 = 3 * hs.OrderBase.ROLLER_PASS.frequency_hz(20)
    x = 0.5 * np.sin(2 * np.pi * f3 * t) + np.random.default_rng(3).normal(0, 0.2, n)
    x[::4999] += 6.0   # spikes for the median, some at chunk boundaries
    bag = write_bag(tmp_path_factory.mktemp("hold") / "bag",
                    BagSpec(plc=plc_states(STEPS), accel={X_TOPIC: ("seat_x", FS, x)}))
    return load_run(bag)


def _hold(run):
    from tbm_rig_ros.analysis.holds import find_holds
    (hold,) = find_holds(run.plc)
    return hold


def _assert_same(streamed, whole):
    assert streamed.samples == whole.samples
    assert streamed.peak == pytest.approx(whole.peak, rel=STREAMED_TO_IN_MEMORY_REL)
    assert streamed.rms == pytest.approx(whole.rms, rel=STREAMED_TO_IN_MEMORY_REL)
    for base in BASES:
        np.testing.assert_allclose(streamed.orders[base], whole.orders[base], rtol=STREAMED_TO_IN_MEMORY_REL)


def test_streamed_measured_hold_equals_the_whole_signal(run):
    acc, hold = run.accel[X_TOPIC], _hold(run)
    source = hs.measured_source(acc, hold)
    streamed = summarise(source, lambda: hs.measured(acc, hold), hold.speed_rpm, BASES, SmallChunks(), True)
    whole = summarise(source, lambda: hs.measured(acc, hold), hold.speed_rpm, BASES, MemoryBudget(), True)
    assert streamed.cut and not whole.cut
    _assert_same(streamed, whole)
    np.testing.assert_array_equal(streamed.head_mps2[:1000], whole.head_mps2[:1000])


def test_the_default_budget_keeps_the_in_memory_numbers_bit_for_bit(run):
    acc, hold = run.accel[X_TOPIC], _hold(run)
    x = hs.measured(acc, hold).samples_mps2
    result = summarise(hs.measured_source(acc, hold), lambda: hs.measured(acc, hold), hold.speed_rpm, BASES,
                       MemoryBudget())
    assert (result.peak, result.rms) == (float(np.max(np.abs(x))), float(np.sqrt(np.mean(np.square(x)))))
    f1 = hs.OrderBase.ROLLER_PASS.frequency_hz(hold.speed_rpm)
    np.testing.assert_array_equal(result.orders[hs.OrderBase.ROLLER_PASS],
                                  spectra.order_amplitudes(x, FS, f1, hs.ORDERS).amplitudes)


def test_a_cut_hold_says_how_much_it_kept(run):
    acc, hold = run.accel[X_TOPIC], _hold(run)
    streamed = summarise(hs.measured_source(acc, hold), lambda: hs.measured(acc, hold), hold.speed_rpm, BASES,
                         SmallChunks(), True)
    assert streamed.bounded_samples == streamed_chunk(SmallChunks()) - (hs.FILTER_WINDOW_SAMPLES - 1) < streamed.samples
    assert streamed.stability is not None and streamed.stability.trajectory.shape[1] == 2
    assert "longer than the memory budget: computed on their first 1 s" in cut_note([streamed])
    assert cut_note([of_signal(hs.measured(acc, hold), hold.speed_rpm, BASES)]) == ""


def test_a_streamed_replay_gives_the_whole_replays_hold_numbers(run):
    hold = _hold(run)
    params = rp.run_parameters(run, FS)
    whole_job = job(("bag", "vibration"), run, params, hold.end_ns, rp.AS_RECORDED, vibration=True)
    streamed_job = job(("bag", "vibration"), run, params, hold.end_ns, rp.AS_RECORDED, vibration=True,
                       streamed=StreamedHolds(((0, hold),), ("seat_x",), "seat_x", BASES, SmallChunks()))
    done = run_replays([whole_job], 1)[("bag", "vibration")]["model"]
    per_hold = run_replays([streamed_job], 1)[("bag", "vibration")]["model"]
    assert isinstance(per_hold, HoldReplay)
    whole = of_signal(hs.predicted(done, "seat_x", hold), hold.speed_rpm, BASES)
    streamed = per_hold.results[(0, "seat_x")]
    assert streamed.cut
    _assert_same(streamed, whole)


def test_the_report_names_the_holds_it_cut_short(run, tmp_path):
    from tbm_rig_ros.paper.report import build_paper_report
    report = build_paper_report([run.path], tmp_path / "out", budget=SmallChunks())
    (finding,) = [f for f in report.findings if "exceed the memory budget" in f]
    assert "streamed over the whole hold" in finding and "use the first 1 s only" in finding
    (spectrum,) = [f for f in report.figures if f.name == "fig13_spectrum"]
    assert "longer than the memory budget" in spectrum.title
    peak = [r for r in report.rows if r.figure == "Fig. 13a" and "with thermal" in r.model_variant]
    assert len(peak) == 1 and peak[0].measured > 0.5 and peak[0].model > 0
