"""Streamed statistics (`analysis.streaming`) against the plain in-memory functions of `spectra`."""

from __future__ import annotations

import numpy as np
import pytest

import tbm_rig_ros.analysis.spectra as spectra
import tbm_rig_ros.analysis.streaming as st
from tbm_rig_ros.analysis.errors import AnalysisError

FS = 20_000.0
N = 60_007            # prime: no chunk size divides it
ROUNDING = 1e-12      # relative: sums taken in a different order


def _signal() -> np.ndarray:
    rng = np.random.default_rng(17)
    t = np.arange(N) / FS
    x = rng.normal(0, 1, N) + 3 * np.sin(2 * np.pi * 7.3 * t) + np.sin(2 * np.pi * 21.9 * t + 0.4)
    x[::997] += 25.0  # spikes, some at chunk boundaries
    return x


X = _signal()


def _chunks(size: int):
    return (X[i:i + size] for i in range(0, N, size))


@pytest.mark.parametrize("size", [1, 7, 1000, 4096, N - 1, N])
def test_filtered_chunks_equal_the_in_memory_filter(size):
    out = np.concatenate(list(st.filtered_chunks(_chunks(size), N, 5, max(size, 5))))
    ref = spectra.average_median_filter(X, 5)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))


@pytest.mark.parametrize("edge", ["nearest", "reflect", "mirror"])
def test_filtered_chunks_keep_the_edge_rule_at_the_signal_ends(edge):
    out = np.concatenate(list(st.filtered_chunks(_chunks(333), N, 7, 500, edge)))
    np.testing.assert_allclose(out, spectra.average_median_filter(X, 7, edge), atol=1e-11)


@pytest.mark.parametrize("size", [1, 999, N])
def test_moments_give_peak_exactly_and_rms_to_rounding(size):
    m = st.moments(_chunks(size))
    assert m.count == N
    assert m.peak == spectra.peak(X)
    assert m.rms == pytest.approx(spectra.rms(X), rel=ROUNDING)


def test_moments_of_nothing_refuse_an_rms():
    with pytest.raises(AnalysisError, match="no samples"):
        _ = st.Moments().rms


@pytest.mark.parametrize("base_hz", [7.3, 3.65, 2.19])
def test_streamed_order_amplitudes_equal_the_spectrum_ones(base_hz):
    ref = spectra.order_amplitudes(X, FS, base_hz).amplitudes
    got = st.order_amplitudes(_chunks(5003), N, FS, base_hz).amplitudes
    np.testing.assert_allclose(got, ref, rtol=1e-9)


def test_a_tone_reads_its_amplitude_hand_computed():
    t = np.arange(40_000) / FS
    x = 2.5 * np.sin(2 * np.pi * 50.0 * t)    # 100 periods: on a bin centre
    got = st.order_amplitudes((x[i:i + 3000] for i in range(0, x.size, 3000)), x.size, FS, 50.0, (1,)).amplitudes
    assert got[0] == pytest.approx(2.5, rel=1e-9)


def test_rechunk_keeps_every_sample_in_order():
    parts = list(st.rechunk(_chunks(10), 333))
    assert [p.size for p in parts[:-1]] == [333] * (len(parts) - 1)
    np.testing.assert_array_equal(np.concatenate(parts), X)


@pytest.mark.parametrize("bad", [0, 255, 1_048_577, 1.5, True, "1024"])
def test_a_memory_budget_outside_its_range_is_refused_naming_value_and_range(bad):
    with pytest.raises(AnalysisError, match=r"memory_mb must be an integer in \[256, 1048576\] MiB; got"):
        st.MemoryBudget(bad)


def test_the_chunk_grows_with_the_budget():
    assert st.MemoryBudget(256).chunk_samples < st.MemoryBudget(1024).chunk_samples
    assert st.MemoryBudget(1024).chunk_samples * st.BYTES_PER_CHUNK_SAMPLE * 2 <= 1024 * 2**20
