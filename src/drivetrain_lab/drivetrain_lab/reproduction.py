"""Does the physics still produce the recorded bags? The oracle for changes that must not move it.

The graph is lock-step and deterministic: a bag's accelerometer and stator current samples follow from the node
parameters and the fault schedule its ground truth records (``gear/fault_state``). ``resimulate`` runs the offline
co-simulation (the same exchange objects as the nodes) with that schedule, the drivetrain description the bag
holds (``gear/drivetrain``; the paper machine for a bag without one) and the nodes' default parameters; the
committed bags were recorded with them. With two bags, ``compare`` sets the samples of one against the
other (a bag re-recorded with ``bag_recording`` against the committed one).

Usage: python -m drivetrain_lab.reproduction BAG [OTHER_BAG]   prints the largest differences; exit 1 if any
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

import numpy as np

from drivetrain_bags.bag import BagReport, read_messages
from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.faults import Fault
from drivetrain_model.description import DrivetrainDescription, parse
from drivetrain_ros import topics


@dataclass(frozen=True)
class Stream:
    """One recorded WaveformBlock stream, gap-free."""

    first_sample: int  # stream index of samples[0]
    samples: np.ndarray  # (n, channels)
    sample_rate: float  # [Hz]
    channel_names: tuple[str, ...]

    @property
    def end(self) -> int:
        return self.first_sample + self.samples.shape[0]


@dataclass(frozen=True)
class RecordedRun:
    accel: Stream  # gear/acceleration [m/s^2]
    current: Stream | None  # motor/current [A]; None for a bag without it
    schedule: list[tuple[int, Fault]]  # (first accelerometer sample, fault), in stream order
    description: DrivetrainDescription  # the one gear/drivetrain records; the paper machine's if none


def _stream(path, name: str, blocks: list) -> Stream:
    for a, b in zip(blocks, blocks[1:]):
        if b.first_sample_index != a.first_sample_index + a.sample_count:
            raise ValueError(f"{path}: the {name} stream has a gap at sample {a.first_sample_index}")
    samples = np.concatenate([np.asarray(b.data).reshape(b.sample_count, -1) for b in blocks])
    return Stream(int(blocks[0].first_sample_index), samples, float(blocks[0].sample_rate),
                  tuple(blocks[0].channel_names))


def read_run(path) -> RecordedRun:
    accel, current, schedule, described = [], [], [], None
    for item in read_messages(path, BagReport(str(path))):
        if item.topic == topics.absolute(topics.GEAR_DRIVETRAIN):
            described = item.message.data
        elif item.topic == topics.absolute(topics.GEAR_ACCELERATION):
            accel.append(item.message)
        elif item.topic == topics.absolute(topics.MOTOR_CURRENT):
            current.append(item.message)
        elif item.topic == topics.absolute(topics.GEAR_FAULT_STATE):
            m = item.message
            schedule.append((int(m.first_sample_index), Fault(m.fault_type, int(m.stage))))
    if not accel:
        raise ValueError(f"{path} holds no {topics.GEAR_ACCELERATION}")
    description = DrivetrainDescription() if described is None else parse(described, f"{path}: gear/drivetrain")
    return RecordedRun(_stream(path, "accelerometer", accel), _stream(path, "current", current) if current else None,
                       sorted(schedule), description)


def resimulate(run: RecordedRun) -> tuple[np.ndarray, np.ndarray | None]:
    """The accelerometer samples and current samples (None for a run without them) the offline co-simulation
    gives for the run's drivetrain, span and fault schedule."""
    if not run.schedule or run.schedule[0][0] != 0:
        raise ValueError("the run's ground truth does not say which fault it started with")
    description = run.description
    config, cracks = description.drivetrain, description.cracks
    sim = Cosimulation(config, cracks.of(run.schedule[0][1]), supply_frequency=config.inverter.rated_frequency,
                       sensor=description.sensor, current_sensor=description.current_sensor)
    changes = {sample: cracks.of(fault) for sample, fault in run.schedule[1:]}
    current_end = run.current.end if run.current is not None else 0
    accel, current = [], []
    while sim.gears.next_sample < run.accel.end or sim.motor.unanswered.first_current_sample < current_end:
        if sim.gears.next_sample in changes:
            sim.gears.request_fault(changes[sim.gears.next_sample])
        out = sim.advance(1)
        accel.append(out.samples)
        current.append(out.currents)
    produced = np.concatenate(accel)[run.accel.first_sample:run.accel.end]
    if run.current is None:
        return produced, None
    return produced, np.concatenate(current)[run.current.first_sample:run.current.end]


def difference(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(largest absolute difference, that over the largest magnitude) of two equally shaped sample arrays."""
    if a.shape != b.shape:
        return float("inf"), float("inf")
    worst = float(np.abs(a - b).max())
    return worst, worst / float(np.abs(b).max())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bag")
    parser.add_argument("other", nargs="?", help="a second bag to compare with, instead of the re-simulation")
    args = parser.parse_args(argv)
    run = read_run(args.bag)
    if args.other:
        other = read_run(args.other)
        # a runtime change lands at the block the parameter request reached: compare up to the earlier one
        last_change = [first for first, _ in run.schedule[1:] + other.schedule[1:]]
        end = min([run.accel.end, other.accel.end] + last_change)
        start = max(run.accel.first_sample, other.accel.first_sample)
        a = run.accel.samples[start - run.accel.first_sample:end - run.accel.first_sample]
        b = other.accel.samples[start - other.accel.first_sample:end - other.accel.first_sample]
        what = f"{args.bag} vs {args.other}, samples {start}-{end}"
        compared = [("accelerometer", "m/s^2", a, b)]
    else:
        accel, current = resimulate(run)
        what = f"{args.bag} vs the offline co-simulation"
        compared = [("accelerometer", "m/s^2", run.accel.samples, accel)]
        if current is not None:
            compared.append(("current", "A", run.current.samples, current))
    worst = 0.0
    for name, unit, a, b in compared:
        absolute, relative = difference(a, b)
        worst = max(worst, absolute)
        print(f"{what}, {a.shape[0]} {name} samples: largest difference {absolute:.3g} {unit} ({relative:.3g} of "
              "the largest sample)")
    return 0 if worst == 0.0 else 1


if __name__ == "__main__":
    sys.exit(main())
