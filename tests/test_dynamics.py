"""Inverter, induction motor and 6-DOF gear pair, against independent numbers and the paper."""
import dataclasses
import functools
import math

import numpy as np
import pytest

from drivetrain_model.sampling import AntiAliasedSampler
from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.drivetrain import CoupledDrivetrain, GearPair
from drivetrain_model.faults import Fault
from drivetrain_model.gear_dynamics import TH1, TH2
from drivetrain_model.induction_motor import MotorModel, ShaftMeasurement, steady_state_slip
from drivetrain_model.inverter import phase_peak_voltage
from drivetrain_model.parameters import DrivetrainConfig, InverterParameters, MotorParameters, SensorParameters
from fault_detector_node.spectrum import amplitude_spectrum

CONFIG = DrivetrainConfig()
RATED_MOTOR_TORQUE = CONFIG.motor.rated_torque
SINE = dataclasses.replace(CONFIG, inverter=InverterParameters(pwm=False))
OUTPUT_RATE = SensorParameters().output_rate
Z1, Z2 = CONFIG.pair.pinion.teeth, CONFIG.pair.gear.teeth


@dataclasses.dataclass
class Record:
    """One second of steady state: fine-step outputs, accelerometer samples and the shaft rotations."""

    fine: object
    accel: np.ndarray
    pinion_turn: float
    gear_turn: float
    config: DrivetrainConfig

    @property
    def shaft_frequency(self) -> float:
        return float(self.fine.pinion_speed.mean() / (2 * math.pi))


def steady_record(config=CONFIG, fault=Fault(), load=None, settle=3.5, record=1.0, standstill=True,
                  then_fault=None):
    """Start up (frequency and load ramps), settle, record; optionally switch the fault and record again."""
    rate = config.integration_rate
    drive = CoupledDrivetrain(config, fault, load, start_from_standstill=standstill)
    sensor = AntiAliasedSampler(rate, OUTPUT_RATE, 4)
    sensor.process(drive.advance(int(settle * rate)).accelerations)
    records = []
    for next_fault in (None, then_fault):
        if next_fault is not None:
            drive.set_fault(next_fault)
            sensor.process(drive.advance(int(0.5 * rate)).accelerations)
        th1, th2 = drive.state[TH1], drive.state[TH2]
        fine = drive.advance(int(record * rate))
        records.append(Record(fine, sensor.process(fine.accelerations), drive.state[TH1] - th1,
                              drive.state[TH2] - th2, config))
        if then_fault is None:
            break
    return records if then_fault is not None else records[0]


@functools.lru_cache(maxsize=None)
def rated_pwm():
    """Inverter-fed, rated load, healthy, then TRF stage 4 on the same run."""
    return steady_record(then_fault=Fault("root_fracture", 4))


# --- motor against its steady-state equivalent circuit -------------------------------------------------
def equivalent_circuit_speed(shaft_torque: float, motor=MotorParameters(), line_voltage=460.0, f=60.0) -> float:
    """Steady speed [rpm] of the T-equivalent circuit at a shaft torque (friction added), solved for slip."""
    return (1 - steady_state_slip(motor, line_voltage, f, shaft_torque)) * 60 * f / motor.pole_pairs


def test_no_load_speed_on_a_sine_supply_is_within_half_a_percent_of_1800_rpm():
    rec = steady_record(SINE, load=0.0, settle=1.5, record=0.5, standstill=False)
    rpm = rec.shaft_frequency * 60
    assert rpm == pytest.approx(1800.0, rel=0.005)


def test_rated_speed_agrees_with_the_equivalent_circuit():
    rec = steady_record(SINE, load=CONFIG.rated_load_torque, settle=2.5, record=0.5, standstill=False)
    rpm = rec.shaft_frequency * 60
    expected = equivalent_circuit_speed(RATED_MOTOR_TORQUE)
    print(f"dq model {rpm:.2f} rpm, equivalent circuit {expected:.2f} rpm, nameplate 1760 rpm")
    assert rpm == pytest.approx(expected, rel=0.002)


# --- inverter ------------------------------------------------------------------------------------------
def test_inverter_fed_torque_carries_fc_pm_3f1_far_above_fc_pm_f1():
    rec = rated_pwm()[0]
    torque = amplitude_spectrum(rec.fine.motor_torque, CONFIG.integration_rate)
    strong = min(torque.line(2320.0), torque.line(2680.0))
    weak = max(torque.line(2440.0), torque.line(2560.0))
    print(f"torque lines: f_c-3f_1 {torque.line(2320.0):.3g}, f_c+3f_1 {torque.line(2680.0):.3g}, "
          f"f_c-f_1 {torque.line(2440.0):.3g}, f_c+f_1 {torque.line(2560.0):.3g} N m")
    assert strong > 1000 * weak


def test_phase_voltage_follows_the_v_f_law():
    inverter = InverterParameters()
    assert phase_peak_voltage(inverter, 60.0) == pytest.approx(375.6, abs=0.1)
    assert phase_peak_voltage(inverter, 0.0) == pytest.approx(20 * math.sqrt(2 / 3))


# --- start-up and the gear pair ------------------------------------------------------------------------
def test_startup_settles_with_force_balance_and_the_tooth_ratio():
    rec = rated_pwm()[0]
    speed = rec.fine.pinion_speed
    assert speed.std() / speed.mean() < 2e-3  # settled: only the mesh ripple is left
    mesh_torque = rec.fine.mesh_force.mean() * CONFIG.pair.gear.base_radius
    assert mesh_torque == pytest.approx(CONFIG.rated_load_torque, rel=0.01)
    assert -rec.gear_turn / rec.pinion_turn == pytest.approx(Z1 / Z2, rel=1e-6)


def test_healthy_spectrum_has_mesh_lines_at_21_fr1_and_the_inverter_lines():
    rec = rated_pwm()[0]
    spectrum = amplitude_spectrum(rec.accel[:, 1], OUTPUT_RATE)  # pinion y
    located = amplitude_spectrum(rec.accel[:, 1], OUTPUT_RATE, window="hann")  # a sharp peak to locate
    fm = Z1 * rec.shaft_frequency
    for harmonic in (1, 2):
        peak = located.peak_frequency(harmonic * fm, search_bins=3)
        assert abs(peak - harmonic * fm) <= spectrum.resolution
        assert spectrum.line(harmonic * fm) > 100 * spectrum.floor(harmonic * fm, 60, 8)
    for line in (2320.0, 2680.0):
        assert spectrum.line(line) > 30 * spectrum.floor(line, 60, 8), line


def test_root_fracture_stage4_raises_the_sidebands_well_above_healthy():
    healthy, broken = rated_pwm()
    s_h = amplitude_spectrum(healthy.accel[:, 1], OUTPUT_RATE)
    s_b = amplitude_spectrum(broken.accel[:, 1], OUTPUT_RATE)
    fr_h, fr_b = healthy.shaft_frequency, broken.shaft_frequency
    for k in range(1, 6):
        for side in (-1, 1):
            h = s_h.line(Z1 * fr_h + side * k * fr_h)
            b = s_b.line(Z1 * fr_b + side * k * fr_b)
            assert b > 100 * h, (k, side, h, b)  # +40 dB
    assert broken.fine.mesh_force.min() == 0.0  # the broken tooth's single-pair zone loses contact


def test_halving_the_step_changes_the_line_amplitudes_by_under_2_percent():
    fine = steady_record(dataclasses.replace(CONFIG, integration_rate=200e3))
    coarse = rated_pwm()[0]
    levels = []
    for rec in (coarse, fine):
        spectrum = amplitude_spectrum(rec.accel[:, 1], OUTPUT_RATE)
        fm = Z1 * rec.shaft_frequency
        levels.append([spectrum.line(f) for f in (fm, 2 * fm, 2320.0, 2680.0)])
    change = np.abs(np.array(levels[1]) / np.array(levels[0]) - 1)
    print("relative change of f_m, 2 f_m, f_c-3f_1, f_c+3f_1:", np.round(change, 4))
    assert np.all(change < 0.02)


# --- block stepping ------------------------------------------------------------------------------------
def test_coupled_run_in_blocks_equals_one_long_run():
    one = CoupledDrivetrain(CONFIG, Fault("flank_fracture", 3)).advance(30000).data
    blocks = CoupledDrivetrain(CONFIG, Fault("flank_fracture", 3))
    parts = np.concatenate([blocks.advance(n).data for n in (1, 9999, 12345, 7655)])
    np.testing.assert_array_equal(parts, one)


def test_motor_and_gear_models_in_blocks_equal_one_long_run():
    shaft = ShaftMeasurement(speed=50.0, torque=0.0)
    torque = MotorModel(CONFIG.dt).advance(20000, shaft).torque
    motor = MotorModel(CONFIG.dt)
    np.testing.assert_array_equal(np.concatenate([motor.advance(n, shaft).torque for n in (7000, 13000)]), torque)
    one = GearPair(CONFIG).advance(torque).data
    gears = GearPair(CONFIG)
    np.testing.assert_array_equal(np.concatenate([gears.advance(torque[:5000]).data,
                                                  gears.advance(torque[5000:]).data]), one)


# --- co-simulation against the coupled reference -------------------------------------------------------
def test_cosimulation_in_5ms_blocks_matches_the_coupled_reference():
    rate = CONFIG.integration_rate
    settle, record = int(3.5 * rate), int(1.0 * rate)
    co = Cosimulation(CONFIG, block_steps=500).advance((settle + record) // 500).fine
    ref = CoupledDrivetrain(CONFIG).advance(settle + record)
    results = []
    for run in (co, ref):
        accel = AntiAliasedSampler(rate, OUTPUT_RATE, 4).process(run.accelerations)[-int(record * OUTPUT_RATE / rate):]
        fr = run.pinion_speed[-record:].mean() / (2 * math.pi)
        spectrum = amplitude_spectrum(accel[:, 1], OUTPUT_RATE, window="hann")  # a sharp peak to locate
        results.append((fr, spectrum.peak_frequency(Z1 * fr, 3), spectrum.peak_frequency(2 * Z1 * fr, 3),
                        accel[:, 1].std()))
    (fr_c, fm_c, f2_c, rms_c), (fr_r, fm_r, f2_r, rms_r) = results
    assert fr_c == pytest.approx(fr_r, rel=0.005)
    assert (fm_c, f2_c) == (fm_r, f2_r)
    assert rms_c == pytest.approx(rms_r, rel=0.05)


def test_invalid_settings_are_refused_with_a_reason():
    with pytest.raises(ValueError, match="non-negative brake torque"):
        GearPair(CONFIG).set_load(-5.0)
    with pytest.raises(ValueError, match="too coarse"):
        MotorModel(1e-4)
