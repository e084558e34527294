"""Block-stepped drivetrain models: the gear pair on a given torque (co-simulation) and the coupled reference.

``GearPair`` is the gear side of the co-simulation: it takes the motor's torque per integration step and
gives accelerations, mesh force and shaft speed. ``CoupledDrivetrain`` integrates motor and gears together at
the same fixed step (the yardstick for the co-simulation, and a fast generator of labelled signals).
``Cosimulation`` runs the exchange the two nodes perform, in one process: block n of the motor starts from
what the shaft did over gear block n - 1.

Every model carries its state between calls: n steps then m steps equal n + m steps in one call.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from motor_node.induction_motor import MotorModel, MotorParameters, ShaftMeasurement, block_mean
from motor_node.inverter import InverterParameters

from .faults import Fault
from .gear_dynamics import (COUPLED, GEAR_ONLY, OUT_AX1, OUT_AX2, OUT_AY1, OUT_AY2, OUT_FORCE, OUT_SPEED,
                            OUT_TORQUE, OUTPUT_SIZE, STATE_SIZE, GearDynamicsParameters, drivetrain_block,
                            gear_parameter_array)
from .geometry import GearPairParameters
from .mesh_stiffness import MeshStiffnessTable, mesh_stiffness

RATED_POWER = 14.9e3  # [W] Table 5
RATED_SPEED = 1760.0 * 2.0 * math.pi / 60.0  # [rad/s] nameplate of the Table 5 machine
RATED_MOTOR_TORQUE = RATED_POWER / RATED_SPEED  # [N m] about 80.8


def rated_load_torque(pair: GearPairParameters = GearPairParameters()) -> float:
    """Brake torque on gear 2 [N m] that loads the motor shaft with its rated torque."""
    return RATED_MOTOR_TORQUE * pair.gear.teeth / pair.pinion.teeth


@dataclass(frozen=True)
class DrivetrainConfig:
    pair: GearPairParameters = field(default_factory=GearPairParameters)
    dynamics: GearDynamicsParameters = field(default_factory=GearDynamicsParameters)
    motor: MotorParameters = field(default_factory=MotorParameters)
    inverter: InverterParameters = field(default_factory=InverterParameters)
    integration_rate: float = 100e3  # [Hz] fixed RK4 step 1/rate: 40 steps per carrier period, ~18 per mesh mode
    stiffness_resolution: float = math.radians(0.05)  # [rad] mesh stiffness table step

    @property
    def dt(self) -> float:
        return 1.0 / self.integration_rate


@dataclass(frozen=True)
class BlockOutput:
    """Per-integration-step outputs of one block."""

    data: np.ndarray  # (n, OUTPUT_SIZE)

    @property
    def accelerations(self) -> np.ndarray:
        """(n, 4): pinion x, pinion y, gear x, gear y [m/s^2]."""
        return self.data[:, [OUT_AX1, OUT_AY1, OUT_AX2, OUT_AY2]]

    @property
    def mesh_force(self) -> np.ndarray:
        return self.data[:, OUT_FORCE]

    @property
    def motor_torque(self) -> np.ndarray:
        return self.data[:, OUT_TORQUE]

    @property
    def pinion_speed(self) -> np.ndarray:
        """[rad/s]"""
        return self.data[:, OUT_SPEED]

    def shaft_measurement(self, pinion_base_radius: float) -> ShaftMeasurement:
        """What the motor gets back: the block's mean pinion speed and mesh torque on the pinion shaft."""
        return ShaftMeasurement(block_mean(self.pinion_speed), block_mean(self.mesh_force) * pinion_base_radius)


ACCELERATION_CHANNELS = ("pinion_accel_x", "pinion_accel_y", "gear_accel_x", "gear_accel_y")


class GearPair:
    """The gear pair, advanced on a motor torque given per integration step."""

    mode = GEAR_ONLY

    def __init__(self, config: DrivetrainConfig = DrivetrainConfig(), fault: Fault = Fault(),
                 load_torque: float | None = None):
        self.config = config
        pair = config.pair
        self._gp = gear_parameter_array(config.dynamics, config.motor, pair)
        self._mp = config.motor.as_array()
        self._ip = config.inverter.as_array()
        self.state = np.zeros(STATE_SIZE)
        self._supply = np.zeros(3)
        self._load = np.zeros(2)  # [present, setpoint]: the load ramps in from 0
        self.step_index = 0
        self.set_load(rated_load_torque(pair) if load_torque is None else load_torque)
        self.set_fault(fault)

    def set_fault(self, fault: Fault) -> None:
        """Rebuild the mesh stiffness for a new fault; applies from the next step on."""
        self.fault = fault
        self.stiffness: MeshStiffnessTable = mesh_stiffness(self.config.pair, fault,
                                                            self.config.stiffness_resolution)

    def set_load(self, torque: float) -> None:
        """Brake torque setpoint on gear 2 [N m]; the load ramps to it."""
        if not (np.isfinite(torque) and torque >= 0.0):
            raise ValueError(f"load torque must be a finite, non-negative brake torque in N m, got {torque}")
        self._load[1] = torque

    @property
    def load_torque(self) -> float:
        return float(self._load[0])

    def _run(self, n: int, torque: np.ndarray) -> BlockOutput:
        out = np.empty((n, OUTPUT_SIZE))
        drivetrain_block(self.mode, self._mp, self._ip, self._gp, self.stiffness.stiffness, self.state,
                         self._supply, self._load, self.step_index, n, self.config.dt, torque, out)
        self.step_index += n
        return BlockOutput(out)

    def advance(self, torque) -> BlockOutput:
        """One step per torque value [N m]."""
        torque = np.ascontiguousarray(torque, dtype=np.float64)
        return self._run(torque.shape[0], torque)


class CoupledDrivetrain(GearPair):
    """Inverter, motor and gear pair integrated together: the reference run."""

    mode = COUPLED

    def __init__(self, config: DrivetrainConfig = DrivetrainConfig(), fault: Fault = Fault(),
                 load_torque: float | None = None, supply_frequency: float = 60.0,
                 start_from_standstill: bool = True):
        super().__init__(config, fault, load_torque)
        self.set_supply_frequency(supply_frequency)
        self._supply[1] = 0.0 if start_from_standstill else supply_frequency

    def set_supply_frequency(self, frequency: float) -> None:
        if not 0.0 <= frequency <= 2.0 * self.config.inverter.rated_frequency:
            raise ValueError(f"supply frequency must lie in [0, {2 * self.config.inverter.rated_frequency}] Hz")
        self._supply[2] = frequency

    @property
    def supply_frequency(self) -> float:
        return float(self._supply[1])

    def advance(self, n: int) -> BlockOutput:  # type: ignore[override]
        return self._run(n, np.zeros(n))


class Cosimulation:
    """The motor/gear exchange of the node graph, in one process (for tests and offline generation).

    Block by block, as motor_node and gear_sim_node do it: the motor computes a torque block from what the
    shaft did over the previous one; the gear pair advances on it and answers with the block's mean pinion
    speed and mesh torque. Deterministic, and copyable (copy.deepcopy) to branch runs from one state.
    """

    def __init__(self, config: DrivetrainConfig = DrivetrainConfig(), fault: Fault = Fault(),
                 load_torque: float | None = None, supply_frequency: float = 60.0, block_steps: int = 500):
        self.config, self.block_steps = config, block_steps
        self.motor = MotorModel(config.dt, config.motor, config.inverter, supply_frequency,
                                pinion_inertia=config.dynamics.pinion_inertia)
        self.gears = GearPair(config, fault, load_torque)
        self._shaft: ShaftMeasurement | None = None

    def advance(self, blocks: int) -> BlockOutput:
        out = []
        for _ in range(blocks):
            block = self.gears.advance(self.motor.advance(self.block_steps, self._shaft).torque)
            self._shaft = block.shaft_measurement(self.config.pair.pinion.base_radius)
            out.append(block.data)
        return BlockOutput(np.concatenate(out))
