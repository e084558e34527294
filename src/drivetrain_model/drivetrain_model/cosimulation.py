"""The node graph's motor/gear co-simulation in one process, through the same exchange objects as the nodes.

Block by block, as motor_node and gear_sim_node do it: the motor computes a torque block from what the shaft
did over the previous one; the gear side advances on it, samples its accelerometers and answers. For the same
parameters and the same fault requests at the same blocks, the accelerometer samples equal the graph's.
Deterministic, and copyable (copy.deepcopy) to branch runs from one state.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .drivetrain import BlockOutput
from .exchange import GearExchange, MotorExchange
from .faults import Fault
from .induction_motor import MotorModel
from .parameters import CurrentSensorParameters, DrivetrainConfig, SensorParameters

BLOCK_DURATION = 0.005  # [s] of simulated time per exchanged block, the graph's default


@dataclass(frozen=True)
class CosimulationOutput:
    fine: BlockOutput  # per integration step
    samples: np.ndarray  # (m, 4) accelerometer samples [m/s^2]
    first_sample: int  # accelerometer stream index of samples[0]
    keyphasor: np.ndarray  # (m,) the once-per-revolution pulse at the samples' instants
    currents: np.ndarray  # (c, 3) the stator current probes' samples, phases a, b, c [A]
    first_current_sample: int  # current stream index of currents[0]


class Cosimulation:
    def __init__(self, config: DrivetrainConfig = DrivetrainConfig(), fault: Fault = Fault(),
                 load_torque: float | None = None, supply_frequency: float = 60.0,
                 block_steps: int | None = None, sensor: SensorParameters = SensorParameters(), run: int = 1,
                 current_sensor: CurrentSensorParameters = CurrentSensorParameters()):
        self.config = config
        self.block_steps = block_steps or int(round(BLOCK_DURATION * config.integration_rate))
        self.motor = MotorExchange(MotorModel(config.dt, config.motor, config.inverter, supply_frequency,
                                              pinion_inertia=config.dynamics.pinion_inertia), self.block_steps,
                                   run, current_sensor)
        self.gears = GearExchange(config, fault, load_torque, sensor)
        self._next = self.motor.start()

    def blocks_of(self, seconds: float) -> int:
        """Whole blocks in ``seconds`` of simulated time."""
        return int(round(seconds * self.config.integration_rate / self.block_steps))

    def advance(self, blocks: int) -> CosimulationOutput:
        fine, samples, keyphasor, first_sample = [], [], [], self.gears.next_sample
        currents, first_current = [], self._next.first_current_sample
        for _ in range(blocks):
            currents.append(self._next.currents)
            step = self.gears.on_torque(self._next.run, self._next.first_step, self._next.torque)
            fine.append(step.fine.data)
            samples.append(step.samples)
            keyphasor.append(step.keyphasor)
            self._next = self.motor.on_answer(step.answer)
        return CosimulationOutput(BlockOutput(np.concatenate(fine)), np.concatenate(samples), first_sample,
                                  np.concatenate(keyphasor), np.concatenate(currents), first_current)
