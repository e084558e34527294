"""A sensor's sampling: a fine-step signal (accelerations, stator currents) filtered, decimated to the output rate,
plus white noise.

The anti-aliasing filter is a linear-phase FIR (Kaiser window) with its passband edge at 0.4 of the output
rate and at least 80 dB of stopband attenuation above the output Nyquist frequency. It is evaluated only at
the kept samples (polyphase decimation: 1/decimation of the work of filtering every fine sample) and keeps
the last fine samples between blocks, so block after block gives the same samples as one long run. Each output
is summed in a fixed order (``decimating_fir``), not by a BLAS kernel, whose order depends on the CPU: the
samples are then the same on every machine.
"""
from __future__ import annotations

import numpy as np
from scipy import signal

from .jit import kernel


PASSBAND = 0.4  # [-] the filter's passband edge as a fraction of the output rate (0.8 of its Nyquist frequency)


def lowest_output_rate(highest_line: float) -> float:
    """The lowest output rate [Hz] whose passband carries ``highest_line`` [Hz]."""
    return highest_line / PASSBAND


def allowed_output_rates(fine_rate: float, highest_line: float) -> list[float]:
    """Output rates [Hz] that divide ``fine_rate`` and carry ``highest_line`` [Hz] inside the passband."""
    lowest = lowest_output_rate(highest_line)
    return [fine_rate / d for d in range(1, int(fine_rate // lowest) + 1) if (fine_rate / d).is_integer()]


def output_rate_problem(fine_rate: float, output_rate: float, highest_line: float) -> str | None:
    """None if ``output_rate`` works, else the reason and what is allowed."""
    if output_rate in allowed_output_rates(fine_rate, highest_line):
        return None
    return (f"output_sample_rate {output_rate:g} Hz must divide the {fine_rate:g} Hz integration rate and be at "
            f"least {lowest_output_rate(highest_line):g} Hz (to carry {highest_line:g} Hz); allowed: "
            + ", ".join(f"{r:g}" for r in allowed_output_rates(fine_rate, highest_line)))


class AntiAliasedSampler:
    def __init__(self, fine_rate: float, output_rate: float, channels: int, noise_std: float = 0.0,
                 seed: int = 0):
        ratio = fine_rate / output_rate
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"output rate {output_rate} Hz must divide the integration rate {fine_rate} Hz")
        if noise_std < 0:
            raise ValueError(f"sensor noise must be a non-negative standard deviation, got {noise_std}")
        self.decimation = int(round(ratio))
        self.noise_std = noise_std
        self._rng = np.random.default_rng(seed)
        if self.decimation > 1:
            nyquist = 0.5 * output_rate
            edge = 2.0 * PASSBAND * nyquist
            numtaps, beta = signal.kaiserord(80.0, (nyquist - edge) / (0.5 * fine_rate))
            numtaps |= 1  # odd: integer group delay
            self.taps = signal.firwin(numtaps, 0.9 * nyquist, window=("kaiser", beta), fs=fine_rate)
        else:
            self.taps = np.array([1.0])
        self._history = np.zeros((len(self.taps) - 1, channels))  # the fine samples before this block
        self._reversed_taps = self.taps[::-1].copy()
        self._phase = 0  # fine samples to skip before the next output sample

    @property
    def phase(self) -> int:
        """Fine samples of the next block before its first output sample (its window's newest sample)."""
        return self._phase

    def process(self, fine: np.ndarray) -> np.ndarray:
        """Fine-step signal (n, channels) -> output-rate samples (m, channels)."""
        extended = np.concatenate([self._history, fine])
        taps = len(self.taps)
        outputs = len(range(self._phase, extended.shape[0] - taps + 1, self.decimation))
        picked = np.empty((outputs, extended.shape[1]))
        decimating_fir(extended, self._reversed_taps, self._phase, self.decimation, picked)
        self._history = extended[extended.shape[0] - (taps - 1):]
        self._phase = (self._phase - fine.shape[0]) % self.decimation
        if self.noise_std > 0:
            picked = picked + self._rng.normal(0.0, self.noise_std, picked.shape)
        return picked


@kernel
def decimating_fir(extended, reversed_taps, phase, decimation, out):
    """out[j, c] = sum_k extended[phase + j decimation + k, c] reversed_taps[k]: output j is made of the fine
    samples from phase + j decimation on, oldest first. Four partial sums over every fourth tap, added in that
    order, keep the adds of one output off a single chain of dependent operations."""
    taps = reversed_taps.shape[0]
    for j in range(out.shape[0]):
        start = phase + j * decimation
        for c in range(out.shape[1]):
            s0 = s1 = s2 = s3 = 0.0
            k = 0
            while k + 4 <= taps:
                s0 += extended[start + k, c] * reversed_taps[k]
                s1 += extended[start + k + 1, c] * reversed_taps[k + 1]
                s2 += extended[start + k + 2, c] * reversed_taps[k + 2]
                s3 += extended[start + k + 3, c] * reversed_taps[k + 3]
                k += 4
            while k < taps:
                s0 += extended[start + k, c] * reversed_taps[k]
                k += 1
            out[j, c] = (s0 + s1) + (s2 + s3)
