"""The detector on gear vibration from outside the twin: Kahraman and Singh's spur pair with a cracked tooth
(drivetrain_lab.outside_model), recorded as bags and replayed through the detector's replay path."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import resample_poly

from drivetrain_lab import outside_model
from drivetrain_lab.machine_evaluation import ALARMS
from drivetrain_lab.outside_evaluation import CHANNEL, CRACKED, RATE, description, noise_rms, write_recording
from drivetrain_lab.outside_model import OutsidePair, transmission_error_acceleration
from drivetrain_ros import topics
from drivetrain_ros.waveform import Waveform
from fault_detector_node.classifier import FaultClassifier
from fault_detector_node.labels import FaultLabel, VerdictKind
from fault_detector_node.machine import nameplate_of
from fault_detector_node.monitor import SpeedHistory, WindowMonitor
from fault_detector_node.replay import replay

PAIR = OutsidePair()
DECLARED = 30  # windows: enough for the tooth trend's 5- and 10-window horizons


def test_the_pair_s_published_values_give_its_frequencies():
    assert PAIR.natural_frequency == pytest.approx(40647, rel=1e-4)  # sqrt(3.8e8 N/m / 0.23 kg)
    assert PAIR.shaft_frequency * PAIR.teeth == pytest.approx(3234.6, rel=1e-4)  # 0.5 omega_n, the mesh
    with pytest.raises(ValueError, match="stiffness loss"):
        transmission_error_acceleration(PAIR, 0.1, 1.0)


@pytest.mark.parametrize("loss", [0.0, 0.13])
def test_the_fixed_step_integration_agrees_with_scipy_s_adaptive_runge_kutta(loss):
    """The same equation by scipy's RK45 at a tolerance far below the signal, sampled at the same instants and
    decimated alike: the recorded signal is the model's, not the integrator's."""
    seconds, wn = 0.02, PAIR.natural_frequency
    fine = RATE * outside_model.OVERSAMPLING
    dropped = int(round(outside_model.SETTLE * fine))
    instants = np.arange(1, dropped + int(round(seconds * fine)) + 1) * (wn / fine)  # [-] after each sample's steps
    args = outside_model.equation_arguments(PAIR, loss)
    accel = outside_model._acceleration.py_func

    solution = solve_ivp(lambda t, y: (y[1], accel(t, y[0], y[1], *args)), (0.0, instants[-1]), (0.0, 0.0),
                         t_eval=instants, rtol=1e-10, atol=1e-12, max_step=0.1)
    reference = np.array([accel(t, x, v, *args) for t, x, v in zip(instants, *solution.y)])
    reference = resample_poly(reference[dropped:], 1, outside_model.OVERSAMPLING) * PAIR.acceleration_scale
    ours = transmission_error_acceleration(PAIR, seconds, loss)
    assert ours.shape == reference.shape
    assert np.max(np.abs(ours - reference)) < 1e-3 * np.std(reference), np.max(np.abs(ours - reference))


def test_a_cracked_tooth_of_an_outside_machine_is_detected_against_its_declared_baseline(tmp_path):
    """Told only its teeth (the description in the bag) and given its first healthy windows, the detector judges
    the outside machine's later healthy windows healthy and every window of its cracked tooth (the workflow's 13 %
    stiffness loss) a fault, of a type the twin's features do not tell on this pair. Undeclared, it refuses the
    true speed: the pair's second mesh harmonic, on its resonance, stands 24 dB over the odd ones, as a speed stream
    at half the truth would make it look."""
    noise = noise_rms(PAIR, 20.0)
    write_recording(tmp_path / "healthy", PAIR, 0.0, 30.0, noise, seed=1)
    write_recording(tmp_path / "cracked", PAIR, 0.13, 8.0, noise, seed=2)
    undeclared = replay(str(tmp_path / "healthy")).reports
    assert undeclared and all("its odd mesh harmonics are empty" in r["summary"] for r in undeclared)
    own = replay(str(tmp_path / "healthy"), declare_healthy=DECLARED)
    assert own.baseline is not None and own.truth == [(0, FaultLabel())]
    assert own.baseline.features.odd_comb_db < -20.0
    judged = [r for r in own.reports if r["verdict"] != VerdictKind.NO_DATA.value]
    assert len(judged) == len(own.reports) - DECLARED == 29
    assert all(r["verdict"] == VerdictKind.HEALTHY.value for r in judged), [r["summary"] for r in judged]
    cracked = replay(str(tmp_path / "cracked"), baseline=own.baseline)
    assert cracked.truth == [(0, CRACKED)]
    assert len(cracked.reports) == 15 and all(r["verdict"] in ALARMS for r in cracked.reports), \
        [r["summary"] for r in cracked.reports]
    # the features' fault types are the twin's pair's: on this one they name none
    assert all(r["fault_type"] == "" for r in cracked.reports), [r["summary"] for r in cracked.reports]
    assert any("calibrated on a 21/57-tooth pair, this one is 16/16" in r["summary"] for r in cracked.reports)

    # the machine's own odd contrast still tells a speed stream at half the truth
    signal = transmission_error_acceleration(PAIR, 3.0) + np.random.default_rng(3).normal(0.0, noise, int(3 * RATE))
    monitor = WindowMonitor(1.0, 0.5, topics.ACCELERATION_CHANNELS[CHANNEL], nameplate_of(description(PAIR)).settings(),
                            FaultClassifier.load())
    monitor.use_baseline(own.baseline)
    half = SpeedHistory()
    half.add(Waveform(np.full((3000, 1), math.pi * PAIR.shaft_frequency), 1000.0, 0, ("rotor_speed",), ("rad/s",), 0))
    samples = np.zeros((signal.shape[0], len(topics.ACCELERATION_CHANNELS)))
    samples[:, CHANNEL] = signal
    events = monitor.add(Waveform(samples, RATE, 0, topics.ACCELERATION_CHANNELS,
                                  ("m/s^2",) * len(topics.ACCELERATION_CHANNELS), 0), half)
    assert events and all("as at half the true speed" in e.unjudged for e in events), [e.unjudged for e in events]
