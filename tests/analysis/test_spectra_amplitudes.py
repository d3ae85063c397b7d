"""Analytic oracles for amplitude spectra, order amplitudes, peak and RMS."""

import numpy as np
import pytest

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.spectra import (amplitude_spectrum, complex_amplitudes, order_amplitudes, peak, rms,
                                          tone_amplitude)

FS_HZ = 1000.0
DURATION_S = 10.0  # bin width 0.1 Hz
AMPLITUDE_TOL = 0.01
ORDER_TOL = 0.02


def _t():
    return np.arange(0.0, DURATION_S, 1.0 / FS_HZ)


@pytest.mark.parametrize("window", ["hann", "boxcar", "flattop"])
def test_bin_centred_sine_peak_reads_its_amplitude(window):
    x = 2.5 * np.sin(2 * np.pi * 37.0 * _t() + 0.4)
    spec = amplitude_spectrum(x, FS_HZ, window)
    k = int(np.argmax(spec.amplitude))
    assert spec.freq_hz[k] == pytest.approx(37.0)
    assert spec.amplitude[k] == pytest.approx(2.5, rel=AMPLITUDE_TOL)


@pytest.mark.parametrize("window", ["hann", "boxcar", "flattop"])
@pytest.mark.parametrize("freq_hz", [37.05, 37.03, 12.37])
def test_off_bin_sine_reads_its_amplitude(window, freq_hz):
    x = 2.5 * np.sin(2 * np.pi * freq_hz * _t() + 1.1)
    spec = amplitude_spectrum(x, FS_HZ, window)
    assert tone_amplitude(spec, freq_hz) == pytest.approx(2.5, rel=AMPLITUDE_TOL)


def test_dc_reads_the_mean():
    spec = amplitude_spectrum(np.full(1000, 3.0), FS_HZ)
    assert spec.amplitude[0] == pytest.approx(3.0)


def test_harmonics_1x_to_5x_of_an_off_bin_base():
    base_hz = 3.78  # roller-pass frequency at 20 rpm (docs/physics.md §5), 0.8 of a bin off-centre
    amps = np.array([0.30, 0.12, 0.494, 0.08, 0.05])
    t = np.arange(0.0, 20.0, 1.0 / FS_HZ)
    x = sum(a * np.sin(2 * np.pi * (k + 1) * base_hz * t + 0.7 * k) for k, a in enumerate(amps))
    result = order_amplitudes(x, FS_HZ, base_hz)
    assert result.orders == (1.0, 2.0, 3.0, 4.0, 5.0)
    assert result.base_frequency_hz == base_hz
    np.testing.assert_allclose(result.amplitudes, amps, rtol=ORDER_TOL)


def test_order_bandwidth_finds_a_slightly_detuned_tone():
    x = 0.5 * np.sin(2 * np.pi * 3.0 * 10.3 * _t())  # 3X of a 10 Hz nominal base, 0.9 Hz off
    narrow = order_amplitudes(x, FS_HZ, 10.0, orders=(3,))
    wide = order_amplitudes(x, FS_HZ, 10.0, orders=(3,), bandwidth_hz=1.5)
    assert narrow.amplitudes[0] < 0.05
    assert wide.amplitudes[0] == pytest.approx(0.5, rel=AMPLITUDE_TOL)


def test_rms_of_a_sine_is_a_over_root_two():
    x = 1.7 * np.sin(2 * np.pi * 5.0 * _t())  # whole number of periods
    assert rms(x) == pytest.approx(1.7 / np.sqrt(2), rel=1e-9)


def test_peak_is_largest_absolute_value():
    assert peak([0.5, -2.0, 1.0]) == 2.0


@pytest.mark.parametrize(("call", "name"), [
    (lambda: amplitude_spectrum(np.ones(10), 0.0), "sample_rate_hz"),
    (lambda: amplitude_spectrum(np.ones(10), 100.0, window="hamming"), "window"),
    (lambda: amplitude_spectrum(np.ones((3, 3)), 100.0), "x"),
    (lambda: amplitude_spectrum([1.0, np.nan, 2.0], 100.0), "x"),
    (lambda: order_amplitudes(np.ones(100), 100.0, -1.0), "base_frequency_hz"),
    (lambda: order_amplitudes(np.ones(100), 100.0, 10.0, orders=(1, 6)), "orders"),
    (lambda: order_amplitudes(np.ones(100), 100.0, 10.0, orders=(0,)), "orders"),
    (lambda: order_amplitudes(np.ones(100), 100.0, 10.0, bandwidth_hz=-1), "bandwidth_hz"),
    (lambda: rms([]), "x"),
    (lambda: peak([]), "x"),
])
def test_bad_arguments_raise_naming_the_argument(call, name):
    with pytest.raises(AnalysisError, match=f"'{name}'"):
        call()


@pytest.mark.parametrize("window", ["hann", "boxcar", "flattop"])
def test_complex_amplitude_reads_amplitude_and_phase_off_the_bin_grid(window):
    """A cos(2 pi f t + phi) at f = 12.37 Hz (not a bin of the 10 s record) reads A e^{i phi}; a second tone
    30 Hz away leaks in by < 1e-4 of its amplitude (hann: the sidelobes fall as 1/d^3)."""
    t = _t()
    x = 1.5 * np.cos(2 * np.pi * 12.37 * t + 0.8) + 0.7 * np.cos(2 * np.pi * 42.1 * t - 1.1)
    c = complex_amplitudes(x, FS_HZ, [12.37, 42.1], window)
    tol = 1e-3 if window == "hann" else 0.02   # boxcar: sinc sidelobes of the other tone
    assert abs(c[0] - 1.5 * np.exp(0.8j)) < tol * 1.5
    assert abs(c[1] - 0.7 * np.exp(-1.1j)) < tol * 1.5


@pytest.mark.parametrize("frequencies", [[0.0], [600.0], [], [float("nan")]])
def test_complex_amplitude_refuses_frequencies_outside_zero_to_nyquist(frequencies):
    with pytest.raises(AnalysisError, match="frequencies_hz"):
        complex_amplitudes(np.ones(100), FS_HZ, frequencies)
