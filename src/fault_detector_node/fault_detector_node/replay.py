"""replay_bag: run the detector over a recorded bag, offline, without DDS.

The same WindowMonitor as the live node, fed with the bag's gear/acceleration, motor/speed and motor/current in
log-time order: deterministic, and as fast as the analysis goes. Writes the reports as JSON lines (--out) and prints a
summary table with the bag's own ground truth (gear/fault_state). A damaged bag is read as far as it goes
and its problems are printed; nothing raises a traceback at the user.
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass, field

from drivetrain_bags.bag import BagError, BagReport, read_messages
from drivetrain_ros import topics
from drivetrain_ros.waveform import MalformedWaveform, from_msg

from .analysis import AnalysisSettings
from .baseline import MachineBaseline
from .classifier import DEFAULT_MODEL, FaultClassifier, ModelError
from .labels import FaultLabel, VerdictKind
from .machine import nameplate_of, read_nameplate
from .monitor import SpeedHistory, WindowMonitor, current_history, report_fields

ACCEL = topics.absolute(topics.GEAR_ACCELERATION)
SPEED = topics.absolute(topics.MOTOR_SPEED)
CURRENT = topics.absolute(topics.MOTOR_CURRENT)
TRUTH = topics.absolute(topics.GEAR_FAULT_STATE)
DRIVETRAIN = topics.absolute(topics.GEAR_DRIVETRAIN)
DEFAULT_CHANNEL = topics.ACCELERATION_CHANNELS[1]


@dataclass
class ReplayResult:
    reports: list  # dicts, one per window
    truth: list  # (first_sample_index, FaultLabel)
    bag: BagReport
    baseline: MachineBaseline | None = None  # the machine's baseline learned from the declared windows
    departures: list = field(default_factory=list)  # (report index, tooth_trend.Departure) of every judged window


def replay(path: str, window: float = 1.0, overlap: float = 0.5, channel: str = DEFAULT_CHANNEL,
           model: str = str(DEFAULT_MODEL), progress=None, settings: AnalysisSettings | None = None,
           baseline: MachineBaseline | None = None, declare_healthy: int = 0) -> ReplayResult:
    """The detector over the bag. ``settings`` None: the nameplate of the drivetrain description the bag holds
    (gear/drivetrain, recorded before the accelerometer data), the paper machine's if it holds none.
    ``baseline``: the machine's own, to judge against; ``declare_healthy`` > 0: the bag's first that many steady
    windows are declared healthy and teach the baseline (the live node's ~/declare_healthy at the start)."""
    learned = None
    bag = BagReport(str(path))
    classifier = FaultClassifier.load(model)
    monitor = None  # made at the first accelerometer block, when the bag's description has been read
    speed = SpeedHistory()
    current = current_history(window)
    reports, truth, departures = [], [], []
    expected = {name: topics.GRAPH_TOPICS[topics.relative(name)].msgtype for name in (ACCEL, SPEED, CURRENT, TRUTH)}
    for n, item in enumerate(read_messages(path, bag)):
        if progress is not None and n % 200 == 0:
            progress(n, item.log_time_ns)
        if item.topic in expected and item.msgtype != expected[item.topic]:
            problem = (f"{item.topic} holds {item.msgtype} messages, not {expected[item.topic]}: they are "
                       "skipped")
            if problem not in bag.problems:
                bag.problems.append(problem)
            continue
        if item.topic == TRUTH:
            truth.append((int(item.message.first_sample_index), FaultLabel.of_fault_state(item.message)))
            continue
        if item.topic == DRIVETRAIN and settings is None and monitor is None:
            try:
                settings = nameplate_of(item.message.data).settings()
            except ValueError as error:
                bag.problems.append(f"{DRIVETRAIN}: {error}; analysed as the paper machine")
            continue
        if item.topic not in (ACCEL, SPEED, CURRENT):
            continue
        try:
            block = from_msg(item.message, expected_names=topics.CURRENT_CHANNELS if item.topic == CURRENT else None)
        except MalformedWaveform as error:
            bag.problems.append(f"malformed {item.topic} block at {item.log_time_ns} ns skipped: {error}")
            continue
        if item.topic in (SPEED, CURRENT):
            problem = (speed if item.topic == SPEED else current).add(block)
            if problem:
                bag.problems.append(problem)
            continue
        if monitor is None:
            monitor = WindowMonitor(window, overlap, channel, settings or AnalysisSettings(), classifier)
            if baseline is not None:
                monitor.use_baseline(baseline)
            if declare_healthy:
                monitor.declare_healthy(declare_healthy)
        learned = take(monitor.add(block, speed, current if len(current) else None), reports, departures, bag,
                       monitor.rate, learned)
    if monitor is not None:
        learned = take(monitor.flush(speed, current if len(current) else None), reports, departures, bag,
                       monitor.rate, learned)
    for topic in (ACCEL, TRUTH):
        if topic not in bag.topics:
            bag.problems.append(f"the bag has no {topic} (it has: {', '.join(sorted(bag.topics)) or 'nothing'})")
    if monitor is not None and monitor.learning is not None:
        bag.problems.append(f"the bag ended {monitor.learning[0]} windows into the {monitor.learning[1]} declared "
                            "healthy: no baseline learned")
    return ReplayResult(reports, truth, bag, learned, departures)


def take(events: list, reports: list, departures: list, bag: BagReport, rate: float,
         learned: MachineBaseline | None) -> MachineBaseline | None:
    """The monitor's events into the reports, the tooth departures and the bag's problems; returns the baseline
    learned so far."""
    for event in events:
        learned = event.learned or learned
        if event.problem:
            bag.problems.append(event.problem)
        if event.report is not None:
            if event.tooth is not None:
                departures.append((len(reports), event.tooth))
            reports.append(dict(report_fields(event), time_s=event.window_start / rate))
    return learned


def truth_at(index: int, truth: list) -> str:
    current = "unknown"
    for first, label in sorted(truth):
        if first <= index:
            current = str(label)
    return current


def window_truth(report: dict, truth: list) -> str:
    """The ground truth over a window: one label, or ``before->after`` for a window a change falls in."""
    first = report["window_first_sample_index"]
    start, end = truth_at(first, truth), truth_at(first + report["window_sample_count"] - 1, truth)
    return start if start == end else f"{start}->{end}"


def change_fraction(report: dict, truth: list) -> float:
    """Where the first change of the ground truth falls in a window, as a fraction of the window; NaN where none
    falls in it."""
    first, count = report["window_first_sample_index"], report["window_sample_count"]
    before = truth_at(first, truth)
    for index, _ in sorted(truth):
        if first < index < first + count and truth_at(index, truth) != before:
            return (index - first) / count
    return float("nan")


def detected_label(report: dict) -> str:
    verdict = VerdictKind(report["verdict"])
    if verdict is VerdictKind.FAULT:
        return f"{report['fault_type']}_{report['stage']}" if report["stage"] else \
            f"{report['fault_type']} (stage undetermined)"
    if verdict is VerdictKind.NO_DATA:  # the summary's reason up to its first colon: "shaft too slow", ...
        return f"no verdict ({report['summary'].removeprefix('no verdict: ').split(':')[0]})"
    return {VerdictKind.HEALTHY: str(FaultLabel()), VerdictKind.UNDETERMINED: "fault, type undetermined"}[verdict]


def print_summary(result: ReplayResult, out=sys.stdout) -> None:
    print(f"{'t [s]':>6}  {'true fault':<33} {'detector':<34} {'max SB [dB]':>11} {'FM4':>7} {'phase':>6} "
          f"{'I f1+-fr [dB]':>13}  {'tooth change':<12}", file=out)
    for r in result.reports:
        first = [level for k, level in zip(r["current_sideband_orders"], r["current_sideband_levels_db"])
                 if abs(k) == 1]
        mark = "" if r["change_fraction"] != r["change_fraction"] else f"at {r['change_fraction']:.0%}"
        print(f"{r['time_s']:6.1f}  {window_truth(r, result.truth):<33} "
              f"{detected_label(r):<34} {max(r['sideband_levels_db'], default=float('nan')):11.1f} {r['fm4']:7.1f} "
              f"{r['phase_area_ratio']:6.2f} {max(first, default=float('nan')):13.1f}  {mark:<12}",
              file=out)
    print(f"{len(result.reports)} windows from {result.bag.messages} messages of {result.bag.path}", file=out)
    for problem in result.bag.problems:
        print(f"problem: {problem}", file=out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bag", help="bag directory (metadata.yaml + .mcap) or an .mcap file")
    parser.add_argument("--out", help="write the reports as JSON lines to this file")
    parser.add_argument("--window", type=float, default=1.0, help="analysis window [s]")
    parser.add_argument("--overlap", type=float, default=0.5, help="window overlap [-]")
    parser.add_argument("--channel", default=DEFAULT_CHANNEL)
    parser.add_argument("--model", default=str(DEFAULT_MODEL), help="classifier model JSON")
    parser.add_argument("--baseline", help="judge against this machine baseline (JSON, as fault_detector_node "
                        "saves it)")
    parser.add_argument("--declare-healthy", type=int, default=0, metavar="N", help="the bag's first N steady "
                        "windows are the machine healthy: learn its baseline from them")
    parser.add_argument("--save-baseline", metavar="FILE", help="write the baseline learned (--declare-healthy)")
    parser.add_argument("--drivetrain", help="the recorded machine: a packaged preset or a description file (its "
                        "tooth counts, pole pairs and carrier); default: the description the bag holds, else paper")
    args = parser.parse_args(argv)

    def progress(n, log_time_ns):
        print(f"\r[replay] {n} messages, t = {log_time_ns / 1e9:.1f} s", end="", file=sys.stderr, flush=True)

    try:
        settings = read_nameplate(args.drivetrain).settings() if args.drivetrain else None
        if args.save_baseline and not args.declare_healthy:
            raise ValueError("--save-baseline saves what --declare-healthy learns: give both")
        baseline = MachineBaseline.load(args.baseline) if args.baseline else None
        result = replay(args.bag, args.window, args.overlap, args.channel, args.model, progress, settings,
                        baseline, args.declare_healthy)
        if args.save_baseline and result.baseline is not None:
            result.baseline.save(args.save_baseline)
    except (BagError, ModelError, ValueError, OSError) as error:
        print(f"\nreplay_bag: {error}", file=sys.stderr)
        return 2
    print(file=sys.stderr)
    if args.out:
        with open(args.out, "w") as handle:
            for report in result.reports:
                handle.write(json.dumps(report) + "\n")
    print_summary(result)
    return 0 if result.reports else 1


if __name__ == "__main__":
    sys.exit(main())
