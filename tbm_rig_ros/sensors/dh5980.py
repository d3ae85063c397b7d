"""DH5980 wireless accelerometer: what the unit does to the true acceleration at its mount.

No public datasheet exists; the paper (Sec. 4) gives a unidirectional sensor whose "frequency
response range is 10-2000 Hz, with an error of 5 %". Read as a datasheet is read: the response is
flat within ±`flatness` (5 %) over `band_low_hz`–`band_high_hz`, so the filter corners (-3 dB) lie
OUTSIDE the band. Model: an order-`highpass_order` (2) Butterworth high-pass and an
order-`lowpass_order` (4) Butterworth low-pass (orders assumed), their corners derived from the band
edges by `band_corners_hz` (|H| = 1 - flatness exactly at each edge, analog prototype: about 5.73 Hz
and 2.64 kHz for the paper's numbers); a gain error drawn once per serial number within
±`gain_error_limit` (the same "error of 5 %", read as the unit-to-unit sensitivity tolerance),
white noise, integer decimation to `sample_rate_hz`, and radio packet loss (a lost block leaves a
sequence gap; nothing is filled in). Filter state carries across blocks.

Anti-aliasing: the low-pass corner is held at or below 0.45 x `sample_rate_hz`. Where the derived
corner is higher (the paper's band at `sample_rate_hz` = 5 kHz: 2.64 kHz > 2.25 kHz) the corner is
clipped to 0.45 x `sample_rate_hz` rather than the configuration refused (5 kHz is an allowed,
documented rate and a sensor sampling at 5 kHz must roll off below 2.5 kHz);
`Dh5980Config.lowpass_clipped` then says so, and the response at `band_high_hz` may fall below
1 - `flatness` (0.86 at 2000 Hz for the 20 kHz model decimated to 5 kHz, instead of 0.96). The band
edge itself must lie at or below 0.45 x `sample_rate_hz`, else the configuration is refused.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

import numpy as np
from scipy import signal

from tbm_rig_ros.model.provenance import Kind, label, param
from tbm_rig_ros.sensors.errors import SensorConfigError

ANTI_ALIAS_FRACTION = 0.45
"""Highest low-pass corner, as a fraction of the output sample rate."""
MAX_FLATNESS = 0.29
"""Largest band flatness accepted: below 1 - 1/sqrt(2), so the corners stay outside the band."""

_BAND = "Sec. 4: \"frequency response range 10-2000 Hz, with an error of 5 %\""


def band_corners_hz(band_low_hz: float, band_high_hz: float, flatness: float,
                    highpass_order: int, lowpass_order: int) -> tuple[float, float]:
    """-3 dB corners (high-pass, low-pass) of Butterworth filters with |H| = 1 - flatness at the edges.

    Butterworth high-pass |H| = 1 / sqrt(1 + (fc / f)^(2n)), low-pass 1 / sqrt(1 + (f / fc)^(2n));
    |H| = 1 - flatness at f = edge gives fc = edge * r^(+-1 / 2n), r = 1 / (1 - flatness)^2 - 1.
    """
    r = 1.0 / (1.0 - flatness) ** 2 - 1.0
    return band_low_hz * r ** (1.0 / (2 * highpass_order)), band_high_hz / r ** (1.0 / (2 * lowpass_order))


@dataclass(frozen=True)
class Dh5980Config:
    serial: str = label("DH5980-0001")
    source_rate_hz: float = param(20000.0, Kind.ASSUMED, "the model's sample rate (RigParameters.sample_rate_hz)")
    sample_rate_hz: float = param(20000.0, Kind.ASSUMED, "the DH5980's rate is not published; configurable, "
                                  ">= 5 kHz (docs/physics.md §7)")
    band_low_hz: float = param(10.0, Kind.MEASURED_IN_PAPER, _BAND + ": lower edge of the flat band")
    band_high_hz: float = param(2000.0, Kind.MEASURED_IN_PAPER, _BAND + ": upper edge of the flat band")
    flatness: float = param(0.05, Kind.MEASURED_IN_PAPER, _BAND + ": read as +-5 % flatness inside the "
                            "band (|H| >= 0.95 at the edges; the corners are derived)")
    highpass_order: int = param(2, Kind.ASSUMED, "Butterworth high-pass order, a guess (no datasheet)")
    lowpass_order: int = param(4, Kind.ASSUMED, "Butterworth low-pass order, a guess (no datasheet)")
    gain_error_limit: float = param(0.05, Kind.MEASURED_IN_PAPER, _BAND + ": read also as the per-unit "
                                    "sensitivity tolerance")
    noise_rms_mps2: float = param(0.002, Kind.ASSUMED, "sensor noise, a guess (no datasheet)")
    packet_loss: float = param(0.0, Kind.ASSUMED, "no radio packet loss by default, a choice")

    def __post_init__(self) -> None:
        _check("sample_rate_hz", self.sample_rate_hz, 5000.0, self.source_rate_hz)
        ratio = self.source_rate_hz / self.sample_rate_hz
        if abs(ratio - round(ratio)) > 1e-9:
            raise SensorConfigError(f"sample_rate_hz={self.sample_rate_hz:g} Hz must divide the "
                                    f"source rate {self.source_rate_hz:g} Hz by an integer")
        _check("flatness", self.flatness, 0.001, MAX_FLATNESS)
        _check_order("highpass_order", self.highpass_order)
        _check_order("lowpass_order", self.lowpass_order)
        _check("band_high_hz", self.band_high_hz, 1.0, ANTI_ALIAS_FRACTION * self.sample_rate_hz)
        _check("band_low_hz", self.band_low_hz, 0.1, self.band_high_hz)
        _check("gain_error_limit", self.gain_error_limit, 0.0, 0.5)
        _check("noise_rms_mps2", self.noise_rms_mps2, 0.0, 10.0)
        _check("packet_loss", self.packet_loss, 0.0, 0.5)

    @property
    def decimation(self) -> int:
        return round(self.source_rate_hz / self.sample_rate_hz)

    def _corners_hz(self) -> tuple[float, float]:
        return band_corners_hz(self.band_low_hz, self.band_high_hz, self.flatness,
                               self.highpass_order, self.lowpass_order)

    @property
    def highpass_corner_hz(self) -> float:
        """-3 dB corner of the high-pass, below `band_low_hz` (5.73 Hz for the paper's band)."""
        return self._corners_hz()[0]

    @property
    def lowpass_corner_hz(self) -> float:
        """-3 dB corner of the low-pass, above `band_high_hz` (2.64 kHz for the paper's band), clipped
        to ANTI_ALIAS_FRACTION x `sample_rate_hz` (see `lowpass_clipped`)."""
        return min(self._corners_hz()[1], ANTI_ALIAS_FRACTION * self.sample_rate_hz)

    @property
    def lowpass_clipped(self) -> bool:
        """True if the derived low-pass corner was lowered to ANTI_ALIAS_FRACTION x `sample_rate_hz`:
        the response at `band_high_hz` is then below 1 - `flatness`."""
        return self._corners_hz()[1] > ANTI_ALIAS_FRACTION * self.sample_rate_hz


def _check(field: str, value: float, low: float, high: float) -> None:
    if not (math.isfinite(value) and low <= value <= high):
        raise SensorConfigError(f"{field}={value:g} refused: allowed {low:g}–{high:g}")


def _check_order(field: str, value: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 8:
        raise SensorConfigError(f"{field}={value!r} refused: allowed an integer 1–8")


class Dh5980:
    """Stateful sensor: feed consecutive true-acceleration blocks to `measure`."""

    def __init__(self, config: Dh5980Config) -> None:
        self.config = config
        seed = zlib.crc32(config.serial.encode())
        self.gain = 1.0 + np.random.default_rng(seed).uniform(-1, 1) * config.gain_error_limit
        self._rng = np.random.default_rng(seed + 1)
        fs = config.source_rate_hz
        self._sos = np.vstack([
            signal.butter(config.highpass_order, config.highpass_corner_hz, "highpass", fs=fs, output="sos"),
            signal.butter(config.lowpass_order, config.lowpass_corner_hz, "lowpass", fs=fs, output="sos")])
        self._zi = np.zeros((self._sos.shape[0], 2))
        self._phase = 0  # source samples to skip before the next kept one

    def measure(self, true_mps2: np.ndarray) -> tuple[np.ndarray, int] | None:
        """Return (samples, index of the first kept source sample) or None if the packet is lost.

        The filter runs on every block (a lost packet is lost on the radio, after the sensor).
        """
        filtered, self._zi = signal.sosfilt(self._sos, np.asarray(true_mps2, float), zi=self._zi)
        first = self._phase
        kept = filtered[first::self.config.decimation]
        self._phase = (first - len(filtered)) % self.config.decimation
        out = self.gain * kept + self._rng.normal(0.0, self.config.noise_rms_mps2, kept.size)
        if self.config.packet_loss and self._rng.random() < self.config.packet_loss:
            return None
        return out, first
