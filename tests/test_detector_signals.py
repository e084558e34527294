"""The detector's features on synthetic signals whose content is known: lines at known frequencies and levels, a
known synchronous waveform, known moments. No simulator: these numbers come from the signal's definition."""
import math

import numpy as np
import pytest

from fault_detector_node.analysis import (AnalysisSettings, analyse_window, estimate_shaft_frequency,
                                          fourth_moment_ratio, time_synchronous_average)
from fault_detector_node.spectrum import amplitude_spectrum

RATE = 20000.0
FR = 29.37  # [Hz] shaft, deliberately between spectrum bins
Z = 21
FM = Z * FR
T = np.arange(int(RATE)) / RATE  # one 1 s window
MESH = 10.0  # [m/s^2]
# sideband k (negative: below f_m) at this many dB under the mesh line, different for every k and side
SIDEBANDS_DB = {k: -(6.0 + 3.0 * abs(k) + (1.5 if k < 0 else 0.0)) for k in range(-6, 7) if k}
INVERTER = 0.8  # [m/s^2] each of f_c - 3 f_1 and f_c + 3 f_1


def tone(frequency, amplitude, phase=0.0):
    return amplitude * np.sin(2 * np.pi * frequency * T + phase)


def gearbox_like() -> np.ndarray:
    """Mesh line, its second harmonic, sidebands of known levels, the two inverter lines."""
    signal = tone(FM, MESH) + tone(2 * FM, 4.0, 0.3)
    for k, level in SIDEBANDS_DB.items():
        signal = signal + tone(FM + k * FR, MESH * 10 ** (level / 20), 0.7 * k)
    settings = AnalysisSettings()
    f1 = settings.pole_pairs * FR
    for sign in (-1, 1):
        signal = signal + tone(settings.carrier_frequency + sign * 3 * f1, INVERTER, 1.1)
    return signal


def test_a_sinusoid_between_bins_reads_its_amplitude_within_0_01_db():
    for frequency in (617.0, 617.25, 617.5):
        spectrum = amplitude_spectrum(tone(frequency, 3.0), RATE)
        assert 20 * math.log10(spectrum.line(frequency) / 3.0) == pytest.approx(0.0, abs=0.01), frequency
        assert spectrum.resolution == pytest.approx(1.0)


def test_sideband_levels_are_read_at_fm_plus_k_fr_for_every_order_and_side():
    features, _ = analyse_window(gearbox_like(), RATE, FR)
    assert features.mesh_frequency == pytest.approx(FM)
    assert features.mesh_level == pytest.approx(MESH, rel=2e-3)
    assert features.second_mesh_level == pytest.approx(4.0, rel=2e-3)
    assert set(features.sideband_levels_db) == set(SIDEBANDS_DB)
    for k, level in SIDEBANDS_DB.items():
        assert features.sideband_levels_db[k] == pytest.approx(level, abs=0.05), k
    assert features.max_sideband_db == pytest.approx(-9.0, abs=0.05)
    assert features.mean_sideband_db == pytest.approx(np.mean([SIDEBANDS_DB[k] for k in (-3, -2, -1, 1, 2, 3)]),
                                                      abs=0.05)
    assert not features.sidebands_exceed_mesh


def test_the_sideband_extent_counts_contiguous_orders_above_the_floor():
    signal = gearbox_like()
    full, _ = analyse_window(signal, RATE, FR)
    assert full.sideband_extent == 6
    missing = signal - tone(FM + 3 * FR, MESH * 10 ** (SIDEBANDS_DB[3] / 20), 2.1)  # remove f_m + 3 f_r
    gap, _ = analyse_window(missing, RATE, FR)
    assert gap.sideband_extent == 2


def test_the_inverter_lines_are_found_at_fc_pm_3_f1_with_their_levels():
    features, _ = analyse_window(gearbox_like(), RATE, FR)
    settings = AnalysisSettings()
    expected = [settings.carrier_frequency + s * 3 * settings.pole_pairs * FR for s in (-1, 1)]
    assert len(features.inverter_lines) == 2
    for (frequency, level), target in zip(features.inverter_lines, expected):
        assert abs(frequency - target) <= 1.0
        assert level == pytest.approx(INVERTER, rel=2e-3)


def test_rms_kurtosis_and_crest_factor_of_a_sinusoid():
    features, _ = analyse_window(tone(FM, 2.0), RATE, FR)
    assert features.rms == pytest.approx(2.0 / math.sqrt(2), rel=1e-3)
    assert features.kurtosis == pytest.approx(1.5, rel=1e-3)
    assert features.crest_factor == pytest.approx(math.sqrt(2), rel=1e-3)


def test_fourth_moment_of_gaussian_noise_is_3():
    noise = np.random.default_rng(5).normal(0.0, 2.0, 400000)
    assert fourth_moment_ratio(noise) == pytest.approx(3.0, abs=0.05)
    assert fourth_moment_ratio(noise, variance=2 * 4.0) == pytest.approx(3.0 / 4, abs=0.02)  # 2 x the variance


def test_the_time_synchronous_average_keeps_the_shaft_synchronous_waveform_and_averages_the_rest_away():
    points = 1008
    synchronous = lambda t: 3.0 * np.sin(2 * np.pi * FR * t) + 1.0 * np.cos(2 * np.pi * 5 * FR * t)  # noqa: E731
    signal = synchronous(T) + tone(1234.5, 2.0)
    tsa = time_synchronous_average(signal, RATE, FR, points)
    angle_times = np.arange(points) / (points * FR)
    assert tsa.shape == (points,)
    np.testing.assert_allclose(tsa, synchronous(angle_times), atol=0.12)  # the 2.0 tone averaged over 29 turns
    with pytest.raises(ValueError, match="two shaft revolutions"):
        time_synchronous_average(signal[:1000], RATE, FR, points)


def test_the_shaft_frequency_is_estimated_from_the_mesh_harmonics():
    signal = tone(FM, 5.0) + tone(2 * FM, 3.0) + tone(3 * FM, 1.0)
    spectrum = amplitude_spectrum(signal, RATE, "hann")
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(FR, rel=1e-3)
