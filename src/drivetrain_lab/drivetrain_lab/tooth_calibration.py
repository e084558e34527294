"""Calibrate the tooth signatures: the shapes by which the detector names the fault of a tooth that departs from
its machine's healthy average (``fault_detector_node.tooth_trend.ToothSignatures``).

The recordings are fleet bags (sweeps/tooth_signatures_healthy.yaml, sweeps/tooth_signatures_faults.yaml): the
paper_realistic machine with imperfection seeds that the held-out evaluation (``machine_evaluation``, seeds 1 and 2)
never uses, each at three steady supplies over 50-60 Hz (a departure rings the structure's resonances, which last
longer in angle the faster the shaft turns, so its shape changes with speed), each under the evaluation's +-10 %
random load (a fluctuating load changes the shape a departure averages to, and templates learnt under it name a
steady load's departures as well as a steady load's templates do; docs/model_parameters.md). Per machine and supply:
its healthy bag's first ``DECLARED_WINDOWS`` windows declared healthy; each fault bag judged against that baseline
through the replay path; the fault's template is the signature of the recording's mean departure from its
HORIZONS[0]-th judged window on; as many templates vote as there are machines. The similarity threshold is set by
the machines against each other: every departing window of a stage >= 2 recording matched against the templates of
the other machines alone (at every supply, one vote fewer); the threshold is the ``THRESHOLD_PERCENTILE``-th
percentile of those that named the right type, so that shapes as alike as one machine's are to another's are named.

Writes the signatures into the packaged model (its ``tooth_signatures``; the source file, as ``calibration``
does). Usage: python -m drivetrain_lab.tooth_calibration [--workers N | --scheduler tcp://HOST:8786]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from fault_detector_node.classifier import DEFAULT_MODEL
from fault_detector_node.labels import FaultLabel
from fault_detector_node.machine import read_nameplate
from fault_detector_node.replay import replay
from fault_detector_node.tooth_trend import DECLARED_WINDOWS, HORIZONS, ToothSignatures, signature

from .fleet import add_cluster_arguments, code_version, dask_client, read_sweep, run_sweep, runs_of

ROOT = Path(__file__).resolve().parents[3]  # the repository's, from the source tree (the build links to it)
SWEEPS = ("sweeps/tooth_signatures_healthy.yaml", "sweeps/tooth_signatures_faults.yaml")
THRESHOLD_PERCENTILE = 5


def machine_departures(out: Path, rows: dict) -> dict:
    """{(drivetrain, seed, operating point): (pinion teeth, {fault label: [mean departure of each judged window]})}
    of the runs ``rows``: each machine at each operating point judged against its healthy run there."""
    machines = {}
    for (drivetrain, seed, fault, point, _), row in sorted(rows.items()):
        if fault != str(FaultLabel()):
            continue
        learned = replay(str(out / row["bag"]), declare_healthy=DECLARED_WINDOWS)
        if learned.baseline is None or learned.baseline.tooth is None:
            raise SystemExit(f"[tooth_calibration] {row['bag']}: no tooth baseline learned ({learned.bag.problems})")
        faults = {}
        for (d, s, label, p, _), fault_row in sorted(rows.items()):
            if (d, s, p) == (drivetrain, seed, point) and label != str(FaultLabel()):
                judged = replay(str(out / fault_row["bag"]), baseline=learned.baseline)
                faults[FaultLabel.parse(label)] = [found.deviation for _, found in judged.departures]
        machines[(drivetrain, seed, point)] = (read_nameplate(drivetrain).settings().pinion_teeth, faults)
        print(f"[tooth_calibration] {drivetrain} seed {seed} at {point}: {len(faults)} fault recordings", flush=True)
    return machines


def calibrate(machines: dict) -> tuple[ToothSignatures, dict]:
    """The signatures of ``machine_departures``, and what the machines-against-each-other matching gave: a machine
    is a drivetrain and a seed, at any of its operating points."""
    count = len({key[:2] for key in machines})
    if count < 2:
        raise ValueError("the tooth signatures' threshold is set by two machines at least, each against the others")
    labels, templates, owners = [], [], []
    for key, (teeth, faults) in machines.items():
        for label, deviations in faults.items():
            labels.append(label)
            templates.append(tuple(signature(np.mean(deviations[HORIZONS[0]:], axis=0), teeth)))
            owners.append(key[:2])
    right, wrong = [], 0
    for key, (teeth, faults) in machines.items():
        others = [i for i, owner in enumerate(owners) if owner != key[:2]]
        held_out = ToothSignatures(tuple(labels[i] for i in others), tuple(templates[i] for i in others), 1.0,
                                   count - 1)
        for label, deviations in faults.items():
            if label.stage < 2:
                continue
            for deviation in deviations[HORIZONS[0]:]:
                found = held_out.match(signature(deviation, teeth))
                if found.label.fault_type == label.fault_type:
                    right.append(found.similarity)
                else:
                    wrong += 1
    threshold = float(np.percentile(right, THRESHOLD_PERCENTILE))
    return ToothSignatures(tuple(labels), tuple(templates), threshold, count), \
        {"machines": sorted({f"{key[0]} seed {key[1]}" for key in machines}),
         "operating_points": sorted({key[2] for key in machines}), "held_out_windows": len(right) + wrong,
         "held_out_type_right": len(right) / (len(right) + wrong)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("out/tooth_signatures"), help="fleet output directory")
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    specs = [spec for sweep in SWEEPS for spec in read_sweep(ROOT / sweep)]
    version = code_version()
    with dask_client(args.workers, args.scheduler) as client:
        run_sweep(specs, args.out, client)
    signatures, held_out = calibrate(machine_departures(args.out, runs_of(args.out, specs, version)))
    model_path = DEFAULT_MODEL.resolve()
    model = json.loads(model_path.read_text())
    model["tooth_signatures"] = dict(signatures.to_dict(), calibration=held_out)
    model_path.write_text(json.dumps(model, indent=1))
    print(f"[tooth_calibration] {len(signatures.labels)} templates, similarity threshold {signatures.threshold:.3f}; "
          f"machines against each other: type right in {100 * held_out['held_out_type_right']:.0f} % of "
          f"{held_out['held_out_windows']} departing windows of stages >= 2; wrote {model_path} in "
          f"{time.perf_counter() - started:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
