"""The measurement chains: from the bearings to the accelerometer samples (housing, mounting, accelerometer, ADC),
the key-phasor, and the motor's stator current probes.

At the integration rate: each accelerometer senses its gear centre's acceleration (no housing modes: the bare
bearing block, the paper's output) or the housing, driven by that bearing's force through a sum of structural
modes g s^2 / (s^2 + 2 zeta w s + w^2) (acceleration per force; g is the inverse modal mass), then its mounting
resonance (base-excitation transmissibility (w^2 + 2 zeta w s) / (s^2 + 2 zeta w s + w^2)) and its sensitivity
error. Each second-order section is the bilinear transform of the analog one with its natural frequency
pre-warped, so that the digital resonance lies at the analog's frequency. Then the anti-aliasing decimation and
white noise (``sampling.AntiAliasedSampler``), 1/f noise, and an ADC that rounds to its step 2 range / 2^bits
and clips at its range.

1/f noise: a sum of equal-variance first-order low-passed white noises with corners half a decade apart from
1 Hz to the output Nyquist frequency; its spectral density falls 10 dB per decade between them (within about
0.5 dB).

The key-phasor: a once-per-revolution pulse, high while the pinion's marker (pinion angle 0 mod 2 pi, the
faulty tooth's entry into mesh) is within ``keyphasor_width`` past the probe, sampled at the accelerometer's
rate and delayed by the anti-aliasing filter's group delay, so that both describe the same instants.

The current probes (``CurrentProbes``): the three phase currents through the same anti-aliasing decimation, white
noise and an optional ADC; an ideal probe otherwise (no bandwidth limit below the filter's, no offset or gain error).

Every part keeps its state between blocks: n steps then m steps give the samples of n + m steps.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import signal

from .sampling import AntiAliasedSampler
from .filters import first_order_bank, parallel_biquads
from .parameters import CurrentSensorParameters, SensorParameters, StructuralMode

FLICKER_LOWEST = 1.0  # [Hz] lowest corner of the 1/f noise
FLICKER_SPACING = math.sqrt(10.0)  # ratio of neighbouring corners


def _second_order_sos(numerator_s: tuple[float, float, float], natural_frequency: float, damping: float,
                      fine_rate: float) -> np.ndarray:
    """The bilinear transform of (b2 s^2 + b1 s + b0) / (s^2 + 2 zeta w s + w^2), w pre-warped; numerator_s holds
    (b2, b1 / w, b0 / w^2) so that it scales with the warped w."""
    warped = 2.0 * fine_rate * math.tan(math.pi * natural_frequency / fine_rate)
    b2, b1, b0 = numerator_s
    b, a = signal.bilinear([b2, b1 * warped, b0 * warped ** 2], [1.0, 2.0 * damping * warped, warped ** 2],
                           fine_rate)
    return signal.tf2sos(b, a)


def housing_mode_sos(mode: StructuralMode, fine_rate: float) -> np.ndarray:
    """Housing acceleration per bearing force of one mode [m/s^2 per N]."""
    return _scaled_sos(_second_order_sos((1.0, 0.0, 0.0), mode.natural_frequency, mode.damping_ratio, fine_rate),
                       mode.gain)


def mounting_sos(frequency: float, damping: float, fine_rate: float) -> np.ndarray:
    """Sensed over housing acceleration of a sensor on a mounting with this resonance."""
    return _second_order_sos((0.0, 2.0 * damping, 1.0), frequency, damping, fine_rate)


def _scaled_sos(sos: np.ndarray, gain: float) -> np.ndarray:
    scaled = sos.copy()
    scaled[0, :3] *= gain
    return scaled


class _ParallelSections:
    """Second-order sections in parallel (their outputs summed) on every channel, state kept between blocks."""

    def __init__(self, sections: list[np.ndarray], channels: int):
        self.sos = np.ascontiguousarray(np.concatenate(sections))
        self.state = np.zeros((self.sos.shape[0], 2, channels))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        out = np.empty_like(x)
        parallel_biquads(self.sos, self.state, np.ascontiguousarray(x), out)
        return out


class FlickerNoise:
    def __init__(self, std: float, rate: float, channels: int, rng: np.random.Generator):
        corners = []
        corner = FLICKER_LOWEST
        while corner < 0.5 * rate:
            corners.append(corner)
            corner *= FLICKER_SPACING
        self.poles = np.exp(-2.0 * math.pi * np.array(corners) / rate)
        branch_std = std / math.sqrt(len(corners))
        # white noise of this spread through (1 - a) / (1 - a z^-1) has branch_std
        self.white_std = branch_std * np.sqrt((1.0 + self.poles) / (1.0 - self.poles))
        self.state = np.zeros((len(corners), channels))
        self.channels, self._rng = channels, rng

    def __call__(self, m: int) -> np.ndarray:
        # one draw for all branches, time first: the stream does not depend on how the samples come in blocks
        white = self._rng.normal(0.0, 1.0, (m, len(self.poles), self.channels)) * self.white_std[None, :, None]
        noise = np.empty((m, self.channels))
        first_order_bank(self.poles, white, self.state, noise)
        return noise


def quantise(x: np.ndarray, full_scale: float, bits: int) -> np.ndarray:
    """An ADC of ``bits`` over +- full_scale: rounded to its step, clipped to its codes."""
    step = 2.0 * full_scale / 2 ** bits
    codes = np.clip(np.round(x / step), -(2 ** (bits - 1)), 2 ** (bits - 1) - 1)
    return codes * step


class SensorChain:
    """The accelerometer samples and the key-phasor of one gearbox from its integration-step outputs."""

    def __init__(self, fine_rate: float, sensor: SensorParameters, channels: int):
        self.sensor = sensor
        self.accelerometer = AntiAliasedSampler(fine_rate, sensor.output_rate, channels, sensor.noise_std,
                                                sensor.seed)
        self._housing = (_ParallelSections([housing_mode_sos(m, fine_rate) for m in sensor.housing_modes], channels)
                         if sensor.housing_modes else None)
        sensitivity = 1.0 + sensor.sensitivity_error
        mounting = (mounting_sos(sensor.mounting_resonance, sensor.mounting_damping, fine_rate)
                    if sensor.mounting_resonance else np.array([[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]]))
        # a rigid mount of the nominal sensitivity passes the acceleration as it is: no filter at all
        self._mounting = (_ParallelSections([_scaled_sos(mounting, sensitivity)], channels)
                          if sensor.mounting_resonance or sensitivity != 1.0 else None)
        # the flicker noise draws from its own stream: the white noise's samples stay those of its seed alone
        self._flicker = (FlickerNoise(sensor.flicker_noise_std, sensor.output_rate, channels,
                                      np.random.default_rng([sensor.seed, 1])) if sensor.flicker_noise_std else None)
        self._delay = (len(self.accelerometer.taps) - 1) // 2
        self._angles = np.zeros(self._delay)  # the pinion angles of the last ``delay`` steps

    @property
    def decimation(self) -> int:
        return self.accelerometer.decimation

    def set_noise(self, noise_std: float) -> None:
        if noise_std < 0:
            raise ValueError(f"sensor noise must be a non-negative standard deviation, got {noise_std}")
        self.accelerometer.noise_std = noise_std

    def process(self, accelerations: np.ndarray, bearing_forces: np.ndarray,
                pinion_angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Integration-step gear-centre accelerations and bearing forces (n, channels), pinion angles (n,) ->
        accelerometer samples (m, channels) [m/s^2] and key-phasor samples (m,) [1 high, 0 low]."""
        if self._housing is not None:
            sensed = self._housing(bearing_forces)
        else:
            sensed = accelerations
        if self._mounting is not None:
            sensed = self._mounting(sensed)
        phase = self.accelerometer.phase
        samples = self.accelerometer.process(sensed)
        if self._flicker is not None:
            samples = samples + self._flicker(samples.shape[0])
        if self.sensor.adc_range:
            samples = quantise(samples, self.sensor.adc_range, self.sensor.adc_bits)
        delayed = np.concatenate([self._angles, pinion_angle])
        picked = delayed[phase::self.decimation][:samples.shape[0]]
        self._angles = delayed[delayed.shape[0] - self._delay:] if self._delay else self._angles
        keyphasor = (np.mod(picked, 2.0 * math.pi) < self.sensor.keyphasor_width).astype(float)
        return samples, keyphasor


class CurrentProbes:
    """The stator current samples of the three phases from the motor's integration-step phase currents."""

    def __init__(self, fine_rate: float, parameters: CurrentSensorParameters):
        self.parameters = parameters
        self.sampler = AntiAliasedSampler(fine_rate, parameters.output_rate, 3, parameters.noise_std, parameters.seed)

    def process(self, phase_currents: np.ndarray) -> np.ndarray:
        """Integration-step phase currents (n, 3) -> current samples (m, 3) [A]."""
        samples = self.sampler.process(phase_currents)
        if self.parameters.adc_range:
            samples = quantise(samples, self.parameters.adc_range, self.parameters.adc_bits)
        return samples
