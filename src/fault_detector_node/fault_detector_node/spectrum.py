"""Amplitude spectra and spectral line levels of sampled signals (signals only: no simulator imports)."""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.signal import get_window


@dataclass(frozen=True)
class AmplitudeSpectrum:
    frequencies: np.ndarray  # [Hz]
    amplitudes: np.ndarray  # peak amplitude of a sinusoid at that frequency, in the signal's unit

    @property
    def resolution(self) -> float:
        return float(self.frequencies[1] - self.frequencies[0])

    def line(self, frequency: float, search_bins: int = 1) -> float:
        """Largest amplitude within +-search_bins of ``frequency`` (the line's level; the end bin's beyond the
        spectrum, as in ``lines``)."""
        centre = int(round(frequency / self.resolution))
        last = len(self.amplitudes) - 1
        lo, hi = min(max(centre - search_bins, 0), last), max(min(centre + search_bins, last), 0)
        return float(self.amplitudes[lo:hi + 1].max())

    def lines(self, frequencies: np.ndarray, search_bins: int = 1) -> np.ndarray:
        """``line`` of every frequency in ``frequencies`` (any shape) at once; ``line`` stays the scalar path,
        which the analysis calls many times a window and which a slice serves five times faster."""
        if search_bins == 1:
            return self.nearby_lines[self.nearby_index(frequencies)]
        centre = np.rint(np.asarray(frequencies) / self.resolution).astype(int)
        offsets = np.arange(-search_bins, search_bins + 1).reshape((-1,) + (1,) * centre.ndim)
        bins = np.clip(centre[None, ...] + offsets, 0, len(self.amplitudes) - 1)
        return self.amplitudes[bins].max(axis=0)

    @functools.cached_property
    def nearby_lines(self) -> np.ndarray:
        """Every bin's ``line`` within one bin, between the end bins' own amplitudes (the line beyond either end),
        read at ``nearby_index``: what ``lines`` reads for its default search, which the speed fit asks of
        thousands of frequencies."""
        amplitudes = self.amplitudes
        nearby = amplitudes.copy()
        np.maximum(nearby[1:], amplitudes[:-1], out=nearby[1:])
        np.maximum(nearby[:-1], amplitudes[1:], out=nearby[:-1])
        return np.concatenate([amplitudes[:1], nearby, amplitudes[-1:]])

    def nearby_index(self, frequencies: np.ndarray) -> np.ndarray:
        """Where ``nearby_lines`` holds the line at each of ``frequencies`` (any shape)."""
        centre = np.rint(np.asarray(frequencies) / self.resolution).astype(int)
        return np.clip(centre, -1, len(self.amplitudes)) + 1

    def peak_frequency(self, frequency: float, search_bins: int = 1) -> float:
        centre = int(round(frequency / self.resolution))
        lo = max(centre - search_bins, 0)
        return float(self.frequencies[lo + int(np.argmax(self.amplitudes[lo:centre + search_bins + 1]))])

    def floor(self, frequency: float, half_width: float, exclude: float) -> float:
        """Median level in [f - half_width, f + half_width] outside +-exclude of f: the local noise floor."""
        distance = np.abs(self.frequencies - frequency)
        band = (distance <= half_width) & (distance > exclude)
        return float(median(self.amplitudes[band]))


def median(values: np.ndarray, axis: int = -1):
    """``np.median`` of finite ``values`` (at least one along ``axis``), the same to the bit without the general
    function's checks, which cost several times the partition of the short arrays the analysis takes a few
    medians of every window."""
    values = np.asarray(values)
    k = values.shape[axis] // 2
    if values.shape[axis] % 2:
        return np.take(np.partition(values, k, axis=axis), k, axis=axis)
    middle = np.partition(values, (k - 1, k), axis=axis)
    return (np.take(middle, k - 1, axis=axis) + np.take(middle, k, axis=axis)) / 2.0


@functools.lru_cache(maxsize=16)
def _window(name: str, n: int) -> np.ndarray:
    return get_window(name, n, fftbins=True)


def amplitude_spectrum(samples: np.ndarray, sample_rate: float, window: str = "flattop") -> AmplitudeSpectrum:
    """One-sided amplitude spectrum of a window of samples, scaled so that a sinusoid reads its amplitude.

    The flat-top window keeps a line's level within 0.01 dB wherever it falls between bins, at the price of
    a main lobe about +-4 bins wide; use "hann" for finer separation.
    """
    samples = np.asarray(samples, dtype=np.float64)
    n = samples.shape[0]
    w = _window(window, n)
    spectrum = np.abs(np.fft.rfft((samples - samples.mean()) * w)) * 2.0 / w.sum()
    return AmplitudeSpectrum(np.fft.rfftfreq(n, 1.0 / sample_rate), spectrum)
