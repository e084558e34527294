"""Window analysis of one accelerometer channel: the features the classifier and the reports rest on.

Signals only: the samples, their rate, the pinion's tooth count (known of the gearbox being monitored) and,
when a speed signal exists, the shaft frequency. Nothing here knows the simulator.

Definitions (condition-monitoring literature, e.g. Lebold et al., "Review of vibration analysis methods for
gearbox diagnostics and prognostics", 2000):
- time-synchronous average (TSA): the signal resampled to the pinion's angle and averaged over the window's
  whole revolutions;
- difference signal: TSA less the regular meshing components (shaft orders 1-2, the mesh harmonics and their
  first-order sidebands); FM4 = its normalised fourth moment (3 for Gaussian noise, larger for a local fault);
- residual signal: TSA less shaft orders 1-2 and the mesh harmonics; NA4 = its fourth moment over the square of
  its variance in the healthy baseline (its own variance when there is no baseline);
- entry-transient deficit (this project's, for the tooth that fails completely): see ``entry_transient_deficit``;
- phase portrait: displacement against velocity, both integrated from the acceleration in the frequency
  domain above ``highpass`` (no drift); its "unstable region" measured as the area the trajectory occupies on
  a grid in units of the healthy baseline's standard deviations, relative to the baseline's own area.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import signal

from .spectrum import AmplitudeSpectrum, amplitude_spectrum, median

MIN_WINDOW_SAMPLES = 16
MIN_REVOLUTIONS = 2  # per window: the TSA averages whole revolutions, and one is no average
# [signal unit, m/s^2 for an accelerometer] a window spanning less is flat: far under any sensor's resolution,
# where the spectrum's lines underflow to 0 and their ratios are undefined
FLAT_SPAN = 1e-9
# [signal unit] a window reaching beyond is no measurement (shock accelerometers end near 1e6 m/s^2): its fourth
# moments would overflow double precision
MAX_MAGNITUDE = 1e12


class Unanalysable(ValueError):
    """A window whose spectral and synchronous features cannot be taken (a flat signal, a shaft too slow, a sample
    rate too low for the mesh frequency); the text says why. Its time-domain features can."""

    def __init__(self, reason: str, features: "WindowFeatures"):
        super().__init__(reason)
        self.features = features


@dataclass(frozen=True)
class AnalysisSettings:
    pinion_teeth: int = 21
    wheel_teeth: int = 57  # the wheel's synchronous part is taken out of the pinion's in the tooth trend
    sideband_orders: int = 6  # k = 1 ... 6 on each side of f_m and of 2 f_m
    floor_margin_db: float = 6.0  # a sideband "stands above the floor" this much above the local median
    highpass: float = 100.0  # [Hz] lower edge of the integration to velocity and displacement
    tsa_points: int = 1008  # TSA samples per revolution: a multiple of pinion_teeth (whole samples per pitch)
    phase_cell: float = 0.25  # [baseline standard deviations] grid cell of the phase-portrait area
    shaft_range: tuple[float, float] = (8.0, 40.0)  # [Hz] search range of the shaft frequency estimate
    carrier_frequency: float = 2500.0  # [Hz] of the inverter feeding the motor (for its f_c +- 3 f_1 lines)
    pole_pairs: int = 2  # of the motor (f_1 is about pole_pairs x f_r)
    # [pinion pitches] where the faulty tooth's entry lies relative to the once-per-revolution impact: one
    # pitch before it, ending before the contact loss, which begins no earlier than (2 - contact ratio) ~ 0.33
    # pitch before the impact (when the tooth ahead leaves mesh)
    entry_window: tuple[float, float] = (-1.1, -0.45)

    def __post_init__(self):
        if self.tsa_points % self.pinion_teeth:
            raise ValueError(f"tsa_points ({self.tsa_points}) must be a multiple of pinion_teeth "
                             f"({self.pinion_teeth})")


@dataclass(frozen=True)
class Baseline:
    """Healthy reference of one channel: learned from the first healthy windows, or loaded from a file."""

    displacement_std: float
    velocity_std: float
    phase_area: float
    residual_variance: float
    windows: int

    @classmethod
    def from_dict(cls, data: dict) -> "Baseline":
        """ValueError names what is missing or wrong."""
        missing = [k for k in cls.__dataclass_fields__ if not isinstance(data, dict) or k not in data]
        if missing:
            raise ValueError(f"a baseline needs {', '.join(cls.__dataclass_fields__)}; missing {', '.join(missing)}")
        return cls(**{k: float(data[k]) if k != "windows" else int(data[k]) for k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class WindowFeatures:
    shaft_frequency: float  # [Hz]
    shaft_frequency_source: str  # "speed" or "signal"
    mesh_frequency: float  # [Hz]
    mesh_level: float  # amplitude of the f_m line [m/s^2]
    second_mesh_level: float  # amplitude of the 2 f_m line [m/s^2]
    sideband_levels_db: dict = field(default_factory=dict)  # k -> f_m + k f_r relative to the mesh line [dB]
    second_sideband_levels_db: dict = field(default_factory=dict)  # same around 2 f_m [dB]
    sideband_extent: int = 0  # highest k with both f_m +- j f_r above the local floor for every j <= k
    sidebands_exceed_mesh: bool = False
    mesh_above_floor_db: float = 0.0  # the mesh line over the local floor between the sidebands [dB]
    inverter_lines: tuple = ()  # ((frequency, amplitude), ...) of f_c - 3 f_1 and f_c + 3 f_1
    rms: float = 0.0  # [m/s^2]
    kurtosis: float = 0.0
    crest_factor: float = 0.0
    fm4: float = 0.0
    na4: float = 0.0
    phase_area_ratio: float = float("nan")
    entry_transient_deficit: float = 0.0  # share of the faulty tooth's entry transient that is missing [-]

    @property
    def mean_sideband_db(self) -> float:
        """Mean of the first three sidebands on both sides, relative to the mesh line [dB]."""
        return float(np.mean([self.sideband_levels_db[k] for k in (-3, -2, -1, 1, 2, 3)]))

    @property
    def max_sideband_db(self) -> float:
        return float(max(self.sideband_levels_db.values(), default=float("nan")))


def integrate(acceleration: np.ndarray, sample_rate: float, highpass: float) -> tuple[np.ndarray, np.ndarray]:
    """Velocity and displacement from acceleration, integrated in the frequency domain above ``highpass``."""
    n = acceleration.shape[0]
    factor = integrator(n, sample_rate, highpass)
    velocity = np.fft.rfft(acceleration) * factor
    velocity, displacement = np.fft.irfft(np.stack([velocity, velocity * factor]), n)
    return velocity, displacement


@functools.lru_cache(maxsize=8)
def integrator(n: int, sample_rate: float, highpass: float) -> np.ndarray:
    """1 / (j omega) at the one-sided spectrum's bins of ``n`` samples, 0 below ``highpass`` (and at DC)."""
    omega = 2.0 * np.pi * np.fft.rfftfreq(n, 1.0 / sample_rate)
    keep = (omega >= 2.0 * np.pi * highpass) & (omega > 0)
    factor = np.zeros(omega.shape[0], dtype=complex)
    factor[keep] = 1.0 / (1j * omega[keep])
    return factor


def estimate_shaft_frequency(spectrum: AmplitudeSpectrum, settings: AnalysisSettings) -> float:
    """Shaft frequency from the signal: the f_r whose first three mesh harmonics z f_r, 2 z f_r, 3 z f_r
    carry the most (log) amplitude, refined by the centroid around the strongest harmonic."""
    z = settings.pinion_teeth
    lo, hi = settings.shaft_range
    nyquist = spectrum.frequencies[-1]
    candidates = np.arange(lo, min(hi, nyquist / (3 * z)), spectrum.resolution / (3 * z))
    logs = np.log(spectrum.amplitudes + 1e-30)
    scores = sum(np.interp(h * z * candidates, spectrum.frequencies, logs) for h in (1, 2, 3))
    fr = float(candidates[int(np.argmax(scores))])
    best = max((1, 2, 3), key=lambda h: spectrum.line(h * z * fr, 2))
    centre = int(round(best * z * fr / spectrum.resolution))
    near = slice(max(centre - 3, 0), centre + 4)
    weights = spectrum.amplitudes[near] ** 2
    return float(np.dot(spectrum.frequencies[near], weights) / weights.sum() / (best * z))


# The low-pass before a resampling to fewer points a revolution than the window has samples: it passes orders up to
# ANGLE_PASSBAND of the resampled Nyquist order and stops those above that order by ANGLE_STOPBAND_DB
ANGLE_PASSBAND = 0.8
ANGLE_STOPBAND_DB = 60.0


def angle_resampled(samples: np.ndarray, sample_rate: float, shaft_frequency: float, points: int) -> np.ndarray:
    """The window's whole revolutions resampled at ``points`` equal angles per revolution of the pinion.

    Where a revolution holds more samples than ``points`` (a slow shaft), the orders above points / 2 are taken
    out first: they would alias onto lower orders with a phase that depends on where the window starts in the
    revolution, so that windows of the same steady vibration averaged differently."""
    revolutions = int(samples.shape[0] / sample_rate * shaft_frequency)
    if revolutions < 2:
        raise ValueError("the window holds fewer than two shaft revolutions: make it longer")
    resampled_nyquist = 0.5 * points * shaft_frequency / (0.5 * sample_rate)  # [-] of the samples' Nyquist
    if resampled_nyquist < 1.0:
        samples = np.convolve(samples, angle_lowpass(resampled_nyquist), mode="same")
    t = np.arange(revolutions * points) / (points * shaft_frequency)
    return np.interp(t, np.arange(samples.shape[0]) / sample_rate, samples)


def angle_lowpass(stop: float) -> np.ndarray:
    """Linear-phase FIR taps (Kaiser window, an odd number: no delay with ``np.convolve(..., "same")``) passing up
    to ANGLE_PASSBAND of ``stop`` and stopping from ``stop`` on (both as fractions of the Nyquist frequency)."""
    numtaps, beta = signal.kaiserord(ANGLE_STOPBAND_DB, (1.0 - ANGLE_PASSBAND) * stop)
    return signal.firwin(numtaps | 1, 0.5 * (1.0 + ANGLE_PASSBAND) * stop, window=("kaiser", beta))


def time_synchronous_average(samples: np.ndarray, sample_rate: float, shaft_frequency: float,
                             points: int) -> np.ndarray:
    return angle_resampled(samples, sample_rate, shaft_frequency, points).reshape(-1, points).mean(axis=0)


def _remove_orders(tsa: np.ndarray, orders: set[int]) -> np.ndarray:
    spectrum = np.fft.rfft(tsa)
    spectrum[0] = 0.0
    spectrum[[o for o in orders if o < spectrum.shape[0]]] = 0.0
    return np.fft.irfft(spectrum, tsa.shape[0])


def tsa_signals(tsa: np.ndarray, teeth: int) -> tuple[np.ndarray, np.ndarray]:
    """(difference, residual) signals of a TSA."""
    mesh = set(range(teeth, tsa.shape[0] // 2, teeth))
    shaft = {1, 2}
    sidebands = {m + s for m in mesh for s in (-1, 1)}
    return _remove_orders(tsa, shaft | mesh | sidebands), _remove_orders(tsa, shaft | mesh)


def entry_transient_deficit(tsa: np.ndarray, teeth: int, window: tuple[float, float]) -> float:
    """How much of the usual tooth-entry transient is missing where the faulty tooth enters mesh.

    Every tooth entering mesh steps the mesh stiffness up and leaves the same transient in the TSA, once per
    pitch. A tooth that carries nothing (TRF 4) takes no load at its entry, so its transient is absent; one
    that carries until it breaks off part-way (TIFF 2) enters like a healthy tooth. Both then lose contact
    until the next tooth enters, and the impact when it takes up the load dominates the signal; the entry is
    where the two differ most plainly. The faulty tooth's entry is found from that impact (the start of the
    largest departure from the tooth-periodic pattern): it lies one pitch earlier. The result is the
    least-squares amplitude of the missing healthy transient in ``window`` (pitches relative to the impact):
    about 1 when the tooth takes no load at entry, 0 for a healthy entry or when there is no impact.
    """
    per_tooth = tsa.shape[0] // teeth
    pitches = tsa.reshape(teeth, per_tooth)
    size = np.abs(tsa - np.tile(median(pitches, axis=0), teeth))
    peak = int(np.argmax(size))
    # the impact starts when the next tooth enters mesh; its largest swing may come a few samples later
    before = (peak - np.arange(per_tooth // 4, -1, -1)) % tsa.shape[0]
    impact = int(before[np.argmax(size[before] >= 0.25 * size[peak])])
    # the healthy pattern: the mean over the pitches clear of the fault (two before the impact's, five after:
    # the rebounds), which noise biases less than the median over all of them
    clear = (impact // per_tooth + np.arange(6, teeth - 2)) % teeth
    pattern = np.tile(pitches[clear].mean(axis=0), teeth)
    departure = tsa - pattern
    at = (impact + np.arange(int(round(window[0] * per_tooth)), int(round(window[1] * per_tooth)))) % tsa.shape[0]
    energy = float(pattern[at] @ pattern[at])
    return float(-(departure[at] @ pattern[at]) / energy) if energy > 0 else 0.0


def fourth_moment_ratio(signal: np.ndarray, variance: float | None = None) -> float:
    """The fourth central moment over ``variance`` squared (the signal's own variance by default: its kurtosis)."""
    centred = signal - signal.mean()
    squared = centred * centred
    variance = float(squared.mean()) if variance is None else variance
    return float(squared @ squared / squared.shape[0] / variance ** 2)


PHASE_GRID_HALF_WIDTH = 80.0  # [baseline standard deviations] extent of the occupancy grid on each side


def phase_area(displacement: np.ndarray, velocity: np.ndarray, displacement_std: float, velocity_std: float,
               cell: float) -> float:
    """Area (in baseline-std units squared) of the grid cells the phase trajectory passes through.

    The grid spans +-PHASE_GRID_HALF_WIDTH standard deviations; points beyond count in the border cells.
    """
    cells_per_side = int(2 * PHASE_GRID_HALF_WIDTH / cell)
    ix = np.clip(np.floor(displacement / (displacement_std * cell) + cells_per_side / 2), 0, cells_per_side - 1)
    iy = np.clip(np.floor(velocity / (velocity_std * cell) + cells_per_side / 2), 0, cells_per_side - 1)
    occupied = np.zeros(cells_per_side ** 2, dtype=bool)
    occupied[(ix * cells_per_side + iy).astype(np.int64)] = True
    return float(np.count_nonzero(occupied) * cell * cell)


def sideband_levels_db(spectrum: AmplitudeSpectrum, centre: float, fr: float, orders: int,
                       above: float = 0.0) -> dict[int, float]:
    """Levels of the lines centre + k f_r (k = +-1 ... +-orders) relative to the line at centre [dB]: those above
    ``above`` [Hz] and below the spectrum's top frequency (a line outside the spectrum has no level)."""
    lines = sideband_lines(spectrum, centre, fr, orders, above)
    return dict(zip(lines, 20.0 * np.log10(np.fromiter(lines.values(), float, len(lines)) / spectrum.line(centre))))


def sideband_lines(spectrum: AmplitudeSpectrum, centre: float, fr: float, orders: int,
                   above: float = 0.0) -> dict[int, float]:
    """The lines centre + k f_r (k = -1, +1, ... -orders, +orders) above ``above`` [Hz] and below the spectrum's top
    frequency, each by its order k."""
    top = spectrum.frequencies[-1]
    keys = [k for order in range(1, orders + 1) for k in (-order, order) if above < centre + k * fr < top]
    return dict(zip(keys, spectrum.lines(np.array([centre + k * fr for k in keys], dtype=float))))


def local_floor(spectrum: AmplitudeSpectrum, fm: float, fr: float, orders: int) -> float:
    """Median amplitude between the lines around f_m (every f_m + k f_r line and its lobe excluded), or around any
    other centre line fm (the motor current's supply line)."""
    half_width = (orders + 1) * fr
    # the bins of the band and one more either side, to which the band's own test is put (the whole spectrum's
    # thousands of bins would be tested for the few dozen in it)
    near = slice(max(int((fm - half_width) / spectrum.resolution) - 1, 0),
                 max(int((fm + half_width) / spectrum.resolution) + 2, 0))
    f = spectrum.frequencies[near]
    band = np.abs(f - fm) <= half_width
    distance_to_line = np.abs((f - fm) / fr - np.round((f - fm) / fr)) * fr
    between = spectrum.amplitudes[near][band & (distance_to_line > 5 * spectrum.resolution)]
    return float(median(between)) if between.size else float("nan")  # sidebands closer than the lobes


COMB_SEARCH = 0.03  # [-] the comb sum's best f_r is sought within this relative distance of the given one
COMB_BEST_HARMONICS = 3  # harmonics the harmonic-to-halfway contrast is averaged over
COMB_LINE_DB = 10.0  # [dB] over the median: a comb member counts in the search by what it stands above this,
COMB_RANGE_DB = 40.0  # [dB] or above this far under the best member (leakage of a clean line is not evidence)


@dataclass(frozen=True)
class SpeedFit:
    """How the mesh comb n z f_r (every harmonic whose sidebands lie below Nyquist) bears out a shaft frequency.

    Where the vibration sits depends on the structure's resonances: the fundamental mesh line can lie far under
    sensor noise that a higher harmonic stands well over, so the whole comb is read, each line by its largest
    bin within one of its frequency, in dB over the spectrum's median amplitude.
    """

    best_db: float  # the best-standing harmonic [dB]: low when no mesh vibration is seen at all
    over_halfway_db: float  # the best harmonics over the lines halfway between them [dB]: near 0 at twice the truth
    odd_db: float  # the best odd harmonic re the best harmonic [dB]: far below 0 at half the truth
    offset: float  # [-] relative distance of the comb's best f_r (within COMB_SEARCH) from the given one
    resolved: float  # [-] the relative distance one spectral bin makes at the highest harmonic that counts


def speed_fit(spectrum: AmplitudeSpectrum, fr: float, teeth: int, orders: int) -> SpeedFit:
    """The ``SpeedFit`` of shaft frequency ``fr`` in ``spectrum`` (a pinion of ``teeth``, sidebands to ``orders``)."""
    reference = max(float(median(spectrum.amplitudes)), 1e-300)
    harmonics = np.arange(1, max(int((spectrum.frequencies[-1] - (orders + 1) * fr) // (teeth * fr)), 1) + 1)

    decibels = 20.0 * np.log10(spectrum.nearby_lines / reference + 1e-300)  # once for the many lookups

    def comb(frequencies: np.ndarray) -> np.ndarray:
        """Levels [dB] of the lines at ``frequencies`` (any shape)."""
        return decibels[spectrum.nearby_index(frequencies)]

    levels = comb(harmonics * teeth * fr)
    halfway = comb((harmonics - 0.5) * teeth * fr)
    top = np.argsort(levels)[-COMB_BEST_HARMONICS:]
    # a quarter bin at the highest harmonic per step of the search
    step = 0.25 * spectrum.resolution / (harmonics[-1] * teeth * fr)
    candidates = fr * (1.0 + np.arange(-COMB_SEARCH, COMB_SEARCH + step / 2, step))
    # members in the noise count nothing, or a dozen of them outweigh the one line a window may have
    counts_from = max(COMB_LINE_DB, float(levels.max()) - COMB_RANGE_DB)
    sums = np.clip(comb(candidates[:, None] * (harmonics * teeth)[None, :]) - counts_from, 0.0, None).sum(axis=1)
    # a line is read by its largest bin within one: the sum is flat over a plateau, whose middle is the estimate
    best = float(median(candidates[sums >= sums.max() - 1e-9])) if sums.max() > 0 else fr
    counting = harmonics[levels > counts_from]
    highest = counting.max() if counting.size else 1
    return SpeedFit(best_db=float(levels.max()), over_halfway_db=float(np.mean(levels[top] - halfway[top])),
                    odd_db=float(levels[0::2].max() - levels.max()), offset=abs(best / fr - 1.0),
                    resolved=spectrum.resolution / (highest * teeth * fr))


def analyse_window(samples: np.ndarray, sample_rate: float, shaft_frequency: float | None = None,
                   settings: AnalysisSettings = AnalysisSettings(),
                   baseline: Baseline | None = None) -> tuple[WindowFeatures, dict]:
    """Features of one window, and the intermediate signals (spectrum, TSA, phase portrait) for plots."""
    samples = np.asarray(samples, dtype=np.float64)
    if samples.ndim != 1 or samples.shape[0] < MIN_WINDOW_SAMPLES:
        raise ValueError(f"a window is a 1-D array of at least {MIN_WINDOW_SAMPLES} samples")
    if not np.all(np.isfinite(samples)):
        raise ValueError("the window holds non-finite samples")
    low, high = float(samples.min()), float(samples.max())
    flat = high - low < FLAT_SPAN  # no line to read levels against: every ratio would be 0 / 0
    measured = shaft_frequency is not None and bool(np.isfinite(shaft_frequency))
    # A speed at standstill or backwards is believed where the signal agrees that the machine is still (elsewhere
    # the signal's own estimate is taken), and a shaft too slow for the window says more than the flat signal of a
    # machine at rest: at rest is one state, whichever side of 0 Hz the speed reads.
    given = measured and (shaft_frequency > 0 or flat)
    reason = unanalysable_reason(samples.shape[0], sample_rate, shaft_frequency, settings) if given else ""
    if not reason and flat:
        reason = (f"flat signal: the window's {samples.shape[0]} samples span {high - low:.3g} from {low + 0.0:.6g} "
                  "(a dead, disconnected or saturated sensor?)")
    if not reason and max(-low, high) > MAX_MAGNITUDE:
        reason = (f"implausible signal: the window's samples reach {max(-low, high):.3g}, beyond any sensor's range "
                  f"({MAX_MAGNITUDE:g})")
    if reason:
        raise Unanalysable(reason, time_domain_features(samples, shaft_frequency if given else float("nan"),
                                                        "speed" if given else "signal"))
    spectrum = amplitude_spectrum(samples, sample_rate)
    source = "speed"
    if not given:
        shaft_frequency, source = estimate_shaft_frequency(amplitude_spectrum(samples, sample_rate, "hann"),
                                                           settings), "signal"
    fr = float(shaft_frequency)
    z, orders = settings.pinion_teeth, settings.sideband_orders
    reason = unanalysable_reason(samples.shape[0], sample_rate, fr, settings)
    if reason:
        raise Unanalysable(reason, time_domain_features(samples, fr, source))
    fm = z * fr
    levels = sideband_levels_db(spectrum, fm, fr, orders)
    second = sideband_levels_db(spectrum, 2 * fm, fr, orders) if 2 * fm + orders * fr < sample_rate / 2 else {}
    mesh_line = spectrum.line(fm)
    noise = local_floor(spectrum, fm, fr, orders)
    floor = noise * 10 ** (settings.floor_margin_db / 20)
    ks = np.arange(1, orders + 1)
    over = np.minimum(spectrum.lines(fm - ks * fr), spectrum.lines(fm + ks * fr)) > floor
    extent = int(np.argmin(over)) if not over.all() else orders  # the sidebands over the floor on both sides
    f1 = settings.pole_pairs * fr
    inverter = tuple((spectrum.peak_frequency(settings.carrier_frequency + s * 3 * f1, 8),
                      spectrum.line(settings.carrier_frequency + s * 3 * f1, 8)) for s in (-1, 1)
                     if settings.carrier_frequency + 3 * f1 < sample_rate / 2)
    centred = samples - samples.mean()
    angle = angle_resampled(centred, sample_rate, fr, settings.tsa_points)
    tsa = angle.reshape(-1, settings.tsa_points).mean(axis=0)
    difference, residual = tsa_signals(tsa, z)
    velocity, displacement = integrate(samples, sample_rate, settings.highpass)
    ratio = float("nan")
    if baseline is not None:
        area = phase_area(displacement, velocity, baseline.displacement_std, baseline.velocity_std,
                          settings.phase_cell)
        ratio = area / baseline.phase_area
    features = replace(
        time_domain_features(samples, fr, source), mesh_frequency=fm, mesh_level=mesh_line,
        second_mesh_level=spectrum.line(2 * fm) if 2 * fm < sample_rate / 2 else float("nan"),
        sideband_levels_db=levels, second_sideband_levels_db=second, sideband_extent=extent,
        sidebands_exceed_mesh=max(sideband_lines(spectrum, fm, fr, orders).values()) > mesh_line,
        mesh_above_floor_db=20.0 * np.log10(mesh_line / noise),
        inverter_lines=inverter, fm4=fourth_moment_ratio(difference),
        na4=fourth_moment_ratio(residual, baseline.residual_variance if baseline else None),
        phase_area_ratio=ratio,
        entry_transient_deficit=entry_transient_deficit(tsa, z, settings.entry_window))
    signals = {"spectrum": spectrum, "tsa": tsa, "angle": angle, "velocity": velocity, "displacement": displacement}
    return features, signals


def unanalysable_reason(samples: int, sample_rate: float, shaft_frequency: float,
                        settings: AnalysisSettings) -> str:
    """Why a window of ``samples`` at this shaft frequency [Hz] has no spectral or synchronous features ("" when it
    has them): no shaft frequency at all, fewer than MIN_REVOLUTIONS revolutions, or the mesh line and its sidebands
    not below Nyquist."""
    seconds = samples / sample_rate
    revolutions = shaft_frequency * seconds
    if not np.isfinite(shaft_frequency):
        return ("no shaft frequency: no speed stream covers the window and its spectrum shows no mesh comb to "
                "estimate one from")
    if not revolutions >= MIN_REVOLUTIONS:
        return (f"shaft too slow: {shaft_frequency:.3g} Hz makes {revolutions:.3g} revolutions in the {seconds:g} s "
                f"window, the analysis needs {MIN_REVOLUTIONS}")
    top = (settings.pinion_teeth + settings.sideband_orders + 1) * shaft_frequency
    if top >= sample_rate / 2:
        return (f"sample rate too low: {sample_rate:g} Hz does not carry the mesh line at "
                f"{settings.pinion_teeth * shaft_frequency:.1f} Hz and its sidebands (up to {top:.1f} Hz)")
    return ""


def time_domain_features(samples: np.ndarray, shaft_frequency: float, source: str) -> WindowFeatures:
    """The features that need neither the spectrum nor the shaft angle (RMS, kurtosis, crest factor); the others
    are NaN."""
    centred = samples - samples.mean()
    peak = float(np.abs(centred).max())
    flat = peak == 0.0  # no moment and no crest to speak of
    # the moments of the signal over its peak: scale-free, and a window of any finite size overflows nothing
    unit = centred / peak if not flat else centred
    unit_rms = float(np.sqrt(np.mean(unit ** 2)))
    nan = float("nan")
    return WindowFeatures(
        shaft_frequency=shaft_frequency, shaft_frequency_source=source, mesh_frequency=nan, mesh_level=nan,
        second_mesh_level=nan, mesh_above_floor_db=nan, rms=peak * unit_rms,
        kurtosis=nan if flat else fourth_moment_ratio(unit),
        crest_factor=nan if flat else 1.0 / unit_rms, fm4=nan, na4=nan,
        entry_transient_deficit=nan)


def learn_baseline(windows: list[np.ndarray], sample_rate: float, shaft_frequencies: list[float | None],
                   settings: AnalysisSettings = AnalysisSettings()) -> Baseline:
    """Baseline from healthy windows: the phase portrait's scale and area, the residual's variance."""
    if not windows:
        raise ValueError("a baseline needs at least one healthy window")
    velocities, displacements, residual_vars = [], [], []
    for samples, fr in zip(windows, shaft_frequencies):
        features, signals = analyse_window(samples, sample_rate, fr, settings)
        velocities.append(signals["velocity"])
        displacements.append(signals["displacement"])
        residual_vars.append(float(np.var(tsa_signals(signals["tsa"], settings.pinion_teeth)[1])))
    d_std = float(np.std(np.concatenate(displacements)))
    v_std = float(np.std(np.concatenate(velocities)))
    area = float(np.mean([phase_area(d, v, d_std, v_std, settings.phase_cell)
                          for d, v in zip(displacements, velocities)]))
    return Baseline(d_std, v_std, area, float(np.mean(residual_vars)), len(windows))
