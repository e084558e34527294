"""`make demo`: the drivetrain graph end to end, saying what it does while it runs.

Starts gear_sim_node, fault_detector_node, the recorder and motor_node (as fast as the exchange allows) on a
DDS domain of their own, lets the drivetrain start up and settle, changes the pinion's fault at runtime
through the parameter service (healthy -> tooth flank fracture stage 2 -> tooth root fracture stage 3), and
stops after 20 s of simulated time. Then replays the recorded bag (out/demo_bag, rosbag2 MCAP) through the
detector offline, prints its verdicts next to the bag's ground truth, and writes the paper-style plots
(Figs. 16-19: time signal, spectrum, zoom around f_m with the sidebands marked, phase portrait) to out/.
"""
import shutil
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drivetrain_ros import topics  # noqa: E402
from fault_detector_node.analysis import analyse_window  # noqa: E402
from fault_detector_node.replay import print_summary, replay  # noqa: E402

from .graph import Collector, fresh_domain, set_parameters, start_node, stop  # noqa: E402
from .reproduction import read_run  # noqa: E402

OUT = Path(__file__).resolve().parents[3] / "out"  # the repository's, from the source tree
PHASES = [(7.0, None), (6.0, "flank_fracture_2"), (7.0, "root_fracture_3")]  # (simulated s, fault set)
BAG = OUT / "demo_bag"
RECORDED = [topics.GEAR_ACCELERATION, topics.GEAR_FAULT_STATE, topics.MOTOR_SPEED, topics.MOTOR_CURRENT,
            topics.DETECTOR_REPORT, topics.CLOCK]


def say(text: str) -> None:
    print(f"[demo] {text}", flush=True)


def main() -> int:
    domain = fresh_domain()
    collector = Collector(domain)
    OUT.mkdir(exist_ok=True)
    if BAG.exists():
        shutil.rmtree(BAG)
    total = sum(seconds for seconds, _ in PHASES)
    say(f"starting gear_sim_node, fault_detector_node and the recorder (DDS domain {domain}, Fast DDS, localhost)")
    gear = start_node("gear_sim_node", domain)
    detector = start_node("fault_detector_node", domain)
    recorder = start_node("drivetrain_bags", domain, executable_name="recorder", bag=str(BAG),
                          topics=RECORDED, stop_time=total)
    collector.wait_for(lambda c: c.publishers_of(topics.DETECTOR_REPORT) and
                       c.recorded(topics.GEAR_FAULT_STATE) >= 1, 60)
    say("starting motor_node, paced to the wall clock: the inverter ramps the supply to 60 Hz at 30 Hz/s, "
        "the load ramps to rated")
    motor = start_node("motor_node", domain, real_time_factor=1.0)
    started = time.monotonic()
    try:
        sim_end = 0.0
        for seconds, fault in PHASES:
            if fault is not None:
                result = set_parameters("/gear_sim_node", domain, fault=fault)
                say(f"set fault={fault} through the parameter service: "
                    f"{'accepted' if result['successful'] else 'refused: ' + result['reason']}")
            sim_end += seconds
            collector.wait_for(lambda c: c.accel_seconds() >= sim_end, 180)
            say(f"simulated {collector.accel_seconds():.1f} s "
                f"({time.monotonic() - started:.1f} s wall)")
        recorder.wait(timeout=60)
    finally:
        for proc in (motor, gear, detector, recorder):
            stop(proc)
        collector.close()
    say(f"stopped the nodes; the recorder closed {BAG}")
    say("replaying the bag through the detector, offline (the same analysis as the live node)")
    result = replay(BAG)
    print()
    print_summary(result)
    print()
    plot(result)
    return 0


def plot(result):
    accel = read_run(BAG).accel
    rate = int(accel.sample_rate)
    y = accel.samples[:, accel.channel_names.index(topics.ACCELERATION_CHANNELS[1])]
    first = accel.first_sample
    reports = result.reports
    # one column per fault the bag went through: its last whole second before the next change
    changes = sorted(result.truth) + [(first + y.shape[0], None)]
    phases = [(label, end) for (_, label), (end, _) in zip(changes, changes[1:])]
    fig, axes = plt.subplots(4, len(phases), figsize=(5 * len(phases), 13), squeeze=False)
    for column, (name, end_index) in enumerate(phases):
        start = end_index - rate - first
        window = y[start:start + rate]
        nearest = min(reports, key=lambda r: abs(r["window_first_sample_index"] - (start + first)))
        features, signals = analyse_window(window, rate, nearest["shaft_frequency"])
        t = np.arange(window.shape[0]) / rate
        axes[0, column].plot(t[:4000], window[:4000], lw=0.6)
        axes[0, column].set(title=f"{name}: pinion y acceleration", xlabel="t [s]", ylabel="m/s^2")
        spectrum = signals["spectrum"]
        axes[1, column].semilogy(spectrum.frequencies, spectrum.amplitudes, lw=0.6)
        axes[1, column].set(xlim=(0, 3000), title="spectrum", xlabel="Hz", ylabel="m/s^2")
        for f_line, _ in features.inverter_lines:
            axes[1, column].axvline(f_line, color="g", ls=":", lw=0.8)
        fm, fr = features.mesh_frequency, features.shaft_frequency
        zoom = np.abs(spectrum.frequencies - fm) < 7 * fr
        axes[2, column].semilogy(spectrum.frequencies[zoom], spectrum.amplitudes[zoom], lw=0.8)
        for k in range(-6, 7):
            axes[2, column].axvline(fm + k * fr, color="r" if k else "k", ls="--" if k else "-", lw=0.6)
        axes[2, column].set(title=f"around f_m = {fm:.0f} Hz (sidebands f_m +- k f_r, red)", xlabel="Hz")
        axes[3, column].plot(signals["displacement"] * 1e6, signals["velocity"] * 1e3, lw=0.3)
        axes[3, column].set(title="phase portrait", xlabel="displacement [um]", ylabel="velocity [mm/s]")
    fig.tight_layout()
    path = OUT / "demo_vibration.png"
    fig.savefig(path, dpi=90)
    say(f"wrote {path} (time signal, spectrum, zoom around f_m, phase portrait for each phase)")


if __name__ == "__main__":
    sys.exit(main())
