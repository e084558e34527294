"""Record the committed bags in bags/ with the project's own nodes and recorder.

Each bag: the three nodes (one drivetrain description for all) and the recorder on a DDS domain of their own,
the motor as fast as the exchange allows, the span 3.0-6.5 s of simulated time (after the start-up transient)
of the accelerometers, the motor speed, the ground truth, the detector's live reports and /clock; the bags of
other drivetrains than the paper's also the key-phasor and the description simulated (gear/drivetrain); the
bags of CURRENT_BAGS also the stator currents (motor/current: 20 kHz, three channels, about 1.4 MB per bag, so
only where the current shows something: a healthy pair and the faults it reveals). One more bag changes the fault
at runtime.

Usage: make bags, or python -m drivetrain_lab.bag_recording [--out bags] [name ...]
"""
import argparse
import shutil
from pathlib import Path

from drivetrain_bags.bag import listed_counts
from drivetrain_model.faults import Fault
from drivetrain_ros import topics

from .graph import Collector, fresh_domain, set_parameters, start_node, stop
from .progress import progress

TOPICS = [topics.GEAR_ACCELERATION, topics.GEAR_FAULT_STATE, topics.MOTOR_SPEED, topics.DETECTOR_REPORT,
          topics.CLOCK]
# the bags of other drivetrains also hold the key-phasor and the description they were simulated with
DESCRIBED_TOPICS = TOPICS + [topics.GEAR_KEYPHASOR, topics.GEAR_DRIVETRAIN]
CURRENT_BAGS = {"healthy", "root_fracture_4", "interior_fatigue_2", "paper_realistic_healthy",
                "paper_realistic_root_fracture_4"}
BAGS = {  # name: (drivetrain, fault at start, runtime change (at simulated s, fault), stop time)
    "healthy": ("paper", ("healthy", 0), None, 6.5),
    "root_fracture_4": ("paper", ("root_fracture", 4), None, 6.5),
    "flank_fracture_2": ("paper", ("flank_fracture", 2), None, 6.5),
    "flank_fracture_4": ("paper", ("flank_fracture", 4), None, 6.5),
    "interior_fatigue_1": ("paper", ("interior_fatigue", 1), None, 6.5),
    "interior_fatigue_2": ("paper", ("interior_fatigue", 2), None, 6.5),
    "runtime_change_healthy_to_flank_fracture_2": ("paper", ("healthy", 0), (5.0, ("flank_fracture", 2)), 8.5),
    "paper_realistic_healthy": ("paper_realistic", ("healthy", 0), None, 6.5),
    "paper_realistic_root_fracture_4": ("paper_realistic", ("root_fracture", 4), None, 6.5),
    "paper_realistic_flank_fracture_4": ("paper_realistic", ("flank_fracture", 4), None, 6.5),
    "paper_realistic_interior_fatigue_2": ("paper_realistic", ("interior_fatigue", 2), None, 6.5),
    "small_50hz_healthy": ("small_50hz", ("healthy", 0), None, 6.5),
    "small_50hz_root_fracture_4": ("small_50hz", ("root_fracture", 4), None, 6.5),
    "small_50hz_realistic_healthy": ("small_50hz_realistic", ("healthy", 0), None, 6.5),
    "small_50hz_realistic_root_fracture_4": ("small_50hz_realistic", ("root_fracture", 4), None, 6.5),
}


ATTEMPTS = 3  # recordings of a bag before giving up on a complete one
# the streams sent once per exchanged block, as the accelerometers are
BLOCK_STREAMS = (topics.MOTOR_SPEED, topics.MOTOR_CURRENT, topics.GEAR_KEYPHASOR)


def missing(counts: dict[str, int], recorded: list[str]) -> list[str]:
    """What a recording lacks: a topic without messages, a block stream with fewer blocks than the accelerometers
    (each is sent once per exchanged block), /clock with fewer ticks than blocks."""
    blocks = counts.get(topics.absolute(topics.GEAR_ACCELERATION), 0)
    lacking = [f"{topic}: none" for topic in map(topics.absolute, recorded) if not counts.get(topic)]
    lacking += [f"{topic}: {counts[topic]} of {blocks} blocks" for topic in map(topics.absolute, BLOCK_STREAMS)
                if counts.get(topic) and counts[topic] != blocks]
    clock = counts.get(topics.absolute(topics.CLOCK))
    if clock and clock < blocks:
        lacking.append(f"{topics.absolute(topics.CLOCK)}: {clock} ticks for {blocks} blocks")
    return lacking


def record(name: str, out: Path) -> None:
    """Record the bag ``name`` into ``out``, again where a recording came out incomplete (a stream the recorder
    had not matched when the motor went to full speed loses its first messages)."""
    for attempt in range(1, ATTEMPTS + 1):
        recorded = record_once(name, out)
        lacking = missing(listed_counts(out / name / "metadata.yaml"), recorded)
        if not lacking:
            return
        print(f"[bags] {name}: attempt {attempt} incomplete ({'; '.join(lacking)})", flush=True)
    raise SystemExit(f"[bags] {name}: no complete recording in {ATTEMPTS} attempts")


def record_once(name: str, out: Path) -> list[str]:
    """One recording of the bag ``name``; returns the topics it records."""
    drivetrain, (fault_type, stage), change, stop_time = BAGS[name]
    path = out / name
    if path.exists():
        shutil.rmtree(path)
    domain = fresh_domain()
    collector = Collector(domain)
    gear = start_node("gear_sim_node", domain, fault=Fault(fault_type, stage).label, drivetrain=drivetrain)
    detector = start_node("fault_detector_node", domain, drivetrain=drivetrain)
    recorded = (TOPICS if drivetrain == "paper" else DESCRIBED_TOPICS) + \
        ([topics.MOTOR_CURRENT] if name in CURRENT_BAGS else [])
    recorder = start_node("drivetrain_bags", domain, executable_name="recorder", bag=str(path), topics=recorded,
                          start_time=3.0, stop_time=stop_time, compression="zstd")
    try:
        collector.wait_for(lambda c: c.publishers_of(topics.DETECTOR_REPORT) and
                           c.recorded(topics.GEAR_FAULT_STATE) >= 1, 60)
        # paced at first, so that the recorder has discovered the motor before the recorded span begins
        motor = start_node("motor_node", domain, real_time_factor=0.5, drivetrain=drivetrain)
        collector.wait_for(lambda c: c.node.count_subscribers(topics.MOTOR_SPEED) >= 3, 30)
        if change is None:  # a runtime change stays paced, so that it lands near its simulated time
            # paced until the recorder has written every topic: a stream whose publisher had not yet matched
            # the recorder when the motor went to full speed lost its first messages
            collector.wait_for(lambda c: all(c.recorded(topic) >= 1 for topic in recorded), 60)
            set_parameters("/motor_node", domain, real_time_factor=0.0)
        else:
            at, (new_type, new_stage) = change
            collector.wait_for(lambda c: c.accel_seconds() >= at, 120)
            result = set_parameters("/gear_sim_node", domain, fault=Fault(new_type, new_stage).label)
            print(f"[bags] {name}: {result}")
        recorder.wait(timeout=300)
        print(f"[bags] {name}: {recorder.communicate()[0].strip().splitlines()[-1]}")
    finally:
        for proc in (motor, gear, detector, recorder):
            stop(proc)
        collector.close()
    return recorded


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[3] / "bags")
    parser.add_argument("names", nargs="*", default=list(BAGS))
    args = parser.parse_args()
    for name in progress(args.names, "bags"):
        record(name, args.out)


if __name__ == "__main__":
    main()
