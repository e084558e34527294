"""The detector's features on synthetic signals whose content is known: lines at known frequencies and levels, a
known synchronous waveform, known moments. No simulator: these numbers come from the signal's definition."""
import math

import numpy as np
import pytest

from fault_detector_node.analysis import (AnalysisSettings, analyse_window, estimate_shaft_frequency,
                                          fourth_moment_ratio, time_synchronous_average)
from fault_detector_node.spectrum import amplitude_spectrum
from fault_detector_node.tooth_trend import aligned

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


def test_a_slow_shaft_s_synchronous_average_is_the_same_wherever_its_window_starts():
    # 12.02 Hz at 20 kHz: 1664 samples a turn against the average's 1200 points, and mesh harmonics on both sides
    # of its Nyquist order 600 (small_50hz's): aliased, those above would fold onto those below with a phase that
    # depends on the window's start angle
    fr, points = 12.02, 1200
    t = np.arange(int(RATE)) / RATE
    orders = (400, 475, 550, 625, 650)

    def average_from(start_angle):
        angle = 2 * np.pi * fr * t + start_angle
        synchronous = sum(np.cos(k * angle + 0.3 * k) for k in orders)
        return time_synchronous_average(synchronous, RATE, fr, points)
    first = average_from(0.0)
    for start in (0.37, 1.9, 4.4):
        assert np.corrcoef(aligned(average_from(start), first), first)[0, 1] > 0.999


def test_the_shaft_frequency_is_estimated_from_the_mesh_harmonics():
    signal = tone(FM, 5.0) + tone(2 * FM, 3.0) + tone(3 * FM, 1.0)
    spectrum = amplitude_spectrum(signal, RATE, "hann")
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(FR, rel=1e-3)


def test_a_line_is_read_in_bins_of_any_resolution():
    half = slice(0, int(RATE) // 2)  # a 0.5 s window: 2 Hz bins
    spectrum = amplitude_spectrum(tone(617.0, 3.0)[half], RATE)
    assert spectrum.resolution == pytest.approx(2.0)
    assert spectrum.line(617.0) == pytest.approx(3.0, rel=2e-3)
    assert spectrum.peak_frequency(611.0, search_bins=3) == pytest.approx(616.0, abs=2.0)


def test_a_line_is_the_largest_amplitude_within_its_search_bins_and_no_further():
    """Hann: a bin-centred tone leaks into its neighbours only (half height), nothing two bins away."""
    signal = tone(617.0, 1.0) + tone(620.0, 10.0)
    spectrum = amplitude_spectrum(signal, RATE, "hann")
    assert spectrum.line(617.0, search_bins=1) == pytest.approx(1.0, rel=1e-6)  # 619 Hz (5.0) is out
    assert spectrum.line(617.0, search_bins=2) == pytest.approx(5.0, rel=1e-6)  # 619 Hz is in
    assert spectrum.peak_frequency(615.0, search_bins=2) == 617.0  # searches 613-617 Hz
    assert spectrum.peak_frequency(616.0, search_bins=2) == 617.0  # 614-618 Hz: 620's lobe reaches 619 only
    assert spectrum.peak_frequency(616.0, search_bins=3) == 619.0  # 613-619 Hz


def test_the_floor_is_the_median_amplitude_between_the_exclusion_and_the_half_width():
    from fault_detector_node.spectrum import AmplitudeSpectrum

    frequencies = np.arange(101.0)
    amplitudes = np.ones(101)
    amplitudes[[48, 49, 51, 52]] = [10.0, 1.0, 2.0, 20.0]
    spectrum = AmplitudeSpectrum(frequencies, amplitudes)
    assert spectrum.floor(50.0, half_width=2.0, exclude=0.5) == pytest.approx(6.0)  # median of 1, 2, 10, 20
    assert spectrum.floor(50.0, half_width=2.0, exclude=1.0) == pytest.approx(15.0)  # 48 and 52 Hz only
    assert spectrum.floor(50.0, half_width=3.0, exclude=1.0) == pytest.approx(5.5)  # 1, 10, 20, 1 (47-53 Hz)


def test_a_constant_offset_does_not_show_in_the_spectrum():
    spectrum = amplitude_spectrum(5.0 + tone(617.0, 1.0), RATE)
    assert spectrum.amplitudes[:3].max() < 1e-3
    assert spectrum.line(617.0) == pytest.approx(1.0, rel=2e-3)


# --- integration, baseline, phase portrait, TSA residuals --------------------------------------------------
from fault_detector_node.analysis import (Baseline, integrate, learn_baseline, phase_area,  # noqa: E402
                                          tsa_signals)


def test_acceleration_integrates_to_velocity_and_displacement_above_the_highpass():
    omega = 2 * np.pi * 600.0
    velocity, displacement = integrate(tone(600.0, 3.0), RATE, 100.0)
    np.testing.assert_allclose(velocity, -3.0 / omega * np.cos(omega * T), atol=1e-9)
    np.testing.assert_allclose(displacement, -3.0 / omega ** 2 * np.sin(omega * T), atol=1e-12)
    slow_v, slow_d = integrate(tone(50.0, 3.0), RATE, 100.0)  # below the highpass: nothing
    assert np.abs(slow_v).max() < 1e-12 and np.abs(slow_d).max() < 1e-12
    kept, _ = integrate(tone(150.0, 3.0), RATE, 100.0)
    assert np.abs(kept).max() == pytest.approx(3.0 / (2 * np.pi * 150.0), rel=1e-6)


def test_the_phase_area_counts_the_grid_cells_the_trajectory_passes_through():
    line = np.linspace(-1.0, 1.0, 2001)  # displacement from -1 to +1 std, velocity 0
    assert phase_area(line, np.zeros_like(line), 1.0, 1.0, 0.25) == pytest.approx(9 * 0.0625)
    assert phase_area(2 * line, np.zeros_like(line), 2.0, 1.0, 0.25) == pytest.approx(9 * 0.0625)  # in std units
    assert phase_area(line, line, 1.0, 1.0, 0.5) == pytest.approx(5 * 0.25)  # the diagonal: 5 cells of 0.5 x 0.5
    far = np.array([1000.0, -1000.0])  # beyond the grid: the border cells
    assert phase_area(far, far, 1.0, 1.0, 0.25) == pytest.approx(2 * 0.0625)
    assert phase_area(np.zeros(5), np.zeros(5), 1.0, 1.0, 0.25) == pytest.approx(0.0625)


def test_the_baseline_of_a_sinusoid_has_its_integrated_spreads_and_residual():
    order5 = 0.4  # [m/s^2] at 5 f_r: not a mesh or shaft order 1-2, so it stays in the residual
    window = tone(FM, 3.0) + tone(5 * FR, order5)
    baseline = learn_baseline([window, window], RATE, [FR, FR])
    mesh, shaft = 2 * np.pi * FM, 2 * np.pi * 5 * FR  # both above the 100 Hz highpass
    assert baseline.windows == 2
    assert baseline.velocity_std == pytest.approx(math.hypot(3.0 / mesh, order5 / shaft) / math.sqrt(2), rel=0.01)
    assert baseline.displacement_std == pytest.approx(
        math.hypot(3.0 / mesh ** 2, order5 / shaft ** 2) / math.sqrt(2), rel=0.01)
    assert baseline.residual_variance == pytest.approx(order5 ** 2 / 2, rel=0.02)
    assert baseline.phase_area > 0
    with pytest.raises(ValueError, match="at least one healthy window"):
        learn_baseline([], RATE, [])


def test_a_baseline_reads_back_from_its_fields_and_names_what_is_missing():
    fields = {"displacement_std": 1e-6, "velocity_std": 2e-3, "phase_area": 3.5, "residual_variance": 0.25,
              "windows": 3}
    baseline = Baseline.from_dict(fields)
    assert baseline == Baseline(1e-6, 2e-3, 3.5, 0.25, 3) and type(baseline.windows) is int
    assert Baseline.from_dict({**fields, "windows": "4"}).windows == 4
    with pytest.raises(ValueError, match="missing phase_area, windows$"):
        Baseline.from_dict({k: v for k, v in fields.items() if k not in ("phase_area", "windows")})
    with pytest.raises(ValueError, match="missing displacement_std"):
        Baseline.from_dict([])


def test_the_tsa_residual_and_difference_signals_remove_the_regular_meshing_orders():
    points = 1008
    angle = np.arange(points) / points * 2 * np.pi
    orders = {1: 1.0, 2: 0.5, 21: 3.0, 42: 1.5, 20: 0.7, 22: 0.6, 41: 0.3, 43: 0.2, 7: 0.25}
    tsa = 4.0 + sum(a * np.sin(k * angle + 0.1 * k) for k, a in orders.items())
    difference, residual = tsa_signals(tsa, Z)
    only = lambda kept: sum(orders[k] * np.sin(k * angle + 0.1 * k) for k in kept)  # noqa: E731
    np.testing.assert_allclose(difference, only([7]), atol=1e-9)
    np.testing.assert_allclose(residual, only([7, 20, 22, 41, 43]), atol=1e-9)


# --- analyse_window: its inputs, the shaft frequency it uses, baseline-relative features --------------------
def test_a_window_that_is_not_a_1_d_finite_array_of_16_samples_is_refused():
    for shape in ((100, 2), (15,)):
        with pytest.raises(ValueError, match="^a window is a 1-D array of at least 16 samples$"):
            analyse_window(np.zeros(shape), RATE, FR)
    for value in (np.inf, np.nan):
        bad = gearbox_like()
        bad[10] = value
        with pytest.raises(ValueError, match="^the window holds non-finite samples$"):
            analyse_window(bad, RATE, FR)


def test_without_a_usable_speed_the_shaft_frequency_comes_from_the_signal():
    signal = gearbox_like()
    for given in (None, float("nan"), 0.0, -5.0):
        features, _ = analyse_window(signal, RATE, given)
        assert features.shaft_frequency_source == "signal"
        assert features.shaft_frequency == pytest.approx(FR, rel=2e-3)
    given, _ = analyse_window(signal, RATE, 30.0)
    assert given.shaft_frequency_source == "speed" and given.shaft_frequency == 30.0


def test_sidebands_above_the_mesh_line_are_noticed():
    strong = gearbox_like() + tone(FM + 2 * FR, 15.0, 0.4)
    features, _ = analyse_window(strong, RATE, FR)
    assert features.sidebands_exceed_mesh and features.max_sideband_db > 0


def test_a_low_sample_rate_has_no_second_mesh_line_and_no_inverter_lines():
    rate = 2000.0  # Nyquist 1000 Hz: 2 f_m = 1234 Hz and the inverter lines lie above it
    t = np.arange(int(rate)) / rate
    signal = np.sin(2 * np.pi * FM * t) + 0.1 * np.sin(2 * np.pi * (FM + FR) * t)
    features, _ = analyse_window(signal, rate, FR)
    assert math.isnan(features.second_mesh_level)
    assert features.second_sideband_levels_db == {} and features.inverter_lines == ()
    assert features.mesh_level == pytest.approx(1.0, rel=2e-3)


def test_fm4_and_na4_read_the_difference_and_residual_signals():
    window = tone(FM, 10.0) + tone(FM + FR, 1.0) + tone(7 * FR, 0.5)
    features, signals = analyse_window(window, RATE, FR)
    assert features.fm4 == pytest.approx(1.5, rel=0.02)  # the difference signal is the order-7 sine
    assert features.na4 > 1.0  # the residual keeps the sideband too
    baseline = Baseline(1e-6, 1e-3, 1.0, residual_variance=0.5, windows=1)
    relative, _ = analyse_window(window, RATE, FR, baseline=baseline)
    _, residual = tsa_signals(signals["tsa"], Z)
    centred = residual - residual.mean()
    assert relative.na4 == pytest.approx(np.mean(centred ** 4) / 0.5 ** 2, rel=1e-9)
    assert math.isnan(features.phase_area_ratio)


def test_the_phase_area_ratio_is_one_against_its_own_baseline_and_grows_with_the_amplitude():
    window = gearbox_like()
    baseline = learn_baseline([window], RATE, [FR])
    same, _ = analyse_window(window, RATE, FR, baseline=baseline)
    assert same.phase_area_ratio == pytest.approx(1.0, rel=1e-9)
    double, _ = analyse_window(2 * window, RATE, FR, baseline=baseline)
    assert double.phase_area_ratio > 2.0


def test_the_mesh_line_stands_above_the_floor_between_the_sidebands_by_its_level_ratio():
    noise = np.random.default_rng(8).normal(0.0, 0.1, T.shape)  # white: a floor proportional to its level
    quiet, _ = analyse_window(tone(FM, 10.0) + noise, RATE, FR)
    loud, _ = analyse_window(tone(FM, 10.0) + 10 * noise, RATE, FR)
    assert quiet.mesh_above_floor_db - loud.mesh_above_floor_db == pytest.approx(20.0, abs=0.5)
    assert 50.0 < quiet.mesh_above_floor_db < 90.0


def test_the_shaft_frequency_estimate_takes_the_strongest_mesh_harmonic_and_stays_in_range():
    second = tone(FM, 1.0) + tone(2 * FM, 5.0) + tone(3 * FM, 0.5)
    spectrum = amplitude_spectrum(second, RATE, "hann")
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(FR, rel=1e-3)
    slow = 12.3
    low = sum(tone(h * Z * slow, 1.0) for h in (1, 2, 3))
    assert estimate_shaft_frequency(amplitude_spectrum(low, RATE, "hann"), AnalysisSettings()) == \
        pytest.approx(slow, rel=1e-3)


def test_tsa_points_must_be_a_multiple_of_the_tooth_count():
    with pytest.raises(ValueError, match=r"tsa_points \(1000\) must be a multiple of pinion_teeth \(21\)"):
        AnalysisSettings(tsa_points=1000)
    AnalysisSettings(tsa_points=1050)


def test_integration_keeps_a_line_at_the_highpass_and_works_for_odd_lengths():
    at_edge, _ = integrate(tone(100.0, 1.0), RATE, 100.0)  # bin 100 exactly: kept
    assert np.abs(at_edge).max() == pytest.approx(1.0 / (2 * np.pi * 100.0), rel=1e-6)
    odd = tone(600.0, 1.0)[:-1]
    velocity, displacement = integrate(odd, RATE, 100.0)
    assert velocity.shape == displacement.shape == odd.shape


def test_the_tsa_needs_two_revolutions_and_no_more():
    two = int(np.ceil(2 * RATE / FR))  # just over two revolutions
    assert time_synchronous_average(tone(FM, 1.0)[:two], RATE, FR, 1008).shape == (1008,)
    with pytest.raises(ValueError, match="^the window holds fewer than two shaft revolutions: make it longer$"):
        time_synchronous_average(tone(FM, 1.0)[:two - 700], RATE, FR, 1008)


def test_mesh_harmonics_up_to_half_the_tsa_length_are_removed():
    points = 1008
    angle = np.arange(points) / points * 2 * np.pi
    tsa = np.sin(420 * angle) + np.sin(421 * angle) + 0.5 * np.sin(7 * angle)  # 420 = 20 x 21, 421 its sideband
    difference, residual = tsa_signals(tsa, Z)
    np.testing.assert_allclose(difference, 0.5 * np.sin(7 * angle), atol=1e-9)
    np.testing.assert_allclose(residual, np.sin(421 * angle) + 0.5 * np.sin(7 * angle), atol=1e-9)


def test_the_shaft_frequency_estimate_follows_the_strongest_of_the_three_harmonics():
    third = tone(FM, 0.5) + tone(2 * FM, 0.7) + tone(3 * FM, 4.0)
    estimate = estimate_shaft_frequency(amplitude_spectrum(third, RATE, "hann"), AnalysisSettings())
    assert estimate == pytest.approx(FR, rel=5e-4)


def test_a_baseline_names_its_fields_when_one_is_missing():
    with pytest.raises(ValueError, match="^a baseline needs displacement_std, velocity_std, phase_area, "
                                         "residual_variance, windows; missing windows$"):
        Baseline.from_dict({"displacement_std": 1.0, "velocity_std": 1.0, "phase_area": 1.0,
                            "residual_variance": 1.0})


def test_the_second_mesh_sidebands_are_read_around_2_fm():
    levels = {k: -(10.0 + 2 * abs(k) + (1.0 if k < 0 else 0.0)) for k in range(-6, 7) if k}
    signal = gearbox_like() + sum(tone(2 * FM + k * FR, 4.0 * 10 ** (db / 20), 0.2 * k) for k, db in levels.items())
    features, _ = analyse_window(signal, RATE, FR)
    assert set(features.second_sideband_levels_db) == set(levels)
    for k, db in levels.items():
        assert features.second_sideband_levels_db[k] == pytest.approx(db, abs=0.05), k


def test_second_mesh_sidebands_are_read_only_when_all_of_them_lie_below_nyquist():
    inside = 2 * (2 * FM + 6 * FR) + 20.0  # a sample rate whose Nyquist clears f = 2 f_m + 6 f_r by 10 Hz
    outside = 2 * (2 * FM + 6 * FR) - 20.0
    for rate, expected in ((inside, 12), (outside, 0)):
        t = np.arange(int(rate)) / rate
        signal = np.sin(2 * np.pi * FM * t) + 0.5 * np.sin(2 * np.pi * 2 * FM * t)
        features, _ = analyse_window(signal, rate, FR)
        assert len(features.second_sideband_levels_db) == expected, rate


def sidebands(orders, level=3.0, sides=(-1, 1)):
    return sum(tone(FM + s * k * FR, level, 0.3 * k + s) for k in orders for s in sides)


def test_the_extent_needs_both_sides_and_every_order_from_1():
    """Over ten noise draws (a floor above the mesh line's own window leakage at f_m +- f_r). Noise alone can
    stand 6 dB over the floor's median at a line position (at f_m - f_r in 4 of these 10 draws, at f_m - 2 f_r
    too in some), which the assertions allow for."""
    def extents(lines):
        return [analyse_window(tone(FM, 10.0) + np.random.default_rng(seed).normal(0.0, 0.3, T.shape) + lines,
                               RATE, FR)[0].sideband_extent for seed in range(10)]

    assert extents(sidebands(range(1, 7))).count(6) >= 9
    assert extents(sidebands(range(1, 8))).count(6) >= 9  # counts to 6 at most
    upper_only = extents(sidebands(range(1, 5), sides=(1,)))
    assert max(upper_only) < 4 and 0 in upper_only  # never the 4 upper orders; 0 where no noise bin stands out
    assert 0 in extents(sidebands(range(2, 7)))  # orders 2-6 do not count without order 1
    assert 3 in extents(sidebands(range(1, 4)))


def test_a_sideband_counts_from_6_db_over_the_local_floor():
    from fault_detector_node.analysis import local_floor

    noise = np.random.default_rng(21).normal(0.0, 0.05, T.shape)
    base = tone(FM, 10.0) + noise
    floor = local_floor(amplitude_spectrum(base, RATE), FM, FR, 6)
    # orders 1-2 clearly above, order 3 8 dB above the floor: counted with the 6 dB margin, not with 9.5 dB
    signal = base + sidebands((1, 2), floor * 10) + sidebands((3,), floor * 10 ** (8 / 20))
    assert analyse_window(signal, RATE, FR)[0].sideband_extent == 3
    weak = base + sidebands((1, 2), floor * 10) + sidebands((3,), floor * 10 ** (-3 / 20))
    assert analyse_window(weak, RATE, FR)[0].sideband_extent == 2


def test_inverter_lines_are_searched_8_bins_around_the_nominal_frequency():
    settings = AnalysisSettings()
    f1 = settings.pole_pairs * FR
    nominal = [settings.carrier_frequency - 3 * f1, settings.carrier_frequency + 3 * f1]
    signal = tone(FM, 10.0) + tone(nominal[0] + 5.0, 0.8) + tone(nominal[1] - 6.0, 0.5)
    features, _ = analyse_window(signal, RATE, FR)
    (f_low, a_low), (f_high, a_high) = features.inverter_lines
    assert abs(f_low - (nominal[0] + 5.0)) <= 1.0 and a_low == pytest.approx(0.8, rel=2e-3)
    assert abs(f_high - (nominal[1] - 6.0)) <= 1.0 and a_high == pytest.approx(0.5, rel=2e-3)


def test_inverter_lines_are_read_only_when_the_upper_one_lies_below_nyquist():
    settings = AnalysisSettings()
    upper = settings.carrier_frequency + 3 * settings.pole_pairs * FR
    for rate, expected in ((2 * upper + 10.0, 2), (2 * upper - 10.0, 0)):
        t = np.arange(int(rate)) / rate
        features, _ = analyse_window(np.sin(2 * np.pi * FM * t), rate, FR)
        assert len(features.inverter_lines) == expected, rate


def test_by_default_a_line_is_read_and_located_within_one_bin():
    spectrum = amplitude_spectrum(tone(617.0, 1.0) + tone(619.0, 10.0), RATE, "hann")
    assert spectrum.line(616.0) == pytest.approx(1.0, rel=1e-6)  # 615-617 Hz: the 619 Hz lobe reaches 618
    assert spectrum.peak_frequency(616.0) == 617.0


def test_an_offset_changes_no_time_domain_feature():
    from fault_detector_node.analysis import entry_transient_deficit

    window = gearbox_like()
    plain, signals = analyse_window(window, RATE, FR)
    shifted, _ = analyse_window(window + 7.0, RATE, FR)
    for name in ("rms", "kurtosis", "crest_factor", "fm4", "na4", "entry_transient_deficit"):
        assert getattr(shifted, name) == pytest.approx(getattr(plain, name), rel=1e-6), name
    assert fourth_moment_ratio(tone(FM, 1.0) + 5.0) == pytest.approx(1.5, rel=1e-3)
    assert set(signals) == {"spectrum", "tsa", "angle", "velocity", "displacement"}
    assert plain.entry_transient_deficit == entry_transient_deficit(signals["tsa"], Z, AnalysisSettings().entry_window)


def test_an_odd_tsa_length_keeps_its_length():
    difference, residual = tsa_signals(np.sin(7 * np.arange(1029) / 1029 * 2 * np.pi), Z)
    assert difference.shape == residual.shape == (1029,)


def test_the_second_mesh_line_is_read_whenever_it_lies_below_nyquist():
    rate = 2 * (2 * FM) + 40.0
    t = np.arange(int(rate)) / rate
    features, _ = analyse_window(np.sin(2 * np.pi * FM * t) + 0.5 * np.sin(2 * np.pi * 2 * FM * t), rate, FR)
    assert features.second_mesh_level == pytest.approx(0.5, rel=2e-3)


def test_a_baseline_needs_a_window():
    with pytest.raises(ValueError, match="^a baseline needs at least one healthy window$"):
        learn_baseline([], RATE, [])


def test_the_phase_grid_spans_80_standard_deviations_and_clips_beyond():
    xs = np.array([-1000.0, -79.99, -79.7, 79.7, 79.99, 1000.0])  # cells 0, 0, 1, 638, 639, 639 of 640
    assert phase_area(xs, np.zeros_like(xs), 1.0, 1.0, 0.25) == pytest.approx(4 * 0.0625)
    assert phase_area(np.zeros_like(xs), xs, 1.0, 1.0, 0.25) == pytest.approx(4 * 0.0625)
    line = np.linspace(-1.0, 1.0, 2001)
    assert phase_area(np.zeros_like(line), line, 1.0, 1.0, 0.25) == pytest.approx(9 * 0.0625)  # velocity alone


@pytest.mark.parametrize("delay, rise_start", [(0, 12.0), (3, 12.0), (9, 12.0), (11, 12.0), (5, 40.0)])
def test_the_entry_deficit_window_sits_1_1_to_0_45_pitches_before_the_impact_s_start(delay, rise_start):
    """A slowly decaying tooth transient, missing over the first 16 samples of the pitch before the impact: the
    deficit is the missing share of the pattern's energy in the window, so it moves with the window's place."""
    from fault_detector_node.analysis import entry_transient_deficit

    teeth, per_tooth = 21, 48
    t = np.arange(per_tooth)
    transient = np.sin(2 * np.pi * 3 * t / per_tooth) * np.exp(-t / 40.0)
    pattern = np.tile(transient, teeth)
    tsa = pattern.copy()
    missing = np.arange(9 * per_tooth, 9 * per_tooth + 16)
    tsa[missing] = 0.0
    start = 10 * per_tooth + delay  # the impact: its largest swing a few samples after its start
    # it starts at 12 and peaks 3 samples later, or starts at its peak (40)
    rise = np.concatenate([np.linspace(rise_start, 40.0, 4), 40.0 * np.exp(-np.arange(8) / 3.0)])
    if rise_start == 40.0:
        rise = 40.0 * np.exp(-np.arange(12) / 3.0)
    tsa[start:start + 12] += rise * np.sign(np.sin(np.arange(1, 13)))
    window = start + np.arange(int(round(-1.1 * per_tooth)), int(round(-0.45 * per_tooth)))
    lost = np.intersect1d(window, missing)
    expected = float(pattern[lost] @ pattern[lost] / (pattern[window] @ pattern[window]))
    assert 0.1 < expected < 0.9
    assert entry_transient_deficit(tsa, teeth, AnalysisSettings().entry_window) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("levels", [(5.0, 1.0, 0.3), (0.5, 4.0, 1.0), (0.4, 0.7, 3.0)])
def test_the_shaft_frequency_estimate_is_the_amplitude_squared_centroid_around_the_strongest_harmonic(levels):
    """After the coarse search, the estimate is the centroid (weights amplitude^2, +-3 bins) of the strongest of
    the first three mesh harmonics, divided by its order times the tooth count."""
    best = 1 + int(np.argmax(levels))
    fr = (round(best * Z * FR) + 0.1) / (best * Z)  # the strongest harmonic 0.1 bin off a bin: no rounding doubt
    signal = sum(tone(h * Z * fr, a, 0.4 * h) for h, a in zip((1, 2, 3), levels))
    spectrum = amplitude_spectrum(signal, RATE, "hann")
    centre = int(round(best * Z * fr / spectrum.resolution))
    near = slice(centre - 3, centre + 4)
    weights = spectrum.amplitudes[near] ** 2
    expected = float(np.dot(spectrum.frequencies[near], weights) / weights.sum() / (best * Z))
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(expected, rel=1e-12)


def test_without_a_tooth_pattern_there_is_no_entry_deficit():
    from fault_detector_node.analysis import entry_transient_deficit

    flat = np.zeros(21 * 48)
    flat[480:484] = [40.0, 20.0, 10.0, 5.0]  # an impact, and nothing regular at all
    assert entry_transient_deficit(flat, 21, AnalysisSettings().entry_window) == 0.0


def test_sixteen_samples_pass_the_shape_check_and_fail_only_for_want_of_revolutions():
    from fault_detector_node.analysis import Unanalysable

    with pytest.raises(Unanalysable, match=r"^shaft too slow: 29.4 Hz makes 0.0235 revolutions in the 0.0008 s "
                                           r"window, the analysis needs 2$") as refusal:
        analyse_window(np.sin(np.arange(16.0)), RATE, FR)
    assert refusal.value.features.rms == pytest.approx(np.std(np.sin(np.arange(16.0))), rel=1e-12)
    assert math.isnan(refusal.value.features.fm4)


def test_a_window_without_two_revolutions_or_with_the_mesh_sidebands_past_nyquist_is_unanalysable():
    from fault_detector_node.analysis import Unanalysable, unanalysable_reason

    settings = AnalysisSettings()
    assert unanalysable_reason(20000, RATE, 2.0, settings) == ""  # exactly two revolutions in 1 s
    assert unanalysable_reason(20000, RATE, 1.99, settings).startswith("shaft too slow: 1.99 Hz makes 1.99 ")
    assert unanalysable_reason(20000, RATE, -3.0, settings).startswith("shaft too slow")  # turning backwards
    # no speed stream and no estimate from the signal (one that overflows its comb's weights)
    assert unanalysable_reason(20000, RATE, float("nan"), settings).startswith(
        "no shaft frequency: no speed stream covers the window and its spectrum shows no mesh comb")
    top = RATE / 2 / (21 + 6 + 1)  # the last sideband f_m + 7 f_r at Nyquist
    assert unanalysable_reason(20000, RATE, 0.999 * top, settings) == ""
    assert unanalysable_reason(20000, RATE, top, settings).startswith("sample rate too low: 20000 Hz does not carry")
    flat = np.zeros(20000)
    import warnings

    with pytest.raises(Unanalysable) as refusal, warnings.catch_warnings():
        warnings.simplefilter("error")  # a flat window has no moments: NaN, and no numpy warning about it
        analyse_window(flat, RATE, 0.5)
    assert refusal.value.features.rms == 0.0 and math.isnan(refusal.value.features.kurtosis)


def test_a_slow_given_shaft_frequency_is_used_as_given():
    rate, slow = 2000.0, 0.8  # [Hz]; a 3 s window holds 2.4 revolutions
    t = np.arange(int(3 * rate)) / rate
    features, _ = analyse_window(np.sin(2 * np.pi * 21 * slow * t), rate, slow)
    assert features.shaft_frequency_source == "speed" and features.shaft_frequency == slow


def test_the_signal_s_own_estimate_is_the_hann_spectrum_one():
    signal = gearbox_like()
    features, _ = analyse_window(signal, RATE, None)
    hann = estimate_shaft_frequency(amplitude_spectrum(signal, RATE, "hann"), AnalysisSettings())
    assert features.shaft_frequency == hann


def test_a_baseline_uses_the_shaft_frequency_and_the_settings_it_is_given():
    settings = AnalysisSettings(tsa_points=1050)
    window = gearbox_like() + tone(5 * FR, 0.4)
    given = 1.003 * FR  # a little off: the baseline must take it, not estimate its own
    baseline = learn_baseline([window], RATE, [given], settings)
    _, signals = analyse_window(window, RATE, given, settings)
    _, residual = tsa_signals(signals["tsa"], Z)
    assert signals["tsa"].shape == (1050,)
    assert baseline.residual_variance == pytest.approx(float(np.var(residual)), rel=1e-12)


def test_the_local_floor_is_the_median_between_the_sideband_lines_out_to_7_orders():
    """mesh_above_floor_db with the floor worked out here: the median amplitude within +-(6 + 1) f_r of f_m,
    leaving out every bin within 5 bins of a line f_m + k f_r."""
    noise = np.random.default_rng(12).normal(0.0, 0.2, T.shape)
    signal = tone(FM, 10.0) + sidebands(range(1, 4), 1.0) + noise
    features, signals = analyse_window(signal, RATE, FR)
    spectrum = signals["spectrum"]
    f = spectrum.frequencies
    in_band = np.abs(f - FM) <= 7 * FR
    off_lines = np.abs((f - FM) / FR - np.round((f - FM) / FR)) * FR > 5 * spectrum.resolution
    floor = float(np.median(spectrum.amplitudes[in_band & off_lines]))
    assert features.mesh_above_floor_db == pytest.approx(20 * np.log10(spectrum.line(FM) / floor), rel=1e-12)


@pytest.mark.parametrize("rate, seconds, fr", [(3000.0, 1.0, 20.2), (RATE, 0.5, FR)])
def test_the_shaft_frequency_estimate_at_a_low_sample_rate_and_in_a_short_window(rate, seconds, fr):
    """The coarse search reaches up to Nyquist / 3 z (23.8 Hz at 3 kHz); the centroid works in bins of any width."""
    t = np.arange(int(rate * seconds)) / rate
    fr = (round(Z * fr * seconds) + 0.1) / (Z * seconds)  # the mesh line 0.1 bin off a bin
    signal = 3.0 * np.sin(2 * np.pi * Z * fr * t) + np.sin(2 * np.pi * 2 * Z * fr * t + 0.3)
    spectrum = amplitude_spectrum(signal, rate, "hann")
    centre = int(round(Z * fr / spectrum.resolution))
    near = slice(centre - 3, centre + 4)
    weights = spectrum.amplitudes[near] ** 2
    expected = float(np.dot(spectrum.frequencies[near], weights) / weights.sum() / Z)
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(expected, rel=1e-12)


def clean_floor(seed: int, level: float, clear_bins: int) -> np.ndarray:
    """A floor of random-phase components at `level` in every bin of f_m +- 8 f_r more than `clear_bins` bins
    from a line f_m + k f_r: the lines' own bins stay free of it, so a line reads exactly its amplitude."""
    n = T.shape[0]
    f = np.fft.rfftfreq(n, 1 / RATE)
    distance = np.abs((f - FM) / FR - np.round((f - FM) / FR)) * FR
    bins = np.flatnonzero((np.abs(f - FM) <= 8 * FR) & (distance > clear_bins * (f[1] - f[0])))
    phases = np.random.default_rng(seed).uniform(0, 2 * np.pi, bins.shape[0])
    return sum(level * np.cos(2 * np.pi * f[b] * T + ph) for b, ph in zip(bins, phases))


@pytest.mark.parametrize("margin_db, counted", [(6.12, True), (5.88, False)])
def test_the_floor_margin_is_6_db_to_a_tenth_of_a_db(margin_db, counted):
    from fault_detector_node.analysis import local_floor

    base = tone(FM, 10.0) + clean_floor(3, 0.01, 7)
    lines = sidebands((1, 2), 1.0)
    floor = local_floor(amplitude_spectrum(base + lines + sidebands((3,), 0.02), RATE), FM, FR, 6)
    signal = base + lines + sidebands((3,), floor * 10 ** (margin_db / 20))
    spectrum = amplitude_spectrum(signal, RATE)
    assert local_floor(spectrum, FM, FR, 6) == pytest.approx(floor, rel=1e-4)  # the lines leave the floor alone
    assert analyse_window(signal, RATE, FR)[0].sideband_extent == (3 if counted else 2)


def test_the_local_floor_leaves_out_5_bins_either_side_of_a_line_in_bins_of_any_width():
    """Half a second: 2 Hz bins, so the exclusion is 10 Hz. The floor is 1 beyond 10 Hz from every line and 0.1
    nearer (a lobe that wide would pull the median down to 0.1 if it were counted)."""
    from fault_detector_node.analysis import local_floor
    from fault_detector_node.spectrum import AmplitudeSpectrum

    f = np.arange(0.0, 10000.0, 2.0)
    distance = np.abs((f - FM) / FR - np.round((f - FM) / FR)) * FR
    amplitudes = np.where(distance > 10.0, 1.0, 0.1)
    amplitudes[distance <= 2.0] = 50.0  # the lines themselves
    assert local_floor(AmplitudeSpectrum(f, amplitudes), FM, FR, 6) == 1.0


def test_a_line_9_bins_from_the_nominal_inverter_frequency_is_outside_the_8_bin_search():
    settings = AnalysisSettings()
    f1 = settings.pole_pairs * FR
    lower, upper = settings.carrier_frequency - 3 * f1, settings.carrier_frequency + 3 * f1
    off_lower, off_upper = round(lower) - 9.0, round(upper) + 9.0  # on bins, 9 bins out
    signal = tone(FM, 10.0) + tone(off_lower, 0.8) + tone(off_upper, 0.5)
    features, signals = analyse_window(signal, RATE, FR)
    amplitudes = signals["spectrum"].amplitudes
    (f_low, a_low), (f_high, a_high) = features.inverter_lines
    assert (f_low, f_high) == (round(lower) - 8.0, round(upper) + 8.0)  # the search's edges
    assert (a_low, a_high) == (amplitudes[round(lower) - 8], amplitudes[round(upper) + 8])
    assert a_low < 0.8 and a_high < 0.5


def line_spectrum(lines: dict[int, float], top_bin: int, resolution: float = 1.0):
    """A spectrum that is zero except in the given bins."""
    from fault_detector_node.spectrum import AmplitudeSpectrum

    amplitudes = np.zeros(top_bin + 1)
    for b, a in lines.items():
        amplitudes[b] = a
    return AmplitudeSpectrum(np.arange(top_bin + 1) * resolution, amplitudes)


def test_the_coarse_search_rewards_all_three_harmonics_over_one_strong_line_and_takes_exact_zeros():
    """20 Hz: mesh harmonics of 1 mV/s^2 at 420, 840, 1260 Hz; 30 Hz: one line of 5 mV/s^2 at 630 Hz and nothing at
    its harmonics. The sum of logs prefers the complete set; every other bin is exactly zero."""
    spectrum = line_spectrum({420: 1e-3, 840: 1e-3, 1260: 1e-3, 630: 5e-3}, 2000)
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(20.0, rel=1e-12)


def test_no_shaft_frequency_whose_third_mesh_harmonic_lies_beyond_nyquist_is_a_candidate():
    """Nyquist at 1500 Hz: 30 Hz would put its third harmonic at 1890 Hz, which the spectrum cannot show. Its first
    two harmonics (630, 1260 Hz) are strong, and so is the Nyquist bin, but 30 Hz is not a candidate: the complete
    weaker set of 20 Hz (420, 840, 1260 Hz) is found."""
    spectrum = line_spectrum({420: 1.0, 840: 1.0, 630: 3.0, 1260: 3.0, 1500: 3.0}, 1500)
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(20.0, rel=1e-12)


def test_the_strongest_harmonic_is_judged_within_2_bins_of_its_place():
    """Harmonic 2 is the strongest line at its own bin; a line 2 bins above harmonic 1 makes harmonic 1 the
    strongest within +-2 bins, one 3 bins above harmonic 3 is further than that. The centroid (+-3 bins) is then
    taken around harmonic 1 and includes that neighbour."""
    spectrum = line_spectrum({420: 1.0, 422: 2.5, 840: 2.0, 1260: 1.0, 1263: 4.0}, 2000)
    expected = (420 * 1.0 + 422 * 2.5 ** 2) / (1.0 + 2.5 ** 2) / Z
    assert estimate_shaft_frequency(spectrum, AnalysisSettings()) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("scale", [1.0, 0.01, 100.0])
def test_the_entry_deficit_finds_the_impact_s_start_a_quarter_pitch_back_and_averages_only_the_clear_pitches(scale):
    """A tooth pattern a quarter of the impact's size; the impact ramps up from 30 % of its peak over 11 samples
    (48 per pitch: within the quarter pitch searched back); rebounds in the five pitches after it; pitch-to-pitch
    scatter in the clear pitches (three or more before the impact's, six or more after) that averages out over
    exactly those. Then the healthy pattern is exact and the deficit is the missing share of the window's
    energy, at any scale of the signal."""
    from fault_detector_node.analysis import entry_transient_deficit

    teeth, per_tooth = 21, 48
    t = np.arange(per_tooth)
    transient = 10.0 * np.sin(2 * np.pi * 3 * t / per_tooth) * np.exp(-t / 40.0)
    pattern = np.tile(transient, teeth)
    pitches = pattern.reshape(teeth, per_tooth).copy()
    clear = [p for p in range(teeth) if p not in range(8, 16)]
    scatter = np.random.default_rng(4).normal(0.0, 0.5, (len(clear), per_tooth))
    pitches[clear] += scatter - scatter.mean(axis=0)
    for p in range(11, 16):  # rebounds, decaying pitch by pitch
        pitches[p] += 12.0 * np.exp(-(p - 11)) * np.sin(2 * np.pi * 5 * t / per_tooth)
    tsa = pitches.reshape(-1)
    missing = np.arange(9 * per_tooth, 9 * per_tooth + 16)
    tsa[missing] = 0.0
    start = 10 * per_tooth + 3
    tsa[start:start + 21] += np.concatenate([np.linspace(12.0, 40.0, 12), 40.0 * np.exp(-np.arange(1, 10) / 3.0)])
    window = start + np.arange(int(round(-1.1 * per_tooth)), int(round(-0.45 * per_tooth)))
    lost = np.intersect1d(window, missing)
    expected = float(pattern[lost] @ pattern[lost] / (pattern[window] @ pattern[window]))
    assert 0.1 < expected < 0.9
    deficit = entry_transient_deficit(scale * tsa, teeth, AnalysisSettings().entry_window)
    assert deficit == pytest.approx(expected, rel=1e-9)


def test_time_domain_features_of_known_signals_and_nan_for_the_rest():
    from fault_detector_node.analysis import time_domain_features

    alternating = np.tile([1.0, -1.0], 500) + 3.0  # RMS exactly 1 about its mean, kurtosis 1, crest 1
    features = time_domain_features(alternating, 12.5, "speed")
    assert (features.shaft_frequency, features.shaft_frequency_source) == (12.5, "speed")
    assert features.rms == 1.0 and features.kurtosis == pytest.approx(1.0) and features.crest_factor == 1.0
    sine = time_domain_features(tone(FM, 2.0), FR, "signal")
    # 616.77 cycles in the window: within 1e-4 of the whole-cycle values
    assert sine.rms == pytest.approx(2.0 / math.sqrt(2), rel=1e-4) and sine.kurtosis == pytest.approx(1.5, rel=1e-4)
    for name in ("mesh_frequency", "mesh_level", "second_mesh_level", "mesh_above_floor_db", "fm4", "na4",
                 "entry_transient_deficit"):
        assert math.isnan(getattr(sine, name)), name
    assert sine.sideband_levels_db == {} and sine.sideband_extent == 0


def test_an_unanalysable_window_keeps_its_shaft_frequency_and_source_and_says_the_mesh_frequency():
    from fault_detector_node.analysis import Unanalysable, unanalysable_reason

    with pytest.raises(Unanalysable) as refusal:
        analyse_window(tone(FM, 1.0)[:4000], RATE, 3.0)  # 0.2 s at 3 Hz: 0.6 revolutions
    assert (refusal.value.features.shaft_frequency, refusal.value.features.shaft_frequency_source) == (3.0, "speed")
    top = RATE / 2 / 28
    assert unanalysable_reason(20000, RATE, top, AnalysisSettings()) == (
        f"sample rate too low: 20000 Hz does not carry the mesh line at {21 * top:.1f} Hz and its sidebands (up to "
        f"{28 * top:.1f} Hz)")


def test_a_band_without_room_between_its_lines_has_no_floor_and_no_warning():
    import warnings

    from fault_detector_node.analysis import local_floor

    spectrum = amplitude_spectrum(tone(FM, 1.0), RATE)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert math.isnan(local_floor(spectrum, 21 * 4.0, 4.0, 6))  # lines 4 Hz apart: every bin near one


# --- the speed fit on a spectrum of known content ----------------------------------------------------------

from fault_detector_node.analysis import speed_fit  # noqa: E402
from fault_detector_node.spectrum import AmplitudeSpectrum  # noqa: E402

COMB_FR, COMB_Z, COMB_ORDERS = 20.0, 21, 6  # mesh 420 Hz


def comb_spectrum(lines: dict[float, float], top: float = 9790.0) -> AmplitudeSpectrum:
    """1 Hz bins up to ``top``, every amplitude 1e-3 (the median) but the ``lines`` {frequency: dB over it}.
    Up to 9790 Hz the 23rd harmonic (9660 Hz) has no room for its sidebands (+7 f_r = 9800 Hz): it is left out."""
    frequencies = np.arange(0.0, top + 0.5, 1.0)
    amplitudes = np.full(frequencies.shape, 1e-3)
    for f, db in lines.items():
        amplitudes[int(round(f))] = 1e-3 * 10 ** (db / 20)
    return AmplitudeSpectrum(frequencies, amplitudes)


def test_the_speed_fit_reads_the_best_harmonic_the_halfway_lines_and_the_odd_ones():
    """Harmonics 1, 3, 8 at 40, 60, 80 dB over the median, a 20 dB line halfway below the 3rd, and a 100 dB line
    at the 23rd harmonic, which has no room for its sidebands and does not count."""
    spectrum = comb_spectrum({420: 40.0, 1260: 60.0, 3360: 80.0, 1050: 20.0, 9660: 100.0})
    fit = speed_fit(spectrum, COMB_FR, COMB_Z, COMB_ORDERS)
    assert fit.best_db == pytest.approx(80.0, abs=1e-9)
    assert fit.over_halfway_db == pytest.approx(((80 - 0) + (60 - 20) + (40 - 0)) / 3, abs=1e-9)
    assert fit.odd_db == pytest.approx(60.0 - 80.0, abs=1e-9)
    assert fit.offset < 1e-4
    assert fit.resolved == pytest.approx(1.0 / (8 * 420.0), rel=1e-12)  # harmonics over 80 - 40 dB: the 8th


def test_the_speed_fit_finds_the_comb_a_few_tenths_of_a_per_cent_away():
    spectrum = comb_spectrum({420: 40.0, 1260: 60.0, 3360: 80.0})
    for claimed in (COMB_FR * 1.004, COMB_FR * 0.995):
        fit = speed_fit(spectrum, claimed, COMB_Z, COMB_ORDERS)
        assert fit.offset == pytest.approx(abs(COMB_FR / claimed - 1.0), abs=2e-4)
        assert fit.best_db < 1.0  # the claimed comb itself misses every line


def test_a_harmonic_counts_where_its_sidebands_have_room_below_the_top():
    """Up to 9810 Hz the 23rd harmonic (9660 Hz) has its seven f_r of room and counts; up to 9790 Hz it does not."""
    lines = {3360: 80.0, 9660: 100.0}
    assert speed_fit(comb_spectrum(lines, top=9810.0), COMB_FR, COMB_Z, COMB_ORDERS).best_db == pytest.approx(
        100.0, abs=1e-9)
    assert speed_fit(comb_spectrum(lines, top=9790.0), COMB_FR, COMB_Z, COMB_ORDERS).best_db == pytest.approx(
        80.0, abs=1e-9)


def test_one_line_barely_over_the_counting_level_still_places_the_comb():
    """A single harmonic 0.5 dB over COMB_LINE_DB: its comb sum is 0.5, enough to find it 0.4 % away."""
    from fault_detector_node.analysis import COMB_LINE_DB
    spectrum = comb_spectrum({3360: COMB_LINE_DB + 0.5})
    fit = speed_fit(spectrum, COMB_FR * 1.004, COMB_Z, COMB_ORDERS)
    assert fit.offset == pytest.approx(1.0 - 1.0 / 1.004, abs=3e-4)


def test_lines_read_many_frequencies_at_once_the_spectrum_s_two_ends_included():
    """Each frequency reads the largest amplitude of the bins within +-search_bins of its nearest bin, cut at
    the spectrum's ends (worked here by slicing), and line reads the same for one frequency."""
    spectrum = comb_spectrum({0: 30.0, 1: 20.0, 3359: 80.0, 3361: 70.0, 9789: 50.0, 9790: 60.0})
    frequencies = np.array([[0.0, 0.4, 1.6, 3358.6], [3360.0, 3361.4, 9789.0, 9790.0]])
    a = spectrum.amplitudes
    for bins in (1, 2):
        expected = [[a[max(int(round(f)) - bins, 0):int(round(f)) + bins + 1].max() for f in row]
                    for row in frequencies]
        np.testing.assert_array_equal(spectrum.lines(frequencies, bins), expected)
        assert [[spectrum.line(f, bins) for f in row] for row in frequencies] == expected
    fine = AmplitudeSpectrum(np.arange(0.0, 100.25, 0.5), np.random.default_rng(5).uniform(size=201))  # 0.5 Hz bins
    wanted = np.array([3.2, 49.6, 77.0])
    np.testing.assert_array_equal(fine.lines(wanted), [fine.amplitudes[c - 1:c + 2].max() for c in (6, 99, 154)])
    # beyond either end, the end bin (a frequency two bins under 0 Hz once made an empty slice and an error)
    outside = np.array([-2.0, -1.0, -40.0, 100.5, 101.0, 400.0])
    expected = [fine.amplitudes[0]] * 3 + [fine.amplitudes[-1]] * 3
    np.testing.assert_array_equal(fine.lines(outside), expected)
    assert [fine.line(f) for f in outside] == expected


def test_a_flat_spectrum_gives_no_evidence_either_way():
    fit = speed_fit(comb_spectrum({}), COMB_FR, COMB_Z, COMB_ORDERS)
    assert (fit.best_db, fit.over_halfway_db, fit.odd_db, fit.offset) == (0.0, 0.0, 0.0, 0.0)
    assert fit.resolved == pytest.approx(1.0 / 420.0, rel=1e-12)  # no harmonic counts: the fundamental's bin


def test_a_line_read_by_its_largest_bin_within_one():
    """A line spread over three bins reads its largest; one two bins away does not count."""
    near = comb_spectrum({3359: 80.0, 3361: 70.0})
    assert speed_fit(near, COMB_FR, COMB_Z, COMB_ORDERS).best_db == pytest.approx(80.0, abs=1e-9)
    far = comb_spectrum({3358: 80.0, 3362: 80.0})
    assert speed_fit(far, COMB_FR, COMB_Z, COMB_ORDERS).best_db == pytest.approx(0.0, abs=1e-9)
