"""`make demo`: the drivetrain graph end to end, saying what it does while it runs.

Starts gear_sim_node, fault_detector_node and motor_node (as fast as the exchange allows) on a DDS domain of
their own, lets the drivetrain start up and settle, changes the pinion's fault at runtime through the
parameter service (healthy -> tooth flank fracture stage 2 -> tooth root fracture stage 3), then stops.
Prints the detector's reports next to the ground truth and writes the paper-style plots (Figs. 16-19: time
signal, spectrum, zoom around f_m with the sidebands marked, phase portrait) to out/.
"""
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_runner import Collector, fresh_domain, set_parameters, start_node, stop  # noqa: E402

from drivetrain_bringup import topics  # noqa: E402
from drivetrain_interfaces.msg import FaultReport  # noqa: E402
from fault_detector_node.analysis import analyse_window  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "out"
RATE = 20000
PHASES = [(6.0, None), (6.0, ("flank_fracture", 2)), (6.0, ("root_fracture", 3))]  # (simulated s, fault)


def say(text: str) -> None:
    print(f"[demo] {text}", flush=True)


def main() -> int:
    domain = fresh_domain()
    collector = Collector(domain)
    reports = []
    collector.node.create_subscription(FaultReport, topics.DETECTOR_REPORT, reports.append, 100)
    say(f"starting gear_sim_node and fault_detector_node (DDS domain {domain}, Fast DDS, localhost)")
    gear = start_node("gear_sim_node", domain)
    detector = start_node("fault_detector_node", domain)
    collector.wait_for(lambda c: c.publishers_of(topics.GEAR_ACCELERATION) and c.publishers_of(topics.DETECTOR_REPORT),
                       60)
    say("starting motor_node: the inverter ramps the supply to 60 Hz at 30 Hz/s, the load ramps to rated")
    motor = start_node("motor_node", domain, real_time_factor=0.0)
    started = time.monotonic()
    try:
        sim_end = 0.0
        for seconds, fault in PHASES:
            if fault is not None:
                result = set_parameters("/gear_sim_node", domain, fault_type=fault[0], fault_stage=fault[1])
                say(f"set fault_type={fault[0]} fault_stage={fault[1]} through the parameter service: "
                    f"{'accepted' if result['successful'] else 'refused: ' + result['reason']}")
            sim_end += seconds
            collector.wait_for(lambda c: c.accel_samples_after() >= sim_end * RATE, 180)
            say(f"simulated {collector.accel_samples_after() / RATE:.1f} s "
                f"({time.monotonic() - started:.1f} s wall)")
        collector.wait_for(lambda c: reports and reports[-1].window_first_sample_index > (sim_end - 2.5) * RATE, 30)
    finally:
        for proc in (motor, gear, detector):
            stop(proc)
        collector.close()
    say("stopped the three nodes")
    print_table(reports, collector.fault_states)
    plot(collector, reports)
    return 0


def truth_at(index, fault_states):
    current = "healthy"
    for state in sorted(fault_states, key=lambda s: s.first_sample_index):
        if state.first_sample_index <= index:
            current = state.fault_type if state.fault_type == "healthy" else f"{state.fault_type} {state.stage}"
    return current


def print_table(reports, fault_states):
    print()
    print(f"{'t [s]':>6}  {'true fault':<18} {'detector':<34} {'f_r [Hz]':>8} {'max SB [dB]':>11} "
          f"{'FM4':>7} {'kurt':>6} {'phase':>6}")
    for r in reports:
        verdict = {"fault": f"{r.fault_type} {r.stage}", "healthy": "healthy",
                   "fault_type_undetermined": "fault, type undetermined",
                   "no_data": "no verdict (speed changing)"}.get(r.verdict, r.verdict)
        print(f"{r.window_first_sample_index / RATE:6.1f}  {truth_at(r.window_first_sample_index, fault_states):<18} "
              f"{verdict:<34} {r.shaft_frequency:8.2f} {max(r.sideband_levels_db):11.1f} {r.fm4:7.1f} "
              f"{r.kurtosis:6.1f} {r.phase_area_ratio:6.2f}")
    print()


def plot(collector, reports):
    with collector.lock:
        blocks = list(collector.accel)
    y = np.concatenate([b.samples[:, 1] for b in blocks])
    first = blocks[0].first_sample_index
    OUT.mkdir(exist_ok=True)
    ends = np.cumsum([s for s, _ in PHASES])
    fig, axes = plt.subplots(4, 3, figsize=(15, 13))
    for column, (end, (_, fault)) in enumerate(zip(ends, PHASES)):
        start = int((end - 1.0) * RATE) - first
        window = y[start:start + RATE]
        report = min(reports, key=lambda r: abs(r.window_first_sample_index - (start + first)))
        features, signals = analyse_window(window, RATE, report.shaft_frequency)
        name = "healthy" if fault is None else f"{fault[0]} stage {fault[1]}"
        t = np.arange(window.shape[0]) / RATE
        axes[0, column].plot(t[:4000], window[:4000], lw=0.6)
        axes[0, column].set(title=f"{name}: pinion y acceleration", xlabel="t [s]", ylabel="m/s^2")
        spectrum = signals["spectrum"]
        axes[1, column].semilogy(spectrum.frequencies, spectrum.amplitudes, lw=0.6)
        axes[1, column].set(xlim=(0, 3000), title="spectrum", xlabel="Hz", ylabel="m/s^2")
        for f_line in (2320, 2680):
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
