"""The parameter dataclasses: derived values worked out by hand, and the values they refuse."""
import math

import pytest

from drivetrain_model.parameters import (DrivetrainConfig, GearDynamicsParameters, InverterParameters,
                                         MotorParameters, SensorParameters)


def test_motor_self_inductances_and_rated_torque():
    motor = MotorParameters()
    assert motor.stator_inductance == pytest.approx(0.078601, abs=1e-9)  # 0.002191 + 0.07641
    assert motor.rotor_inductance == pytest.approx(0.078601, abs=1e-9)
    other = MotorParameters(stator_leakage_inductance=0.001, rotor_leakage_inductance=0.003, mutual_inductance=0.07)
    assert (other.stator_inductance, other.rotor_inductance) == (pytest.approx(0.071), pytest.approx(0.073))
    # 14.9 kW at 1760 rpm = 184.31 rad/s
    assert motor.rated_speed == pytest.approx(184.3068, rel=1e-6)
    assert motor.rated_torque == pytest.approx(80.843, rel=1e-4)


def test_the_rated_load_on_gear_2_is_the_rated_motor_torque_through_57_21():
    config = DrivetrainConfig()
    assert config.rated_load_torque == pytest.approx(80.843 * 57 / 21, rel=1e-4)  # 219.43 N m
    assert config.dt == pytest.approx(1e-5)
    assert config.stiffness_resolution == pytest.approx(math.radians(0.05))


def test_inverter_limits_and_lines():
    inverter = InverterParameters()
    assert inverter.max_frequency == 120.0
    assert inverter.inverter_lines(60.0) == (2320.0, 2680.0)
    assert InverterParameters(carrier_frequency=5000.0).inverter_lines(50.0) == (4850.0, 5150.0)
    for bad in ({"carrier_frequency": 0.0}, {"carrier_amplitude": -1.0}, {"rated_frequency": 0.0}):
        with pytest.raises(ValueError, match="must be positive"):
            InverterParameters(**bad)
    with pytest.raises(ValueError, match="frequency ramp must be positive"):
        InverterParameters(frequency_ramp=0.0)


@pytest.mark.parametrize("name", ["pinion_mass", "gear_mass", "pinion_inertia", "gear_inertia", "bearing_stiffness",
                                  "load_fade_speed", "load_ramp"])
def test_gear_dynamics_parameters_must_be_positive(name):
    with pytest.raises(ValueError, match=f"{name} must be positive"):
        GearDynamicsParameters(**{name: 0.0})
    GearDynamicsParameters(**{name: 1e-6})  # any positive value is taken


def test_sensor_parameters_refuse_a_non_positive_rate_and_negative_noise():
    assert SensorParameters().output_rate == 20e3
    with pytest.raises(ValueError, match="output rate must be positive"):
        SensorParameters(output_rate=0.0)
    with pytest.raises(ValueError, match="non-negative"):
        SensorParameters(noise_std=-0.1)
    SensorParameters(noise_std=0.0)


def test_small_positive_values_are_positive():
    InverterParameters(carrier_frequency=0.5, carrier_amplitude=0.5, rated_frequency=0.5, frequency_ramp=0.5)
    SensorParameters(output_rate=0.5)
    with pytest.raises(ValueError, match="^carrier frequency, carrier amplitude and rated frequency must be positive$"):
        InverterParameters(carrier_amplitude=0.0)
