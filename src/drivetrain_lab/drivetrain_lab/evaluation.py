"""Held-out evaluation of the fault detector; writes docs/detector_evaluation.md and its PNG.

Operating points not used for calibration (supply 45 and 55 Hz x load 35, 65, 90 % of rated), sensor noise
none, 20 dB and 10 dB SNR, three noise seeds each; 1 s windows with 50 % overlap, pinion y channel, shaft
frequency from the speed signal; every window judged by the detector's own WindowMonitor. The operating points
run on Dask (``fleet.dask_client``), gathered in grid order.

Usage: python -m drivetrain_lab.evaluation [--workers N | --scheduler tcp://HOST:8786]
"""
import argparse
import math
import time
from collections import Counter, defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drivetrain_model.description import load as load_description  # noqa: E402
from drivetrain_model.faults import Fault  # noqa: E402
from fault_detector_node.classifier import FaultClassifier  # noqa: E402
from fault_detector_node.labels import FAULT_TYPES, FaultLabel, VerdictKind  # noqa: E402

from .fleet import add_cluster_arguments, dask_client  # noqa: E402
from .progress import progress  # noqa: E402
from .roc import ROC_CLASSES, area, best_detection, rate_above, roc, roc_panel, stage_class  # noqa: E402
from .signatures import ALL_FAULTS, current_windows, featurize, label, operating_grid, record  # noqa: E402

FREQUENCIES = (45.0, 55.0)
LOADS = (0.35, 0.65, 0.9)
NOISE_DB = (float("inf"), 20.0, 10.0)
SEEDS = (1, 2, 3)
# [A] the current probes' white noise: none, a tenth of paper_realistic's, paper_realistic's (model_parameters.md)
CURRENT_NOISE = (0.0, 0.005, 0.05)
CURRENT_RISE_DB = 6.0  # a window reveals a fault in the current when f_1 +- f_r stand this far over the healthy's
REALISTIC = "paper_realistic"  # whose current is evaluated too: runout, load fluctuation, its own probes' noise
REALISTIC_FAULTS = (Fault(), Fault("root_fracture", 4), Fault("interior_fatigue", 2))
DOCS = Path(__file__).resolve().parents[3] / "docs"  # the repository's, from the source tree
HEALTHY = str(FaultLabel())
CLASSES = [str(label(f)) for f in ALL_FAULTS]
PREDICTED = CLASSES + [f"{t}_?" for t in sorted(FAULT_TYPES)] + ["undetermined"]


def predicted_label(kind: VerdictKind, fault_type: str, stage: int) -> str:
    """A verdict as the confusion matrices' columns name it: a class, a type without its stage, or undetermined."""
    if kind is VerdictKind.HEALTHY:
        return HEALTHY
    if kind is VerdictKind.FAULT:
        return str(FaultLabel(fault_type, stage)) if stage else f"{fault_type}_?"
    return "undetermined"


def point_rows(point) -> tuple[list, float, list]:
    """(true, predicted, noise, features, detection score: the healthy distance over its threshold) of every
    window of ``point``, the peak mesh force of TIFF 2 over that of
    TRF 4 there, and (true, probe noise, the weaker of f_1 +- f_r [dB re f_1], that over the highest healthy
    window's of another noise draw at the same point and noise [dB]) of every current window (on a worker)."""
    classifier = FaultClassifier.load()
    recordings = record(point)
    peak = {str(label(r.fault)): r.peak_mesh_force for r in recordings}
    rows = [(str(true), predicted_label(verdict.verdict, verdict.fault_type, verdict.stage), snr, features,
             verdict.healthy_distance / classifier.threshold)
            for snr in NOISE_DB for seed in SEEDS
            for true, features, verdict in featurize(recordings, snr, seed, classifier)]
    current_rows = []
    for noise in CURRENT_NOISE:
        levels = {}  # seed -> class -> the windows' first sidebands
        for seed in SEEDS:
            rng = np.random.default_rng([seed, 7])
            levels[seed] = {str(label(r.fault)): [first_pair_db(s) for s in current_windows(r, noise, rng)]
                            for r in recordings}
        for seed, baseline_seed in zip(SEEDS, SEEDS[1:] + SEEDS[:1]):
            # the machine's healthy level from another noise draw
            current_rows += rise_rows(levels[seed], max(levels[baseline_seed][HEALTHY]), noise)
    # the machine with runout and a fluctuating load, through its own noisy probes
    realistic = record(point, faults=REALISTIC_FAULTS, description=load_description(REALISTIC))
    levels = {str(label(r.fault)): [first_pair_db(s) for s in current_windows(r, 0.0, None)] for r in realistic}
    current_rows += rise_rows(levels, max(levels[HEALTHY]), REALISTIC, f"{REALISTIC} ")
    return rows, peak["interior_fatigue_2"] / peak["root_fracture_4"], current_rows


def confusion_matrix(pairs) -> np.ndarray:
    """Window counts by true class (rows, CLASSES) and verdict (columns, PREDICTED) of (true, predicted) pairs."""
    confusion = np.zeros((len(CLASSES), len(PREDICTED)), dtype=int)
    for true, predicted in pairs:
        confusion[CLASSES.index(true), PREDICTED.index(predicted)] += 1
    return confusion


def confusion_table(confusion: np.ndarray) -> list[str]:
    """A confusion matrix as a markdown table, the classes no window is of left out."""
    lines = ["| true \\ verdict | " + " | ".join(PREDICTED) + " |", "|---" * (len(PREDICTED) + 1) + "|"]
    return lines + [f"| {cls} | " + " | ".join(str(v) for v in confusion[i]) + " |"
                    for i, cls in enumerate(CLASSES) if confusion[i].any()]


def rise_rows(levels: dict, reference: float, noise, prefix: str = "") -> list:
    """(class, noise, level, level over ``reference``) of every window's first sidebands in ``levels``."""
    return [(prefix + cls, noise, level, level - reference) for cls, values in levels.items() for level in values]


def first_pair_db(signature) -> float:
    """The weaker of the current's f_1 +- f_r sidebands [dB re f_1]."""
    return float(min(signature.sideband_levels_db[k] for k in (-1, 1)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    rows = []  # (true, predicted, noise, features, detection score)
    impact_ratios = []  # peak mesh force of TIFF 2 over that of TRF 4, per operating point
    current_rows = []  # (true, probe noise, first sidebands [dB re f_1], their rise over healthy [dB])
    grid = operating_grid(FREQUENCIES, LOADS)
    with dask_client(args.workers, args.scheduler) as client:
        futures = client.map(point_rows, grid, pure=False)
        for point, future in progress(zip(grid, futures), "evaluation, operating point by point", len(grid)):
            point_result, ratio, point_currents = future.result()
            rows += point_result
            impact_ratios.append(ratio)
            current_rows += point_currents
            print(f"[evaluate] {point}: {len(rows)} windows ({time.perf_counter() - started:.0f} s)", flush=True)
    write_report(rows, impact_ratios, current_rows, time.perf_counter() - started)


def rates(rows):
    out = {}
    for cls in CLASSES:
        mine = [r for r in rows if r[0] == cls]
        detected = sum(r[1] != HEALTHY for r in mine) / len(mine)
        kind = FaultLabel.parse(cls).fault_type
        typed = [r for r in mine if r[1] not in ("undetermined", HEALTHY) and r[1].rpartition("_")[0] == kind]
        staged = sum(r[1] == cls for r in typed)
        unstaged = sum(r[1] == f"{kind}_?" for r in typed)
        n = len(mine)
        out[cls] = (n, detected, len(typed) / n, staged / n, unstaged / n, (len(typed) - staged - unstaged) / n)
    return out


# What moved since the evaluation before it (at commit eb23f8f), stated once the run was looked at.
CHANGES = """## What changed since the previous evaluation

- A fault is now reported with the type and stage most of the last 20 judged windows that named a type named
  (`fault_detector_node.type_vote`; its length chosen on the tooth signatures' calibration machines under the
  supply sweep, `docs/model_parameters.md`). On the ideal twin every recording's windows already agreed on their
  type: this report is the same window for window.
- On the realistic machines (`docs/machine_evaluation.md`, each against its own baseline) the vote changes what the
  supply sweep types: stages 2-4 typed right in 85 % of their windows (76 % by each window alone), another type
  named in 9 % (18 %); TFF 3 and 4 staged right in 74 % (67 %). It also carries a wrong majority: seed 2's TIFF 2
  under the sweep, named a TIFF in 37 % of its windows alone, is now in 12 %, and seed 1's TFF 3 is staged right in
  10 % (37 %). At the rated supply and under the +-10 % load the types are as before (100 % and 94 %); detection,
  false alarms and the ROC curves do not change, since the vote names no fault the window did not find.
"""


def current_summary(current_rows, cls: str, noise) -> tuple[float, float, float]:
    """(median f_1 +- f_r level [dB], median rise [dB], share of windows revealing the fault) of a class."""
    mine = [(level, rise) for c, n, level, rise in current_rows if c == cls and n == noise]
    return (float(np.median([level for level, _ in mine])), float(np.median([rise for _, rise in mine])),
            float(np.mean([rise >= CURRENT_RISE_DB for _, rise in mine])))


def current_section(current_rows) -> list[str]:
    """What the stator current alone reveals, per class and probe noise."""
    lines = ["## The motor current alone (MCSA)", "",
             "The same recordings' phase a stator current (motor_node's motor/current, 20 kHz) over the same 1 s "
             "windows, through the detector's `current_signature`: the weaker of the sidebands f_1 +- f_r, in dB "
             "re the supply line, and its rise over the highest healthy window's of another noise draw at the same "
             "operating point and probe noise (the machine's healthy baseline). A window *reveals* the fault when "
             "that rise is at least "
             f"{CURRENT_RISE_DB:g} dB. Probe noise: white, per phase sample (paper_realistic's probes: 0.05 A). "
             "The co-simulation's exchange puts TRF 4's and TIFF 2's f_1 +- f_r about 5 dB above the fully coupled "
             "model's (docs/model_parameters.md, stator current probes).", "",
             "| class | " + " | ".join(f"probe noise {n:g} A: f_1 +- f_r median [dB] / rise median [dB] / revealed"
                                      for n in CURRENT_NOISE) + " |",
             "|---" * (len(CURRENT_NOISE) + 1) + "|"]
    revealed_by = {}
    for cls in CLASSES:
        cells = []
        for noise in CURRENT_NOISE:
            level, rise, revealed_by[cls, noise] = current_summary(current_rows, cls, noise)
            cells.append(f"{level:.1f} / {rise:+.1f} / {revealed_by[cls, noise]:.1%}")
        lines.append(f"| {cls} | " + " | ".join(cells) + " |")
    lines += ["", f"On {REALISTIC} (its runout, load fluctuation and 0.05 A probes, the same operating points, "
              "the rise over its own healthy windows' highest):", "",
              "| class | f_1 +- f_r median [dB] | rise median [dB] | revealed |", "|---|---|---|---|"]
    for fault in REALISTIC_FAULTS:
        cls = str(label(fault))
        level, rise, revealed_by[REALISTIC, cls] = current_summary(current_rows, f"{REALISTIC} {cls}", REALISTIC)
        lines.append(f"| {cls} | {level:.1f} | {rise:+.1f} | {revealed_by[REALISTIC, cls]:.1%} |")
    lines.append("")
    for noise in CURRENT_NOISE:
        shown = [c for c in CLASSES if c != HEALTHY and revealed_by[c, noise] >= 0.95]
        lines.append(f"- Probe noise {noise:g} A: the current alone reveals (in at least 95 % of windows) "
                     + (", ".join(shown) if shown else "no fault stage") + f"; healthy windows over the baseline "
                     f"(false alarms) {revealed_by[HEALTHY, noise]:.1%}.")
    shown = [str(label(f)) for f in REALISTIC_FAULTS[1:] if revealed_by[REALISTIC, str(label(f))] >= 0.95]
    lines.append(f"- {REALISTIC}: the current alone reveals " + (", ".join(shown) if shown else "no fault") +
                 "; its healthy pair's runout (16 and 19 um) already puts f_r sidebands into the current, which a "
                 "fault has to rise over.")
    lines.append("")
    return lines


def noise_name(snr: float) -> str:
    return "none" if math.isinf(snr) else f"{snr:g} dB SNR"


def roc_section(rows) -> list[str]:
    """Per noise level, the ROC figures of the detection score (the healthy distance over its threshold: a window
    is a fault where it exceeds 1) for stage 1 and for stages 2-4 against the healthy windows; writes
    docs/detector_roc.png."""
    lines = ["## ROC curves of the detection score", "",
             "Per noise level, the detection score of a window is its features' distance from the calibration's "
             "healthy class over the distance the detector takes as a fault: it alarms where the score exceeds 1, "
             "the operating point marked on the curves. 'at 1 %' is what the same score would detect at the lowest "
             "threshold that keeps the false alarms within 1 % of the healthy windows, and that threshold. Per "
             "machine, imperfection level and speed profile, each machine with its own declared baseline (and the "
             "tooth trend), the same figures are in docs/machine_evaluation.md.", "", "![ROC curves](detector_roc.png)",
             "", "| noise | healthy windows | false alarms at 1 | class | windows | AUC | detected at 1 | at 1 % "
             "(threshold) |", "|---|---|---|---|---|---|---|---|"]
    fig, axes = plt.subplots(1, len(NOISE_DB), figsize=(3.4 * len(NOISE_DB), 3.6), squeeze=False)
    for ax, snr in zip(axes[0], NOISE_DB):
        mine = [r for r in rows if r[2] == snr]
        negatives = [r[4] for r in mine if r[0] == HEALTHY]
        classes = {cls: [r[4] for r in mine if r[0] != HEALTHY and stage_class(FaultLabel.parse(r[0]).stage) == cls]
                   for cls in ROC_CLASSES}
        for name, positives in classes.items():
            rate, threshold = best_detection(negatives, positives, 0.01)
            lines.append(f"| {noise_name(snr)} | {len(negatives)} | {rate_above(negatives, 1.0):.1%} | {name} | "
                         f"{len(positives)} | {area(*roc(negatives, positives)):.3f} | "
                         f"{rate_above(positives, 1.0):.1%} | {rate:.1%} ({threshold:.2f}) |")
        roc_panel(ax, negatives, classes, 0.01, f"noise: {noise_name(snr)}", first=ax is axes[0][0])
    fig.tight_layout()
    DOCS.mkdir(exist_ok=True)
    fig.savefig(DOCS / "detector_roc.png", dpi=110)
    plt.close(fig)
    agree = sum((r[4] > 1.0) == (r[1] != HEALTHY) for r in rows)
    return lines + ["", f"The score over 1 and the detector's alarm agree in {agree} of {len(rows)} windows.", ""]


def write_report(rows, impact_ratios, current_rows, seconds):
    lines = ["# Fault detector: held-out evaluation", "",
             f"Generated by `make evaluate` (`drivetrain_lab.evaluation`, {len(rows)} windows, {seconds:.0f} s). "
             f"Operating points not used for calibration: supply {FREQUENCIES} Hz x load {LOADS} of rated; sensor "
             f"noise none, 20 dB and 10 dB SNR (white, relative to the recording's power); noise seeds {SEEDS}. 1 s "
             "windows, 50 % overlap, pinion y acceleration, shaft frequency from the speed signal. Signals from the "
             "same co-simulation as the node graph (5 ms blocks), features and verdicts from the detector's "
             "WindowMonitor (the baseline learned from the healthy recording's first steady windows).", "",
             CHANGES]
    for title, subset in [("All noise levels", rows)] + [
            (f"Noise: {noise_name(n)}", [r for r in rows if r[2] == n])
            for n in NOISE_DB]:
        lines += [f"## {title}", "", "| class | windows | detected | type right | type and stage right | "
                  "type right, stage undetermined | type right, stage wrong |", "|---|---|---|---|---|---|---|"]
        for cls, (n, det, typ, stg, unstaged, wrong) in rates(subset).items():
            if cls == HEALTHY:
                lines.append(f"| healthy | {n} | false alarms {det:.1%} | | | | |")
            else:
                lines.append(f"| {cls} | {n} | {det:.1%} | {typ:.1%} | {stg:.1%} | {unstaged:.1%} | {wrong:.1%} |")
        lines.append("")
    overall = rates(rows)

    def worst(cls):
        return min(rates([r for r in rows if r[2] == n])[cls][2] for n in NOISE_DB)

    early = ", ".join(f"{c} {overall[c][1]:.1%}" for c in ("root_fracture_1", "flank_fracture_1", "interior_fatigue_1"))
    lines += ["## What this says", "",
              f"- Stage 1 is detected in {early} of windows: with these features the first stages of all three "
              "faults look healthy (the paper finds the early stages hard to tell apart too). The detector does "
              "not guess.",
              f"- Complete fractures: TRF 4 detected {overall['root_fracture_4'][1]:.1%}, typed "
              f"{overall['root_fracture_4'][2]:.1%}; TIFF 2 detected {overall['interior_fatigue_2'][1]:.1%}, typed "
              f"{overall['interior_fatigue_2'][2]:.1%}; TFF 4 detected {overall['flank_fracture_4'][1]:.1%}, typed "
              f"{overall['flank_fracture_4'][2]:.1%} (worst noise level: TRF 4 {worst('root_fracture_4'):.1%}, "
              f"TIFF 2 {worst('interior_fatigue_2'):.1%}, TFF 4 {worst('flank_fracture_4'):.1%}). TRF 4 and TIFF 2 "
              "both lose contact once per revolution and end it with an impact; what tells them apart is the "
              "entry-transient deficit (medians below): the broken-off root takes no load at its entry, the "
              "interior fracture's tooth enters like a healthy one and breaks off later.",
              "- Stages: where the evidence names a type but does not separate its stages the detector says so "
              "(stage 0, 'stage undetermined') rather than guess: "
              + (", ".join(f"{c} {overall[c][4]:.1%}" for c in CLASSES if c != HEALTHY and overall[c][4] > 0.01)
                 or "no class") + " of windows.",
              "- The healthy false-alarm rate and the stage 2-4 detection rates are in the tables above.", ""]
    clean = [r for r in rows if math.isinf(r[2])]
    lines += ["## The paper's qualitative findings, in these numbers (no noise)", ""]
    by_class = defaultdict(list)
    for true, _, _, f, _ in clean:
        by_class[true].append(f)
    area = {}  # phase-portrait area ratio median per complete fracture
    for cls in ("root_fracture_4", "interior_fatigue_2", "flank_fracture_4"):
        fs = by_class[cls]
        extent = dict(sorted(Counter(f.sideband_extent for f in fs).items()))
        exceed = np.mean([f.sidebands_exceed_mesh for f in fs])
        visible = np.median([f.mesh_above_floor_db for f in fs])
        fifth = np.median([min(f.sideband_levels_db[-5], f.sideband_levels_db[5]) for f in fs])
        area[cls] = np.median([f.phase_area_ratio for f in fs])
        deficit = np.median([f.entry_transient_deficit for f in fs])
        lines.append(f"- {cls}: sideband extent (highest k with f_m +- j f_r above the floor for all j <= k) "
                     f"{extent}; mesh line {visible:.1f} dB above the floor (median); sidebands exceed it in "
                     f"{exceed:.0%} of windows; f_m +- 5 f_r median "
                     f"{fifth:.1f} dB re the mesh line (the weaker side); phase-portrait area ratio median "
                     f"{area[cls]:.2f}; entry-transient deficit median {deficit:.2f}")
    ordered = area["root_fracture_4"] > area["interior_fatigue_2"] > area["flank_fracture_4"]
    verb = "holds" if ordered else "does not hold"
    lines += ["", f"- The paper's phase-portrait order TRF 4 > TIFF 2 > TFF 4 {verb} here "
              f"({area['root_fracture_4']:.2f}, {area['interior_fatigue_2']:.2f}, {area['flank_fracture_4']:.2f})."]
    lines.append("  Both portraits are dominated by the impact when the next tooth takes up the load after the free "
                 "flight; TIFF 2's peak mesh force (the simulator's) is "
                 f"{min(impact_ratios):.2f}-{max(impact_ratios):.2f} times TRF 4's over these operating points.")
    lines.append("")
    lines += current_section(current_rows)
    lines += roc_section(rows)
    confusion = confusion_matrix((true, predicted) for true, predicted, _, _, _ in rows)
    fig, ax = plt.subplots(figsize=(10, 8))
    shares = confusion / confusion.sum(axis=1, keepdims=True)
    ax.imshow(shares, cmap="Blues", vmin=0, vmax=1)
    for i in range(len(CLASSES)):
        for j in range(len(PREDICTED)):
            if confusion[i, j]:
                ax.text(j, i, f"{shares[i, j]:.2f}", ha="center", va="center", fontsize=7,
                        color="white" if shares[i, j] > 0.5 else "black")
    ax.set_xticks(range(len(PREDICTED)), PREDICTED, rotation=60, ha="right", fontsize=8)
    ax.set_yticks(range(len(CLASSES)), CLASSES, fontsize=8)
    ax.set(xlabel="detector verdict", ylabel="true fault", title="Held-out confusion (all noise levels)")
    fig.tight_layout()
    DOCS.mkdir(exist_ok=True)
    fig.savefig(DOCS / "detector_confusion.png", dpi=110)
    lines += ["## Confusion matrix (all noise levels)", "", "![confusion](detector_confusion.png)", "",
              *confusion_table(confusion)]
    (DOCS / "detector_evaluation.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
