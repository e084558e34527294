"""The detector on gear vibration from outside this project's simulator (python -m drivetrain_lab.outside_evaluation;
`make evaluate-outside`).

The signals come from Kahraman and Singh's spur pair with a cracked tooth (``outside_model``): another model, other
authors, another machine (16 and 16 teeth, 202 Hz shafts, a mesh at 3.2 kHz against the twin's 21 / 57 teeth at
30 Hz). Each recording is written as a bag in the recorder's layout and replayed through the detector's own replay
path (``replay_bag``), as a user would: the acceleration at 20 kHz with white noise at each of ``SNRS_DB`` under
the healthy signal, the speed stream a tachometer gives, the ground truth, and the machine's description (its
teeth), which is all the detector is told of it. Per noise level and seed: the healthy recording's first
``DECLARED_WINDOWS`` judged windows are declared healthy and teach the baseline, its later windows count the false
alarms, and the cracked-tooth recordings of the workflow's 13 % stiffness loss and of smaller ones are judged
against that baseline. Writes docs/outside_evaluation.md.
"""
from __future__ import annotations

import argparse
import functools
import math
import shutil
import time
from pathlib import Path

import numpy as np

from drivetrain_ros import topics
from fault_detector_node.labels import FaultLabel, VerdictKind
from fault_detector_node.replay import DEFAULT_CHANNEL, replay
from fault_detector_node.tooth_trend import DECLARED_WINDOWS

from .fleet import add_cluster_arguments, dask_client
from .machine_evaluation import ROOT, percent, rate_spread, rates
from .outside_model import OVERSAMPLING, SETTLE, STEPS_PER_SAMPLE, OutsidePair, transmission_error_acceleration

RATE = 20000.0  # [Hz] the recorded acceleration's, as the twin's accelerometers
SPEED_RATE = 1000.0  # [Hz] the speed stream's, as motor_node's
SNRS_DB = (20.0, 10.0)  # the healthy signal's power over the noise's: the level, and ten times the noise
HEALTHY_SECONDS = 100.0  # the declared windows (60.5 s) and 39.5 s to count false alarms in
FAULT_SECONDS = 30.0
# the workflow's cracked tooth's peak stiffness loss, and a half, a fifth, a tenth and a twentieth of it
LOSSES = (0.13, 0.065, 0.026, 0.013, 0.0065)
SEEDS = (1, 2, 3)
CHANNEL = topics.ACCELERATION_CHANNELS.index(DEFAULT_CHANNEL)  # pinion_accel_y: the line of action, where the
# detector listens
CRACKED = FaultLabel("root_fracture", 0)  # a cracked tooth, its stage in the twin's terms unknown


def description(pair: OutsidePair) -> str:
    """The machine's description as the detector reads it: its teeth, and a synchronous speed at its shafts' (the
    span the detector searches a speed in without a stream). It has no motor or inverter: the carrier is the
    twin's default, the lines it looks for there are absent."""
    return (f"# Kahraman and Singh's spur pair (drivetrain_lab.outside_model), {pair.shaft_frequency:.2f} Hz shafts\n"
            f"drivetrain:\n  pair:\n    pinion: {{teeth: {pair.teeth}}}\n    gear: {{teeth: {pair.teeth}}}\n"
            f"  motor: {{pole_pairs: 1}}\n  inverter: {{rated_frequency: {pair.shaft_frequency:.6f}}}\n")


def noise_rms(pair: OutsidePair, snr_db: float) -> float:
    """[m/s^2] the noise's at ``snr_db`` under the healthy signal's RMS."""
    return healthy_rms(pair) * 10 ** (-snr_db / 20)


@functools.lru_cache(maxsize=4)
def healthy_rms(pair: OutsidePair) -> float:
    """[m/s^2] the healthy signal's RMS, over 2 s: once per pair and process, whatever the noise levels."""
    return float(np.std(transmission_error_acceleration(pair, 2.0, 0.0, RATE)))


def write_recording(path: Path, pair: OutsidePair, stiffness_loss: float, seconds: float, noise: float,
                    seed: int) -> None:
    """One recording as a bag at ``path`` (a new directory): /gear/drivetrain, /gear/fault_state, the acceleration
    (the model's one signal in pinion_accel_y, the channels it has no equivalent of at 0) and the speed stream, in
    the nodes' STREAM_PERIOD messages."""
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from drivetrain_bags.bag import BagWriter
    from drivetrain_ros import streams

    signal = transmission_error_acceleration(pair, seconds, stiffness_loss, RATE)
    signal += np.random.default_rng(seed).normal(0.0, noise, signal.shape)
    samples = np.zeros((signal.shape[0], len(topics.ACCELERATION_CHANNELS)))
    samples[:, CHANNEL] = signal
    speed = np.full(int(round(seconds * SPEED_RATE)), 2 * math.pi * pair.shaft_frequency)
    label = CRACKED if stiffness_loss > 0 else FaultLabel()
    writer = BagWriter(path, compression="zstd")
    try:
        writer.write(topics.absolute(topics.GEAR_DRIVETRAIN), "std_msgs/msg/String", 0,
                     serialize_message(String(data=description(pair))))
        writer.write(topics.absolute(topics.GEAR_FAULT_STATE), "drivetrain_interfaces/msg/FaultState", 0,
                     serialize_message(streams.fault_state(label.fault_type, label.stage, 0, 0)))
        waveform = "drivetrain_interfaces/msg/WaveformBlock"
        per_message, speed_per_message = int(streams.STREAM_PERIOD * RATE), int(streams.STREAM_PERIOD * SPEED_RATE)
        for k, first in enumerate(range(0, samples.shape[0], per_message)):
            stamp = round(first / RATE * 1e9)
            writer.write(topics.absolute(topics.MOTOR_SPEED), waveform, stamp, serialize_message(
                streams.rotor_speed(speed[k * speed_per_message:(k + 1) * speed_per_message], SPEED_RATE,
                                    k * speed_per_message, 1)))
            writer.write(topics.absolute(topics.GEAR_ACCELERATION), waveform, stamp, serialize_message(
                streams.acceleration(samples[first:first + per_message], RATE, first, 1)))
    finally:
        writer.close()


def evaluate_seed(snr_db: float, seed: int, out: Path, pair: OutsidePair = OutsidePair()) -> dict:
    """The healthy recording of noise seed ``seed`` at ``snr_db`` declared and judged, and each cracked one judged
    against its baseline: {"healthy": rates, "learned": bool, "faults": {loss: rates}, "wall_s": float}."""
    started = time.perf_counter()
    noise = noise_rms(pair, snr_db)
    directory = out / f"snr_{snr_db:g}_seed_{seed}"
    shutil.rmtree(directory, ignore_errors=True)
    directory.mkdir(parents=True)
    write_recording(directory / "healthy", pair, 0.0, HEALTHY_SECONDS, noise, 1000 * seed)
    learned = replay(str(directory / "healthy"), declare_healthy=DECLARED_WINDOWS)
    entry = {"healthy": rates(learned.reports, FaultLabel()), "learned": learned.baseline is not None, "faults": {},
             "problems": list(learned.bag.problems)}
    for k, loss in enumerate(LOSSES):
        bag = directory / f"cracked_{1000 * loss:g}"
        write_recording(bag, pair, loss, FAULT_SECONDS, noise, 1000 * seed + k + 1)
        result = replay(str(bag), baseline=learned.baseline)
        entry["faults"][loss] = dict(rates(result.reports, CRACKED), verdicts=verdict_counts(result.reports))
    entry["wall_s"] = time.perf_counter() - started
    return entry


def verdict_counts(reports: list[dict]) -> dict[str, int]:
    """How often each verdict (a fault with its type) was given."""
    counts: dict[str, int] = {}
    for r in reports:
        name = r["verdict"] if r["verdict"] != VerdictKind.FAULT.value else f"fault: {r['fault_type']}"
        counts[name] = counts.get(name, 0) + 1
    return counts


def write_report(results: dict, path: Path, seconds: float, pair: OutsidePair) -> None:
    lines = ["# The detector on gear vibration from outside this project's simulator", "",
             f"Generated by `python -m drivetrain_lab.outside_evaluation` in {seconds:.0f} s. The source, its "
             "parameters and how the recordings are made are in the sections below the results.", "",
             "## Results", "",
             "Per noise level (white noise this far under the healthy signal) and seed: the healthy recording's first "
             f"{DECLARED_WINDOWS} judged windows declared healthy, its later windows judged against them (the false "
             "alarms), then each cracked-tooth recording judged against the same baseline. 'detected': the share of "
             "judged windows with a fault or an undetermined verdict; 'typed': a fault named a tooth root fracture "
             "(the twin's name for a cracked tooth); 'mistyped': a fault of another type named.", "",
             "| SNR, seed | healthy: judged, false alarms % | " + " | ".join(
                 f"{100 * loss:g} % loss: judged, detected, typed, mistyped %" for loss in LOSSES) + " |",
             "|---|---|" + "---|" * len(LOSSES)]
    for (snr, seed), entry in results.items():
        h = entry["healthy"]
        cells = [f"{r['judged']}, {percent(r['detected'])}, {percent(r['typed'])}, {percent(r['mistyped'])}"
                 for r in entry["faults"].values()]
        lines.append(f"| {snr:g} dB, {seed} | {h['judged']}, {percent(h['detected'])}"
                     f"{'' if entry['learned'] else ' (NO baseline learned)'} | " + " | ".join(cells) + " |")
    names = sorted({v for e in results.values() for r in e["faults"].values() for v in r["verdicts"]})
    lines += ["", "The verdicts of the cracked recordings, the seeds of a noise level together:", "",
              "| SNR | loss | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for snr in SNRS_DB:
        for loss in LOSSES:
            lines.append(f"| {snr:g} dB | {100 * loss:g} % | " + " | ".join(
                str(sum(e["faults"][loss]["verdicts"].get(v, 0) for (level, _), e in results.items() if level == snr))
                for v in names) + " |")
    problems = sorted({p for e in results.values() for p in e["problems"]})
    if problems:
        lines += ["", "Problems the replay reported: " + "; ".join(problems)]
    lines += ["", "## Against the issue's targets", ""] + summary_lines(results) + [""]
    lines += source_section(pair)
    path.write_text("\n".join(lines))


def summary_lines(results: dict) -> list[str]:
    out = []
    for snr in SNRS_DB:
        entries = [e for (level, _), e in results.items() if level == snr]
        out.append(f"- At {snr:g} dB SNR, false alarms on the healthy recordings: "
                   f"{rate_spread([e['healthy']['detected'] for e in entries])} of the judged windows (target for "
                   "another machine: <= 2 %).")
        for loss in LOSSES:
            faults = [e["faults"][loss] for e in entries]
            out.append(f"  - The cracked tooth at {100 * loss:g} % stiffness loss: detected in "
                       f"{rate_spread([f['detected'] for f in faults])} of the judged windows, typed a root fracture "
                       f"in {rate_spread([f['typed'] for f in faults])}, another type named in "
                       f"{rate_spread([f['mistyped'] for f in faults])}.")
    return out


def source_section(pair: OutsidePair) -> list[str]:
    return ["## The source", "",
            "Kahraman, A. and Singh, R. (1991), *Interactions between time-varying mesh stiffness and clearance "
            "non-linearities in a geared system*, J. Sound Vib. 146(1), 135-156: a spur pair's dynamic transmission "
            "error in one torsional degree of freedom, non-dimensional, with backlash and a mesh stiffness and a "
            "transmission error excitation of three harmonics each. The parameter values and the cracked tooth are "
            "those of the public MATLAB workflow of Climaco, Garcke and Iza-Teran (Fraunhofer SCAI, repository "
            "`Fraunhofer-SCAI/mrDMD-damage-detection`, for *Multi-resolution Dynamic Mode Decomposition for Damage "
            "Detection in Wind Turbine Gearboxes*, Data-Centric Engineering, 2022), after Antoniadou et al. (MSSP "
            "64-65, 2015). Nothing of it is calibrated to this project's twin, and this project's code is not theirs:"
            " `drivetrain_lab/outside_model.py` integrates the published equation with the published values.", "",
            "| quantity | value | |", "|---|---|---|",
            f"| teeth, both gears | {pair.teeth} | |",
            f"| base radius, both gears | {pair.base_radius * 1e3:g} mm | |",
            f"| rotary inertia, each gear | {pair.inertia:g} kg m^2 | two like gears: m_c = I / (2 r_b^2) = "
            f"{pair.inertia / (2 * pair.base_radius ** 2):.3g} kg |",
            f"| equivalent mass m_c | {pair.equivalent_mass} kg | |",
            f"| mean mesh stiffness k_m | {pair.mesh_stiffness:.3g} N/m | omega_n = {pair.natural_frequency:.0f} rad/s"
            f" ({pair.natural_frequency / (2 * math.pi):.0f} Hz) |",
            f"| backlash b_g | {pair.backlash * 1e3:g} mm | the scale of x |",
            f"| damping ratio | {pair.damping_ratio} | |",
            f"| mesh frequency Omega / omega_n | {pair.mesh_frequency} | {pair.teeth * pair.shaft_frequency:.1f} Hz;"
            f" shafts {pair.shaft_frequency:.2f} Hz |",
            f"| mean force F_m | {pair.mean_force} | |",
            f"| stiffness harmonics k_1..3 | {', '.join(map(str, pair.stiffness_harmonics))} | |",
            f"| transmission-error harmonics e_1..3 | {', '.join(map(str, pair.error_harmonics))} | |",
            f"| cracked tooth | {100 * LOSSES[0]:g} % lower stiffness from {pair.crack_angle:g} deg of each turn, "
            f"recovering linearly over {pair.crack_duration:g} units of omega_n t | "
            f"{pair.crack_duration / pair.natural_frequency * 1e3:.2f} ms, "
            f"{pair.crack_duration * pair.mesh_frequency / (2 * math.pi):.1f} mesh periods |",
            "", "## How the recordings are made", "",
            "- The equation is integrated from rest by fixed-step fourth-order Runge-Kutta, "
            f"{STEPS_PER_SAMPLE} steps a sample at {OVERSAMPLING * RATE / 1e3:g} kHz; the first {SETTLE:g} s are "
            "dropped; x'' (the workflow's acceleration signal) is "
            f"scaled to m/s^2 by b_g omega_n^2 = {pair.acceleration_scale:.4g} and decimated to {RATE / 1e3:g} kHz "
            "through a polyphase low-pass (scipy's `resample_poly`). tests/test_outside.py checks the integration "
            "against scipy's adaptive Runge-Kutta (RK45 at a relative tolerance of 1e-10) over 0.02 s, healthy and "
            "cracked: the recorded samples differ by at most 0.04 % of the signal's RMS (the test allows 0.1 %).",
            "- It is the relative acceleration along the line of action, written to the pinion_accel_y channel (the"
            " model has one signal; the other channels are 0). The healthy signal is about 14.6 km/s^2 RMS: a 10 um"
            " transmission error at the 6.5 kHz second mesh harmonic, at the pair's resonance (2 Omega = omega_n).",
            "- The speed stream is the constant shaft speed at 1 kHz, as a tachometer gives it; the model has no "
            "motor, no speed fluctuation and no manufacturing errors. The noise is white Gaussian, its own seed per "
            "recording.",
            "- The description in each bag gives the pair's teeth and, as the supply of a motor of one pole pair, "
            "its shaft frequency: the detector searches a speed around it only where no speed stream covers a "
            "window. The inverter's carrier is the twin's default; the lines the detector looks for there are "
            "absent.",
            "- Every recording is a bag in `out/outside_evaluation/snr_S_seed_N/` (healthy, and cracked_L with the "
            "loss L in thousandths): `replay_bag` reads them like any other. The healthy one lasts "
            f"{HEALTHY_SECONDS:g} s, each cracked one {FAULT_SECONDS:g} s.", ""]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("out/outside_evaluation"), help="where the bags go")
    parser.add_argument("--report", type=Path, default=ROOT / "docs" / "outside_evaluation.md")
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    out = args.out.resolve()
    with dask_client(args.workers, args.scheduler) as client:
        futures = {(snr, seed): client.submit(evaluate_seed, snr, seed, out, pure=False)
                   for snr in SNRS_DB for seed in SEEDS}
        results = {key: future.result() for key, future in futures.items()}
    pair = OutsidePair()
    write_report(results, args.report, time.perf_counter() - started, pair)
    print("\n".join(summary_lines(results)))
    print(f"[outside_evaluation] wrote {args.report}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
