"""The detector on machines it was not calibrated on, judged against the calibration's healthy gear and against
each machine's own declared-healthy baseline (python -m drivetrain_lab.machine_evaluation; `make evaluate-machines`).

The recordings are bags of the fleet (sweeps/machine_healthy.yaml, sweeps/machine_faults.yaml: each machine a
preset and a seed, so its own pitch errors; each recording its own noise; sweeps/machine_conditions_*.yaml: the
same paper_realistic machines under a supply sweep and under a random load), replayed through the detector's
replay path. Per machine and condition: the healthy bag's first ``DECLARED_WINDOWS`` judged windows are declared healthy
and teach the baseline; its later windows count the false alarms; every fault bag of the same machine under the
same condition is then judged with that baseline, and without it. Writes docs/machine_evaluation.md, with each
machine and condition's confusion matrix and the ROC curves of the detection score (docs/machine_roc.png).
"""
from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from fault_detector_node.labels import FaultLabel, VerdictKind  # noqa: E402
from fault_detector_node.replay import replay  # noqa: E402
from fault_detector_node.tooth_trend import DECLARED_WINDOWS, HORIZONS  # noqa: E402

from .evaluation import confusion_matrix, confusion_table, predicted_label  # noqa: E402
from .fleet import RunSpec, add_cluster_arguments, code_version, dask_client, read_sweep, run_sweep, runs_of  # noqa: E402
from .roc import ROC_CLASSES, area, best_detection, rate_above, roc, roc_panel, stage_class  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]  # the repository's, from the source tree (the build links to it)
SWEEPS = ("sweeps/machine_healthy.yaml", "sweeps/machine_faults.yaml")
# the same machines under a supply sweep and a random load, each with a baseline declared under that condition
CONDITION_SWEEPS = ("sweeps/machine_conditions_healthy.yaml", "sweeps/machine_conditions_faults.yaml")
OPERATING_SWEEP = "sweeps/operating_faults.yaml"  # the calibration's machine at constant and changing conditions
ALARMS = (VerdictKind.FAULT.value, VerdictKind.UNDETERMINED.value)
LONG = HORIZONS[-1]  # [windows] the tooth trend's long horizon


def judged(reports: list[dict]) -> list[dict]:
    return [r for r in reports if r["verdict"] != VerdictKind.NO_DATA.value]


def rates(reports: list[dict], truth: FaultLabel) -> dict:
    """Of the judged windows: detected (any alarm), typed (the right type), mistyped (a fault of another type: what
    misleads a maintenance engineer, where "type undetermined" does not), staged (type and stage); and detected
    once the tooth trend's long horizon holds its windows (from the LONG-th judged window of the recording)."""
    seen = judged(reports)
    n = len(seen)
    alarm = sum(r["verdict"] in ALARMS for r in seen)
    settled = seen[LONG - 1:]
    settled_alarm = sum(r["verdict"] in ALARMS for r in settled)
    typed = sum(r["verdict"] == VerdictKind.FAULT.value and r["fault_type"] == truth.fault_type for r in seen)
    mistyped = sum(r["verdict"] == VerdictKind.FAULT.value and r["fault_type"] != truth.fault_type for r in seen)
    staged = sum(r["verdict"] == VerdictKind.FAULT.value and (r["fault_type"], r["stage"]) ==
                 (truth.fault_type, truth.stage) for r in seen)
    return {"windows": len(reports), "judged": n, "detected": alarm / n if n else float("nan"),
            "typed": typed / n if n else float("nan"), "mistyped": mistyped / n if n else float("nan"),
            "staged": staged / n if n else float("nan"),
            "settled": len(settled), "detected_settled": settled_alarm / len(settled) if settled else float("nan")}


def detection_score(report: dict) -> float:
    """A judged window's detection score: the larger of its features' distance from the healthy windows and its
    tooth's departure, each over the value the detector takes as a fault (NaN parts, no tooth trend, left out).
    The detector alarms exactly where it exceeds 1: the operating point its ROC curve marks."""
    ratios = [report[value] / report[limit] for value, limit in (("healthy_distance", "healthy_distance_threshold"),
                                                                 ("tooth_departure", "tooth_departure_threshold"))
              if report[value] == report[value] and report[limit] > 0]
    return max(ratios) if ratios else float("nan")


def window_outcomes(reports: list[dict]) -> list[tuple[float, str, bool]]:
    """(detection score, predicted class as the confusion matrices name it, alarmed) of every judged window."""
    return [(detection_score(r), predicted_label(VerdictKind(r["verdict"]), r["fault_type"], r["stage"]),
             r["verdict"] in ALARMS) for r in judged(reports)]


def evaluate_operating(out: Path, specs: list[RunSpec], version: str) -> dict:
    """{operating point (JSON): {fault: rates}}: the calibration's machine judged as calibrated."""
    results = defaultdict(dict)
    for (_, _, fault, point, _), row in sorted(runs_of(out, specs, version).items()):
        results[point][fault] = rates(replay(str(out / row["bag"])).reports, FaultLabel.parse(fault))
    return dict(results)


def evaluate(out: Path, specs: list[RunSpec], version: str) -> dict:
    """{(drivetrain, seed, operating point JSON): {"healthy": {...}, "faults": {label: {"calibration": rates,
    "baseline": rates}}}}: a machine under one condition, its baseline declared under it."""
    latest = {(d, s, p, f): row for (d, s, f, p, _), row in runs_of(out, specs, version).items()}
    machines = sorted({(d, s, p) for d, s, p, _ in latest})
    results = {}
    for drivetrain, seed, point in machines:
        healthy = latest[(drivetrain, seed, point, "healthy")]
        learned = replay(str(out / healthy["bag"]), declare_healthy=DECLARED_WINDOWS)
        plain = replay(str(out / healthy["bag"]))
        after = [r for r in learned.reports if r["verdict"] != VerdictKind.NO_DATA.value]
        learned_end = max((r["window_first_sample_index"] for r in learned.reports
                           if "learning this machine" in r["summary"]), default=0)
        tail = [r for r in plain.reports if r["window_first_sample_index"] > learned_end]
        tooth = learned.baseline.tooth if learned.baseline is not None else None
        entry = {"healthy": {"baseline": rates(after, FaultLabel()), "calibration": rates(tail, FaultLabel()),
                             "outcomes": window_outcomes(after),
                             "learned": learned.baseline is not None,
                             "tooth_thresholds": tooth.thresholds if tooth else (),
                             "band_thresholds": tooth.band_thresholds if tooth else (),
                             "tooth_worst": max((r["tooth_departure"] / r["tooth_departure_threshold"] for r in after),
                                                default=float("nan"))},
                 "faults": {}}
        for (d, s, p, fault), row in sorted(latest.items()):
            if (d, s, p) != (drivetrain, seed, point) or fault == "healthy":
                continue
            truth = FaultLabel.parse(fault)
            bag = str(out / row["bag"])
            own = replay(bag, baseline=learned.baseline).reports
            entry["faults"][fault] = {"calibration": rates(replay(bag).reports, truth), "baseline": rates(own, truth),
                                      "outcomes": window_outcomes(own)}
        results[(drivetrain, seed, point)] = entry
    return results


def condition(point: str) -> str:
    """An operating point (JSON) in words: the steady recordings have none."""
    return "at its rated supply" if point == "{}" else f"at {point}"


def percent(x: float) -> str:
    return "-" if x != x else f"{100 * x:.0f}"


def rate_spread(values: list[float]) -> str:
    """The range and mean of rates over recordings, in per cent (NaN, no judged window, left out)."""
    values = [v for v in values if v == v]
    if not values:
        return "- (no window judged)"
    return f"{percent(min(values))}-{percent(max(values))} % (mean {percent(sum(values) / len(values))} %)"


def write_report(results: dict, operating: dict, path: Path, seconds: float) -> None:
    lines = ["# The detector on machines it was not calibrated on", "",
             f"Generated by `python -m drivetrain_lab.machine_evaluation` in {seconds:.0f} s from the fleet's bags of "
             "`sweeps/machine_healthy.yaml`, `sweeps/machine_faults.yaml`, `sweeps/machine_conditions_healthy.yaml`, "
             "`sweeps/machine_conditions_faults.yaml` and `sweeps/operating_faults.yaml`. The detector's model is the"
             " packaged calibration (the ideal `paper` machine, `make calibrate`). A machine is a preset and a seed "
             "(its own pitch errors); every recording has its own noise and load fluctuation. 'calibration': judged "
             "against the calibration's healthy gear, as the detector does until told otherwise; 'baseline': the "
             f"healthy recording's first {DECLARED_WINDOWS} judged windows declared healthy (`replay_bag "
             "--declare-healthy`, the node's `~/declare_healthy`), every later window and every fault recording of "
             "the same machine under the same condition judged against them: the features' distance from its"
             " healthy windows, and the tooth"
             " trend (a pinion pitch's departure from its healthy synchronous average, the wheel's taken out, over "
             "the last judged windows, read in all orders and, where the healthy period was declared at one "
             "speed, in the mesh band too, each against its own threshold; `fault_detector_node/tooth_trend.py`). "
             "A departing tooth is named by its "
             "departure's shape where that is as alike one of the tooth signatures as the calibration's machines are"
             " to each other (`make calibrate`'s `drivetrain_lab.tooth_calibration`: paper_realistic seeds 11-14 "
             "at 50, 55 and 60 Hz under the random load, never judged here); otherwise its features type it, or it "
             "is 'fault, type undetermined'. Rates are of the judged windows (no verdict during the start's ramp or "
             "outside the speeds the model or the baseline covers).", ""]
    for (drivetrain, seed, point), entry in results.items():
        h = entry["healthy"]
        lines += [f"## {drivetrain}, seed {seed}, {condition(point)}", "",
                  f"Healthy: false alarms {percent(h['calibration']['detected'])} % of "
                  f"{h['calibration']['judged']} judged windows against the calibration, "
                  f"{percent(h['baseline']['detected'])} % of {h['baseline']['judged']} against its own baseline "
                  f"({'learned' if h['learned'] else 'NOT learned'}). The tooth trend's thresholds: "
                  + ", ".join(f"{t:.2f} over {n} windows" for n, t in h["tooth_thresholds"])
                  + ("; in the mesh band " + ", ".join(f"{t:.2f}" for _, t in h["band_thresholds"])
                     if h["band_thresholds"] else "; no mesh band (declared at speeds that differ)")
                  + f"; the healthy departure after learning at most {percent(h['tooth_worst'])} % of its "
                  "threshold.", "",
                  "| fault | judged (cal / own) | detected % (cal / own) | own: detected % from window "
                  f"{LONG} on | type right % (cal / own) | type wrong % (cal / own) | stage right % (cal / own) |",
                  "|---|---|---|---|---|---|---|"]
        for fault, r in entry["faults"].items():
            c, b = r["calibration"], r["baseline"]
            lines.append(f"| {fault} | {c['judged']} / {b['judged']} | {percent(c['detected'])} / "
                         f"{percent(b['detected'])} | {percent(b['detected_settled'])} of {b['settled']} | "
                         f"{percent(c['typed'])} / {percent(b['typed'])} | "
                         f"{percent(c['mistyped'])} / {percent(b['mistyped'])} | "
                         f"{percent(c['staged'])} / {percent(b['staged'])} |")
        lines.append("")
    lines += ["## The calibration's machine at changing conditions", "",
              "The `paper` machine judged as calibrated, at a constant 50 Hz supply, under a supply ramp (40 to 60 "
              "Hz over the recording: the speed changes by 3 to 5 % within every window, where the detector gave "
              "no verdict before it tracked orders), and with a random load torque. Every window is order-tracked "
              "(resampled at equal shaft angles from the speed stream):", "",
              "| fault | " + " | ".join(f"{point} judged / detected / type / stage %" for point in operating) + " |",
              "|---|" + "---|" * len(operating)]
    faults = sorted({fault for by_fault in operating.values() for fault in by_fault})
    for fault in faults:
        cells = []
        for by_fault in operating.values():
            r = by_fault.get(fault)
            cells.append("-" if r is None else f"{r['judged']} / {percent(r['detected'])} / {percent(r['typed'])} / "
                                              f"{percent(r['staged'])}")
        lines.append(f"| {fault} | " + " | ".join(cells) + " |")
    groups = by_condition(results)
    roc_figure(groups, path.with_name("machine_roc.png"))
    lines += ["", "For healthy, 'detected' is the false-alarm rate.", "", *condition_lines(groups),
              "## Against the issue's targets", ""] + summary_lines(results) + [""]
    path.write_text("\n".join(lines))


def by_condition(results: dict) -> dict:
    """{(drivetrain, point): {"healthy": outcomes, "stage 1": outcomes, "stages 2-4": outcomes, "pairs": [(true,
    predicted)]}}: the own-baseline windows of every seed of a machine under one condition."""
    groups = defaultdict(lambda: defaultdict(list))
    for (drivetrain, _, point), entry in results.items():
        group = groups[(drivetrain, point)]
        group["healthy"] += entry["healthy"]["outcomes"]
        group["pairs"] += [(str(FaultLabel()), predicted) for _, predicted, _ in entry["healthy"]["outcomes"]]
        for fault, r in entry["faults"].items():
            group[stage_class(FaultLabel.parse(fault).stage)] += r["outcomes"]
            group["pairs"] += [(fault, predicted) for _, predicted, _ in r["outcomes"]]
    return {key: dict(group) for key, group in groups.items()}


def scores_of(group: dict) -> tuple[list[float], dict[str, list[float]]]:
    """The detection scores of a ``by_condition`` group: its healthy windows', and each class's."""
    return ([score for score, _, _ in group["healthy"]],
            {cls: [score for score, _, _ in group.get(cls, ())] for cls in ROC_CLASSES})


def allowed_false_alarms(drivetrain: str) -> float:
    """The issue's false-alarm target: 1 % on paper_realistic, 2 % on another machine."""
    return 0.01 if drivetrain == "paper_realistic" else 0.02


def condition_lines(groups: dict) -> list[str]:
    """Per machine and condition: the detection score's ROC figures with the operating point, and the confusion
    matrix of the own-baseline verdicts."""
    lines = ["## ROC curves and confusion matrices, machine by machine and condition by condition", "",
             "Own baseline, every seed of a machine together. The detection score of a judged window is the larger "
             "of its features' distance from the declared healthy windows and its tooth's departure, each over the "
             "value the detector takes as a fault (`detection_score`): the detector alarms where it exceeds 1, the "
             "operating point marked on the curves. 'at the target' is what the same score would detect at the "
             "lowest threshold that keeps the false alarms within the target (1 % of the healthy windows on "
             "paper_realistic, 2 % on another machine), and that threshold.", "",
             "![ROC curves](machine_roc.png)", "",
             "| machine | condition | healthy windows | false alarms at 1 | class | windows | AUC | detected at 1 "
             "| at the target (threshold) |", "|---|---|---|---|---|---|---|---|---|"]
    matrices = []
    for (drivetrain, point), group in groups.items():
        negatives, classes = scores_of(group)
        for cls, positives in classes.items():
            rate, threshold = best_detection(negatives, positives, allowed_false_alarms(drivetrain))
            lines.append(f"| {drivetrain} | {condition(point)} | {len(negatives)} | "
                         f"{percent(rate_above(negatives, 1.0))} % | {cls} | {len(positives)} | "
                         f"{area(*roc(negatives, positives)):.3f} | {percent(rate_above(positives, 1.0))} % | "
                         f"{percent(rate)} % ({threshold:.2f}) |")
        matrices += [f"### {drivetrain}, {condition(point)}", "", *confusion_table(confusion_matrix(group["pairs"])),
                     ""]
    outcomes = [o for group in groups.values() for key in ("healthy", *ROC_CLASSES) for o in group.get(key, ())]
    agree = sum((score > 1.0) == alarmed for score, _, alarmed in outcomes)
    lines += ["", f"The score over 1 and the detector's alarm agree in {agree} of {len(outcomes)} judged windows.", "",
              "Confusion matrices (window counts; columns as in docs/detector_evaluation.md: a class, a type whose "
              "stage is undetermined, or 'undetermined', a fault of undetermined type):", ""]
    return lines + matrices


def roc_figure(groups: dict, path: Path) -> None:
    fig, axes = plt.subplots(1, len(groups), figsize=(3.2 * len(groups), 3.6), squeeze=False)
    for ax, ((drivetrain, point), group) in zip(axes[0], groups.items()):
        name = "rated" if point == "{}" else ("load" if "load_fluctuation" in point else "sweep")
        roc_panel(ax, *scores_of(group), allowed_false_alarms(drivetrain), f"{drivetrain}\n{name}",
                  first=ax is axes[0][0])
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def summary_lines(results: dict) -> list[str]:
    """The figures the targets name, from the tables above, with their verdicts."""
    by_machine = defaultdict(lambda: defaultdict(list))
    for (drivetrain, _, point), entry in results.items():
        figures = by_machine[(drivetrain, point)]
        figures["fa"].append(entry["healthy"]["baseline"]["detected"])
        for fault, r in entry["faults"].items():
            label = FaultLabel.parse(fault)
            key = "stage1" if label.stage == 1 else "later"
            figures[key + "_detected"].append(r["baseline"]["detected"])
            figures[key + "_settled"].append(r["baseline"]["detected_settled"])
            figures[key + "_typed"].append(r["baseline"]["typed"])
            figures[key + "_mistyped"].append(r["baseline"]["mistyped"])

    def mean(figures: dict, key: str) -> float:
        values = [v for v in figures.get(key, ()) if v == v]
        return sum(values) / len(values) if values else float("nan")

    out = []
    for (drivetrain, point), figures in by_machine.items():
        def spread(key: str) -> str:
            return rate_spread(figures[key])
        line = (f"- {drivetrain} {condition(point)} with its own baseline: false alarms {spread('fa')} of the "
                f"healthy windows (target <= 1 % on paper_realistic, <= 2 % on another machine); stage 1 detected "
                f"in {spread('stage1_detected')} of the windows (target >= 80 %), in {spread('stage1_settled')} from "
                f"the {LONG}th window of the recording on (the tooth trend's long horizon full); stages >= 2 "
                f"detected in {spread('later_detected')} (target >= 95 %, >= 90 % on another machine), type right "
                f"in {spread('later_typed')} (target >= 95 %), another type named in {spread('later_mistyped')}.")
        steady = by_machine.get((drivetrain, "{}"))
        if point != "{}" and steady is not None:
            names = {"fa": "false alarms", "stage1_detected": "stage 1 detected", "later_detected":
                     "stages >= 2 detected", "later_typed": "typed"}
            shifts = [(names[key], 100 * (mean(figures, key) - mean(steady, key))) for key in names]
            line += (" Against the same machines at their rated supply (target: within 5 points), in points of "
                     "the means: " + ", ".join(f"{name} {shift:+.0f}" for name, shift in shifts)
                     + f"; {'all' if all(abs(v) <= 5 for _, v in shifts) else 'NOT all'} within 5.")
        out.append(line)
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("out/machine_evaluation"), help="fleet output directory")
    parser.add_argument("--report", type=Path, default=ROOT / "docs" / "machine_evaluation.md")
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    specs = [spec for sweep in SWEEPS + CONDITION_SWEEPS for spec in read_sweep(ROOT / sweep)]
    operating_specs = read_sweep(ROOT / OPERATING_SWEEP)
    # once, as the sweeps take it: a source edited while they run must not hide their runs from the report
    version = code_version()
    with dask_client(args.workers, args.scheduler) as client:
        run_sweep(specs, args.out, client)
        run_sweep(operating_specs, args.out / "operating", client)
    results = evaluate(args.out, specs, version)
    operating = evaluate_operating(args.out / "operating", operating_specs, version)
    write_report(results, operating, args.report, time.perf_counter() - started)
    print("\n".join(summary_lines(results)))
    print(f"[machine_evaluation] wrote {args.report}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
