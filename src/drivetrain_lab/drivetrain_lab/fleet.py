"""Fleets of drivetrain runs on Dask distributed: one sweep file, every combination a run, each run a bag and
rows of detector features.

Usage: python -m drivetrain_lab.fleet SWEEP.yaml [--out DIR] [--workers N | --scheduler tcp://HOST:8786]

A sweep file crosses drivetrains (presets or description files) x faults x operating points x seeds:

    drivetrains: [paper, small_50hz]
    faults: [healthy, root_fracture_4]       # labels as gear_sim_node's fault parameter takes them, or a change
                                             # during the recording: 'healthy -> root_fracture_2 @ 1.5' (s)
    operating_points:                        # supply_frequency [Hz] (default: the drivetrain's rated one) or a
      - {load_fraction: 1.0}                 # supply_profile ('t0:f0, ...' s:Hz); load_fraction of the rated load;
      - {supply_frequency: 45.0, load_fraction: 0.5}    # load_fluctuation: LoadFluctuation's fields
      - {supply_profile: '0:60, 2:50', load_fluctuation: {periodic_amplitude: 10.0, periodic_frequency: 7.0}}
    seeds: [0, 1]                            # each run's seed of its errors, load fluctuation and sensor noise
    settle: 3.0                              # [s] simulated before the recording starts
    duration: 3.0                            # [s] recorded

Each run is the offline co-simulation (``drivetrain_model.cosimulation``, the exchange objects the nodes run)
from rest, written as a rosbag2 MCAP bag in the recorder's layout (gear/acceleration, gear/keyphasor, the shaft
speed on motor/speed, gear/fault_state, gear/drivetrain; log times the simulated time), then replayed through the
detector (``fault_detector_node.replay``, as a user replays a bag): one row of features per window into a Parquet
file of that run. ``DIR/features/`` is the sweep's table (``pyarrow.dataset.dataset(DIR / "features")``), each
run's rows in their own file, so that no process holds the whole sweep.

Runs are content-addressed: a run's id hashes its full description (the drivetrain's resolved YAML, fault,
operating point, seed, spans) and the code version (the sources of the model, the detector and this module).
A run is done when its features file is there (written last, by rename); a re-run skips the done ones, so a
killed sweep resumes where it stopped. ``DIR/manifest.jsonl`` records every finished run: its id, description,
code version, output paths, wall time and the worker's peak resident memory.

``LocalCluster`` (one single-threaded worker process per core, each with a memory limit) by default;
``--scheduler`` runs the same sweep on an existing Dask cluster whose workers have this project installed and
share ``DIR`` (a network file system).
"""
from __future__ import annotations

import argparse
import contextlib
import dataclasses
import hashlib
import itertools
import json
import os
import resource
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

MEMORY_LIMIT = "2GiB"  # per worker: Dask pauses and then restarts a worker that grows past it
SOURCE_PACKAGES = ("drivetrain_description", "drivetrain_model", "fault_detector_node")


class SweepError(ValueError):
    """A sweep file that cannot be run; the text says why."""


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep, everything that determines its outputs."""

    drivetrain: str  # the preset name or file as the sweep gives it
    description: str  # its resolved YAML (drivetrain_model.description.to_yaml), so that an edit is a new run
    fault: str
    operating_point: str  # JSON, keys sorted
    seed: int
    settle: float
    duration: float

    def run_id(self, code_version: str) -> str:
        text = json.dumps([dataclasses.asdict(self), code_version], sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def summary(self) -> dict:
        return {"drivetrain": self.drivetrain, "fault": self.fault, "operating_point": json.loads(self.operating_point),
                "seed": self.seed, "settle": self.settle, "duration": self.duration}


def code_version() -> str:
    """A hash of the sources a run's outputs depend on."""
    digest = hashlib.sha256()
    roots = [Path(__import__(name).__file__).resolve().parent for name in SOURCE_PACKAGES] + [Path(__file__)]
    for root in roots:
        for path in sorted(root.rglob("*.py") if root.is_dir() else [root]):
            digest.update(path.name.encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


OPERATING_KEYS = {"supply_frequency", "supply_profile", "load_fraction", "load_fluctuation"}


def read_sweep(path: str | Path) -> list[RunSpec]:
    """Every run of the sweep file at ``path``; SweepError says what is wrong with it."""
    from drivetrain_model.description import DescriptionError, load, to_yaml
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as error:
        raise SweepError(f"{path}: {error}") from None
    if not isinstance(data, dict):
        raise SweepError(f"{path}: a sweep is a mapping of drivetrains, faults, operating_points, seeds, ...")
    unknown = set(data) - {"drivetrains", "faults", "operating_points", "seeds", "settle", "duration"}
    if unknown:
        raise SweepError(f"{path}: unknown keys {sorted(unknown)}")
    descriptions = {}
    for name in data.get("drivetrains", ["paper"]):
        try:
            descriptions[name] = to_yaml(load(str(name)))
        except DescriptionError as error:
            raise SweepError(f"{path}: drivetrain {error}") from None
    faults = data.get("faults", ["healthy"])
    settle, duration = float(data.get("settle", 3.0)), float(data.get("duration", 3.0))
    for label in faults:
        try:
            schedule = fault_schedule(label)
        except ValueError as error:
            raise SweepError(f"{path}: {error}") from None
        if schedule[-1][0] >= duration:
            raise SweepError(f"{path}: {label!r} changes at {schedule[-1][0]:g} s, after the {duration:g} s recorded")
    points = data.get("operating_points", [{}])
    for point in points:
        if not isinstance(point, dict) or set(point) - OPERATING_KEYS:
            raise SweepError(f"{path}: an operating point is a mapping of {sorted(OPERATING_KEYS)}, got {point!r}")
        try:
            check_operating_point(point)
        except (TypeError, ValueError) as error:
            raise SweepError(f"{path}: operating point {point}: {error}") from None
    seeds = data.get("seeds", [0])
    if not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds):
        raise SweepError(f"{path}: seeds are whole numbers >= 0, got {seeds}")
    if not (settle >= 0 and duration >= 1.0):
        raise SweepError(f"{path}: settle >= 0 s and duration >= 1 s (one detector window), got {settle}, {duration}")
    return [RunSpec(name, descriptions[name], fault, json.dumps(point, sort_keys=True), seed, settle, duration)
            for name, fault, point, seed in itertools.product(descriptions, faults, points, seeds)]


def fault_schedule(label) -> list[tuple[float, str]]:
    """The faults a sweep's fault entry names, with the time into the recording each applies from [s]: one label
    (from the start), or labels changing during the recording, ``'healthy -> root_fracture_2 @ 1.5 ->
    root_fracture_3 @ 3'``. ValueError says what is wrong with it."""
    from drivetrain_model.faults import Fault
    if not isinstance(label, str):
        raise ValueError(f"a fault entry is a label or 'label -> label @ seconds ...', got {label!r}")
    parts = [part.strip() for part in label.split("->")]
    schedule = [(0.0, parts[0])]
    for part in parts[1:]:
        name, at, when = part.partition("@")
        try:
            seconds = float(when)
        except ValueError:
            raise ValueError(f"{label!r}: a change is 'label @ seconds into the recording', got {part!r}") from None
        if not at or not seconds > schedule[-1][0]:
            raise ValueError(f"{label!r}: each change comes after the one before it and after 0 s, got {part!r}")
        schedule.append((seconds, name.strip()))
    for _, name in schedule:
        Fault.parse(name)
    return schedule


def check_operating_point(point: dict) -> None:
    """Raise ValueError (or TypeError) unless the point's values are ones a run can take."""
    from drivetrain_model.inverter import SupplyProfile
    from drivetrain_model.parameters import LoadFluctuation
    if not float(point.get("load_fraction", 1.0)) >= 0:
        raise ValueError("load_fraction must be >= 0")
    if not float(point.get("supply_frequency", 1.0)) >= 0:
        raise ValueError("supply_frequency must be >= 0 Hz")
    if point.get("supply_profile"):
        SupplyProfile.parse(point["supply_profile"])
    LoadFluctuation(**point.get("load_fluctuation", {}))


def seeded(description, seed: int, recording: str = ""):
    """The description of machine ``seed``: its pitch errors drawn from ``seed``; its load fluctuation and sensor
    noise drawn from ``seed`` and ``recording`` (the run's fault and operating point), so that two recordings of
    one machine share its gears but not their noise."""
    config = description.drivetrain
    drawn = seed if not recording else int.from_bytes(hashlib.sha256(f"{seed}/{recording}".encode()).digest()[:4],
                                                      "little")
    config = dataclasses.replace(config, errors=dataclasses.replace(config.errors, seed=seed),
                                 load=dataclasses.replace(config.load, seed=drawn))
    return dataclasses.replace(description, drivetrain=config,
                               sensor=dataclasses.replace(description.sensor, seed=drawn),
                               current_sensor=dataclasses.replace(description.current_sensor, seed=drawn))


SPEED_RATE = 1000.0  # [Hz] of motor/speed, as motor_node publishes it


def write_bag(spec: RunSpec, path: Path) -> None:
    """Simulate the run and write its bag at ``path`` (a new directory)."""
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from drivetrain_bags.bag import BagWriter
    from drivetrain_model.cosimulation import Cosimulation
    from drivetrain_model.description import parse, to_yaml
    from drivetrain_model.exchange import decimated
    from drivetrain_model.faults import Fault
    from drivetrain_model.inverter import SupplyProfile
    from drivetrain_ros import streams, topics

    description = seeded(parse(spec.description, spec.drivetrain), spec.seed, f"{spec.fault} {spec.operating_point}")
    config, point = description.drivetrain, json.loads(spec.operating_point)
    if point.get("load_fluctuation"):
        config = dataclasses.replace(config, load=dataclasses.replace(config.load, **point["load_fluctuation"]))
    schedule = [(time, description.cracks.of(Fault.parse(name))) for time, name in fault_schedule(spec.fault)]
    fault = schedule.pop(0)[1]
    sim = Cosimulation(config, fault, point.get("load_fraction", 1.0) * config.rated_load_torque,
                       point.get("supply_frequency", config.inverter.rated_frequency), sensor=description.sensor,
                       current_sensor=description.current_sensor)
    if point.get("supply_profile"):
        sim.motor.model.set_supply_profile(SupplyProfile.parse(point["supply_profile"]))
    run, rate, current_rate = 1, description.sensor.output_rate, description.current_sensor.output_rate
    sim.advance(sim.blocks_of(spec.settle))
    writer = BagWriter(path, compression="zstd")
    try:
        start_ns = round(sim.gears.next_sample / rate * 1e9)
        writer.write(topics.absolute(topics.GEAR_DRIVETRAIN), "std_msgs/msg/String", start_ns,
                     serialize_message(String(data=to_yaml(description))))
        def write_fault_state(state, stamp_ns: int) -> None:
            writer.write(topics.absolute(topics.GEAR_FAULT_STATE), "drivetrain_interfaces/msg/FaultState", stamp_ns,
                         serialize_message(streams.fault_state(state.fault.type.value, state.fault.stage,
                                                               state.first_sample,
                                                               round(state.first_step / config.integration_rate
                                                                     * 1e9))))

        state = sim.gears.fault_state
        write_fault_state(state, start_ns)
        every = int(round(config.integration_rate / SPEED_RATE))
        waveform = "drivetrain_interfaces/msg/WaveformBlock"
        # the nodes' message layout: each stream's samples gathered over streams.STREAM_PERIOD
        gear_batches = streams.StreamBatcher.for_period(streams.STREAM_PERIOD, rate)
        speed_batches = streams.StreamBatcher.for_period(streams.STREAM_PERIOD, SPEED_RATE)
        current_batches = streams.StreamBatcher.for_period(streams.STREAM_PERIOD, current_rate)

        def write_samples(gear: list, speeds: list, currents: list) -> None:
            for batch in gear:
                samples, keyphasor = batch.parts
                stamp = round(batch.first_sample / rate * 1e9)
                writer.write(topics.absolute(topics.GEAR_ACCELERATION), waveform, stamp,
                             serialize_message(streams.acceleration(samples, rate, batch.first_sample, run)))
                writer.write(topics.absolute(topics.GEAR_KEYPHASOR), waveform, stamp,
                             serialize_message(streams.keyphasor(keyphasor, rate, batch.first_sample, run)))
            for batch in speeds:
                writer.write(topics.absolute(topics.MOTOR_SPEED), waveform,
                             round(batch.first_sample / SPEED_RATE * 1e9),
                             serialize_message(streams.rotor_speed(batch.parts[0], SPEED_RATE, batch.first_sample,
                                                                   run)))
            for batch in currents:
                writer.write(topics.absolute(topics.MOTOR_CURRENT), waveform,
                             round(batch.first_sample / current_rate * 1e9),
                             serialize_message(streams.stator_current(batch.parts[0], current_rate,
                                                                      batch.first_sample, run)))

        for block in range(sim.blocks_of(spec.duration)):
            if schedule and block >= sim.blocks_of(schedule[0][0]):
                sim.gears.request_fault(schedule.pop(0)[1])
            first_step = sim.gears.next_step
            out = sim.advance(1)
            if sim.gears.fault_state != state:
                state = sim.gears.fault_state
                write_fault_state(state, round(state.first_sample / rate * 1e9))
            first_speed, speed = decimated(first_step, out.fine.pinion_speed, every)
            write_samples(gear_batches.add(out.first_sample, run, out.samples, out.keyphasor),
                          speed_batches.add(first_speed, run, speed),
                          current_batches.add(out.first_current_sample, run, out.currents))
        write_samples(gear_batches.flush(), speed_batches.flush(), current_batches.flush())
    finally:
        writer.close()


def execute(spec: RunSpec, run_id: str, out: Path) -> dict:
    """One run, on a worker: its bag, its features file (last, by rename) and its manifest row."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from fault_detector_node.replay import change_fraction, replay, window_truth

    started = time.perf_counter()
    bag = out / "bags" / run_id
    if bag.exists():  # a run killed half-way: start it again
        shutil.rmtree(bag)
    bag.parent.mkdir(parents=True, exist_ok=True)
    write_bag(spec, bag)
    result = replay(str(bag))
    if result.bag.problems:
        raise RuntimeError(f"run {run_id}: its bag does not replay cleanly: {result.bag.problems}")
    summary = spec.summary()
    rows = [dict(report, run_id=run_id, drivetrain=spec.drivetrain, true_fault=spec.fault,
                 true_window=window_truth(report, result.truth),
                 true_change_fraction=change_fraction(report, result.truth), seed=spec.seed,
                 operating_point=spec.operating_point)
            for report in result.reports]
    features = out / "features" / f"{run_id}.parquet"
    features.parent.mkdir(parents=True, exist_ok=True)
    partial = features.with_suffix(".parquet.partial")
    pq.write_table(pa.Table.from_pylist(rows), partial)
    os.replace(partial, features)
    return {"run_id": run_id, **summary, "bag": str(bag.relative_to(out)), "features": str(features.relative_to(out)),
            "windows": len(rows), "wall_s": round(time.perf_counter() - started, 3),
            "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
            "worker_pid": os.getpid()}


def done_runs(out: Path) -> dict[str, dict]:
    """The manifest's rows of the runs whose features file is there."""
    manifest = out / "manifest.jsonl"
    rows = {}
    if manifest.exists():
        for line in manifest.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                if (out / row["features"]).exists():
                    rows[row["run_id"]] = row
    return rows


def add_cluster_arguments(parser: argparse.ArgumentParser) -> None:
    """--workers N | --scheduler tcp://HOST:8786, the two ways a lab script finds its Dask cluster."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    where.add_argument("--scheduler", help="an existing Dask scheduler, e.g. tcp://HOST:8786")


@contextlib.contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None):
    """A client of the cluster at ``scheduler``, or of a LocalCluster of ``workers`` single-threaded worker
    processes (default: one per core), each with MEMORY_LIMIT."""
    from distributed import Client, LocalCluster

    if scheduler:
        with Client(scheduler) as client:
            yield client
        return
    with LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, memory_limit=MEMORY_LIMIT,
                      processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


def runs_of(out: Path, specs: list[RunSpec], version: str) -> dict:
    """The manifest rows of the runs of ``specs`` at code version ``version``, by their summary (the directory may
    also hold the runs of other sweeps and code versions)."""
    wanted = {spec.run_id(version) for spec in specs}
    latest = {}
    for line in (out / "manifest.jsonl").read_text().splitlines():
        row = json.loads(line)
        if row["run_id"] in wanted:
            latest[(row["drivetrain"], row["seed"], row["fault"], json.dumps(row["operating_point"], sort_keys=True),
                    row["duration"])] = row
    return latest


def run_sweep(specs: list[RunSpec], out: Path, client) -> list[dict]:
    """Every run of ``specs`` not done yet, on the Dask ``client``'s cluster; returns the manifest rows of the
    runs done now."""
    from distributed import as_completed

    from .progress import progress

    out.mkdir(parents=True, exist_ok=True)
    version = code_version()
    done = done_runs(out)
    todo = {spec.run_id(version): spec for spec in specs}
    skipped = [run_id for run_id in todo if run_id in done]
    for run_id in skipped:
        del todo[run_id]
    print(f"[fleet] {len(specs)} runs, {len(skipped)} done already, {len(todo)} to run (code {version})",
          flush=True)
    futures = [client.submit(execute, spec, run_id, out, key=f"run-{run_id}", pure=False)
               for run_id, spec in todo.items()]
    finished = []
    with open(out / "manifest.jsonl", "a") as manifest:
        for future in progress(as_completed(futures), "fleet", total=len(futures)):
            row = future.result()
            manifest.write(json.dumps(row, sort_keys=True) + "\n")
            manifest.flush()
            finished.append(row)
            print(f"[fleet] {len(finished)}/{len(futures)} {row['run_id']} {row['drivetrain']} {row['fault']} "
                  f"seed {row['seed']}: {row['windows']} windows, {row['wall_s']:.1f} s", flush=True)
    return finished


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep", help="the sweep file (YAML)")
    parser.add_argument("--out", type=Path, default=Path("out/fleet"), help="output directory")
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    try:
        specs = read_sweep(args.sweep)
    except SweepError as error:
        print(f"fleet: {error}", file=sys.stderr)
        return 2
    with dask_client(args.workers, args.scheduler) as client:
        finished = run_sweep(specs, args.out, client)
    if finished:
        rss = max(row["peak_rss_mb"] for row in finished)
        print(f"[fleet] {len(finished)} runs done; peak resident memory of a worker {rss:.0f} MB; table: "
              f"{args.out / 'features'}, manifest: {args.out / 'manifest.jsonl'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
