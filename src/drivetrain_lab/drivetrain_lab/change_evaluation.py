"""Evaluate the mark of a window that straddles a fault change (``fault_detector_node.tooth_change``) and set
its threshold.

The recordings are fleet bags (sweeps/fault_changes.yaml, sweeps/fault_changes_supply.yaml): a fault appears,
grows or goes 2.25 s into each 5 s recording, on the paper, paper_realistic and small_50hz machines, at the rated
supply, under +-10 % random load and under a supply ramp; each replayed through the detector as a user replays a
bag (no baseline declared). Seeds ``CALIBRATION_SEEDS`` set the threshold: the ``NULL_PERCENTILE``-th percentile
of the change score over their windows that no change falls in, rounded up to a tenth. The other seeds are the
held-out machines; the report gives, per machine and condition, how many of the windows without a change are
marked (false marks), how many of those a change falls in are marked, by the change, how far the marked change
lies from the true one, and how far the share of the window the verdict's state holds (``consistent_fraction``,
which scales the confidence) lies from the truth.

Writes docs/change_evaluation.md. Usage: python -m drivetrain_lab.change_evaluation [--workers N |
--scheduler tcp://HOST:8786]
"""
from __future__ import annotations

import argparse
import json
import math
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from fault_detector_node.labels import FaultLabel, VerdictKind
from fault_detector_node.tooth_change import CHANGE_THRESHOLD, MIN_TURNS, SEARCHED_TURNS

from .fleet import add_cluster_arguments, code_version, dask_client, read_sweep, run_sweep, runs_of

ROOT = Path(__file__).resolve().parents[3]  # the repository's, from the source tree (the build links to it)
SWEEPS = ("sweeps/fault_changes.yaml", "sweeps/fault_changes_supply.yaml")
CALIBRATION_SEEDS = (11, 12)
NULL_PERCENTILE = 99
HEALTHY = str(FaultLabel())


def windows_of(out: Path, rows: dict) -> list[dict]:
    """Every window of the runs ``rows`` whose change score was taken (a usable speed), as the fleet's rows."""
    import pyarrow.parquet as pq
    found = []
    for row in rows.values():
        for window in pq.read_table(out / row["features"]).to_pylist():
            if window["change_score"] == window["change_score"]:
                found.append(window)
    return found


def condition(point: str) -> str:
    described = json.loads(point)
    if "supply_profile" in described:
        return "supply ramp"
    return "±10 % random load" if "load_fluctuation" in described else "rated"


def calibration_quiet_scores(windows: list[dict]) -> list[float]:
    """The change scores of the calibration seeds' windows that no change falls in."""
    return [w["change_score"] for w in windows if w["seed"] in CALIBRATION_SEEDS and "->" not in w["true_window"]]


def chosen_threshold(quiet: list[float]) -> float:
    """The threshold that ``calibration_quiet_scores`` set."""
    return math.ceil(np.percentile(quiet, NULL_PERCENTILE) * 10) / 10


def true_consistent(window: dict) -> float:
    """The share of a straddling window in the state its verdict names, from the ground truth: the part whose
    label the verdict names (a stage-0 fault: any stage of its type), the faulty parts for a fault of undetermined
    type, the healthy part for a healthy verdict."""
    before, after = window["true_window"].split("->")
    shares = ((before, window["true_change_fraction"]), (after, 1.0 - window["true_change_fraction"]))
    verdict = VerdictKind(window["verdict"])
    if verdict is VerdictKind.HEALTHY:
        return sum(share for label, share in shares if label == HEALTHY)
    if verdict is VerdictKind.UNDETERMINED:
        return sum(share for label, share in shares if label != HEALTHY)
    return sum(share for label, share in shares
               if label != HEALTHY and FaultLabel.parse(label).fault_type == window["fault_type"]
               and window["stage"] in (0, FaultLabel.parse(label).stage))


def evaluate(windows: list[dict], threshold: float) -> dict:
    """Per (drivetrain, condition) of the held-out seeds: the windows without a change and those marked; per change,
    the straddling windows, those marked, the marked ones' errors."""
    results = defaultdict(lambda: {"quiet": 0, "false_marks": 0, "changes": defaultdict(list)})
    for w in windows:
        if w["seed"] in CALIBRATION_SEEDS:
            continue
        cell = results[(w["drivetrain"], condition(w["operating_point"]))]
        marked = w["change_score"] >= threshold
        if "->" not in w["true_window"]:
            cell["quiet"] += 1
            cell["false_marks"] += marked
            continue
        duration = w["window_sample_count"] * w["time_s"] / w["window_first_sample_index"]  # [s]
        judged = w["verdict"] != VerdictKind.NO_DATA.value
        truth = true_consistent(w) if judged else None
        cell["changes"][w["true_window"]].append({
            "marked": marked, "judged": judged,
            "place_error_s": abs(w["change_fraction"] - w["true_change_fraction"]) * duration if marked else None,
            "consistent_error": abs(w["consistent_fraction"] - truth) if judged else None,
            "names_a_part": judged and truth > 0,
            "unmarked_consistent_error": abs(1.0 - truth) if judged else None})
    return results


def percent(part: float, whole: float) -> str:
    return f"{100 * part / whole:.0f} %" if whole else "-"


def write_report(results: dict, threshold: float, calibration: dict, path: Path, seconds: float) -> None:
    conditions = sorted(results)
    changes = sorted({change for cell in results.values() for change in cell["changes"]})
    out = [
        "# The mark of a window that straddles a fault change",
        "",
        f"Generated by `python -m drivetrain_lab.change_evaluation` ({seconds:.0f} s); the recordings are "
        f"{', '.join(f'`{s}`' for s in SWEEPS)}: a fault appears, grows or goes 2.25 s into each 5 s recording, "
        "replayed through the detector as a user replays a bag (1 s windows, half overlapping, no baseline "
        "declared). The detector marks a window whose pinion turns change at one tooth between an earlier and a "
        "later part (`fault_detector_node/tooth_change.py`); the share of the window in the state its verdict "
        "names (`consistent_fraction`) scales the verdict's confidence.",
        "",
        "## The threshold",
        "",
        f"Set on seeds {', '.join(map(str, CALIBRATION_SEEDS))} alone: the {NULL_PERCENTILE}th percentile of the "
        f"change score over their {calibration['quiet']} windows that no change falls in, rounded up to a tenth: "
        f"**{threshold:.1f}** (largest {calibration['largest']:.2f}). The detector's `CHANGE_THRESHOLD` is "
        f"{CHANGE_THRESHOLD:g}" + ("." if abs(threshold - CHANGE_THRESHOLD) < 1e-9 else
                                  f": NOT the value chosen here; set it to {threshold:.1f}.") +
        f" A change is placed between splits that leave {MIN_TURNS} turns either side, so one that falls in the "
        f"outer turns of a window cannot be placed there, and a window of fewer than {SEARCHED_TURNS} turns is not "
        "searched (no score: small_50hz's windows hold about 12).",
        "",
        "## Held-out machines (seeds other than the threshold's)",
        "",
        "Windows that no change falls in, and how many the detector marks (false marks):",
        "",
        "| machine | condition | windows | marked |",
        "|---|---|---|---|",
    ]
    for key in conditions:
        cell = results[key]
        out.append(f"| {key[0]} | {key[1]} | {cell['quiet']} | {percent(cell['false_marks'], cell['quiet'])} |")
    out += ["", "Windows that a change falls in, marked, per change (all conditions of each machine together; each "
            "change falls 0.25 s into one window and 0.75 s into the next):", "",
            "| change | " + " | ".join(sorted({k[0] for k in conditions})) + " |",
            "|---|" + "---|" * len({k[0] for k in conditions})]
    machines = sorted({k[0] for k in conditions})
    for change in changes:
        cells = []
        for machine in machines:
            found = [w for key in conditions if key[0] == machine for w in results[key]["changes"].get(change, [])]
            cells.append(f"{percent(sum(w['marked'] for w in found), len(found))} of {len(found)}")
        out.append(f"| {change} | " + " | ".join(cells) + " |")
    out += ["", "Per condition, every change together. The consistent share is the share of the window in the state "
            "its verdict names; where the verdict names neither of the window's states (a fault of another type or "
            "stage) the true share is 0 whatever the mark says, so the marked windows are also counted by whether "
            "their verdict names one of them and, of those, how many shares lie within 0.1 of the truth:", "",
            "| machine | condition | windows | marked | place error of the marked [s] (median, max) | error of the "
            "marked windows' consistent share (mean) | the same windows unmarked, a share of 1 (mean) | marked with a "
            "verdict that names one of the states | of those, share within 0.1 |",
            "|---|---|---|---|---|---|---|---|---|"]
    for key in conditions:
        found = [w for ws in results[key]["changes"].values() for w in ws]
        marked = [w for w in found if w["marked"]]
        judged = [w for w in marked if w["judged"]]
        naming = [w for w in judged if w["names_a_part"]]
        places = [w["place_error_s"] for w in marked]
        out.append(f"| {key[0]} | {key[1]} | {len(found)} | {percent(len(marked), len(found))} | "
                   + (f"{np.median(places):.2f}, {max(places):.2f}" if places else "-") + " | "
                   + (f"{np.mean([w['consistent_error'] for w in judged]):.2f}" if judged else "-") + " | "
                   + (f"{np.mean([w['unmarked_consistent_error'] for w in judged]):.2f}" if judged else "-")
                   + f" | {len(naming)} of {len(marked)} | "
                   + f"{sum(w['consistent_error'] < 0.1 for w in naming)} of {len(naming)} |")
    path.write_text("\n".join(out) + "\n")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("out/change_evaluation"), help="fleet output directory")
    parser.add_argument("--report", type=Path, default=ROOT / "docs" / "change_evaluation.md")
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    specs = [spec for sweep in SWEEPS for spec in read_sweep(ROOT / sweep)]
    version = code_version()  # once, as the sweep takes it
    with dask_client(args.workers, args.scheduler) as client:
        run_sweep(specs, args.out, client)
    windows = windows_of(args.out, runs_of(args.out, specs, version))
    quiet = calibration_quiet_scores(windows)
    threshold = chosen_threshold(quiet)
    results = evaluate(windows, threshold)
    write_report(results, threshold, {"quiet": len(quiet), "largest": max(quiet)}, args.report,
                 time.perf_counter() - started)
    print(f"[change_evaluation] threshold {threshold:.1f} (the detector's {CHANGE_THRESHOLD:g}); wrote {args.report}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
