"""The packaged drivetrains (presets): each loads, the paper_realistic one is the paper machine with imperfections
only, and the second machine, small_50hz, is checked as the paper's is: its mesh stiffness against ISO 6336-1,
its motor against its equivalent circuit, every fault stage's stiffness, and the detector's nameplate of it."""
import dataclasses
import math

import numpy as np
import pytest

from drivetrain_model.description import DrivetrainDescription, load, preset_names
from drivetrain_model.drivetrain import CoupledDrivetrain
from drivetrain_model.faults import ALL_FAULTS, Fault
from drivetrain_model.geometry import MeshGeometry
from drivetrain_model.induction_motor import steady_state_slip
from drivetrain_model.inverter import phase_peak_voltage
from drivetrain_model.mesh_stiffness import PairStiffnessModel, iso6336_single_stiffness, mesh_stiffness
from drivetrain_model.parameters import GearErrors, LoadFluctuation, SensorParameters
from fault_detector_node.analysis import AnalysisSettings
from fault_detector_node.machine import Nameplate, read_nameplate

SMALL = load("small_50hz")


def test_the_presets_are_the_paper_machine_its_realistic_twin_and_a_second_machine():
    assert {"paper", "paper_realistic", "small_50hz"} <= set(preset_names())
    paper, realistic = load("paper"), load("paper_realistic")
    assert realistic.drivetrain.pair == paper.drivetrain.pair and realistic.drivetrain.motor == paper.drivetrain.motor
    assert dataclasses.replace(realistic.drivetrain, errors=GearErrors(), load=LoadFluctuation()) == paper.drivetrain
    assert paper.drivetrain.errors.ideal and not realistic.drivetrain.errors.ideal
    assert paper.sensor == SensorParameters() and len(realistic.sensor.housing_modes) == 3
    assert SMALL.drivetrain.errors.ideal and SMALL.sensor == SensorParameters()


def test_the_second_machine_differs_in_every_main_figure():
    paper, small = DrivetrainDescription().drivetrain, SMALL.drivetrain
    for get in (lambda c: c.pair.pinion.teeth, lambda c: c.pair.gear.teeth, lambda c: c.pair.pinion.module,
                lambda c: c.pair.face_width, lambda c: c.inverter.rated_frequency, lambda c: c.motor.rated_power,
                lambda c: c.inverter.carrier_frequency, lambda c: c.inverter.rated_voltage,
                lambda c: c.motor.pole_pairs):
        assert get(small) != get(paper)


def test_the_second_machine_s_mesh_stiffness_against_iso_6336():
    """As for the paper's pair (tests/test_mesh_stiffness.py): the single-pair stiffness per face width within
    the order of ISO 6336-1's c', and the mean mesh stiffness against c_gamma_alpha as the paper pair has it."""
    pair = SMALL.drivetrain.pair
    mesh = MeshGeometry(pair)
    s = np.linspace(mesh.s_start, mesh.s_end, 400)
    single_zone = (s > mesh.s_end - mesh.base_pitch) & (s < mesh.s_start + mesh.base_pitch)
    ratio = PairStiffnessModel(pair).stiffness(s)[single_zone].max() / pair.face_width / iso6336_single_stiffness(pair)
    assert 0.5 < ratio < 1.5

    def mean_over_iso(p):
        c_gamma_alpha = iso6336_single_stiffness(p) * (0.75 * MeshGeometry(p).contact_ratio + 0.25)
        return mesh_stiffness(p).stiffness.mean() / p.face_width / c_gamma_alpha
    assert mean_over_iso(pair) == pytest.approx(mean_over_iso(DrivetrainDescription().drivetrain.pair), rel=0.05)


@pytest.mark.parametrize("fault", ALL_FAULTS, ids=[f.label for f in ALL_FAULTS])
def test_every_fault_stage_of_the_second_machine_softens_the_mesh(fault):
    pair, healthy = SMALL.drivetrain.pair, mesh_stiffness(SMALL.drivetrain.pair).stiffness
    stiffness = mesh_stiffness(pair, SMALL.cracks.of(fault)).stiffness
    assert np.all(stiffness <= healthy * (1 + 1e-9))
    assert (stiffness.mean() < healthy.mean()) == (fault != Fault())


def steady_speed(config, load: float, supply: float) -> float:
    """The shaft speed [rpm] after 2 s on an ideal sinusoidal supply, started at the supply frequency."""
    sine = dataclasses.replace(config, inverter=dataclasses.replace(config.inverter, pwm=False))
    drive = CoupledDrivetrain(sine, Fault(), load, supply, start_from_standstill=False)
    drive.advance(int(2.0 * config.integration_rate))
    return float(drive.advance(int(0.5 * config.integration_rate)).pinion_speed.mean()) * 60 / (2 * math.pi)


def test_the_second_machine_s_motor_runs_at_its_equivalent_circuit_s_speed():
    """On its 50 Hz drive, at no load and at the rated torque; and the measured circuit against the motor's own
    60 Hz, 220 V nameplate (860 rpm), which it misses by 1.3 % (docs/model_parameters.md)."""
    config = SMALL.drivetrain
    motor, inverter = config.motor, config.inverter
    f = inverter.rated_frequency
    no_load = steady_speed(config, 0.0, f)
    assert no_load == pytest.approx(60 * f / motor.pole_pairs, rel=0.005)
    line_voltage = phase_peak_voltage(inverter, f) / math.sqrt(2 / 3)
    slip = steady_state_slip(motor, line_voltage, f, motor.rated_torque)
    circuit = (1 - slip) * 60 * f / motor.pole_pairs
    rated = steady_speed(config, config.rated_load_torque, f)
    nameplate = (1 - steady_state_slip(motor, 220.0, 60.0, motor.rated_torque)) * 3600 / motor.pole_pairs
    print(f"small_50hz: dq model {rated:.1f} rpm, equivalent circuit {circuit:.1f} rpm at 50 Hz; the circuit at the "
          f"60 Hz nameplate {nameplate:.1f} rpm, the nameplate {motor.rated_speed * 60 / (2 * math.pi):.0f} rpm")
    assert rated == pytest.approx(circuit, rel=0.002)
    assert nameplate == pytest.approx(motor.rated_speed * 60 / (2 * math.pi), rel=0.015)


@pytest.mark.parametrize("name", preset_names())
def test_the_detector_reads_each_preset_s_nameplate_as_the_simulator_does(name):
    config = load(name).drivetrain
    assert read_nameplate(name) == Nameplate(config.pair.pinion.teeth, config.pair.gear.teeth, config.motor.pole_pairs,
                                             config.inverter.carrier_frequency, config.inverter.rated_frequency)


def test_the_detector_reads_a_description_based_on_another_as_the_simulator_does(tmp_path):
    machine = tmp_path / "machine.yaml"
    machine.write_text("based_on: small_50hz_realistic\ndrivetrain:\n  inverter: {carrier_frequency: 4.0e3}\n")
    config = load(str(machine)).drivetrain
    assert read_nameplate(str(machine)) == Nameplate(25, 73, 4, 4000.0, 50.0)
    assert config.inverter.carrier_frequency == 4000.0 and config.pair.pinion.teeth == 25
    (tmp_path / "beside.yaml").write_text("based_on: machine.yaml\n")  # found beside it, wherever the reader runs
    assert read_nameplate(str(tmp_path / "beside.yaml")) == read_nameplate(str(machine))
    machine.write_text(f"based_on: {machine}\n")
    with pytest.raises(ValueError, match=rf"^drivetrain {machine}: based_on: {machine} -> {machine} does not end"):
        read_nameplate(str(machine))
    machine.write_text("based_on: no_such_machine\n")
    with pytest.raises(ValueError, match=rf"^drivetrain {machine}: based_on: drivetrain no_such_machine: neither a "
                                         "preset"):
        read_nameplate(str(machine))


def test_the_detector_reads_a_partial_description_file_with_the_paper_s_values_for_the_rest(tmp_path):
    machine = tmp_path / "machine.yaml"
    machine.write_text("drivetrain:\n  motor: {pole_pairs: 3}\n  inverter:\n    carrier_frequency: 4.0e3\n")
    assert read_nameplate(str(machine)) == Nameplate(21, 57, 3, 4000.0, 60.0)
    assert load(str(machine)).drivetrain.inverter.carrier_frequency == 4000.0  # 4.0e3 is a number to both
    settings = read_nameplate("small_50hz").settings()
    assert settings.pinion_teeth == 25 and settings.tsa_points % 25 == 0 and settings.carrier_frequency == 5000.0
    assert settings.wheel_teeth == 73
    assert settings.shaft_range == pytest.approx((8.0 * 12.5 / 30, 40.0 * 12.5 / 30))  # 50 Hz, 8 poles: 12.5 Hz
    assert read_nameplate("paper").settings() == AnalysisSettings()  # the paper machine's settings unchanged
    machine.write_text("drivetrain:\n  pair:\n    pinion: {teeth: many}\n")
    with pytest.raises(ValueError, match=r"drivetrain\.pair\.pinion\.teeth: expected a number, got 'many'"):
        read_nameplate(str(machine))


def received(blocks) -> float:
    """The simulated time [s] the samples of a stream's received messages span."""
    return sum(b.samples.shape[0] for b in blocks) / blocks[0].sample_rate if blocks else 0.0


@pytest.fixture(scope="module")
def graph():
    """motor_node and gear_sim_node started with drivetrain:=small_50hz, as the launch file starts them."""
    from drivetrain_lab.graph import (Collector, fresh_domain, get_parameters, reached, set_parameters,
                                      start_node, stop)
    domain = fresh_domain()
    collector = Collector(domain)
    motor = start_node("motor_node", domain, drivetrain="small_50hz", real_time_factor=0.0)
    gear = start_node("gear_sim_node", domain, drivetrain="small_50hz")
    try:
        # 1.5 s of both streams as received (a subscriber may join after the first messages), each past 4.5 s, so
        # past the 2 s supply ramp: the speed stream may arrive after the accelerometer blocks it covers
        assert collector.wait_for(lambda c: received(c.accel) > 1.5 and received(c.motor_speed) > 1.5 and
                                  min(reached(c.accel), reached(c.motor_speed)) >= 4.5, 180), "no accelerometer data"
        with collector.lock:
            before = dict(accel=list(collector.accel), speed=list(collector.motor_speed))  # all at the rated 50 Hz
        refused = set_parameters("/gear_sim_node", domain, load_noise_bandwidth=0.0)
        ripple = set_parameters("/gear_sim_node", domain, load_ripple_amplitude=3.0, load_ripple_frequency=60.0)
        defaults = get_parameters("/gear_sim_node", ["load_torque", "output_sample_rate"], domain)
        profile = set_parameters("/motor_node", domain, supply_profile="'0:50, 0.4:40'")
        bad_profile = set_parameters("/motor_node", domain, supply_profile="'0:50, 0.4:400'")
        with collector.lock:
            start = collector.motor_speed[-1].next_sample_index
        assert collector.wait_for(lambda c: c.motor_speed[-1].next_sample_index > start + 2500, 180)
        with collector.lock:
            yield dict(before=before, refused=refused, ripple=ripple, profile=profile,
                       bad_profile=bad_profile, defaults=defaults, profile_start=start,
                       accel=list(collector.accel), keyphasor=list(collector.keyphasor),
                       speed=list(collector.motor_speed), descriptions=list(collector.descriptions))
    finally:
        stop(motor), stop(gear)
        collector.close()


def test_the_gears_run_at_the_second_machine_s_mesh_frequency(graph):
    """300.5 Hz at the rated 12.02 Hz of the 8-pole motor on 50 Hz."""
    accel, speed = graph["before"]["accel"], graph["before"]["speed"]
    start = max(3.0, *(b[0].first_sample_index / b[0].sample_rate for b in (accel, speed)))  # settled
    blocks = [b for b in accel if b.first_sample_index / b.sample_rate >= start]
    rate = blocks[0].sample_rate
    samples = np.concatenate([b.samples[:, 1] for b in blocks])[:int(rate)]  # 1 s
    assert samples.size == int(rate)
    window = np.hanning(samples.size)
    spectrum = np.abs(np.fft.rfft((samples - samples.mean()) * window))
    freqs = np.fft.rfftfreq(samples.size, 1.0 / rate)
    speed = np.concatenate([b.samples[:, 0] for b in speed
                            if start <= b.first_sample_index / b.sample_rate < start + 1.0])
    mesh = SMALL.drivetrain.pair.pinion.teeth * speed.mean() / (2 * math.pi)
    near = (freqs > 0.9 * mesh) & (freqs < 1.1 * mesh)
    assert freqs[near][np.argmax(spectrum[near])] == pytest.approx(mesh, abs=1.5)
    assert mesh == pytest.approx(300.5, rel=0.01)  # describe's rated figure
    assert graph["defaults"]["load_torque"] == pytest.approx(SMALL.drivetrain.rated_load_torque)


def test_the_key_phasor_comes_with_every_accelerometer_block(graph):
    accel = {(b.first_sample_index, b.samples.shape[0]) for b in graph["accel"]}
    pulses = {(b.first_sample_index, b.samples.shape[0]) for b in graph["keyphasor"]}
    assert len(accel) > 100 and len(accel - pulses) <= 2  # the last one or two may still be on their way
    assert all(set(np.unique(b.samples)) <= {0.0, 1.0} for b in graph["keyphasor"])


def test_the_simulated_description_is_published_latched(graph):
    from drivetrain_model.description import parse
    assert graph["descriptions"] and parse(graph["descriptions"][-1].data) == SMALL


def test_the_load_fluctuation_changes_at_runtime_and_a_bad_one_is_refused(graph):
    assert graph["ripple"]["successful"], graph["ripple"]
    assert not graph["refused"]["successful"]
    assert "random_bandwidth must be positive" in graph["refused"]["reason"]


def test_a_supply_profile_moves_the_supply_and_a_bad_one_is_refused(graph):
    assert graph["profile"]["successful"], graph["profile"]
    assert not graph["bad_profile"]["successful"] and "supply frequency must lie in [0, 100]" in \
        graph["bad_profile"]["reason"]
    speed = np.concatenate([b.samples[:, 0] for b in graph["speed"]
                            if b.first_sample_index >= graph["profile_start"] + 1500])
    # 40 Hz on the 8-pole motor: 600 rpm synchronous, less its slip
    assert speed.mean() * 60 / (2 * math.pi) == pytest.approx(600 * (1 - 0.04), rel=0.02)
