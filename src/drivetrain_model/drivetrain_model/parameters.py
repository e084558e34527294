"""The parameters of the drivetrain: small frozen dataclasses, SI units, owned by neither the models nor the nodes.

Values are the paper's Tables 2 and 5 where it gives them; the readings and the choices it leaves open are
written, with their reasons, in docs/model_parameters.md. The gear geometry's parameters (teeth, module,
material, ...) are in ``geometry``, next to the profile they define.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .geometry import GearPairParameters


@dataclass(frozen=True)
class MotorParameters:
    """The induction machine of Table 5 (a 20 HP, 460 V, 60 Hz, 4-pole machine)."""

    stator_resistance: float = 0.2761  # [ohm] R_s
    rotor_resistance: float = 0.1645  # [ohm] R_r
    stator_leakage_inductance: float = 0.002191  # [H] L_ls (Table 5 prints it as "stator inductance")
    rotor_leakage_inductance: float = 0.002191  # [H] L_lr
    mutual_inductance: float = 0.07641  # [H] L_m
    pole_pairs: int = 2  # [-] p of eq. (26)
    friction: float = 0.01771  # [N m s] viscous friction of the rotor (Table 5's F)
    rotor_inertia: float = 0.102  # [kg m^2] not in Table 5: the value quoted for the same machine
    rated_power: float = 14.9e3  # [W] P
    rated_speed: float = 1760.0 * 2.0 * math.pi / 60.0  # [rad/s] the machine's nameplate

    def __post_init__(self):
        for name in ("stator_resistance", "rotor_resistance", "mutual_inductance", "rotor_inertia", "rated_power",
                     "rated_speed"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        for name in ("stator_leakage_inductance", "rotor_leakage_inductance", "friction"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)}")
        if self.pole_pairs < 1:
            raise ValueError(f"pole_pairs must be at least 1, got {self.pole_pairs}")

    @property
    def stator_inductance(self) -> float:
        """L_s = L_ls + L_m [H]: eq. (25) needs the self inductance."""
        return self.stator_leakage_inductance + self.mutual_inductance

    @property
    def rotor_inductance(self) -> float:
        """L_r = L_lr + L_m [H]."""
        return self.rotor_leakage_inductance + self.mutual_inductance

    @property
    def rated_torque(self) -> float:
        """Nameplate torque P / omega_N [N m] (about 80.8)."""
        return self.rated_power / self.rated_speed


@dataclass(frozen=True)
class InverterParameters:
    """The SPWM inverter with constant V/f and boost of Section 3.1 and Table 5."""

    rated_voltage: float = 460.0  # [V] U_N, line-to-line RMS
    rated_frequency: float = 60.0  # [Hz] f_N
    boost_voltage: float = 20.0  # [V] U_0, line-to-line RMS at 0 Hz
    carrier_amplitude: float = 500.0  # [V] peak of the triangular carrier = V_dc / 2
    carrier_frequency: float = 2500.0  # [Hz] f_c
    frequency_ramp: float = 30.0  # [Hz/s] rate at which the supply frequency follows a new setpoint
    pwm: bool = True  # False: ideal sinusoidal supply with the same V/f law

    def __post_init__(self):
        if not (self.carrier_frequency > 0 and self.carrier_amplitude > 0 and self.rated_frequency > 0):
            raise ValueError("carrier frequency, carrier amplitude and rated frequency must be positive")
        if self.frequency_ramp <= 0:
            raise ValueError(f"frequency ramp must be positive (Hz/s), got {self.frequency_ramp}")
        if not 0.0 <= self.boost_voltage < self.rated_voltage:
            raise ValueError(f"the V/f law needs 0 <= boost_voltage < rated_voltage, got {self.boost_voltage} V, "
                             f"{self.rated_voltage} V")

    @property
    def max_frequency(self) -> float:
        """Highest supply frequency setpoint [Hz]: twice the rated one (field weakening is not modelled)."""
        return 2.0 * self.rated_frequency

    def inverter_lines(self, supply_frequency: float) -> tuple[float, float]:
        """The lines f_c -+ 3 f_1 the inverter puts into torque and vibration [Hz] (Figs. 16b-18b)."""
        return (self.carrier_frequency - 3.0 * supply_frequency, self.carrier_frequency + 3.0 * supply_frequency)


@dataclass(frozen=True)
class GearDynamicsParameters:
    """Table 2 and the load; the rotor's inertia and friction come from MotorParameters."""

    pinion_mass: float = 1.6  # [kg] m_1
    gear_mass: float = 4.14  # [kg] m_2
    pinion_inertia: float = 0.005  # [kg m^2] J_1
    gear_inertia: float = 0.095  # [kg m^2] J_2
    bearing_stiffness: float = 1e9  # [N/m] k_bx = k_by, both gears
    bearing_damping: float = 1e4  # [N s/m] c_bx = c_by, both gears
    mesh_damping: float = 1e4  # [N s/m] along the line of action (Table 2 prints N s/rad)
    load_fade_speed: float = 1.0  # [rad/s] gear speed below which the brake torque fades to zero
    load_ramp: float = 400.0  # [N m/s] rate at which the load follows a new setpoint

    def __post_init__(self):
        for name in ("pinion_mass", "gear_mass", "pinion_inertia", "gear_inertia", "bearing_stiffness",
                     "load_fade_speed", "load_ramp"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        for name in ("bearing_damping", "mesh_damping"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)}")


@dataclass(frozen=True)
class GearErrors:
    """Manufacturing errors of the pair, as static transmission errors along the line of action (all zero: ideal).

    Eccentricity (runout) of a gear displaces its teeth along the line of action by e sin(angle + phase), once
    per revolution of that gear. Pitch errors: each tooth's cumulative pitch deviation, drawn (``seed``) from the
    single-pitch tolerance of the ISO 1328-1:2013 flank tolerance class ``accuracy_grade`` and scaled into its
    cumulative tolerance (0: no pitch errors). Tip relief: a linear profile modification of depth ``tip_relief``
    on every tooth of both gears, from the tip down to the start of the single-contact zone.
    """

    pinion_eccentricity: float = 0.0  # [m]
    pinion_eccentricity_phase: float = 0.0  # [rad]
    gear_eccentricity: float = 0.0  # [m]
    gear_eccentricity_phase: float = 0.0  # [rad]
    accuracy_grade: int = 0  # [-] ISO 1328-1:2013 flank tolerance class 1..11; 0: no pitch errors
    tip_relief: float = 0.0  # [m]
    seed: int = 0  # of the pitch errors

    def __post_init__(self):
        for name in ("pinion_eccentricity", "gear_eccentricity", "tip_relief"):
            if not 0.0 <= getattr(self, name) <= 1e-3:
                raise ValueError(f"{name} must lie in 0 .. 1e-3 m, got {getattr(self, name)}")
        if not 0 <= self.accuracy_grade <= 11:
            raise ValueError(f"accuracy_grade is an ISO 1328-1 class 1..11 (0: none), got {self.accuracy_grade}")

    @property
    def ideal(self) -> bool:
        return not (self.pinion_eccentricity or self.gear_eccentricity or self.accuracy_grade or self.tip_relief)


@dataclass(frozen=True)
class LoadFluctuation:
    """What the brake torque on gear 2 adds to its setpoint: a periodic component and band-limited noise."""

    periodic_amplitude: float = 0.0  # [N m]
    periodic_frequency: float = 0.0  # [Hz]
    random_std: float = 0.0  # [N m] standard deviation of the band-limited random torque
    random_bandwidth: float = 20.0  # [Hz] its first-order low-pass corner
    seed: int = 0  # of the random torque

    def __post_init__(self):
        if not (self.periodic_amplitude >= 0 and self.random_std >= 0 and self.periodic_frequency >= 0):
            raise ValueError("load fluctuation amplitudes and frequency must be non-negative")
        if not self.random_bandwidth > 0:
            raise ValueError(f"random_bandwidth must be positive, got {self.random_bandwidth} Hz")


@dataclass(frozen=True)
class DrivetrainConfig:
    """Everything a run of the drivetrain models is built from."""

    pair: GearPairParameters = field(default_factory=GearPairParameters)
    dynamics: GearDynamicsParameters = field(default_factory=GearDynamicsParameters)
    motor: MotorParameters = field(default_factory=MotorParameters)
    inverter: InverterParameters = field(default_factory=InverterParameters)
    errors: GearErrors = field(default_factory=GearErrors)
    load: LoadFluctuation = field(default_factory=LoadFluctuation)
    integration_rate: float = 100e3  # [Hz] fixed RK4 step 1/rate: 40 steps per carrier period, ~18 per mesh mode
    stiffness_resolution: float = math.radians(0.05)  # [rad] mesh stiffness table step

    def __post_init__(self):
        if not self.integration_rate > 0:
            raise ValueError(f"integration_rate must be positive, got {self.integration_rate} Hz")
        if not 0 < self.stiffness_resolution <= math.radians(1.0):
            raise ValueError(f"stiffness_resolution must lie in (0, 1 deg] (in rad), got {self.stiffness_resolution}")

    @property
    def dt(self) -> float:
        return 1.0 / self.integration_rate

    @property
    def rated_load_torque(self) -> float:
        """Brake torque on gear 2 [N m] that loads the motor shaft with its rated torque."""
        return self.motor.rated_torque * self.pair.gear.teeth / self.pair.pinion.teeth


@dataclass(frozen=True)
class StructuralMode:
    """One mode of the housing between a bearing and its accelerometer."""

    natural_frequency: float  # [Hz]
    damping_ratio: float  # [-]
    gain: float  # [m/s^2 per N] the housing's acceleration per bearing force well above the mode (1 / modal mass)

    def __post_init__(self):
        if not (self.natural_frequency > 0 and 0 < self.damping_ratio < 1 and self.gain > 0):
            raise ValueError(f"a structural mode needs a positive frequency, a damping ratio in (0, 1) and a positive "
                             f"gain, got {self.natural_frequency} Hz, {self.damping_ratio}, {self.gain}")


@dataclass(frozen=True)
class SensorParameters:
    """The accelerometers on both bearing housings and the once-per-revolution key-phasor.

    With no housing modes an accelerometer senses its gear centre's acceleration (the bare bearing block); with
    modes it senses the housing, driven by that bearing's force through each mode. The sensor then adds its
    mounting resonance (0 Hz: rigid), a sensitivity error, white and 1/f noise, and an ADC of ``adc_bits`` over
    +- ``adc_range`` (0: no ADC, no quantisation or clipping).
    """

    output_rate: float = 20e3  # [Hz]
    noise_std: float = 0.0  # [m/s^2] additive white noise
    seed: int = 0  # of the noise
    housing_modes: tuple[StructuralMode, ...] = ()
    mounting_resonance: float = 0.0  # [Hz] 0: rigidly mounted
    mounting_damping: float = 0.05  # [-]
    sensitivity_error: float = 0.0  # [-] actual over nominal sensitivity, minus 1
    flicker_noise_std: float = 0.0  # [m/s^2] standard deviation of the 1/f noise over 1 Hz .. output_rate / 2
    adc_range: float = 0.0  # [m/s^2] full scale +- adc_range; 0: no ADC
    adc_bits: int = 16  # [-]
    keyphasor_width: float = 0.1  # [rad] of pinion rotation the key-phasor pulse stays high

    def __post_init__(self):
        if not self.output_rate > 0:
            raise ValueError(f"output rate must be positive, got {self.output_rate} Hz")
        if self.noise_std < 0 or self.flicker_noise_std < 0:
            raise ValueError("sensor noise must be a non-negative standard deviation, got "
                             f"{min(self.noise_std, self.flicker_noise_std)}")
        if self.mounting_resonance < 0 or not 0 < self.mounting_damping < 1:
            raise ValueError("the mounting resonance is a frequency >= 0 with a damping ratio in (0, 1)")
        if not -0.5 < self.sensitivity_error < 0.5:
            raise ValueError(f"sensitivity_error must lie within +-0.5, got {self.sensitivity_error}")
        if self.adc_range < 0 or not 2 <= self.adc_bits <= 32:
            raise ValueError(f"the ADC needs a range >= 0 and 2..32 bits, got {self.adc_range}, {self.adc_bits}")
        if not 0 < self.keyphasor_width < 3.0:
            raise ValueError(f"keyphasor_width must lie in (0, 3) rad, got {self.keyphasor_width}")


@dataclass(frozen=True)
class CurrentSensorParameters:
    """The motor's stator current probes, one per phase (motor/current): the phase currents filtered and sampled
    as the accelerometers are (``sampling.AntiAliasedSampler``), plus white noise and an ADC of ``adc_bits`` over
    +- ``adc_range`` (0: none)."""

    output_rate: float = 20e3  # [Hz]
    noise_std: float = 0.0  # [A] additive white noise
    seed: int = 0  # of the noise
    adc_range: float = 0.0  # [A] full scale +- adc_range; 0: no ADC
    adc_bits: int = 16  # [-]

    def __post_init__(self):
        if not self.output_rate > 0:
            raise ValueError(f"output rate must be positive, got {self.output_rate} Hz")
        if self.noise_std < 0:
            raise ValueError(f"current noise must be a non-negative standard deviation, got {self.noise_std} A")
        if self.adc_range < 0 or not 2 <= self.adc_bits <= 32:
            raise ValueError(f"the ADC needs a range >= 0 and 2..32 bits, got {self.adc_range}, {self.adc_bits}")
