"""The tooth trend: a pinion pitch departing from the machine's own healthy synchronous average."""
import numpy as np
import pytest

from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.faults import Fault
from drivetrain_ros import topics
from drivetrain_ros.waveform import Waveform
from fault_detector_node.analysis import AnalysisSettings, analyse_window, learn_baseline
from fault_detector_node.baseline import MachineBaseline
from fault_detector_node.classifier import FaultClassifier, Verdict
from fault_detector_node.labels import FaultLabel, VerdictKind
from fault_detector_node.monitor import SpeedHistory, WindowMonitor, tooth_verdict
from fault_detector_node import tooth_trend
from fault_detector_node.tooth_trend import (ADJACENT, ALL_ORDERS, BAND_WINDOWS, DIRECTIONS_PER,
                                             DIRECTIONS_WINDOWS, HORIZONS, MARGIN, MESH_BAND, NULL_QUANTILE,
                                             SIGNATURE_PITCHES, SIGNATURE_POINTS, SPAN, SPEED_BANDWIDTH, SPEED_SPAN,
                                             Departure, ToothBaseline, ToothSignatures, ToothTrend, aligned,
                                             band_weights, departure, departures_of, gaussian_departure,
                                             healthy_spread, learn_tooth_baseline, learnable, order_weights,
                                             pinion_average, pinion_turns, principal_directions, signature,
                                             similarity, smoothed_power, span_energies, speed_weights, template_of,
                                             unexplained, weighted, without)
from helpers.pinion import PER_PITCH, POINTS, ZP, ZW, mesh, shaft_pattern, tooth_departure, window

FR = 29.6  # [Hz] the shaft frequency the windows are judged at


def test_the_pinion_average_takes_the_wheel_s_synchronous_part_out():
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 1)
    wheel = 0.5 * shaft_pattern(PER_PITCH * ZW, 2)
    common = 3 * PER_PITCH  # gcd(21, 57) = 3 pitches: what repeats that often turns with both shafts, the pinion's
    wheel -= np.tile(wheel.reshape(-1, common).mean(axis=0), ZW // 3)
    for turns in (12, 29):
        signal = window(turns, pinion, wheel)
        plain = signal.reshape(turns, POINTS).mean(axis=0)
        leak_plain = np.std(plain - pinion) / np.std(wheel)
        leak_separated = np.std(pinion_average(signal, POINTS, ZP, ZW) - pinion) / np.std(wheel)
        assert leak_plain > 0.03  # not a whole number of hunting periods (19 turns)
        assert leak_separated < 1e-3 * leak_plain


def rotated(signal: np.ndarray, shift: float) -> np.ndarray:
    """``signal`` turned on by ``shift`` samples (any fraction), as a window starting at another angle sees it."""
    k = np.arange(signal.shape[0] // 2 + 1)
    return np.fft.irfft(np.fft.rfft(signal) * np.exp(-2j * np.pi * k * shift / signal.shape[0]), signal.shape[0])


@pytest.mark.parametrize("shift", [137.37, 2.81, -400.55, 0.5])
def test_alignment_recovers_a_rotation_between_samples_and_a_load_s_gain(shift):
    # vibration high in orders, as paper_realistic's at 114-119, where whole samples are far too coarse
    angle = 2 * np.pi * np.arange(POINTS) / POINTS
    template = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 3) + 0.8 * np.cos(117 * angle + 0.4)
    turned = 1.15 * rotated(template, shift)
    back = aligned(turned, template)
    whole = np.roll(turned, -int(round(shift))) / 1.15  # the best whole-sample alignment, at the true gain
    assert np.max(np.abs(back - template)) < 0.02 * np.max(np.abs(whole - template)) + 1e-9
    assert np.max(np.abs(back - template)) < 1e-3 * np.max(np.abs(template))


@pytest.mark.parametrize("shift", [0.5, 7.45, 100.55, -3.5])
def test_alignment_finds_the_peak_of_an_average_whose_energy_lies_near_its_nyquist_order(shift):
    # small_50hz's vibration lies at orders 400-550 of a 1200-point turn: its correlation swings from sample to
    # sample, and at whole samples a lobe beside the peak can stand higher than the samples either side of it
    angle = 2 * np.pi * np.arange(POINTS) / POINTS
    template = sum(np.cos(order * angle + 0.1 * order) for order in range(375, 476, 25)) + 0.2 * mesh(POINTS)
    back = aligned(rotated(template, shift), template)
    assert np.corrcoef(back, template)[0, 1] > 0.999  # 0.56 on a neighbouring lobe


def test_a_departure_on_one_tooth_stands_over_noise_spread_over_all():
    noise = np.random.default_rng(1).normal(size=POINTS)
    plain = departure(noise, ZP)
    bump = noise.copy()
    tooth = slice(5 * PER_PITCH, 6 * PER_PITCH)
    bump[tooth] += 6.0 * np.hanning(PER_PITCH)  # 6.75 times a pitch's noise energy
    assert plain < 2.5  # the largest of 21 two-pitch noise energies over their median
    assert departure(bump, ZP) > 3 * plain
    assert departure(3.0 * bump, ZP) == pytest.approx(departure(bump, ZP))  # scale-free: the noise level drops out
    assert SPAN == 2


def healthy_averages(count: int, noise: float, pinion: np.ndarray, wheel: np.ndarray, seed: int) -> list[np.ndarray]:
    """``count`` windows' pinion averages, each window from a random angle with its own noise."""
    rng = np.random.default_rng(seed)
    return [pinion_average(window(29, pinion, wheel, noise, int(rng.integers(POINTS)), rng), POINTS, ZP, ZW)
            for _ in range(count)]


def test_a_crack_on_one_tooth_raises_the_trend_over_the_baseline_s_threshold_and_healthy_windows_do_not():
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 4)
    wheel = 0.3 * shaft_pattern(PER_PITCH * ZW, 5)
    baseline = learn_tooth_baseline(healthy_averages(20, 0.3, pinion, wheel, seed=1), ZP)
    assert baseline.windows == 20 and len(baseline.template) == POINTS
    (horizon, threshold), = baseline.thresholds  # 20 windows learn the shortest horizon only
    assert horizon == HORIZONS[0] and threshold > MARGIN
    healthy = ToothTrend(baseline, ZP)
    assert not any(healthy.add(a, FR).departs for a in healthy_averages(40, 0.3, pinion, wheel, seed=2))
    cracked = pinion.copy()
    cracked[7 * PER_PITCH:8 * PER_PITCH] *= 0.9  # 10 % less while tooth 7 is in mesh
    trend = ToothTrend(baseline, ZP)
    found = [trend.add(a, FR) for a in healthy_averages(horizon, 0.3, cracked, wheel, seed=3)]
    assert trend.windows == horizon and [f.windows for f in found] == list(range(1, horizon + 1))
    assert found[-1].departs and found[-1].departure > found[0].departure  # more windows, less noise
    trend.clear()
    assert trend.windows == 0


def test_a_crack_under_the_short_horizon_s_healthy_spread_departs_over_the_long_one():
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 6)
    wheel = 0.3 * shaft_pattern(PER_PITCH * ZW, 7)
    short, long = HORIZONS[0], HORIZONS[-1]
    assert learnable(3 * short - 1) == () and learnable(3 * long) == HORIZONS
    baseline = learn_tooth_baseline(healthy_averages(3 * long, 0.6, pinion, wheel, seed=5), ZP)
    assert [h for h, _ in baseline.thresholds] == list(HORIZONS)
    healthy = ToothTrend(baseline, ZP)
    assert not any(healthy.add(a, FR).departs for a in healthy_averages(2 * long, 0.6, pinion, wheel, seed=6))
    cracked = pinion.copy()
    cracked[7 * PER_PITCH:8 * PER_PITCH] *= 0.94
    trend = ToothTrend(baseline, ZP)
    found = [trend.add(a, FR) for a in healthy_averages(long, 0.6, cracked, wheel, seed=7)]
    assert not any(f.departs for f in found[:short])  # too weak for a few windows
    assert found[-1].departs and found[-1].horizon == long and found[-1].windows == long


def test_a_tooth_baseline_needs_enough_windows_and_round_trips():
    pinion = mesh(POINTS)
    with pytest.raises(ValueError, match=f"at least {3 * HORIZONS[0]} declared windows"):
        learn_tooth_baseline(healthy_averages(3 * HORIZONS[0] - 1, 0.1, pinion, np.zeros(PER_PITCH * ZW), seed=4), ZP)
    baseline = ToothBaseline((1.0, 2.0, 3.0), ((5, 2.5), (40, 2.0)), 120)
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline
    with pytest.raises(ValueError, match="incomplete or malformed"):
        ToothBaseline.from_dict({"template": [1.0]})
    with pytest.raises(ValueError, match="3 points a turn, this detector takes 1008"):
        ToothBaseline.from_dict(baseline.to_dict(), points=1008)
    with pytest.raises(ValueError, match="no horizon with a positive threshold"):
        ToothBaseline.from_dict(dict(baseline.to_dict(), thresholds=[[5, 0.0]]))


def span_threshold(spans: np.ndarray, weights: np.ndarray, residuals: np.ndarray,
                   rng: np.random.Generator | None = None) -> float:
    """MARGIN over the weighted ``spans``' (rows, consecutive) largest departure, each without the first singular
    directions (a quarter of the declared windows', from 120 of them on, and then 1.7 over it; the caller knows the
    windows move along them) of the weighted ``residuals`` (each declared window less the others' average) outside
    it and a window either side; with ``rng`` (the mesh band's) over the Gaussian tail of their spectrum where that
    is larger."""
    read = weighted(spans, weights)
    horizon = residuals.shape[0] - read.shape[0] + 1
    count = residuals.shape[0] // 4 if residuals.shape[0] >= 120 else 0
    for first in range(read.shape[0] if count else 0):
        outside = [i for i in range(residuals.shape[0]) if i < first - 1 or i > first + horizon]
        top = np.linalg.svd(weighted(residuals[outside], weights), full_matrices=False)[2][:count]
        read[first] -= top.T @ (top @ read[first])
    worst = float(departures_of(read, ZP).max())
    margin = 1.7 if count else MARGIN
    if rng is None:
        return margin * worst
    power = np.mean(np.abs(np.fft.rfft(read, axis=-1)) ** 2, axis=0)
    return margin * max(worst, gaussian_departure(power, POINTS, ZP, rng))


@pytest.mark.parametrize("odd", [None, 0, -1])
def test_a_horizon_s_threshold_is_the_margin_over_its_worst_declared_span_against_the_others(odd):
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 8)
    averages = healthy_averages(3 * HORIZONS[0] + 2, 0.4, pinion, 0.2 * shaft_pattern(PER_PITCH * ZW, 9), seed=8)
    if odd is not None:  # one declared window with a tooth of its own: the worst span is the first or the last
        averages[odd] = averages[odd] + 0.5 * tooth_departure(POINTS, ZP, 7, 3.0, 1.0)
    baseline = learn_tooth_baseline(averages, ZP)
    template = template_of(averages)
    deviations = [aligned(a, template) for a in averages]
    assert np.allclose(baseline.template, np.mean(deviations, axis=0))
    weights = order_weights(np.array(deviations) - np.mean(deviations, axis=0), ZP)
    assert np.allclose(baseline.order_weights, weights)
    horizon = HORIZONS[0]
    assert baseline.thresholds == ((horizon, pytest.approx(span_threshold(
        spans_of(deviations, horizon), weights, spans_of(deviations, 1)), rel=1e-9)),)
    assert len(averages) < BAND_WINDOWS and baseline.band_weights == () and baseline.band_thresholds == ()


def spans_of(deviations: list[np.ndarray], horizon: int) -> np.ndarray:
    """Each ``horizon`` consecutive rows' mean less the mean of all the others."""
    return np.array([np.mean(deviations[i:i + horizon], axis=0) - np.mean(deviations[:i] + deviations[i + horizon:],
                                                                           axis=0)
                     for i in range(len(deviations) - horizon + 1)])


def test_from_band_windows_declared_at_one_speed_the_mesh_band_is_learnt_as_all_orders_are_over_its_tail():
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 8)
    averages = healthy_averages(BAND_WINDOWS, 0.4, pinion, 0.2 * shaft_pattern(PER_PITCH * ZW, 9), seed=8)
    baseline = learn_tooth_baseline(averages, ZP)
    template = template_of(averages)
    deviations = [aligned(a, template) for a in averages]
    healthy = np.array(deviations) - np.mean(deviations, axis=0)
    band = band_weights(healthy, np.mean(deviations, axis=0), ZP)
    assert np.allclose(baseline.band_weights, band)
    assert [h for h, _ in baseline.band_thresholds] == [h for h, _ in baseline.thresholds] == list(HORIZONS[:2])
    spans, residuals = spans_of(deviations, HORIZONS[0]), spans_of(deviations, 1)
    band_threshold = span_threshold(spans, band, residuals, np.random.default_rng(0))
    assert baseline.band_thresholds[0][1] == pytest.approx(band_threshold, rel=1e-9)
    assert band_threshold > span_threshold(spans, band, residuals)  # white noise: the band's tail over its largest


def test_the_trend_reports_the_horizon_that_stands_highest_over_its_threshold():
    template = mesh(POINTS)
    short, long = HORIZONS[0], HORIZONS[-1]
    departing = template.copy()
    departing[3 * PER_PITCH:4 * PER_PITCH] *= 1.5
    strict_short = ToothTrend(ToothBaseline(tuple(template), ((short, 1e3), (long, 1.0)), 1), ZP)
    found = [strict_short.add(departing, FR) for _ in range(long)]
    assert [f.horizon for f in found] == [short] * (long - 1) + [long]  # the long one is read once it is full
    assert found[-1].departs and found[-1].departure == pytest.approx(found[-2].departure)
    strict_long = ToothTrend(ToothBaseline(tuple(template), ((short, 1.0), (long, 1e3)), 1), ZP)
    assert {strict_long.add(departing, FR).horizon for _ in range(long)} == {short}


def test_a_departure_s_shape_is_taken_from_its_windows_at_the_latest_one_s_speed():
    template = mesh(POINTS)
    slow, fast = tooth_departure(POINTS, ZP, 6, 2.3, 0.8), tooth_departure(POINTS, ZP, 6, 3.4, 0.8)
    speeds = [FR, 1.1 * FR] * HORIZONS[0]  # a sweep: the ringing changes with speed
    trend = ToothTrend(ToothBaseline(tuple(template), ((HORIZONS[0], 1e-3),), 1), ZP)
    found = [trend.add(template + 0.2 * (slow if fr == FR else fast), fr) for fr in speeds + [FR]][-1]
    assert found.windows == HORIZONS[0] and found.shape_windows == HORIZONS[0] // 2 + 1
    shape = signature(found.deviation, ZP)
    assert similarity(shape, signature(slow, ZP)) > 0.99 > 0.9 > similarity(shape, signature(fast, ZP))
    typed = tooth_verdict(Verdict(VerdictKind.HEALTHY, "", 0, 1.0, 0.5, "healthy"), found,
                          signatures_of(("root_fracture_2", 2.3, 0.8), ("flank_fracture_2", 3.4, 0.8)), ZP)
    assert (typed.fault_type, typed.stage) == ("root_fracture", 2)
    assert f"its shape from the {HORIZONS[0] // 2 + 1} of them at this speed" in typed.summary
    steady = ToothTrend(ToothBaseline(tuple(template), ((HORIZONS[0], 1e-3),), 1), ZP)
    last = [steady.add(template + 0.2 * slow, FR) for _ in speeds][-1]
    assert last.shape_windows == last.windows and "at this speed" not in tooth_verdict(
        Verdict(VerdictKind.HEALTHY, "", 0, 1.0, 0.5, "healthy"), last,
        signatures_of(("root_fracture_2", 2.3, 0.8), ("flank_fracture_2", 3.4, 0.8)), ZP).summary


def test_a_departure_s_signature_is_its_shape_wherever_the_tooth_and_whatever_its_size_or_machine():
    one = signature(tooth_departure(POINTS, ZP, 4, 2.3, 0.8), ZP)
    assert one.shape == (SIGNATURE_PITCHES * SIGNATURE_POINTS,) and np.linalg.norm(one) == pytest.approx(1.0)
    # another tooth, three times the size, a window turned by a fraction of a pitch, 25 teeth at 40 points a pitch
    assert similarity(one, signature(3 * tooth_departure(POINTS, ZP, 15, 2.3, 0.8), ZP)) > 0.999
    assert similarity(one, signature(rotated(tooth_departure(POINTS, ZP, 9, 2.3, 0.8), 17.4), ZP)) > 0.99
    assert similarity(one, signature(tooth_departure(25 * 40, 25, 7, 2.3, 0.8), 25)) > 0.99
    assert similarity(one, signature(tooth_departure(POINTS, ZP, 4, 3.1, 0.8), ZP)) < 0.5  # another ringing
    assert similarity(one, one) == pytest.approx(1.0)


def signatures_of(*shapes: tuple[str, float, float], threshold: float = 0.8) -> ToothSignatures:
    return ToothSignatures(tuple(FaultLabel.parse(label) for label, _, _ in shapes),
                           tuple(tuple(signature(tooth_departure(POINTS, ZP, 3, f, d), ZP)) for _, f, d in shapes),
                           threshold)


def test_tooth_signatures_name_the_most_alike_template_and_the_nearest_other_type():
    known = signatures_of(("root_fracture_2", 2.3, 0.8), ("root_fracture_3", 2.3, 1.6), ("flank_fracture_2", 3.1, 0.8))
    found = known.match(signature(tooth_departure(POINTS, ZP, 11, 2.3, 1.5), ZP))
    assert found.label == FaultLabel("root_fracture", 3) and found.similarity > 0.99
    assert found.other_type == "flank_fracture" and found.other_similarity < 0.6
    assert ToothSignatures.from_dict(known.to_dict()) == known


def test_the_most_alike_templates_vote_so_that_one_odd_template_does_not_name_the_fault():
    # three machines' root fractures ring a little apart; one machine's flank fracture rings like the departure
    known = ToothSignatures(
        tuple(FaultLabel.parse(label) for label in ("root_fracture_2", "root_fracture_3", "root_fracture_2",
                                                    "flank_fracture_2", "flank_fracture_3", "flank_fracture_3")),
        tuple(tuple(signature(tooth_departure(POINTS, ZP, 3, f, 0.8), ZP)) for f in (2.2, 2.35, 2.45, 2.3, 3.6, 3.7)),
        0.5, votes=3)
    departing = signature(tooth_departure(POINTS, ZP, 9, 2.3, 0.8), ZP)
    nearest = ToothSignatures(known.labels, known.templates, 0.5, votes=1)
    assert nearest.match(departing).label == FaultLabel("flank_fracture", 2)
    found = known.match(departing)
    assert found.label.fault_type == "root_fracture" and found.other_type == "flank_fracture"
    assert found.label.stage in (2, 3) and found.similarity < found.other_similarity
    with pytest.raises(ValueError, match="votes are 1 to the 6 templates"):
        ToothSignatures(known.labels, known.templates, 0.5, votes=7)


@pytest.mark.parametrize("change, reason", [
    (lambda d: d.pop("threshold"), r"incomplete or malformed \(KeyError: 'threshold'\)$"),
    (lambda d: d.update(threshold=1.5), "threshold is in"),
    (lambda d: d.update(labels=["root_fracture_2", "root_fracture_3"]), "labelled finite templates"),
    (lambda d: d.update(labels=["root_fracture_2", "crack_9"]), "malformed"),
    (lambda d: d["templates"][0].__setitem__(3, float("nan")), "finite"),
    (lambda d: d.update(labels=["root_fracture_2", "root_fracture_3"], templates=d["templates"][:2]),
     r"\(ValueError: tooth signatures need templates of at least two fault types\)$")])
def test_damaged_tooth_signatures_are_refused_with_the_reason(change, reason):
    data = signatures_of(("root_fracture_2", 2.3, 0.8), ("root_fracture_3", 2.3, 1.6),
                         ("flank_fracture_2", 3.1, 0.8)).to_dict()
    change(data)
    with pytest.raises(ValueError, match=reason):
        ToothSignatures.from_dict(data)


def test_a_departing_tooth_is_named_by_its_shape_only_where_it_is_as_alike_as_the_calibration_s_machines():
    known = signatures_of(("root_fracture_2", 2.3, 0.8), ("flank_fracture_4", 3.1, 0.8))
    healthy = Verdict(VerdictKind.HEALTHY, "", 0, 0.9, 1.2, "features within the healthy range")
    typed = Verdict(VerdictKind.FAULT, "flank_fracture", 2, 0.9, 30.0, "flank_fracture stage 2")

    def found(frequency: float, departs: bool = True) -> Departure:
        return Departure(9.0 if departs else 2.0, 4.0, 5, 5, tooth_departure(POINTS, ZP, 8, frequency, 0.8))

    named = tooth_verdict(healthy, found(2.3), known, ZP)
    assert (named.verdict, named.fault_type, named.stage) == (VerdictKind.FAULT, "root_fracture", 2)
    assert named.confidence > 0.99 and "by its tooth's departure" in named.summary
    assert tooth_verdict(typed, found(2.3), known, ZP).fault_type == "root_fracture"  # the shape over the features
    unknown = tooth_verdict(healthy, found(1.4), known, ZP)  # a shape the calibration has not seen
    assert unknown.verdict is VerdictKind.UNDETERMINED and "type undetermined" in unknown.summary
    assert tooth_verdict(typed, found(1.4), known, ZP) == typed
    assert tooth_verdict(healthy, found(2.3, departs=False), known, ZP) == healthy
    assert tooth_verdict(healthy, found(2.3), None, ZP).verdict is VerdictKind.UNDETERMINED
    # the features' distance stays what the features say, whatever names the fault: the report carries it
    assert named.healthy_distance == unknown.healthy_distance == 1.2
    assert tooth_verdict(typed, found(2.3), known, ZP).healthy_distance == 30.0
    # the evidence says which reading departs
    assert "over the last 5 windows, in all orders)" in named.summary
    in_band = Departure(9.0, 4.0, 5, 5, tooth_departure(POINTS, ZP, 8, 1.4, 0.8), weighting=MESH_BAND)
    assert "over the last 5 windows, in the mesh band)" in tooth_verdict(healthy, in_band, known, ZP).summary


def swept_averages(speeds: np.ndarray, noise: float, seed: int, cracked: bool = False) -> list[np.ndarray]:
    """Pinion averages of windows at ``speeds`` [Hz] of a machine whose ringing after each tooth's entry lasts
    longer in angle the faster it turns (a resonance in time), each tooth's as strong as its pitch error makes it,
    as a supply sweep shows it."""
    rng = np.random.default_rng(seed)
    base = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 10)
    wheel = 0.2 * shaft_pattern(PER_PITCH * ZW, 11)
    errors = np.random.default_rng(17).uniform(0.0, 0.8, ZP)
    averages = []
    for fr in speeds:
        pinion = base + sum(errors[t] * tooth_departure(POINTS, ZP, t, 2.0 * FR / fr, 0.6) for t in range(ZP))
        if cracked:
            pinion = pinion + 0.25 * tooth_departure(POINTS, ZP, 7, 3.1, 0.8)
        averages.append(pinion_average(window(29, pinion, wheel, noise, int(rng.integers(POINTS)), rng), POINTS,
                                       ZP, ZW))
    return averages


def test_declared_over_a_speed_sweep_the_healthy_average_follows_the_speed():
    rng = np.random.default_rng(12)
    declared = FR * (1 + 0.09 * np.sin(np.arange(60) / 4))  # +-9 %, a 60-50-60 Hz supply sweep
    averages = swept_averages(declared, 0.3, seed=13)
    baseline = learn_tooth_baseline(averages, ZP, list(declared))
    assert len(baseline.declared_averages) == 60 and baseline.declared_speeds == tuple(declared)
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline
    later = FR * (1 + rng.uniform(-0.09, 0.09, 30))
    healthy = ToothTrend(baseline, ZP)
    assert not any(healthy.add(a, fr).departs for a, fr in zip(swept_averages(later, 0.3, seed=14), later))
    trend = ToothTrend(baseline, ZP)
    found = [trend.add(a, fr) for a, fr in zip(swept_averages(later, 0.3, seed=15, cracked=True), later)]
    assert all(f.departs for f in found[HORIZONS[0]:])
    # one average for every speed: the sweep's own change hides the crack under a threshold it has to allow for
    # (the order weights take part of that change out: 1.44 times the regression's threshold here)
    flat = learn_tooth_baseline(averages, ZP)
    assert flat.declared_averages == () and flat.thresholds[0][1] > baseline.thresholds[0][1]
    trend = ToothTrend(flat, ZP)
    assert not all(trend.add(a, fr).departs for a, fr in zip(swept_averages(later, 0.3, seed=15, cracked=True),
                                                               later))


def test_declared_at_a_steady_speed_the_healthy_average_is_one():
    steady = FR * (1 + 0.01 * np.sin(np.arange(20)))  # slip under a fluctuating load: 1 %
    baseline = learn_tooth_baseline(swept_averages(steady, 0.3, seed=16), ZP, list(steady))
    assert baseline.declared_averages == () and baseline.declared_speeds == ()
    assert np.array_equal(ToothTrend(baseline, ZP).template_at(2 * FR), np.array(baseline.template))


def test_the_healthy_average_at_a_speed_is_exact_for_one_that_changes_linearly_with_it():
    speeds = FR * (1 + 0.08 * np.sin(np.arange(40) / 3))
    shape, change = mesh(POINTS), shaft_pattern(POINTS, 3)
    averages = tuple(tuple(shape + (f / FR - 1) * change) for f in speeds)
    trend = ToothTrend(ToothBaseline(tuple(shape), ((5, 2.0),), 40, averages, tuple(speeds)), ZP)
    for at in (FR, 1.03 * FR, speeds.min(), speeds.max()):  # inside the range and at its ends
        assert np.allclose(trend.template_at(at), shape + (at / FR - 1) * change, atol=1e-9)
    for beyond, end in ((0.9 * speeds.min(), speeds.min()), (1.1 * speeds.max(), speeds.max())):
        assert np.array_equal(trend.template_at(beyond), trend.template_at(end))  # held, not extrapolated
    weights = speed_weights(FR, speeds, slice(0, 10))
    assert np.all(weights[:10] == 0.0) and weights.sum() == pytest.approx(1.0)


def test_order_weights_follow_the_healthy_spread_s_bands_and_stop_at_its_median():
    rng = np.random.default_rng(21)
    noise = rng.standard_normal((200, POINTS))
    spectrum = np.fft.rfft(noise, axis=-1)
    spectrum[:, 200:260] *= 10.0  # a resonance's band: 100 times the power
    spectrum[:, 400:] *= 0.01  # orders the healthy windows hardly hold
    spectrum[:, :30] *= 10.0  # a band from the lowest order: its edge smoothed over the band reflected
    weights = order_weights(np.fft.irfft(spectrum, POINTS, axis=-1), ZP)
    assert np.sqrt(np.mean(weights ** 2)) == pytest.approx(1.0)
    flat = np.median(weights[60:180])
    assert weights[225:235].max() < 0.12 * flat  # a tenth, as the amplitude is ten times
    assert weights[:8].max() < 0.12 * flat
    assert np.allclose(weights[430:], flat, rtol=0.1)  # floored: not raised over the flat spread's
    assert np.array_equal(weighted(noise[0], None), noise[0])


def test_damaged_declared_averages_are_refused():
    baseline = ToothBaseline((1.0, 2.0, 3.0), ((5, 2.5),), 120, ((0.1, 0.2, 0.3), (0.2, 0.3, 0.4)), (29.6, 30.1))
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline
    for damaged in (dict(baseline.to_dict(), declared_averages=[[0.1, 0.2], [0.2, 0.3]]),
                    dict(baseline.to_dict(), declared_speeds=[29.6, 0.0]),
                    dict(baseline.to_dict(), declared_speeds=[29.6]),
                    dict(baseline.to_dict(), declared_averages=[[0.1, float("nan"), 0.3], [0.2, 0.3, 0.4]])):
        with pytest.raises(ValueError, match="declared averages"):
            ToothBaseline.from_dict(damaged)
    for weights in ([1.0], [1.0, 0.0], [1.0, float("inf")]):
        with pytest.raises(ValueError, match="order weights"):
            ToothBaseline.from_dict(dict(baseline.to_dict(), order_weights=weights))
    with pytest.raises(ValueError, match="polynomial terms"):
        ToothBaseline.from_dict(dict(baseline.to_dict(), speed_terms=[[0.1, 0.2, 0.3]], reference_speed=29.6))
    steady = baseline.to_dict()
    del steady["declared_averages"], steady["declared_speeds"]
    assert ToothBaseline.from_dict(steady).declared_averages == ()  # one average at any speed


def test_the_trend_weighs_each_order_as_its_baseline_says_and_keeps_its_longest_horizon_s_windows():
    template = mesh(POINTS)
    departing = template + 0.3 * tooth_departure(POINTS, ZP, 6, 2.3, 0.8)
    weights = np.linspace(0.2, 1.8, POINTS // 2 + 1)
    trend = ToothTrend(ToothBaseline(tuple(template), ((HORIZONS[0], 1.0), (HORIZONS[-1], 1.0)), 1,
                                     order_weights=tuple(weights)), ZP)
    found = [trend.add(departing, FR) for _ in range(HORIZONS[-1] + 10)][-1]
    deviation = aligned(departing, template) - template
    assert found.departure == pytest.approx(departure(weighted(deviation, weights), ZP), rel=1e-9)
    assert found.departure != pytest.approx(departure(deviation, ZP), rel=1e-3)  # the weights matter here
    assert trend.windows == HORIZONS[-1]


def test_a_departure_s_shape_takes_the_windows_within_half_the_speed_span_of_the_latest_one():
    template = mesh(POINTS)
    departing = template + 0.2 * tooth_departure(POINTS, ZP, 6, 2.3, 0.8)
    trend = ToothTrend(ToothBaseline(tuple(template), ((HORIZONS[0], 1e-3),), 1), ZP)
    inside, outside = 0.8 * SPEED_SPAN / 2, 1.6 * SPEED_SPAN / 2
    for offset in (outside, inside, -inside, -outside, 0.0):
        found = trend.add(departing, FR * (1 + offset))
    assert found.windows == HORIZONS[0] and found.shape_windows == 3


def test_speed_weights_are_a_gaussian_of_the_bandwidth_and_the_mean_where_one_speed_is_in_reach():
    bandwidth = SPEED_BANDWIDTH * FR
    weights = speed_weights(FR, np.array([FR - bandwidth, FR, FR + bandwidth]))  # symmetric: the kernel itself
    assert weights[0] / weights[1] == pytest.approx(np.exp(-0.5), rel=1e-12) and weights[2] == pytest.approx(weights[0])
    assert weights.sum() == pytest.approx(1.0)
    assert np.array_equal(speed_weights(FR, np.full(4, FR)), np.full(4, 0.25))  # one speed: the windows' mean


def test_span_energies_sum_each_pitch_with_the_next_round_the_turn():
    deviation = np.zeros(POINTS)
    deviation[-1], deviation[0] = 2.0, 1.0  # the last pitch's energy 4, the first's 1
    expected = np.zeros(ZP)
    expected[-2], expected[-1], expected[0] = 4.0, 5.0, 1.0
    assert np.array_equal(span_energies(deviation, ZP), expected)
    assert np.array_equal(span_energies(np.stack([deviation, 2 * deviation]), ZP), np.stack([expected, 4 * expected]))


def test_a_silent_average_departs_by_nothing_and_aligns_to_nothing():
    silent, meshing = departures_of(np.stack([np.zeros(POINTS), mesh(POINTS)]), ZP)
    assert silent == 0.0 and meshing == pytest.approx(1.0)  # every span of a mesh pattern alike
    assert np.array_equal(aligned(np.zeros(POINTS), mesh(POINTS)), np.zeros(POINTS))
    assert np.array_equal(signature(np.zeros(POINTS), ZP), np.zeros(SIGNATURE_PITCHES * SIGNATURE_POINTS))
    quiet = 1e-3 * mesh(POINTS)  # scaled to the template, however small the vibration
    assert np.allclose(aligned(0.5 * quiet, quiet), quiet, atol=1e-12)


def test_a_signature_is_centred_on_its_departing_span():
    deviation = np.zeros(POINTS)
    deviation[5 * PER_PITCH:7 * PER_PITCH] = 1.0  # pitches 5 and 6: the span that departs starts at 5
    shape = signature(deviation, ZP)
    lead = (SIGNATURE_PITCHES - SPAN) // 2
    inside = np.arange(lead * SIGNATURE_POINTS, (lead + SPAN) * SIGNATURE_POINTS)
    assert np.all(shape[inside] > 0) and np.all(np.delete(shape, inside) == 0)


def test_fewer_samples_than_a_wheel_turn_are_the_pinion_s_turns_as_they_are():
    short = np.arange(2 * POINTS, dtype=float)  # two pinion turns, under one turn of the 57-tooth wheel
    assert np.array_equal(pinion_turns(short, POINTS, ZP, ZW), short.reshape(2, POINTS))


def test_tooth_signatures_keep_their_votes_name_the_type_with_the_most_and_refuse_what_is_out_of_range():
    departing = signature(tooth_departure(POINTS, ZP, 9, 3.1, 0.8), ZP)
    shapes = (("root_fracture_2", 2.3, 0.8), ("root_fracture_3", 3.0, 0.8), ("flank_fracture_2", 3.1, 0.8),
              ("flank_fracture_3", 3.15, 0.8))
    known = signatures_of(*shapes)
    voting = ToothSignatures(known.labels, known.templates, 1.0, votes=len(shapes))  # every template votes
    found = voting.match(departing)
    assert found.label.fault_type == "flank_fracture"  # by the votes' similarity, not by the types' names
    assert found.other_type == "root_fracture"
    assert found.other_similarity == pytest.approx(similarity(departing, np.array(known.templates[1])))
    assert ToothSignatures.from_dict(voting.to_dict()) == voting and voting.to_dict()["votes"] == len(shapes)
    saved = voting.to_dict()
    del saved["votes"]
    assert ToothSignatures.from_dict(saved).votes == 1
    for threshold in (0.0, -0.1):
        with pytest.raises(ValueError, match="threshold is in"):
            ToothSignatures(known.labels, known.templates, threshold)
    with pytest.raises(ValueError, match="labelled finite templates"):
        ToothSignatures(known.labels, tuple(t[:-1] for t in known.templates), 0.8)  # all of another length


@pytest.mark.parametrize("change, message", [
    (dict(speed_terms=[[0.1]]), "the baseline's tooth average follows the speed by polynomial terms, which this "
                                "detector does not read: declare the healthy period again"),
    (dict(template=[1.0, float("nan"), 3.0]), "the baseline's tooth average holds non-finite values, or no horizon "
                                              "with a positive threshold"),
    (dict(declared_averages=[[0.1, 0.2, 0.3], [0.2, 0.3, 0.4]], declared_speeds=[]),
     "the baseline's declared averages are not finite averages of its length, one for each of at least two "
     "positive shaft frequencies"),
    (dict(order_weights=[1.0]), "the baseline's order weights are not 2 positive finite weights, one for each order "
                                "of its average"),
    (dict(template=[1.0, 2.0, 3.0, 4.0], order_weights=[1.0]), "the baseline's order weights are not 3 positive "
                                                               "finite weights, one for each order of its average"),
    (dict(windows="many"), "the baseline's tooth average is incomplete or malformed (ValueError: invalid literal for "
                           "int() with base 10: 'many')")])
def test_a_damaged_tooth_baseline_is_refused_with_its_reason(change, message):
    data = dict(ToothBaseline((1.0, 2.0, 3.0), ((5, 2.5),), 120).to_dict(), **change)
    with pytest.raises(ValueError) as refused:
        ToothBaseline.from_dict(data)
    assert str(refused.value) == message


def test_a_tooth_baseline_takes_any_whole_horizon_positive_threshold_and_speed_and_weights_of_its_orders():
    baseline = ToothBaseline((1.0, 2.0, 3.0), ((1, 0.5),), 120, ((0.1, 0.2, 0.3), (0.2, 0.3, 0.4)), (0.5, 0.7),
                             (1.0, 2.0))
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline
    bare = baseline.to_dict()
    for key in ("declared_averages", "declared_speeds", "order_weights"):
        del bare[key]
    assert ToothBaseline.from_dict(bare) == ToothBaseline((1.0, 2.0, 3.0), ((1, 0.5),), 120)


def test_over_a_sweep_a_horizon_s_threshold_judges_each_span_against_the_others_at_its_speeds():
    horizon = HORIZONS[0]
    speeds = FR * (1 + 0.08 * np.sin(np.arange(3 * horizon + 2) / 2))
    averages = swept_averages(speeds, 0.3, seed=23)
    averages[-1] = averages[-1] + 1.0 * tooth_departure(POINTS, ZP, 4, 2.3, 0.8)  # the last span the worst
    baseline = learn_tooth_baseline(averages, ZP, list(speeds))
    template = np.array(baseline.template)
    onto = np.array([aligned(a, template) for a in averages])
    weights = order_weights(onto - np.array([speed_weights(f, speeds) for f in speeds]) @ onto, ZP)
    assert np.allclose(baseline.order_weights, weights, rtol=1e-12)

    def others(first: int) -> np.ndarray:
        return np.array([speed_weights(f, speeds, slice(first, first + horizon))
                         for f in speeds[first:first + horizon]]) @ onto

    spans = np.array([(onto[i:i + horizon] - others(i)).mean(axis=0) for i in range(len(averages) - horizon + 1)])
    residuals = onto - np.array([speed_weights(f, speeds, slice(i, i + 1)) for i, f in enumerate(speeds)]) @ onto
    assert baseline.thresholds == ((horizon, pytest.approx(span_threshold(spans, weights, residuals), rel=1e-9)),)
    assert len(averages) < BAND_WINDOWS and baseline.band_weights == () and baseline.band_thresholds == ()


def test_over_a_sweep_the_band_expects_a_fault_s_power_where_the_declared_windows_mean_average_holds_it():
    speeds = FR * (1 + 0.08 * np.sin(np.arange(BAND_WINDOWS) / 2))
    averages = swept_averages(speeds, 0.3, seed=23)
    baseline = learn_tooth_baseline(averages, ZP, list(speeds))
    onto = np.array([aligned(a, np.array(baseline.template)) for a in averages])
    fitted = np.array([speed_weights(f, speeds) for f in speeds]) @ onto
    assert np.allclose(baseline.band_weights, band_weights(onto - fitted, fitted.mean(axis=0), ZP), rtol=1e-12)
    assert [h for h, _ in baseline.band_thresholds] == [h for h, _ in baseline.thresholds]
    assert all(t > 0 for _, t in baseline.band_thresholds)
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline


def test_a_sweep_declared_below_1_hz_is_learnt_as_the_same_sweep_faster():
    # the regression reads each speed relative to the declared mean: a slow shaft's sweep is the same sweep
    horizon = HORIZONS[0]
    speeds = FR * (1 + 0.08 * np.sin(np.arange(3 * horizon + 2) / 2))
    averages = swept_averages(speeds, 0.3, seed=23)
    fast = learn_tooth_baseline(averages, ZP, list(speeds))
    slow = learn_tooth_baseline(averages, ZP, list(speeds / 50.0))
    assert len(slow.declared_averages) == len(averages) and max(slow.declared_speeds) < 1.0
    assert np.allclose(slow.declared_averages, fast.declared_averages, rtol=0, atol=1e-12)
    (h_slow, t_slow), = slow.thresholds
    (h_fast, t_fast), = fast.thresholds
    assert h_slow == h_fast and t_slow == pytest.approx(t_fast, rel=1e-9)


def test_weighting_scales_each_order_of_a_turn_by_its_weight():
    angle = 2 * np.pi * np.arange(POINTS) / POINTS
    weights = np.linspace(0.5, 2.0, POINTS // 2 + 1)
    deviation = np.cos(3 * angle) + 0.5 * np.sin(40 * angle)
    expected = weights[3] * np.cos(3 * angle) + 0.5 * weights[40] * np.sin(40 * angle)
    assert np.allclose(weighted(deviation, weights), expected, atol=1e-12)
    assert np.allclose(weighted(np.stack([deviation, 2 * deviation]), weights), [expected, 2 * expected], atol=1e-12)


def test_order_weights_of_a_silent_or_a_quiet_machine():
    assert np.array_equal(order_weights(np.zeros((4, POINTS)), ZP), np.ones(POINTS // 2 + 1))
    rng = np.random.default_rng(22)
    spectrum = np.fft.rfft(rng.standard_normal((200, POINTS)), axis=-1)
    spectrum[:, 200:260] *= 10.0
    spectrum[:, :15] *= 10.0  # a band at the lowest orders, where the smoothing reflects the spectrum
    loud = order_weights(np.fft.irfft(spectrum, POINTS, axis=-1), ZP)
    quiet = order_weights(1e-3 * np.fft.irfft(spectrum, POINTS, axis=-1), ZP)
    assert np.allclose(quiet, loud, rtol=1e-9)  # the weights are of the spread's shape, not of its size
    flat = np.median(loud[60:180])
    assert 0.08 * flat < loud[225:235].min() and loud[225:235].max() < 0.12 * flat  # the inverse root of the power
    assert loud[0] == pytest.approx(loud[5], rel=0.1)


def band_noise(rng: np.random.Generator, count: int, loud: slice, level: float) -> np.ndarray:
    """``count`` turns of Gaussian noise, white at 0.05 and ``level`` times as loud in the orders ``loud``: the
    non-synchronous vibration a fluctuating load rings a structure's resonance with."""
    spectrum = np.fft.rfft(0.05 * rng.standard_normal((count, POINTS)), axis=-1)
    spectrum[:, loud] *= level
    return np.fft.irfft(spectrum, POINTS, axis=-1)


def test_band_weights_follow_the_healthy_average_s_power_over_a_mesh_order_over_the_healthy_spread():
    rng = np.random.default_rng(31)
    template = np.cos(2 * np.pi * 2 * ZP * np.arange(POINTS) / POINTS)  # the second mesh harmonic alone
    white = band_noise(rng, 200, slice(0), 1.0)
    weights = band_weights(white, template, ZP)
    assert np.sqrt(np.mean(weights ** 2)) == pytest.approx(1.0)
    outside = np.r_[weights[:ZP], weights[3 * ZP + 1:]]
    assert outside.max() < 1e-9 * weights.max()  # a mesh order either side only (a rounding's leakage outside)
    assert weights[2 * ZP - 10:2 * ZP + 11].min() > 0.9 * weights.max()  # alike over the band, across its noise
    # a resonance's spread in half of the band: weighed down by its power, not its root as in all orders
    resonance = band_noise(rng, 200, slice(2 * ZP, 3 * ZP + 1), 10.0)
    band, orders = band_weights(resonance, template, ZP), order_weights(resonance, ZP)
    quiet, loud = ZP + 4, 3 * ZP - 4
    assert orders[loud] / orders[quiet] < 0.6  # the spread differs there, if by a mesh order's smoothing
    assert band[loud] / band[quiet] == pytest.approx((orders[loud] / orders[quiet]) ** 2, rel=1e-3)
    assert np.array_equal(band_weights(np.zeros((4, POINTS)), template, ZP), np.ones(POINTS // 2 + 1))
    assert np.array_equal(band_weights(white, np.zeros(POINTS), ZP), np.ones(POINTS // 2 + 1))
    assert np.allclose(band_weights(3.0 * white, 2.0 * template, ZP), weights)  # the levels drop out


def test_a_crack_hidden_in_all_orders_by_a_resonance_departs_in_the_mesh_band():
    """A load's fluctuation rings a resonance far above the mesh band; a tooth that meshes 10 % weaker modulates
    the mesh vibration, whose sidebands lie in the band. Whitened over all orders the resonance's band weighs as
    much as the crack's; read in the mesh band, the crack stands out."""
    rng = np.random.default_rng(32)
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 6)  # a once-a-turn pattern: an average aligns to a turn
    loud = slice(150, 450)
    baseline = learn_tooth_baseline(list(pinion + band_noise(rng, 120, loud, 10.0)), ZP)
    assert [h for h, _ in baseline.band_thresholds] == [h for h, _ in baseline.thresholds] == list(HORIZONS)
    healthy, broadband = ToothTrend(baseline, ZP), ToothTrend(ToothBaseline(
        baseline.template, baseline.thresholds, baseline.windows, order_weights=baseline.order_weights), ZP)
    assert not any(healthy.add(a, FR).departs for a in pinion + band_noise(rng, 80, loud, 10.0))
    cracked = pinion * np.where(np.arange(POINTS) // PER_PITCH == 7, 0.9, 1.0)
    windows = cracked + band_noise(rng, HORIZONS[-1], loud, 10.0)
    found = [healthy.add(a, FR) for a in windows][-1]
    hidden = [broadband.add(a, FR) for a in windows][-1]
    assert found.departs and found.weighting == MESH_BAND
    assert not hidden.departs and hidden.weighting == ALL_ORDERS


def test_a_mesh_band_threshold_is_at_least_the_margin_over_the_gaussian_tail_of_its_spans_spectrum():
    rng = np.random.default_rng(33)
    flat = np.ones(POINTS // 2 + 1)
    white = departures_of(rng.standard_normal((20000, POINTS)), ZP)
    drawn = np.quantile(white, NULL_QUANTILE)
    # the two estimates' own sampling error: 0.6 % here (draws of another shape of spectrum: 6 %)
    assert gaussian_departure(flat, POINTS, ZP, np.random.default_rng(0)) == pytest.approx(drawn, rel=0.03)
    assert gaussian_departure(1e4 * flat, POINTS, ZP, np.random.default_rng(0)) == pytest.approx(
        gaussian_departure(flat, POINTS, ZP, np.random.default_rng(0)), rel=1e-9)  # scale-free
    narrow = np.where(np.abs(np.arange(POINTS // 2 + 1) - 2 * ZP) <= 5, 1.0, 0.0)
    assert gaussian_departure(narrow, POINTS, ZP, np.random.default_rng(0)) > 2 * drawn  # few orders: a long tail
    # healthy windows of white noise only, read in few orders: the margin over the tail sets the band's threshold
    template = np.cos(2 * np.pi * 2 * ZP * np.arange(POINTS) / POINTS) + 0.3 * shaft_pattern(POINTS, 6)
    baseline = learn_tooth_baseline(list(band_noise(rng, BAND_WINDOWS, slice(0), 1.0) + template), ZP)
    band = np.array(baseline.band_weights)
    assert baseline.band_thresholds[0][1] > 1.5 * baseline.thresholds[0][1]  # a long tail in the band
    assert baseline.band_thresholds[0][1] == pytest.approx(MARGIN * gaussian_departure(
        band ** 2 * np.mean(np.abs(np.fft.rfft(band_noise(rng, 4000, slice(0), 1.0), axis=-1)) ** 2, axis=0),
        POINTS, ZP, np.random.default_rng(1)), rel=0.1)


def assert_each_refused(baseline: ToothBaseline, message: str, *damages: dict) -> None:
    """Each of ``damages`` (entries replacing the saved ``baseline``'s) is refused by ``from_dict`` with ``message``."""
    for damaged in damages:
        with pytest.raises(ValueError) as refused:
            ToothBaseline.from_dict(dict(baseline.to_dict(), **damaged))
        assert str(refused.value) == message


def test_a_tooth_baseline_s_mesh_band_round_trips_and_a_damaged_one_is_refused():
    baseline = ToothBaseline((1.0, 2.0, 3.0), ((5, 2.5), (10, 2.0)), 120, order_weights=(1.0, 1.0),
                             band_weights=(0.0, 1.4), band_thresholds=((5, 4.0), (10, 3.5)))
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline
    bare = baseline.to_dict()
    del bare["band_weights"], bare["band_thresholds"]
    assert ToothBaseline.from_dict(bare).band_weights == ()  # saved before the band: all orders only
    message = ("the baseline's mesh band is not 2 finite non-negative weights, not all zero, with a positive "
               "threshold for each of its horizons")
    assert_each_refused(baseline, message, dict(band_weights=[1.0]), dict(band_weights=[0.0, 0.0]),
                        dict(band_weights=[-1.0, 2.0]), dict(band_weights=[1.0, float("nan")]),
                        dict(band_thresholds=[[5, 4.0]]), dict(band_thresholds=[[5, 4.0], [10, 0.0]]),
                        dict(band_weights=[]))
    longer = dict(baseline.to_dict(), template=[1.0, 2.0, 3.0, 4.0], order_weights=[1.0] * 3)
    with pytest.raises(ValueError, match="the baseline's mesh band is not 3 finite"):
        ToothBaseline.from_dict(dict(longer, band_weights=[0.5, 0.5]))
    small = ToothBaseline((1.0, 2.0, 3.0, 4.0), ((5, 2.5),), 120, order_weights=(1.0,) * 3,
                          band_weights=(0.0, 0.5, 0.2), band_thresholds=((5, 0.5),))  # any positive scale
    assert ToothBaseline.from_dict(small.to_dict()) == small


def test_gaussian_departures_are_drawn_from_gaussian_deviations_of_the_spectrum_of_any_turn(monkeypatch):
    monkeypatch.setattr(tooth_trend, "NULL_QUANTILE", 0.5)
    white = departures_of(np.random.default_rng(35).standard_normal((20000, POINTS)), ZP)
    median = gaussian_departure(np.ones(POINTS // 2 + 1), POINTS, ZP, np.random.default_rng(0))
    assert median == pytest.approx(np.median(white), rel=0.01)  # 0.1 %; heavy-tailed spectra's draws: 2 %
    # a spectrum held in few orders: drawn here by filtering white noise (0.4 %; a non-circular draw's: 1.7 %)
    narrow = np.where((np.arange(POINTS // 2 + 1) >= 30) & (np.arange(POINTS // 2 + 1) < 60), 1.0, 0.0)
    filtered = np.fft.irfft(np.fft.rfft(np.random.default_rng(38).standard_normal((20000, POINTS)), axis=-1) *
                            np.sqrt(narrow), POINTS, axis=-1)
    assert gaussian_departure(narrow, POINTS, ZP, np.random.default_rng(0)) == pytest.approx(
        np.median(departures_of(filtered, ZP)), rel=0.01)
    odd = ZP * 49  # a turn of an odd number of points: its rfft's length does not give it back
    assert gaussian_departure(np.ones(odd // 2 + 1), odd, ZP, np.random.default_rng(0)) == pytest.approx(
        np.median(departures_of(np.random.default_rng(36).standard_normal((20000, odd)), ZP)), rel=0.01)


def test_a_turn_of_an_odd_number_of_points_learns_both_readings():
    odd = ZP * 49
    rng = np.random.default_rng(37)
    angle = 2 * np.pi * np.arange(odd) / odd
    averages = [np.cos(ZP * angle) + 0.3 * np.cos(angle + 0.2) + 0.05 * rng.standard_normal(odd)
                for _ in range(BAND_WINDOWS)]
    baseline = learn_tooth_baseline(averages, ZP)
    assert len(baseline.band_weights) == odd // 2 + 1 and len(baseline.band_thresholds) == 2


def test_band_weights_expect_the_template_s_power_less_the_share_of_the_spread_its_windows_keep():
    """The declared average holds 1/count of the declared windows' spread: that share is not a fault's."""
    rng = np.random.default_rng(34)
    count = 400
    deviations = 0.1 * band_noise(rng, count, slice(250, 350), 2.0)  # four times the spread at orders 250-350
    kept = np.mean(np.abs(np.fft.rfft(deviations, axis=-1)) ** 2, axis=0) / count
    spectrum = np.zeros(POINTS // 2 + 1, complex)
    spectrum[100], spectrum[300] = np.sqrt(2 * kept[100]), np.sqrt(5 * kept[300])  # 1 and 4 shares over their own
    weights = band_weights(deviations, np.fft.irfft(spectrum, POINTS), ZP)
    spread = healthy_spread(deviations, ZP)  # under 1 everywhere: a quiet machine's weights alike
    assert spread.max() < 1
    expected = np.sqrt(4 * kept[300] / kept[100]) * spread[100] / spread[300]
    assert weights[300] / weights[100] == pytest.approx(expected, rel=1e-9)
    assert weights[200] == 0.0  # a mesh order from either line: no power expected


def test_a_short_turn_s_power_is_smoothed_over_all_its_orders_reflected():
    assert np.allclose(smoothed_power(np.array([1.0, 2.0, 4.0]), ZP), [2.6, 2.2, 2.0])  # [4 2 1 2 4 2 1] in fives
    assert np.allclose(smoothed_power(np.arange(60.0), 2), np.r_[1.2, 1.4, np.arange(2.0, 58.0), 57.6, 57.8])


def test_the_monitor_judges_each_window_s_pinion_average_by_the_machine_s_tooth_trend():
    """The live node's and the replay's path: each judged window's whole pinion turns, averaged, go to the
    baseline's tooth trend at the window's shaft frequency, and the report carries what the trend found."""
    sim = Cosimulation(fault=Fault("root_fracture", 3))
    rate = sim.gears.sensor.output_rate
    sim.advance(sim.blocks_of(3.5))  # steady
    out = sim.advance(sim.blocks_of(4.0))
    accel = out.samples
    speed = out.fine.pinion_speed[::int(round(sim.config.integration_rate / 1000.0))]
    settings, classifier = AnalysisSettings(), FaultClassifier.load()
    n, fr = int(rate), float(out.fine.pinion_speed.mean() / (2 * np.pi))
    _, signals = analyse_window(accel[:n, 1], rate, fr)
    template = pinion_average(signals["angle"], settings.tsa_points, settings.pinion_teeth, settings.wheel_teeth)
    # declared over two speeds whose averages differ in shape: the average the trend takes follows the speed
    other = template + 0.2 * np.std(template) * shaft_pattern(template.shape[0], 11)
    tooth = ToothBaseline(tuple(template), ((HORIZONS[0], 2.0),), 2, (tuple(template), tuple(other)),
                          (0.97 * fr, 1.03 * fr))
    monitor = WindowMonitor(1.0, 0.5, topics.ACCELERATION_CHANNELS[1], settings, classifier)
    monitor.use_baseline(MachineBaseline(learn_baseline([accel[:n, 1]], rate, [fr]), tooth=tooth))
    assert monitor.tooth_trend.baseline == tooth and monitor.tooth_trend.pinion_teeth == settings.pinion_teeth
    expected, speeds, judged = ToothTrend(tooth, settings.pinion_teeth), SpeedHistory(), 0
    step = int(0.5 * rate)
    for i in range(8):
        speeds.add(Waveform(speed[i * 500:(i + 1) * 500, None], 1000.0, i * 500, topics.SPEED_CHANNELS, ("",), 0,
                            run_id=1))
        accel_block = Waveform(accel[i * step:(i + 1) * step], rate, i * step, topics.ACCELERATION_CHANNELS,
                               ("",) * len(topics.ACCELERATION_CHANNELS), 0, run_id=1)
        for event in monitor.add(accel_block, speeds, None):
            if event.report is None or event.unjudged:
                continue
            turns = pinion_turns(event.signals["angle"], settings.tsa_points, settings.pinion_teeth,
                                 settings.wheel_teeth)
            assert event.tooth == expected.add(turns.mean(axis=0), event.report[0].shaft_frequency)
            judged += 1
    assert judged >= 4


def test_principal_directions_are_the_first_right_singular_vectors_and_no_more_than_the_rows_span():
    rng = np.random.default_rng(40)
    rows = rng.standard_normal((30, POINTS)) * np.linspace(3.0, 0.5, POINTS)
    directions = principal_directions(rows, 7)
    assert directions.shape == (7, POINTS)
    assert np.allclose(directions @ directions.T, np.eye(7), atol=1e-10)
    singular = np.linalg.svd(rows, full_matrices=False)[2][:7]
    assert np.allclose(np.abs(np.sum(directions * singular, axis=1)), 1.0, atol=1e-9)  # the same, up to sign
    assert np.allclose(principal_directions(rows, 7, rows @ rows.T), directions)
    two = rng.standard_normal((30, 2)) @ rng.standard_normal((2, POINTS))  # rows along two shapes only
    assert principal_directions(two, 5).shape == (2, POINTS)
    assert principal_directions(np.zeros((10, POINTS)), 3).shape == (0, POINTS)
    assert principal_directions(rows, 0).shape == (0, POINTS)
    kept = without(rows, directions)
    assert np.allclose(kept @ directions.T, 0.0, atol=1e-9)
    assert np.allclose(rows - kept, (rows @ directions.T) @ directions)
    assert np.array_equal(without(rows, np.zeros((0, POINTS))), rows)


def nuisance_averages(count: int, pinion: np.ndarray, shapes: np.ndarray, seed: int) -> list[np.ndarray]:
    """``count`` windows' averages of ``pinion``, each moved along the whole-turn ``shapes`` (rows) by its own
    random amounts, with a little white noise: what a healthy machine's windows do (the wheel's pattern left in an
    average, the load's mean)."""
    rng = np.random.default_rng(seed)
    return [pinion + rng.standard_normal(shapes.shape[0]) @ shapes + 0.02 * rng.standard_normal(POINTS)
            for _ in range(count)]


def test_a_crack_hidden_by_a_healthy_machine_s_own_few_shapes_departs_once_they_are_taken_out(monkeypatch):
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 41)
    angle = 2 * np.pi * np.arange(POINTS) / POINTS
    rng = np.random.default_rng(42)  # four shapes, each a few orders over the whole turn
    shapes = np.array([0.15 * sum(np.cos(order * angle + rng.uniform(0, 2 * np.pi)) for order in
                                  rng.integers(2, 200, 6)) for _ in range(4)])
    declared = nuisance_averages(3 * HORIZONS[-1], pinion, shapes, seed=43)
    cracked = pinion + 0.08 * tooth_departure(POINTS, ZP, 7, 2.3, 0.8)
    baseline = learn_tooth_baseline(declared, ZP)
    # whitened over all orders these shapes are the spread itself, and what is left differs as stationary noise
    # does; in the mesh band they stand out of it
    assert (len(baseline.order_directions), len(baseline.band_directions)) == (0, len(declared) // DIRECTIONS_PER)
    monkeypatch.setattr(tooth_trend, "DIRECTIONS_PER", len(declared) + 1)
    bare = learn_tooth_baseline(declared, ZP)
    assert bare.order_directions == bare.band_directions == ()
    for learnt, finds in ((baseline, True), (bare, False)):
        healthy, trend = ToothTrend(learnt, ZP), ToothTrend(learnt, ZP)
        assert not any(healthy.add(a, FR).departs for a in nuisance_averages(60, pinion, shapes, seed=44))
        found = [trend.add(a, FR) for a in nuisance_averages(HORIZONS[1], cracked, shapes, seed=45)]
        assert found[-1].departs is finds


def moving_shapes(seed: int) -> np.ndarray:
    """Eight whole-turn shapes of 40 orders each between 2 and 400, for ``nuisance_averages``: shapes that stand
    out of the spread in all orders and in the mesh band alike."""
    rng = np.random.default_rng(seed)
    angle = 2 * np.pi * np.arange(POINTS) / POINTS
    return np.array([0.05 * sum(np.cos(order * angle + rng.uniform(0, 2 * np.pi)) for order in
                                rng.integers(2, 400, 40)) for _ in range(8)])


def test_a_span_s_threshold_is_learnt_without_the_directions_of_the_windows_outside_it_and_beside_it():
    # two windows beside the first span hold a shape of their own: taken into the directions the span is judged
    # without, they would take out part of the span's own departure too
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 46)
    averages = nuisance_averages(DIRECTIONS_WINDOWS, pinion, moving_shapes(47), seed=48)
    for i in (0, HORIZONS[0]):
        averages[i] = averages[i] + 0.6 * tooth_departure(POINTS, ZP, 3, 2.7, 1.0)
    baseline = learn_tooth_baseline(averages, ZP)
    assert len(baseline.order_directions) == len(baseline.band_directions) == DIRECTIONS_WINDOWS // DIRECTIONS_PER
    template = template_of(averages)
    deviations = [aligned(a, template) for a in averages]
    weights = order_weights(np.array(deviations) - np.mean(deviations, axis=0), ZP)
    assert ADJACENT == 1
    assert baseline.thresholds[0][1] == pytest.approx(span_threshold(
        spans_of(deviations, HORIZONS[0]), weights, spans_of(deviations, 1)), rel=1e-9)


def test_fewer_declared_windows_than_every_horizon_s_or_a_sweep_take_no_healthy_directions_out():
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 50)
    averages = nuisance_averages(DIRECTIONS_WINDOWS, pinion, moving_shapes(51), seed=52)
    short = learn_tooth_baseline(averages[:-1], ZP)
    assert short.order_directions == short.band_directions == () and len(short.band_weights) > 0
    assert len(learn_tooth_baseline(averages, ZP).order_directions) == DIRECTIONS_WINDOWS // DIRECTIONS_PER
    speeds = FR * (1 + 0.09 * np.sin(np.arange(DIRECTIONS_WINDOWS) / 4))
    swept = learn_tooth_baseline(swept_averages(speeds, 0.3, seed=53), ZP, list(speeds))
    assert len(swept.declared_averages) == DIRECTIONS_WINDOWS and swept.order_directions == ()


def test_a_tooth_baseline_s_directions_round_trip_and_damaged_ones_are_refused():
    template = tuple(np.cos(np.arange(8.0)))
    rows = tuple(map(tuple, np.linalg.qr(np.random.default_rng(49).standard_normal((8, 2)))[0].T))
    baseline = ToothBaseline(template, ((5, 2.5),), 15, order_weights=(1.0,) * 5, band_weights=(0.5,) * 5,
                             band_thresholds=((5, 3.0),), order_directions=rows, band_directions=rows[:1])
    assert ToothBaseline.from_dict(baseline.to_dict()) == baseline
    bare = baseline.to_dict()
    del bare["order_directions"], bare["band_directions"]
    assert ToothBaseline.from_dict(bare).order_directions == ()  # saved before the directions: none taken out
    message = ("the baseline's order directions are not orthonormal finite turns of its average's length, fewer "
               "than its declared windows")
    assert_each_refused(baseline, message, dict(order_directions=[list(rows[0])[:-1]]),
                        dict(order_directions=[[2 * v for v in rows[0]]]),
                        dict(order_directions=[list(rows[0]), list(rows[0])]),
                        dict(order_directions=[[float("nan")] * 8]), dict(order_directions=[list(rows[0])], windows=1))
    with pytest.raises(ValueError, match="band directions are not orthonormal"):
        ToothBaseline.from_dict(dict(baseline.to_dict(), band_directions=[[1.0] * 8]))
    with pytest.raises(ValueError, match="band directions but no mesh band"):
        ToothBaseline.from_dict(dict(baseline.to_dict(), band_weights=[], band_thresholds=[]))


def test_the_variance_left_outside_the_first_directions_is_over_that_of_stationary_noise_of_the_same_spectrum():
    rng = np.random.default_rng(54)
    noise = band_noise(rng, 120, slice(100, 300), 5.0)  # stationary, coloured
    assert unexplained(noise - noise.mean(axis=0), 30) == pytest.approx(1.0, abs=0.1)
    shapes = rng.standard_normal((4, POINTS))
    moving = rng.standard_normal((120, 4)) @ shapes + 0.1 * noise
    assert unexplained(moving - moving.mean(axis=0), 30) < 0.05
    assert unexplained(moving - moving.mean(axis=0), 2) > unexplained(moving - moving.mean(axis=0), 4)
    assert unexplained(np.zeros((120, POINTS)), 30) == 1.0


def test_a_machine_whose_healthy_windows_differ_as_stationary_noise_does_takes_no_directions_out(monkeypatch):
    # the outside pair's case: no shape to take out, only noise's degrees of freedom, at a larger margin
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 55)
    declared = list(pinion + band_noise(np.random.default_rng(56), DIRECTIONS_WINDOWS, slice(0), 1.0))
    baseline = learn_tooth_baseline(declared, ZP)
    assert baseline.order_directions == baseline.band_directions == () and len(baseline.band_weights) > 0
    monkeypatch.setattr(tooth_trend, "DIRECTIONS_WINDOWS", DIRECTIONS_WINDOWS + 1)
    assert learn_tooth_baseline(declared, ZP) == baseline  # as learnt without directions
