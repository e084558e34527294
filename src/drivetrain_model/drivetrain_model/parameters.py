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


@dataclass(frozen=True)
class DrivetrainConfig:
    """Everything a run of the drivetrain models is built from."""

    pair: GearPairParameters = field(default_factory=GearPairParameters)
    dynamics: GearDynamicsParameters = field(default_factory=GearDynamicsParameters)
    motor: MotorParameters = field(default_factory=MotorParameters)
    inverter: InverterParameters = field(default_factory=InverterParameters)
    integration_rate: float = 100e3  # [Hz] fixed RK4 step 1/rate: 40 steps per carrier period, ~18 per mesh mode
    stiffness_resolution: float = math.radians(0.05)  # [rad] mesh stiffness table step

    @property
    def dt(self) -> float:
        return 1.0 / self.integration_rate

    @property
    def rated_load_torque(self) -> float:
        """Brake torque on gear 2 [N m] that loads the motor shaft with its rated torque."""
        return self.motor.rated_torque * self.pair.gear.teeth / self.pair.pinion.teeth


@dataclass(frozen=True)
class SensorParameters:
    """The accelerometers on both bearing housings."""

    output_rate: float = 20e3  # [Hz]
    noise_std: float = 0.0  # [m/s^2] additive white noise
    seed: int = 0  # of the noise

    def __post_init__(self):
        if not self.output_rate > 0:
            raise ValueError(f"output rate must be positive, got {self.output_rate} Hz")
        if self.noise_std < 0:
            raise ValueError(f"sensor noise must be a non-negative standard deviation, got {self.noise_std}")
