"""The detector's pure core piece by piece: labels, the classifier on fitted synthetic classes, the window monitor
on synthetic streams. No simulator, no DDS."""
import itertools
import math

import numpy as np
import pytest

from drivetrain_interfaces.msg import FaultReport, FaultState
from drivetrain_ros.waveform import Waveform
from fault_detector_node.analysis import AnalysisSettings, WindowFeatures
from fault_detector_node.classifier import DETECTION_FEATURES, FEATURE_NAMES, FaultClassifier, feature_vector, fit
from fault_detector_node.labels import FAULT_TYPES, FaultLabel, VerdictKind
from fault_detector_node.monitor import ORDER_TRACKED, STEADY, SpeedHistory, WindowMonitor, report_fields

RATE = 20000.0
FR = 29.37
CHANNEL = "pinion_accel_y"


# --- labels ----------------------------------------------------------------------------------------------
def test_labels_read_and_write_one_text_form():
    assert str(FaultLabel()) == "healthy" and FaultLabel().healthy
    label = FaultLabel("root_fracture", 4)
    assert str(label) == "root_fracture_4" and not label.healthy
    for text in ("healthy", "root_fracture_4", "flank_fracture_2", "interior_fatigue_1"):
        assert str(FaultLabel.parse(text)) == text
    assert FaultLabel.parse("flank_fracture_3") == FaultLabel("flank_fracture", 3)
    assert sorted([FaultLabel("root_fracture", 2), FaultLabel("flank_fracture", 4), FaultLabel()])[0] == \
        FaultLabel("flank_fracture", 4)
    assert FAULT_TYPES == ("root_fracture", "flank_fracture", "interior_fatigue")


def test_labels_refuse_what_is_not_a_label():
    for text in ("pitting_1", "root_fracture", "root_fracture_x", "_2", "healthy_0"):
        with pytest.raises(ValueError):
            FaultLabel.parse(text)
    with pytest.raises(ValueError, match="healthy has no stage"):
        FaultLabel("healthy", 2)
    with pytest.raises(ValueError, match="unknown fault type 'pitting'"):
        FaultLabel("pitting", 1)


def test_the_label_of_a_ground_truth_message():
    assert FaultLabel.of_fault_state(FaultState(fault_type="interior_fatigue", stage=2)) == \
        FaultLabel("interior_fatigue", 2)
    assert FaultLabel.of_fault_state(FaultState(fault_type="", stage=3)) == FaultLabel()
    assert FaultLabel.of_fault_state(FaultState(fault_type="healthy", stage=1)) == FaultLabel()


# --- classifier ------------------------------------------------------------------------------------------
def features_of(vector) -> WindowFeatures:
    """WindowFeatures whose feature_vector is ``vector`` (vector[1], the max sideband, >= vector[0], the mean)."""
    mean, peak, extent, log_kurtosis, log_crest, log_fm4, mesh_to_second, second, deficit = vector
    levels = {k: mean for k in (-3, -2, -1, 1, 2, 3)} | {k: peak for k in (-6, -5, -4, 4, 5, 6)}
    return WindowFeatures(shaft_frequency=FR, shaft_frequency_source="speed", mesh_frequency=21 * FR,
                          mesh_level=10 ** (mesh_to_second / 20), second_mesh_level=1.0, sideband_levels_db=levels,
                          second_sideband_levels_db={k: second for k in (-4, -3, -2, -1, 1, 2, 3, 4)},
                          sideband_extent=extent, kurtosis=10 ** log_kurtosis, crest_factor=10 ** log_crest,
                          fm4=10 ** log_fm4, entry_transient_deficit=deficit)


def test_the_feature_vector_is_read_off_the_window_features_in_feature_name_order():
    vector = [-30.0, -12.0, 3, 0.5, 0.6, 0.7, 15.0, -25.0, 0.9]
    np.testing.assert_allclose(feature_vector(features_of(vector)), vector, atol=1e-12)
    assert len(FEATURE_NAMES) == 9 and DETECTION_FEATURES == 8 and FEATURE_NAMES[-1] == "entry_transient_deficit"


CENTRES = {  # class -> mean feature vector; the unit noise of fit_model spreads every feature by 1
    "healthy": [-30, -25, 0, 0.5, 0.6, 0.5, 20, -30, 0],
    "root_fracture_2": [-10, -5, 4, 0.5, 0.6, 1.5, 20, -30, 0],
    "root_fracture_4": [-10, -5, 4, 0.5, 0.6, 1.5, 20, -30, 8],
    "flank_fracture_2": [-30, -25, 0, 0.5, 0.6, 6.5, 20, -30, 0],
}


def fitted(**kwargs) -> dict:
    rng = np.random.default_rng(11)
    vectors, labels = [], []
    for name, centre in CENTRES.items():
        vectors.append(np.array(centre, dtype=float) + rng.normal(0.0, 1.0, (300, len(centre))))
        labels += [FaultLabel.parse(name)] * 300
    return fit(np.concatenate(vectors), labels, **kwargs)


def fit_model(**kwargs) -> FaultClassifier:
    return FaultClassifier(fitted(**kwargs))


def test_fit_stores_its_classes_features_threshold_and_uniform_priors():
    rng = np.random.default_rng(11)
    vectors = np.concatenate([np.array(c, dtype=float) + rng.normal(0.0, 1.0, (300, 9)) for c in CENTRES.values()])
    labels = [FaultLabel.parse(n) for n in CENTRES for _ in range(300)]
    model = fit(vectors, labels, type_confidence=0.7, stage_confidence=0.6, margin=1.5)
    assert model["classes"] == ["flank_fracture_2", "root_fracture_2", "root_fracture_4"]
    assert model["feature_names"] == list(FEATURE_NAMES)
    assert model["priors"] == pytest.approx([1 / 3] * 3)
    assert (model["type_confidence"], model["stage_confidence"]) == (0.7, 0.6)
    np.testing.assert_allclose(model["offset"], vectors.mean(axis=0))
    np.testing.assert_allclose(model["scale"], vectors.std(axis=0) + 1e-9)
    healthy = (vectors[:300] - vectors.mean(axis=0)) / (vectors.std(axis=0) + 1e-9)
    np.testing.assert_allclose(model["healthy_mean"], healthy[:, :DETECTION_FEATURES].mean(axis=0))
    z = (vectors - vectors.mean(axis=0)) / (vectors.std(axis=0) + 1e-9)
    residuals = np.concatenate([z[300 * i:300 * (i + 1)] - z[300 * i:300 * (i + 1)].mean(axis=0) for i in (2, 1, 3)])
    np.testing.assert_allclose(model["pooled_covariance"], np.cov(residuals.T) + 1e-6 * np.eye(9), rtol=1e-9)
    np.testing.assert_allclose(model["healthy_covariance"], np.cov(z[:300, :DETECTION_FEATURES].T) + 1e-6 * np.eye(8),
                               rtol=1e-9)
    classifier = FaultClassifier(model)
    distances = [classifier.healthy_distance(v) for v in vectors[:300]]
    assert model["healthy_threshold"] == pytest.approx(np.percentile(distances, 99.9) * 1.5, rel=1e-9)


def test_a_window_near_the_healthy_class_is_healthy_with_its_confidence():
    classifier = fit_model()
    verdict = classifier.classify(features_of(CENTRES["healthy"]))
    assert verdict.verdict is VerdictKind.HEALTHY and (verdict.fault_type, verdict.stage) == ("", 0)
    assert verdict.healthy_distance < classifier.threshold
    assert verdict.confidence == pytest.approx(1 - verdict.healthy_distance / (2 * classifier.threshold))
    assert "within the healthy range" in verdict.summary


def test_a_window_at_a_fault_class_gets_its_type_and_stage():
    classifier = fit_model()
    for name in ("root_fracture_2", "root_fracture_4", "flank_fracture_2"):
        verdict = classifier.classify(features_of(CENTRES[name]))
        label = FaultLabel.parse(name)
        assert verdict.verdict is VerdictKind.FAULT, name
        assert (verdict.fault_type, verdict.stage) == (label.fault_type, label.stage), name
        assert verdict.confidence > 0.99 and verdict.healthy_distance > classifier.threshold
        assert verdict.summary.startswith(f"{label.fault_type} stage {label.stage}; distance")


def test_the_packaged_model_carries_its_calibrated_teeth_and_tooth_signatures_and_a_bare_model_neither():
    import json

    from fault_detector_node.classifier import DEFAULT_MODEL
    from fault_detector_node.tooth_trend import ToothSignatures

    packaged = FaultClassifier.load()
    saved = json.loads(DEFAULT_MODEL.read_text())
    assert packaged.calibrated_teeth == (21, 57) == tuple(saved["calibrated_teeth"])
    assert packaged.tooth_signatures == ToothSignatures.from_dict(saved["tooth_signatures"])
    bare = fit_model()
    assert bare.calibrated_teeth is None and bare.tooth_signatures is None


def test_a_machine_s_offset_from_the_calibration_s_healthy_is_taken_out_before_its_fault_is_typed():
    from fault_detector_node.baseline import FeatureBaseline

    classifier = fit_model()
    model = fitted()
    # a machine whose healthy windows read every sideband 20 dB over the calibration's healthy gear: its flank
    # fracture then reads the sidebands of a root fracture, and only its own offset tells the two apart
    offset = np.array([20.0, 20.0, 0, 0, 0, 0, 0, 0, 0])
    scale = np.array(model["scale"])
    own_mean = np.concatenate([classifier.healthy_mean, [0.0]]) + offset / scale
    machine = FeatureBaseline(FEATURE_NAMES, tuple(own_mean), tuple(map(tuple, model["healthy_covariance"])),
                              (0.9 * FR, 1.1 * FR))
    flank = np.array(CENTRES["flank_fracture_2"], dtype=float)
    as_calibrated = classifier.classify(features_of(flank))
    on_machine = classifier.classify(features_of(flank + offset), machine)
    assert (on_machine.verdict, on_machine.fault_type, on_machine.stage) == (VerdictKind.FAULT, "flank_fracture", 2)
    assert on_machine.confidence == pytest.approx(as_calibrated.confidence, rel=1e-9)
    assert on_machine.healthy_distance == pytest.approx(as_calibrated.healthy_distance, rel=1e-9)
    # judged against the calibration's healthy gear, the same window is a root fracture
    assert classifier.classify(features_of(flank + offset)).fault_type == "root_fracture"


def test_between_two_types_the_type_is_undetermined_and_between_two_stages_the_stage():
    classifier = fit_model()
    between_types = 0.5 * (np.array(CENTRES["root_fracture_2"]) + np.array(CENTRES["flank_fracture_2"]))
    verdict = classifier.classify(features_of(between_types))
    assert verdict.verdict is VerdictKind.UNDETERMINED and (verdict.fault_type, verdict.stage) == ("", 0)
    assert 0.2 < verdict.confidence < 0.8
    assert "type undetermined (" in verdict.summary
    between_stages = 0.5 * (np.array(CENTRES["root_fracture_2"]) + np.array(CENTRES["root_fracture_4"]))
    verdict = classifier.classify(features_of(between_stages))
    assert verdict.verdict is VerdictKind.FAULT and (verdict.fault_type, verdict.stage) == ("root_fracture", 0)
    assert verdict.confidence > 0.99
    assert verdict.healthy_distance == pytest.approx(classifier.healthy_distance(between_stages), rel=1e-12)
    posterior = lda_posterior(classifier, between_stages)  # classes: flank_fracture_2, root_fracture_2, _4
    stages = sorted(((2, posterior[1]), (4, posterior[2])), key=lambda item: -item[1])
    likely = ", ".join(f"stage {s}: {p / (posterior[1] + posterior[2]):.2f}" for s, p in stages)
    assert verdict.summary.startswith(f"root_fracture, stage undetermined ({likely}); distance")


def test_lower_confidence_thresholds_name_what_the_default_ones_leave_undetermined():
    classifier = fit_model(type_confidence=0.3, stage_confidence=0.3)
    between_stages = 0.5 * (np.array(CENTRES["root_fracture_2"]) + np.array(CENTRES["root_fracture_4"]))
    verdict = classifier.classify(features_of(between_stages))
    assert verdict.verdict is VerdictKind.FAULT and verdict.stage in (2, 4)
    between_types = 0.5 * (np.array(CENTRES["root_fracture_2"]) + np.array(CENTRES["flank_fracture_2"]))
    assert classifier.classify(features_of(between_types)).verdict is VerdictKind.FAULT


# --- window monitor --------------------------------------------------------------------------------------
def blocks(signal: np.ndarray, first: int = 0, size: int = 100, rate: float = RATE, channel: str = CHANNEL):
    for start in range(0, signal.shape[0], size):
        part = signal[start:start + size]
        yield Waveform(part[:, None], rate, first + start, (channel,), ("m/s^2",), 0)


def speed_history(seconds: float, frequency: float = FR) -> SpeedHistory:
    history = SpeedHistory()
    samples = np.full(int(seconds * 1000), 2 * math.pi * frequency)
    history.add(Waveform(samples[:, None], 1000.0, 0, ("rotor_speed",), ("rad/s",), 0))
    return history


def mesh_signal(seconds: float, seed: int = 0) -> np.ndarray:
    t = np.arange(int(seconds * RATE)) / RATE
    noise = np.random.default_rng(seed).normal(0.0, 0.05, t.shape)
    return np.sin(2 * math.pi * 21 * FR * t) + 0.1 * np.sin(2 * math.pi * 22 * FR * t) + noise


def feed(monitor: WindowMonitor, signal: np.ndarray, history: SpeedHistory, **kwargs):
    events = []
    for block in blocks(signal, **kwargs):
        events += monitor.add(block, history)
    return events


def test_windows_overlap_as_asked_and_the_first_is_judged_in_orders_from_the_speed_stream():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None, baseline_windows=3)
    events = feed(monitor, mesh_signal(3.0), speed_history(3.0))
    assert [e.window_start for e in events] == [0, 10000, 20000, 30000, 40000]
    assert all(e.window_samples == 20000 and not e.problem for e in events)
    # the speed stream covers every window, the first included: each is taken in orders
    assert not any(e.unjudged for e in events)
    assert [e.report[0].shaft_frequency_source for e in events] == [ORDER_TRACKED] * 5
    # without one, the first window has no earlier estimate to tell a steady speed by
    without_speed = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None), mesh_signal(3.0), SpeedHistory())
    assert without_speed[0].unjudged == "the speed is changing"
    assert all(e.report[1] is None for e in events)  # no classifier: features only
    assert all(e.report[0].shaft_frequency == pytest.approx(FR) for e in events)


def test_the_baseline_is_learned_from_the_first_steady_windows():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None, baseline_windows=3)
    events = feed(monitor, mesh_signal(3.0), speed_history(3.0))
    ratios = [e.report[0].phase_area_ratio for e in events]
    assert all(math.isnan(r) for r in ratios[:3]) and all(map(math.isfinite, ratios[3:]))  # windows 1-3 teach it
    assert monitor.baseline.windows == 3 and ratios[4] > 0
    none = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None, baseline_windows=0)
    feed(none, mesh_signal(3.0), speed_history(3.0))
    assert none.baseline is None


def test_a_changing_speed_is_judged_in_orders_and_left_unjudged_without_a_speed_stream():
    history = SpeedHistory()
    ramp = 2 * math.pi * np.linspace(FR, 1.1 * FR, 3000)  # +10 % over 3 s: more than STEADY within a window
    history.add(Waveform(ramp[:, None], 1000.0, 0, ("rotor_speed",), ("rad/s",), 0))
    t = np.arange(60000) / RATE
    angle = 2 * math.pi * (FR * t + 0.1 * FR * t ** 2 / 6.0)  # the ramp's shaft angle
    signal = np.sin(21 * angle) + 0.1 * np.sin(22 * angle)  # a mesh line and a sideband, in orders
    events = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None), signal, history)
    assert STEADY == 0.01
    assert [e.unjudged for e in events] == [""] * 5
    assert all(e.report[0].shaft_frequency_source == ORDER_TRACKED for e in events)
    for e in events:  # each window's lines at orders 21 and 22 of its mean speed again, sideband 20 dB down
        mean = (FR * (1 + 0.1 * (e.window_start / RATE + 0.5) / 3.0))
        assert e.report[0].shaft_frequency == pytest.approx(mean, rel=1e-4)
        assert e.report[0].sideband_levels_db[1] == pytest.approx(-20.0, abs=0.2)
    blind = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None), signal, SpeedHistory())
    assert all(e.unjudged for e in blind)


def noise_classifier() -> FaultClassifier:
    """A classifier fitted on random features: every path of the monitor runs through it, its verdicts mean
    nothing."""
    return FaultClassifier(fit(np.random.default_rng(3).normal(size=(40, len(FEATURE_NAMES))),
                               [FaultLabel()] * 20 + [FaultLabel("root_fracture", 4)] * 20))


def test_a_flat_or_an_implausibly_large_channel_gets_no_verdict_that_names_it_while_the_shaft_turns():
    """A dead, disconnected or saturated accelerometer (every sample alike, or spanning less than FLAT_SPAN) while
    the shaft turns: its lines are all 0, every level a 0 / 0 (the detector stopped on a division by zero there);
    a machine at rest is named by its speed."""
    from fault_detector_node.analysis import FLAT_SPAN
    classifier = noise_classifier()
    for flat in (np.zeros(60000), np.full(60000, 3.0), 0.3 * FLAT_SPAN * mesh_signal(3.0)):
        events = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier), flat, speed_history(3.0))
        assert len(events) == 5 and all(e.report[1].verdict is VerdictKind.NO_DATA for e in events)
        assert all(e.report[1].summary.startswith("no verdict: flat signal: the window's 20000 samples span")
                   for e in events), events[0].report[1].summary
    # a stray block of 1e150 m/s^2 (its fourth moments overflowed Python's floats and stopped the detector)
    huge = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier), 1e150 * mesh_signal(3.0),
                speed_history(3.0))
    assert all(e.report[1].summary.startswith("no verdict: implausible signal: the window's samples reach")
               for e in huge), huge[0].report[1].summary
    # at rest the shaft's speed says more than the flat signal, be it a crawl, a standstill or a backward drift:
    # the machine at rest is one state, logged once
    for crawl in (0.01, 0.0, -0.002):
        resting = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier), np.zeros(60000),
                       speed_history(3.0, frequency=crawl))
        assert len(resting) == 5, crawl
        assert all(e.report[1].summary.startswith("no verdict: shaft too slow") for e in resting), crawl
    blind = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier), np.zeros(60000), SpeedHistory())
    assert all(e.report[1].summary.startswith("no verdict: flat signal") for e in blind)


def test_gaps_rewinds_rate_changes_and_missing_channels_are_reported():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    history = speed_history(10.0)
    signal = mesh_signal(0.5)
    assert feed(monitor, signal, history) == []
    gap = feed(monitor, signal[:100], history, first=10400)
    assert [e.problem for e in gap] == ["gap of 400 samples before sample 10400: the window restarts"]
    back = feed(monitor, signal[:100], history, first=5000)
    assert [e.problem for e in back] == ["stream went back by 5500 samples before sample 5000: the window restarts"]
    rate = feed(monitor, signal[:100], history, first=5100, rate=10000.0)
    assert [e.problem for e in rate] == ["sample rate changed from 20000 to 10000 Hz: analysis restarts"]
    missing = feed(monitor, signal[:100], history, first=5200, channel="gear_accel_y", rate=10000.0)
    assert [e.problem for e in missing] == ["block has no channel 'pinion_accel_y' (it has gear_accel_y)"]


def test_after_a_gap_the_next_window_starts_at_the_first_sample_after_it():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    history = speed_history(10.0)
    feed(monitor, mesh_signal(0.5), history)
    events = [e for e in feed(monitor, mesh_signal(1.2), history, first=30000) if not e.problem]
    assert [e.window_start for e in events] == [30000]


def test_a_shaft_frequency_outside_the_calibration_gives_no_verdict():
    classifier = FaultClassifier.load()
    low, high = classifier.shaft_frequency_range
    slow = 0.5 * low
    t = np.arange(int(3 * RATE)) / RATE
    signal = np.sin(2 * math.pi * 21 * slow * t)
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    events = feed(monitor, signal, speed_history(3.0, slow))
    verdicts = [e.report[1] for e in events]
    assert all(v.verdict is VerdictKind.NO_DATA for v in verdicts)
    assert verdicts[1].summary == (f"no verdict: shaft frequency {slow:.1f} Hz outside the calibrated "
                                   f"{low:.1f}-{high:.1f} Hz")
    assert events[1].unjudged.startswith("shaft frequency")
    assert monitor.baseline is None  # nothing judged, nothing learned


def test_the_speed_history_gives_a_window_s_mean_only_when_it_covers_most_of_it():
    history = SpeedHistory(keep=5.0)
    speed = 2 * math.pi * np.concatenate([np.full(1000, 20.0), np.full(1000, 30.0)])
    history.add(Waveform(speed[:, None], 1000.0, 0, ("rotor_speed",), ("rad/s",), 0))
    assert history.shaft_frequency(0.0, 1.0) == pytest.approx(20.0)
    assert history.shaft_frequency(0.5, 1.5) == pytest.approx(25.0)
    assert history.shaft_frequency(1.5, 2.25) is None  # 0.5 s of 0.75 s covered: under 80 %
    assert history.shaft_frequency(1.2, 2.0) == pytest.approx(30.0)
    later = np.full(1000, 2 * math.pi * 40.0)
    history.add(Waveform(later[:, None], 1000.0, 6000, ("rotor_speed",), ("rad/s",), 0))
    assert history.shaft_frequency(0.0, 1.0) is None  # older than keep: forgotten
    assert history.shaft_frequency(6.0, 7.0) == pytest.approx(40.0)


def test_a_report_has_exactly_the_fields_of_the_fault_report_message():
    classifier = FaultClassifier.load()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    events = feed(monitor, mesh_signal(2.0), speed_history(2.0))
    fields = report_fields(events[1])
    message = FaultReport(**fields)
    assert message.window_first_sample_index == 10000 and message.window_sample_count == 20000
    assert message.verdict == events[1].report[1].verdict.value
    assert list(message.sideband_orders) == [-6, -5, -4, -3, -2, -1, 1, 2, 3, 4, 5, 6]
    assert list(message.sideband_levels_db) == pytest.approx(
        [events[1].report[0].sideband_levels_db[k] for k in message.sideband_orders])
    assert message.shaft_frequency == pytest.approx(FR) and message.mesh_frequency == pytest.approx(21 * FR)
    assert not events[1].unjudged and message.healthy_distance == events[1].report[1].healthy_distance
    assert message.healthy_distance_threshold == classifier.threshold
    assert set(fields) == set(FaultReport.get_fields_and_field_types()) - {"header"}


def test_the_second_mesh_sidebands_count_orders_up_to_3_and_a_missing_second_mesh_counts_0():
    levels = {k: -float(abs(k)) * 10 for k in (-5, -4, -3, -2, -1, 1, 2, 3, 4, 5)}  # -10 ... -50 dB
    features = features_of([-30.0, -12.0, 3, 0.5, 0.6, 0.7, 15.0, 0.0, 0.9])
    features = WindowFeatures(**{**features.__dict__, "second_sideband_levels_db": levels, "second_mesh_level": 2.0,
                                 "mesh_level": 20.0})
    vector = feature_vector(features)
    assert vector[7] == pytest.approx(-20.0)  # mean of the orders 1-3 on both sides
    assert vector[6] == pytest.approx(20.0)  # 20 log10(20 / 2)
    empty = WindowFeatures(**{**features.__dict__, "second_sideband_levels_db": {}})
    assert feature_vector(empty)[7] == 0.0


def lda_posterior(classifier: FaultClassifier, vector) -> np.ndarray:
    """Linear discriminant analysis written out: softmax over -1/2 Mahalanobis^2 (pooled) + log prior."""
    z = (np.asarray(vector, dtype=float) - classifier.offset) / classifier.scale
    scores = np.array([-0.5 * (z - m) @ classifier.pooled_inverse @ (z - m) for m in classifier.means])
    scores = scores + classifier.log_priors
    weights = np.exp(scores - scores.max())
    return weights / weights.sum()


def test_the_type_confidence_is_the_lda_posterior_summed_over_the_type_s_stages():
    classifier = fit_model()
    a, b = np.array(CENTRES["root_fracture_2"], float), np.array(CENTRES["flank_fracture_2"], float)
    # a point on the line between the two centres where the posterior is neither 0.5 nor 1
    point = next(p for p in (a + t * (b - a) for t in np.linspace(0.45, 0.55, 401))
                 if 0.6 < lda_posterior(classifier, p)[1] + lda_posterior(classifier, p)[2] < 0.75)
    posterior = lda_posterior(classifier, point)
    verdict = classifier.classify(features_of(point))
    by_type = {}
    for label, p in zip(classifier.classes, posterior):
        by_type[label.fault_type] = by_type.get(label.fault_type, 0.0) + p
    assert 0.6 < max(by_type.values()) < 0.75
    assert verdict.verdict is VerdictKind.UNDETERMINED  # under the 0.8 type confidence
    assert verdict.confidence == pytest.approx(max(by_type.values()), rel=1e-9)
    assert verdict.healthy_distance == pytest.approx(classifier.healthy_distance(np.asarray(point)), rel=1e-12)
    first, second = sorted(by_type.items(), key=lambda item: -item[1])
    assert first[0] == "root_fracture"
    assert verdict.summary.startswith(f"fault; type undetermined ({first[0]} {first[1]:.2f}, "
                                      f"{second[0]} {second[1]:.2f}); distance {verdict.healthy_distance:.1f}")


def test_the_stage_shares_are_the_posteriors_within_the_type_even_when_the_type_is_not_certain():
    model = fitted(type_confidence=0.5)
    classifier = FaultClassifier(model)
    stages_midpoint = 0.5 * (np.array(CENTRES["root_fracture_2"], float) + np.array(CENTRES["root_fracture_4"], float))
    flank = np.array(CENTRES["flank_fracture_2"], float)
    # towards flank_fracture_2 until root_fracture holds only 60-75 % of the posterior
    point = next(p for p in (stages_midpoint + t * (flank - stages_midpoint) for t in np.linspace(0.4, 0.6, 801))
                 if 0.6 < lda_posterior(classifier, p)[1] + lda_posterior(classifier, p)[2] < 0.75)
    posterior = lda_posterior(classifier, point)  # classes: flank_fracture_2, root_fracture_2, _4
    p_type = posterior[1] + posterior[2]
    stages = sorted(((2, posterior[1] / p_type), (4, posterior[2] / p_type)), key=lambda item: -item[1])
    (stage, share), _ = stages
    # a stage is named when its share within the type reaches the stage confidence, and left open below it
    named = FaultClassifier(dict(model, stage_confidence=share - 0.01)).classify(features_of(point))
    assert named.verdict is VerdictKind.FAULT and (named.fault_type, named.stage) == ("root_fracture", stage)
    assert named.confidence == pytest.approx(p_type, rel=1e-9)
    undetermined = FaultClassifier(dict(model, stage_confidence=share + 0.01)).classify(features_of(point))
    assert (undetermined.fault_type, undetermined.stage) == ("root_fracture", 0)
    likely = ", ".join(f"stage {s}: {p:.2f}" for s, p in stages)
    assert undetermined.summary.startswith(f"root_fracture, stage undetermined ({likely}); distance")


def test_priors_weigh_the_classes():
    model = fitted()
    tilted = dict(model, priors=[0.02, 0.49, 0.49])  # flank_fracture_2 rare
    point = 0.5 * (np.array(CENTRES["root_fracture_2"]) + np.array(CENTRES["flank_fracture_2"]))
    verdict = FaultClassifier(tilted).classify(features_of(point))
    assert verdict.fault_type == "root_fracture" or verdict.verdict is VerdictKind.UNDETERMINED
    posterior = lda_posterior(FaultClassifier(tilted), point)
    assert posterior[0] < 0.1  # the rare class loses at the midpoint


def test_a_window_far_from_every_class_still_gets_a_finite_verdict():
    classifier = fit_model()
    far = np.array(CENTRES["root_fracture_4"], dtype=float) + 60.0
    verdict = classifier.classify(features_of(far))
    assert verdict.verdict in (VerdictKind.FAULT, VerdictKind.UNDETERMINED)
    assert math.isfinite(verdict.confidence)


def test_a_model_without_a_calibrated_range_takes_any_shaft_frequency():
    model = dict(fitted())
    model.pop("shaft_frequency_range_hz", None)
    assert FaultClassifier(model).shaft_frequency_range == (0.0, float("inf"))
    model["shaft_frequency_range_hz"] = [10.0, 40.0]
    assert FaultClassifier(model).shaft_frequency_range == (10.0, 40.0)


def test_label_refusals_say_what_a_label_is():
    for text in ("root_fracture_x", "_2", "pitting", "healthy_0"):
        with pytest.raises(ValueError, match=f"^a fault label is 'healthy' or '<fault_type>_<stage>', got '{text}'$"):
            FaultLabel.parse(text)
    with pytest.raises(ValueError, match="^unknown fault type 'pitting'; known: healthy, root_fracture, "
                                         "flank_fracture, interior_fatigue$"):
        FaultLabel("pitting", 1)


def test_a_window_is_cut_from_the_stream_exactly():
    from fault_detector_node.analysis import analyse_window

    signal = mesh_signal(1.5)
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    events = feed(monitor, signal, SpeedHistory())  # no speed stream: the samples analysed as they came
    expected, _ = analyse_window(signal[:20000], RATE)
    assert events[0].report[0].rms == expected.rms and events[0].report[0].kurtosis == expected.kurtosis


def test_a_gap_of_one_sample_is_a_gap():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    history = speed_history(10.0)
    feed(monitor, mesh_signal(0.01), history)
    assert [e.problem for e in feed(monitor, mesh_signal(0.01), history, first=201)] == [
        "gap of 1 samples before sample 201: the window restarts"]


def test_the_speed_history_covers_a_window_from_several_blocks():
    history = SpeedHistory()
    for first in range(0, 2000, 100):  # 0.1 s blocks
        history.add(Waveform(np.full((100, 1), 2 * math.pi * 25.0), 1000.0, first, ("rotor_speed",), ("rad/s",), 0))
    assert history.shaft_frequency(0.25, 1.25) == pytest.approx(25.0)


def test_no_data_verdicts_name_nothing():
    classifier = FaultClassifier.load()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    first = feed(monitor, mesh_signal(1.0), SpeedHistory())[0].report[1]  # no speed stream: no earlier estimate
    assert (first.verdict, first.fault_type, first.stage, first.confidence) == (VerdictKind.NO_DATA, "", 0, 0.0)
    assert math.isnan(first.healthy_distance) and first.summary == "no verdict: the speed is changing"


def classifier_for_mesh_signals() -> FaultClassifier:
    """A classifier whose healthy class is made of mesh_signal windows and whose one fault class is far off."""
    from fault_detector_node.analysis import analyse_window

    healthy = np.array([feature_vector(analyse_window(mesh_signal(1.0, seed), RATE, FR)[0]) for seed in range(40)])
    fault = healthy + np.array([20.0, 20.0, 4, 0.5, 0.5, 1.0, -10.0, 10.0, 1.0])
    labels = [FaultLabel()] * 40 + [FaultLabel("root_fracture", 3)] * 40
    return FaultClassifier(fit(np.concatenate([healthy, fault]), labels, margin=3.0))


def test_the_live_baseline_comes_from_the_first_three_steady_windows_that_look_healthy():
    classifier = classifier_for_mesh_signals()
    settings = AnalysisSettings(phase_cell=0.5)
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, settings, classifier)  # baseline_windows defaults to 3
    events = feed(monitor, mesh_signal(3.0), speed_history(3.0))
    assert [e.report[1].verdict for e in events] == [VerdictKind.HEALTHY] * 5
    assert monitor.baseline.windows == 3
    from fault_detector_node.analysis import learn_baseline

    expected = learn_baseline([mesh_signal(3.0)[s:s + 20000] for s in (0, 10000, 20000)], RATE, [FR] * 3,
                              settings)
    for name in ("displacement_std", "velocity_std", "phase_area", "residual_variance", "windows"):
        assert getattr(monitor.baseline, name) == pytest.approx(getattr(expected, name), rel=1e-12), name
    faulty = WindowMonitor(1.0, 0.5, CHANNEL, settings, classifier)
    feed(faulty, 20 * mesh_signal(3.0) + np.sin(2 * math.pi * 7 * FR * np.arange(60000) / RATE) * 30,
         speed_history(3.0))
    assert faulty.baseline is None  # nothing looked healthy


def test_model_file_problems_say_what_is_wrong(tmp_path):
    from fault_detector_node.classifier import ModelError

    (tmp_path / "text.json").write_text("not json")
    with pytest.raises(ModelError, match=f"^the classifier model {tmp_path / 'text.json'} is not JSON: Expecting"):
        FaultClassifier.load(tmp_path / "text.json")
    (tmp_path / "empty.json").write_text("{}")
    with pytest.raises(ModelError, match=f"^the classifier model {tmp_path / 'empty.json'} is incomplete or "
                                         r"malformed \(KeyError: 'feature_names'\)$"):
        FaultClassifier.load(tmp_path / "empty.json")


def test_a_missing_channel_names_the_ones_there_are():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    block = Waveform(np.zeros((10, 2)), RATE, 0, ("gear_accel_x", "gear_accel_y"), ("m/s^2",) * 2, 0)
    assert [e.problem for e in monitor.add(block, speed_history(1.0))] == [
        "block has no channel 'pinion_accel_y' (it has gear_accel_x, gear_accel_y)"]
    assert SpeedHistory().keep == 30.0


def speed_block(first: int, samples, run: int = 1, rate: float = 1000.0) -> Waveform:
    return Waveform(np.asarray(samples, float)[:, None], rate, first, ("rotor_speed",), ("rad/s",), 0, "", run)


def test_the_speed_history_starts_again_when_the_stream_goes_back_or_the_run_changes_and_is_bounded():
    history = SpeedHistory(keep=5.0, max_blocks=50)
    omega = 2 * math.pi * FR
    assert history.add(speed_block(0, np.full(1000, omega))) == ""
    assert history.add(speed_block(10**9, np.full(5, 3 * omega))) == ""  # a bogus jump ahead: kept for now
    problem = history.add(speed_block(1000, np.full(1000, omega)))
    assert problem.startswith("speed stream went back from 1000000.005 s to 1.000 s: speed history restarts")
    assert len(history) == 1 and history.shaft_frequency(1.0, 2.0) == pytest.approx(FR)
    assert history.add(speed_block(0, np.full(1000, omega / 2), run=2)) == (
        "speed stream of run 2 after run 1: speed history restarts")
    assert history.shaft_frequency(0.0, 1.0) == pytest.approx(FR / 2)
    for i in range(1, 200):
        history.add(speed_block(1000 + 5 * i, np.full(5, omega), run=2))
    assert len(history) == 50  # at most max_blocks, whatever the stamps


def test_a_shaft_too_slow_for_the_window_gets_a_report_with_no_verdict_and_the_time_domain_features():
    classifier = FaultClassifier.load()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    events = feed(monitor, mesh_signal(2.0), speed_history(2.0, 1.5))  # 1.5 revolutions a window
    assert events and all(e.report[1].verdict is VerdictKind.NO_DATA for e in events)
    assert events[0].unjudged.startswith("shaft too slow: 1.5 Hz makes 1.5 revolutions in the 1 s window")
    assert [(e.window_start, e.window_samples) for e in events] == [(0, 20000), (10000, 20000), (20000, 20000)]
    verdict = events[0].report[1]
    assert (verdict.fault_type, verdict.stage, verdict.confidence) == ("", 0, 0.0) and math.isnan(
        verdict.healthy_distance)
    assert verdict.summary == f"no verdict: {events[0].unjudged}" and events[0].signals is None
    features = events[0].report[0]
    assert features.rms == pytest.approx(np.std(mesh_signal(2.0)[:20000]), rel=1e-9)
    assert math.isnan(features.fm4) and features.sideband_levels_db == {}
    fields = report_fields(events[0])
    assert fields["summary"].startswith("no verdict: shaft too slow") and fields["sideband_levels_db"] == []


def test_a_speed_twice_the_truth_gives_no_verdict():
    """A gear's mesh line has harmonics: at twice the speed the claimed mesh line is the true second harmonic,
    strong over the floor; the true mesh line then lies halfway between the claimed harmonics and gives the speed
    away."""
    classifier = FaultClassifier.load()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    t = np.arange(int(3.0 * RATE)) / RATE
    signal = mesh_signal(3.0) + 0.5 * np.sin(2 * math.pi * 42 * FR * t)
    events = feed(monitor, signal, speed_history(3.0, 2 * FR))
    assert events[2].report[0].mesh_above_floor_db > 20.0  # the mesh-line test alone would pass it
    assert events[2].unjudged.startswith(f"the speed stream's {2 * FR:.2f} Hz does not fit the signal: the lines "
                                         "halfway between its mesh harmonics are as strong")
    assert events[2].report[1].verdict is VerdictKind.NO_DATA
    right = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    assert not any("does not fit" in e.unjudged for e in feed(right, mesh_signal(3.0), speed_history(3.0)))


def test_a_speed_stream_that_fitted_is_not_held_to_the_halfway_lines_while_it_goes_on_without_a_jump():
    """A broken tooth fills the lines between the mesh harmonics as a stream at twice the truth would: held to them
    from its first window, a stream that has fitted the comb and goes on without a jump cannot have doubled."""
    t = np.arange(int(6.0 * RATE)) / RATE
    filled = mesh_signal(6.0) + 0.8 * np.sin(2 * math.pi * 10.5 * FR * t)
    fresh = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    refused = feed(fresh, filled[:int(3.0 * RATE)], speed_history(3.0))
    assert refused and all("halfway between its mesh harmonics are as strong" in e.unjudged for e in refused)
    following = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    events = feed(following, np.concatenate([mesh_signal(3.0), filled[int(3.0 * RATE):]]), speed_history(6.0))
    assert len(events) == 11 and not any(e.unjudged for e in events)


def test_a_speed_half_the_truth_or_half_a_per_cent_off_gives_no_verdict():
    """At half the speed every odd member of the claimed comb is empty; 0.5 % off, the comb's best fit lies away
    from the claim by more than its lines resolve."""
    t = np.arange(int(3.0 * RATE)) / RATE
    signal = mesh_signal(3.0) + 0.3 * np.sin(2 * math.pi * 42 * FR * t) + 0.2 * np.sin(2 * math.pi * 63 * FR * t)
    for claimed, why in ((0.5 * FR, "its odd mesh harmonics are empty"), (1.005 * FR, "the mesh harmonics sit")):
        monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), FaultClassifier.load())
        events = feed(monitor, signal, speed_history(3.0, claimed))
        assert all(why in e.unjudged for e in events[1:]), [e.unjudged for e in events]
    right = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), FaultClassifier.load())
    assert not any(e.unjudged for e in feed(right, signal, speed_history(3.0))[1:])


def test_a_new_run_restarts_the_windows_and_a_rate_that_gives_no_window_is_ignored():
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    history = speed_history(3.0)
    signal = mesh_signal(1.5)
    events = [e for b in blocks(signal) for e in monitor.add(b, history)]
    assert [e.window_start for e in events if e.report] == [0, 10000]
    restarted = Waveform(signal[:100, None], RATE, 0, (CHANNEL,), ("m/s^2",), 0, "", 5)
    events = monitor.add(restarted, history)
    assert events[0].problem == "the drivetrain started run 5 (after run 0): the analysis restarts at its sample 0"
    slow = Waveform(signal[:10, None], 1.0, 0, (CHANNEL,), ("m/s^2",), 0, "", 5)
    assert monitor.add(slow, history)[0].problem == (
        "a 1 Hz stream gives 1 samples per 1 s window (the analysis takes 16 to 10000000): block ignored")
    assert monitor.rate == RATE  # the ignored block changed nothing


def test_a_window_s_view_holds_its_spectrum_around_the_mesh_line_its_tsa_and_its_phase_portrait():
    from drivetrain_interfaces.msg import WindowView
    from fault_detector_node.monitor import PHASE_POINTS, view_fields

    settings = AnalysisSettings()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, settings, None)
    event = next(e for e in feed(monitor, mesh_signal(1.0), speed_history(1.0)) if e.report)
    fields = view_fields(event, settings)
    assert set(fields) == set(WindowView.get_fields_and_field_types()) - {"header"}
    view = WindowView(**fields)  # the message takes every field as it is
    assert view.shaft_frequency == pytest.approx(FR, rel=1e-12) and view.mesh_frequency == pytest.approx(21 * FR)
    fm = event.report[0].mesh_frequency
    f = np.array(view.spectrum_frequency)
    assert f.min() >= fm - 8 * FR and f.max() <= fm + 8 * FR and f.max() - f.min() > 15 * FR
    assert abs(f[int(np.argmax(view.spectrum_amplitude))] - fm) <= 1.0  # the mesh line is the highest
    assert list(view.sideband_order) == list(range(-6, 7))
    k0 = list(view.sideband_order).index(0)
    assert view.sideband_amplitude[k0] == pytest.approx(event.report[0].mesh_level)
    assert view.sideband_frequency[k0 + 1] == pytest.approx(fm + FR)
    spectrum = event.signals["spectrum"]
    for k in (-2, 1, 3):
        assert view.sideband_amplitude[k0 + k] == spectrum.line(fm + k * FR)
    assert f.min() == spectrum.frequencies[spectrum.frequencies >= fm - 8 * FR][0]
    assert view.tsa_angle[1] == pytest.approx(2 * math.pi / settings.tsa_points)
    np.testing.assert_array_equal(view.tsa, event.signals["tsa"])
    assert len(view.tsa) == len(view.tsa_angle) == settings.tsa_points and view.tsa_angle[0] == 0.0
    assert 0 < len(view.phase_displacement) == len(view.phase_velocity) <= PHASE_POINTS
    assert view.window_first_sample_index == event.window_start


def test_a_speed_block_one_sample_into_the_last_is_the_stream_going_back_and_the_history_holds_12000_blocks():
    history = SpeedHistory()
    omega = 2 * math.pi * FR
    assert history.add(speed_block(0, np.full(1000, omega))) == ""
    assert history.add(speed_block(1000, np.full(10, omega))) == ""  # exactly where the last one ended
    assert history.add(speed_block(1009, np.full(10, omega))).startswith("speed stream went back")
    for i in range(12001):
        history.add(speed_block(2000 + i, [omega]))
    assert len(history) == 12000


def test_windows_are_judged_again_after_unanalysable_ones_and_without_a_classifier_none_gets_a_verdict():
    slow, fast = speed_history(2.0, 1.5), speed_history(4.0)
    calibrating = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    assert all(e.report[1] is None for e in feed(calibrating, mesh_signal(2.0), slow))
    judging = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    events = feed(judging, mesh_signal(2.0), slow) + feed(judging, mesh_signal(2.0), fast, first=40000)
    after = [e for e in events if e.report and e.window_start >= 40000]
    assert after and after[-1].unjudged == "" and after[-1].signals is not None


@pytest.mark.parametrize("rate, ignored", [(16.0, False), (15.0, True), (1e7, False), (1.0000001e7, True)])
def test_a_window_of_16_to_ten_million_samples_is_taken(rate, ignored):
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    block = Waveform(np.zeros((4, 1)), rate, 0, (CHANNEL,), ("m/s^2",), 0)
    problems = [e.problem for e in monitor.add(block, SpeedHistory())]
    assert any("block ignored" in p for p in problems) == ignored


def test_the_speed_misfit_refuses_past_each_threshold_and_says_by_how_much():
    from dataclasses import replace as with_fields

    from fault_detector_node.analysis import SpeedFit
    from fault_detector_node.monitor import (COMB_OFFSET, COMB_OVER_FLOOR_DB, COMB_OVER_HALFWAY_DB, ODD_COMB_DB,
                                             OFFSET_BINS, speed_misfit)
    at_limits = SpeedFit(COMB_OVER_FLOOR_DB, COMB_OVER_HALFWAY_DB, ODD_COMB_DB, COMB_OFFSET, COMB_OFFSET / OFFSET_BINS)
    assert speed_misfit(at_limits, FR) == ""  # each limit itself still fits
    cases = {"best_db": (COMB_OVER_FLOOR_DB - 0.5, f"no mesh harmonic of the speed stream's {FR:.2f} Hz stands "
                                                   "over the spectrum (6 dB)"),
             "over_halfway_db": (COMB_OVER_HALFWAY_DB - 0.5, "halfway between its mesh harmonics are as strong (10 "
                                                             "dB under them, 11 dB expected), as at twice the true "
                                                             "speed"),
             "odd_db": (ODD_COMB_DB - 0.5, "its odd mesh harmonics are empty (16 dB under the best, 15 dB at most "
                                           "expected), as at half the true speed"),
             "offset": (0.006, "the mesh harmonics sit 0.60 % away from it")}
    for field_name, (value, said) in cases.items():
        misfit = speed_misfit(with_fields(at_limits, **{field_name: value}), FR)
        assert said in misfit, (field_name, misfit)
    # where the lines resolve no better than two bins, those two bins are the limit
    assert speed_misfit(with_fields(at_limits, offset=0.004, resolved=0.0021), FR) == ""
    # a machine's own contrasts hold in place of the defaults, and none is held while a healthy period is declared
    weak = with_fields(at_limits, over_halfway_db=4.0)
    assert speed_misfit(weak, FR, 3.5) == "" and speed_misfit(weak, FR, -math.inf) == ""
    assert "(4 dB under them, 5 dB expected)" in speed_misfit(weak, FR, 5.0)
    lopsided = with_fields(at_limits, odd_db=-24.0)
    assert speed_misfit(lopsided, FR, odd_db=-27.0) == "" and speed_misfit(lopsided, FR, odd_db=-math.inf) == ""
    assert "(24 dB under the best, 21 dB at most expected)" in speed_misfit(lopsided, FR, odd_db=-21.0)


def test_a_machine_s_own_comb_contrast_is_its_declared_windows_lowest_less_a_margin_under_the_default():
    from fault_detector_node.monitor import COMB_MARGIN_DB, COMB_OVER_HALFWAY_DB, ODD_COMB_DB, declared_contrast
    assert declared_contrast([7.0, 5.0, math.nan, 9.0], COMB_OVER_HALFWAY_DB) == 5.0 - COMB_MARGIN_DB
    assert declared_contrast([COMB_OVER_HALFWAY_DB + COMB_MARGIN_DB, 30.0], COMB_OVER_HALFWAY_DB) is None
    assert declared_contrast([math.nan], COMB_OVER_HALFWAY_DB) is None and declared_contrast([], ODD_COMB_DB) is None
    assert declared_contrast([-24.0, -20.0], ODD_COMB_DB) == -24.0 - COMB_MARGIN_DB
    assert declared_contrast([-9.0, -2.0], ODD_COMB_DB) is None  # the default holds


@pytest.mark.parametrize("f0, rise", [(20.0, 8.0), (28.0, -8.0)])  # [Hz], [Hz/s]: 40 % faster, 29 % slower
def test_order_tracking_of_a_chirp_gives_the_steady_signal_of_its_mean_speed(f0, rise):
    from fault_detector_node.order_tracking import angle_grid

    t = np.arange(20000) / RATE
    angle = 2 * math.pi * (f0 * t + 0.5 * rise * t ** 2)
    signal = np.sin(21 * angle) + 0.3 * np.cos(7 * angle)
    speed_t = np.arange(0.0, 1.001, 0.001)
    grid = angle_grid(signal.shape[0], RATE, 0.0, speed_t, 2 * math.pi * (f0 + rise * speed_t))
    resampled, mean = grid.resample(signal), grid.mean_frequency
    assert mean == pytest.approx(f0 + 0.5 * rise * t[-1], rel=1e-9)
    steady = 2 * math.pi * mean * t
    np.testing.assert_allclose(resampled, np.sin(21 * steady) + 0.3 * np.cos(7 * steady), atol=1e-4)
    with pytest.raises(ValueError, match="^the shaft does not turn forward over the whole window$"):
        angle_grid(signal.shape[0], RATE, 0.0, speed_t, np.zeros_like(speed_t))


def test_declaring_the_machine_healthy_learns_its_baseline_from_the_next_windows_and_judges_against_it():
    from fault_detector_node.baseline import MachineBaseline

    classifier = classifier_for_mesh_signals()
    rough = 3 * mesh_signal(3.0) + np.sin(2 * math.pi * 20 * FR * np.arange(60000) / RATE)  # another machine
    calibrated = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier), rough, speed_history(3.0))
    assert all(e.report[1].verdict is not VerdictKind.HEALTHY for e in calibrated)
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    with pytest.raises(ValueError, match="^a baseline is learned from at least one window, got 0$"):
        monitor.declare_healthy(0)
    monitor.declare_healthy(1)
    monitor.declare_healthy(3)  # a restart: three from now
    assert monitor.learning == (0, 3)
    events = feed(monitor, rough, speed_history(3.0))
    assert [e.report[1].summary for e in events[:3]] == [
        f"no verdict: learning this machine's healthy baseline: window {k} of 3" for k in (1, 2, 3)]
    assert [e.report[1].verdict for e in events[:3]] == [VerdictKind.NO_DATA] * 3
    assert [e.learned is not None for e in events] == [False, False, True, False, False]
    learned = events[2].learned
    assert isinstance(learned, MachineBaseline) and monitor.learning is None
    assert monitor.machine == learned.features and monitor.baseline == learned.phase and learned.phase.windows == 3
    assert learned.features.shaft_frequency_range == pytest.approx((FR, FR), rel=1e-6)
    for e in events[3:]:  # judged against this machine: healthy, at its own distance
        features, verdict = e.report
        assert verdict.verdict is VerdictKind.HEALTHY
        assert verdict.healthy_distance == pytest.approx(
            classifier.healthy_distance(feature_vector(features), monitor.machine), rel=1e-12)
        assert verdict.healthy_distance != pytest.approx(classifier.healthy_distance(feature_vector(features)))


def test_a_machine_baseline_holds_within_ten_percent_of_the_speeds_it_was_learned_at():
    classifier = classifier_for_mesh_signals()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    monitor.declare_healthy(2)
    feed(monitor, mesh_signal(1.5), speed_history(1.5))
    assert monitor.machine is not None
    low, high = monitor.machine.speed_range()
    assert (low, high) == pytest.approx((0.9 * FR, 1.1 * FR), rel=1e-6)
    t = np.arange(40000) / RATE
    fast = 1.15 * FR
    signal = np.sin(2 * math.pi * 21 * fast * t) + 0.1 * np.sin(2 * math.pi * 22 * fast * t)
    later = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    later.use_baseline(monitor.machine_baseline)
    events = feed(later, signal, speed_history(2.0, fast))
    assert {e.report[1].summary for e in events} == {
        f"no verdict: shaft frequency {fast:.1f} Hz outside its baseline's {low:.1f}-{high:.1f} Hz"}


def test_the_speed_history_gives_the_samples_that_cover_a_span():
    history = speed_history(2.0)
    times, speeds = history.samples(0.5005, 0.9995)  # between samples: the ones either side come too
    assert times[0] == pytest.approx(0.5) and times[-1] == pytest.approx(1.0) and times.shape == (501,)
    on_grid = history.samples(0.5, 1.0)[0]
    assert on_grid[0] == pytest.approx(0.5) and on_grid[-1] == pytest.approx(1.0) and on_grid.shape == (501,)
    assert speeds == pytest.approx(2 * math.pi * FR)
    assert history.samples(-1.0, 0.001)[0][0] == 0.0 and history.samples(1.9995, 5.0)[0][-1] == pytest.approx(1.999)
    empty = SpeedHistory().samples(0.0, 1.0)
    assert empty[0].shape == (0,) and empty[1].shape == (0,)


def test_a_shaft_the_speed_stream_says_stands_still_is_not_order_tracked():
    history = SpeedHistory()
    history.add(Waveform(np.zeros((3000, 1)), 1000.0, 0, ("rotor_speed",), ("rad/s",), 0))
    events = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None), mesh_signal(3.0), history)
    assert [e.report[0].shaft_frequency_source for e in events] == ["signal"] * 5
    assert events[0].unjudged == "the speed is changing"


def test_without_a_speed_stream_a_window_is_judged_once_the_estimate_holds_from_the_last():
    t = np.arange(60000) / RATE
    clean = np.sin(2 * math.pi * 21 * FR * t) + 0.1 * np.sin(2 * math.pi * 22 * FR * t)
    events = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None), clean, SpeedHistory())
    assert [e.report[0].shaft_frequency_source for e in events] == ["signal"] * 5
    assert [e.unjudged for e in events] == ["the speed is changing", "", "", "", ""]
    sped_up = np.concatenate([clean[:20000], np.sin(2 * math.pi * 21 * 1.05 * FR * t[:40000])
                              + 0.1 * np.sin(2 * math.pi * 22 * 1.05 * FR * t[:40000])])
    changed = feed(WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None), sped_up, SpeedHistory())
    # 5 % faster from 1 s: a window reaching into the new speed is not judged, the ones after it are
    assert "the speed is changing" in {changed[1].unjudged, changed[2].unjudged} and changed[4].unjudged == ""


def test_every_window_of_any_finite_stream_gets_a_report_and_nothing_stops_the_monitor():
    """Odd but finite streams, each accelerometer signal with each speed stream and each current: every window
    gets a report (a verdict or the reason for none), no exception escapes. Such streams stopped the detector
    three times (a coasting motor's current, a flat channel, a stray block of 1e150)."""
    from fault_detector_node.monitor import current_history

    rng = np.random.default_rng(8)
    n, t = 44000, np.arange(44000) / RATE
    mesh = np.sin(2 * math.pi * 21 * FR * t) + 0.1 * rng.normal(size=n)
    accelerations = {"mesh": mesh, "spike": np.where(np.arange(n) % 7919 == 0, 1e6, 0.0), "square": np.sign(mesh),
                     "clipped": np.clip(mesh, -0.2, 0.2), "huge": 1e150 * mesh, "tiny": 1e-7 * mesh,
                     "step": np.where(t > 1.1, 5.0, 0.0), "flat": np.zeros(n)}
    w = 2 * math.pi * FR
    speeds = {"steady": np.full(2200, w), "reversed": np.full(2200, -w), "coasting": np.linspace(w, 0.0, 2200),
              "wild": w * (1 + rng.normal(size=2200)), "none": None}
    supply = np.sin(2 * math.pi * 60.0 * t)
    currents = {"supply": np.column_stack([supply] * 3), "zero": np.zeros((n, 3)), "huge": 1e200 * np.column_stack(
        [supply] * 3), "slow": np.column_stack([np.sin(2 * math.pi * 1.5 * t)] * 3), "none": None}
    classifier = noise_classifier()
    for (a, signal), (s, speed), (c, current) in itertools.product(accelerations.items(), speeds.items(),
                                                                   currents.items()):
        monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
        history, phases = SpeedHistory(), None if current is None else current_history(1.0)
        events = []
        for first in range(0, n, 100):
            if speed is not None:
                history.add(Waveform(speed[first // 20:first // 20 + 5, None], 1000.0, first // 20,
                                     ("rotor_speed",), ("rad/s",), 0))
            if phases is not None:
                phases.add(Waveform(current[first:first + 100], RATE, first, ("phase_a_current", "phase_b_current",
                                                                              "phase_c_current"), ("A",) * 3, 0))
            events += monitor.add(Waveform(signal[first:first + 100, None], RATE, first, (CHANNEL,), ("m/s^2",), 0),
                                  history, phases)
        events += monitor.flush(history, phases)
        reports = [e.report for e in events if e.report is not None]
        assert len(reports) == 3 and all(verdict is not None for _, verdict in reports), (a, s, c)


def test_the_features_type_a_fault_only_on_the_pair_they_were_calibrated_on():
    from fault_detector_node.classifier import Verdict
    from fault_detector_node.monitor import typed_where_calibrated
    typed = Verdict(VerdictKind.FAULT, "flank_fracture", 3, 0.97, 13.4, "flank_fracture stage 3; distance 13.4")
    paper, other = AnalysisSettings(), AnalysisSettings(pinion_teeth=16, wheel_teeth=16, tsa_points=768)
    assert typed_where_calibrated(typed, (21, 57), paper) is typed
    assert typed_where_calibrated(typed, None, other) is typed  # a model that does not say types on any pair
    untyped = typed_where_calibrated(typed, (21, 57), other)
    assert (untyped.verdict, untyped.fault_type, untyped.stage) == (VerdictKind.UNDETERMINED, "", 0)
    assert untyped.healthy_distance == 13.4 and untyped.summary.startswith(
        "fault; type undetermined: the features' fault types are calibrated on a 21/57-tooth pair, this one is 16/16")
    healthy = Verdict(VerdictKind.HEALTHY, "", 0, 0.9, 1.2, "features within the healthy range")
    assert typed_where_calibrated(healthy, (21, 57), other) is healthy


def test_a_fault_type_is_withheld_where_the_shaft_speeds_up_faster_than_the_types_were_calibrated_at():
    """A supply sweep's 5 % per second keeps the type; a start from rest (the window after the ramp shares samples
    with one that sped up 41 % per second) gives a fault of undetermined type; other verdicts pass unchanged."""
    from fault_detector_node.classifier import Verdict
    from fault_detector_node.monitor import RUNNING_ACCELERATION, typed_at_running_speed
    typed = Verdict(VerdictKind.FAULT, "root_fracture", 2, 0.89, 13.4, "root_fracture stage 2; distance 13.4")
    assert typed_at_running_speed(typed, 0.05) is typed and typed_at_running_speed(typed, -0.05) is typed
    assert typed_at_running_speed(typed, RUNNING_ACCELERATION) is typed
    for acceleration in (0.41, -0.41):
        untyped = typed_at_running_speed(typed, acceleration)
        assert (untyped.verdict, untyped.fault_type, untyped.stage) == (VerdictKind.UNDETERMINED, "", 0)
        assert untyped.healthy_distance == 13.4 and untyped.summary.startswith(
            "fault; type undetermined: the shaft speed changes by 41 % per second")
    healthy = Verdict(VerdictKind.HEALTHY, "", 0, 0.9, 1.2, "features within the healthy range")
    assert typed_at_running_speed(healthy, 0.41) is healthy


def test_the_monitor_withholds_the_type_in_the_windows_that_share_samples_with_a_start_up_ramp():
    """WindowMonitor._acceleration: the change per second between consecutive windows, and a window that shares
    samples with a faster-changing one takes that one's."""
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), None)
    monitor.rate = 1000.0
    ramp = [(0, 22.0), (500, 27.7), (1000, 29.6), (1500, 29.6), (2000, 29.6)]
    got = [monitor._acceleration(start, 1000, fr) for start, fr in ramp]
    assert got[0] == 0.0
    assert got[1] == pytest.approx((27.7 - 22.0) / 27.7 / 0.5)
    assert got[2] == pytest.approx(got[1])  # shares samples with the window that sped up more
    assert got[3] == pytest.approx((29.6 - 27.7) / 29.6 / 0.5)  # shares samples with the ramp's last window
    assert got[4] == 0.0
    assert monitor._acceleration(5000, 1000, 29.6) == 0.0  # not adjacent: nothing shared, no change measured


# --- the vote on the type --------------------------------------------------------------------------------
def _fault(fault_type: str, stage: int, confidence: float = 0.8):
    from fault_detector_node.classifier import Verdict
    return Verdict(VerdictKind.FAULT, fault_type, stage, confidence, 12.0, f"{fault_type} stage {stage} alone")


def test_the_vote_names_the_type_and_stage_most_of_the_last_windows_named():
    """Agreeing windows pass as they are; a window that names another type takes the majority's, its stage the one
    most of that type's windows named, its confidence the type's share times their mean confidence."""
    from fault_detector_node.type_vote import TypeVote
    vote = TypeVote(4)
    first = _fault("flank_fracture", 3, 0.9)
    assert vote.voted(first) is first
    assert vote.voted(_fault("flank_fracture", 3, 0.7)).stage == 3
    odd = vote.voted(_fault("root_fracture", 4, 0.95))
    assert (odd.verdict, odd.fault_type, odd.stage) == (VerdictKind.FAULT, "flank_fracture", 3)
    assert odd.confidence == pytest.approx(2 / 3 * 0.8) and odd.healthy_distance == 12.0
    assert odd.summary.startswith("flank_fracture stage 3 by the recent windows (2 of the last 3 windows that named "
                                  "a type named flank_fracture, 2 of them stage 3); this window alone: root_fracture")
    staged = vote.voted(_fault("flank_fracture", 4, 0.6))  # flank 3, 3, 4 and a root: stage 3 most
    assert (staged.fault_type, staged.stage) == ("flank_fracture", 3)
    # the window four back (flank 3, 0.9) no longer counts: flank 3, root 4, flank 4, root 4 tie; the last named wins
    tied = vote.voted(_fault("root_fracture", 4, 0.5))
    assert tied.fault_type == "root_fracture" and tied.stage == 4


def test_the_vote_leaves_what_names_no_type_and_forgets_it_in_time():
    """Healthy windows and faults of undetermined type pass unchanged and hold a judged window's place; a stage
    undetermined type counts for its type only; clearing forgets everything."""
    from fault_detector_node.classifier import Verdict
    from fault_detector_node.type_vote import TypeVote
    vote = TypeVote(3)
    vote.voted(_fault("root_fracture", 2))
    healthy = Verdict(VerdictKind.HEALTHY, "", 0, 0.9, 1.0, "features within the healthy range")
    untyped = Verdict(VerdictKind.UNDETERMINED, "", 0, 0.7, 14.0, "fault; type undetermined")
    assert vote.voted(healthy) is healthy and vote.voted(untyped) is untyped
    alone = _fault("interior_fatigue", 2)  # the root fracture three judged windows back is forgotten
    assert vote.voted(alone) is alone
    vote.clear()
    vote.voted(_fault("flank_fracture", 0))
    named = vote.voted(_fault("flank_fracture", 0))
    assert (named.fault_type, named.stage) == ("flank_fracture", 0)
    unstaged = vote.voted(_fault("root_fracture", 2))  # flank twice, no stage named: the flank without a stage
    assert (unstaged.fault_type, unstaged.stage) == ("flank_fracture", 0)
    assert unstaged.summary.startswith("flank_fracture, stage undetermined by the recent windows (2 of the last 3 "
                                       "windows that named a type named flank_fracture); this window alone: root")
    outvoted = vote.voted(_fault("root_fracture", 3))  # root 2 and 3 against flank: root, its last-named stage
    assert (outvoted.fault_type, outvoted.stage) == ("root_fracture", 3)
    with pytest.raises(ValueError, match="at least one window"):
        TypeVote(0)
    single = TypeVote(1)  # a vote of one window: each window as it names itself
    single.voted(_fault("root_fracture", 4))
    own = _fault("flank_fracture", 2)
    assert single.voted(own) is own


def test_the_monitor_forgets_the_types_it_voted_on_where_the_windows_stop_being_one_state():
    """A window that cannot be judged (here the declared healthy windows, which get no verdict) and a new baseline
    clear the vote, so a type named before them no longer outvotes what a later window names; so does a stream that
    restarts its windows."""
    classifier = classifier_for_mesh_signals()
    monitor = WindowMonitor(1.0, 0.5, CHANNEL, AnalysisSettings(), classifier)
    for _ in range(3):
        monitor.type_vote.voted(_fault("root_fracture", 4))
    monitor.declare_healthy(2)
    events = feed(monitor, mesh_signal(2.0), speed_history(2.0))
    assert any(e.learned is not None for e in events)
    flank = _fault("flank_fracture", 2)
    assert monitor.type_vote.voted(flank) is flank
    monitor.type_vote.voted(_fault("root_fracture", 4))
    monitor._restart_windows()  # a gap in the stream, or it went back
    assert len(monitor.type_vote) == 0
