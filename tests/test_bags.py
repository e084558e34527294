"""Committed bags replay through the detector, open in the usual readers, still follow from the physics, and
damage is handled."""
import re
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from drivetrain_bags.bag import BagReport, BagWriter, listed_counts, read_messages
from drivetrain_lab.graph import Collector, executable, fresh_domain, start_node, stop
from drivetrain_lab.bag_recording import CURRENT_BAGS
from drivetrain_lab.reproduction import difference, read_run, resimulate
from drivetrain_model.description import load
from drivetrain_ros import topics
from fault_detector_node.labels import FaultLabel, VerdictKind
from fault_detector_node.replay import change_fraction, replay

BAGS = sorted(p for p in (Path(__file__).resolve().parents[1] / "bags").iterdir() if p.is_dir())
REPLAY = executable("fault_detector_node", "replay_bag")
# a bag of one is named <preset>_<fault label>; the longer of two names that start alike first
OTHER_MACHINES = ("paper_realistic", "small_50hz_realistic", "small_50hz")
PAPER_BAGS = [b for b in BAGS if not b.name.startswith(OTHER_MACHINES)]


def machine_of(bag: Path) -> tuple[str, str]:
    """(preset, the rest of the name) of a bag: the paper's unless the name starts with another preset."""
    preset = next((m for m in OTHER_MACHINES if bag.name.startswith(m + "_")), "paper")
    return preset, bag.name.removeprefix(preset + "_") if preset != "paper" else bag.name


def test_the_committed_bags_are_the_issue_s_set_and_small():
    names = {b.name for b in BAGS}
    assert {"healthy", "root_fracture_4", "flank_fracture_2", "flank_fracture_4", "interior_fatigue_1",
            "interior_fatigue_2"} <= names and any(n.startswith("runtime_change") for n in names)
    assert {"paper_realistic_healthy", "paper_realistic_root_fracture_4", "paper_realistic_flank_fracture_4",
            "paper_realistic_interior_fatigue_2", "small_50hz_healthy", "small_50hz_root_fracture_4",
            "small_50hz_realistic_healthy", "small_50hz_realistic_root_fracture_4"} <= names
    assert sum(f.stat().st_size for bag in BAGS for f in bag.iterdir()) < 40 * 2**20
    for bag in BAGS:
        assert sum(f.stat().st_size for f in bag.iterdir()) < 5 * 2**20, bag
        preset, fault = machine_of(bag)
        assert read_run(bag).description == load(preset), bag
        truth = replay(bag).truth
        start = FaultLabel.parse(fault.split("_to_")[0].removeprefix("runtime_change_"))
        assert truth[0][1] == start, bag
        if bag.name.startswith("runtime_change"):  # the change happens inside the recorded span, once
            assert [label for _, label in truth] == [start, FaultLabel.parse(bag.name.split("_to_")[1])], truth
        else:
            assert len(truth) == 1, truth


COMPLETE_FRACTURES = (FaultLabel("root_fracture", 4), FaultLabel("flank_fracture", 4),
                      FaultLabel("interior_fatigue", 2))


@pytest.mark.parametrize("bag", PAPER_BAGS, ids=[b.name for b in PAPER_BAGS])
def test_replay_verdicts_agree_with_the_bag_s_ground_truth(bag):
    result = replay(bag)
    assert not result.bag.problems, result.bag.problems
    assert result.truth, "every bag holds its ground truth"
    judged = 0
    for report in result.reports:
        start, end = report["window_first_sample_index"], report["window_first_sample_index"] + \
            report["window_sample_count"]
        truths = {label for first, label in result.truth if first < end}
        latest = max((f, label) for f, label in result.truth if f < end)
        if report["verdict"] == VerdictKind.NO_DATA or latest[0] > start:
            continue  # the speed is not steady yet, or the window straddles a fault change
        truth = latest[1]
        judged += 1
        if truth.healthy or truth.stage == 1:
            # stage 1 is not detectable with these features (docs/detector_evaluation.md)
            assert report["verdict"] == VerdictKind.HEALTHY, (bag.name, report)
        else:
            assert report["verdict"] in (VerdictKind.FAULT, VerdictKind.UNDETERMINED), (bag.name, report)
            if report["verdict"] == VerdictKind.FAULT:  # detected, never the wrong type, a stage only the true one
                assert report["fault_type"] == truth.fault_type, (bag.name, report)
                assert report["stage"] in (0, truth.stage), (bag.name, report)
            if truth in COMPLETE_FRACTURES:  # these are typed, not left undetermined
                assert report["verdict"] == VerdictKind.FAULT, (bag.name, report)
        assert truths
    assert judged >= 4


def test_the_recorded_runtime_change_marks_the_window_it_falls_in_and_no_other():
    result = replay(BAGS[0].parent / "runtime_change_healthy_to_flank_fracture_2")
    straddling = [r for r in result.reports if change_fraction(r, result.truth) == change_fraction(r, result.truth)]
    assert len(straddling) == 2  # 1 s windows, half overlapping
    for report in result.reports:
        if report not in straddling:
            assert report["change_score"] < report["change_threshold"], report
            assert report["change_fraction"] != report["change_fraction"] and report["consistent_fraction"] == 1.0
    # the window with the change furthest from its ends (its other one may hold as few as 5 turns after it)
    central = min(straddling, key=lambda r: abs(change_fraction(r, result.truth) - 0.5))
    truth = change_fraction(central, result.truth)
    assert central["change_score"] >= central["change_threshold"], central
    assert central["change_fraction"] == pytest.approx(truth, abs=0.07)  # two pinion turns of 29
    named = truth if central["verdict"] == VerdictKind.HEALTHY else 1 - truth  # the healthy or the faulty part
    assert central["consistent_fraction"] == pytest.approx(named, abs=0.07), central
    assert "a tooth changes" in central["summary"]


def first_current_sidebands(report: dict) -> float:
    """The weaker of a report's f_1 +- f_r current sidebands [dB re f_1]."""
    levels = dict(zip(report["current_sideband_orders"], report["current_sideband_levels_db"]))
    return min(levels[-1], levels[1])


def current_levels(bag: str) -> list[float]:
    """The weaker first current sidebands of every window of a bag's replay that read them."""
    result = replay(BAGS[0].parent / bag)
    judged = [r for r in result.reports if r["current_sideband_orders"]]
    assert len(judged) >= 4 and all(abs(r["supply_frequency"] - 60.0) < 0.1 for r in judged), bag
    return [first_current_sidebands(r) for r in judged]


def test_a_broken_tooth_s_current_sidebands_replay_from_its_bag_far_over_the_ideal_healthy_pair_s():
    """motor/current replays through the detector's current signature: on the ideal machine the broken root's
    f_1 +- f_r stand far over the healthy pair's (docs/detector_evaluation.md)."""
    healthy, broken = current_levels("healthy"), current_levels("root_fracture_4")
    assert min(broken) > max(healthy) + 20.0, (healthy, broken)
    assert max(broken) < -60.0  # no louder than the co-simulation gives them (-68 dB)


def test_the_realistic_pair_s_runout_puts_f_r_sidebands_into_its_current_as_strong_as_a_broken_tooth_s():
    """paper_realistic's healthy pair, its runout turning once per revolution, modulates the current at f_r as much
    as the ideal machine's broken root does: on that machine the current alone does not tell the fault."""
    realistic = current_levels("paper_realistic_healthy")
    assert min(realistic) > max(current_levels("healthy")) + 20.0
    assert min(realistic) > -75.0 and max(realistic) > min(current_levels("paper_realistic_root_fracture_4"))


@pytest.mark.parametrize("bag", BAGS, ids=[b.name for b in BAGS])
def test_the_physics_still_produces_the_committed_bags_sample_for_sample(bag):
    """The graph is lock-step and deterministic: the offline co-simulation of a bag's fault schedule gives its
    accelerometer and stator current samples exactly, on any x86-64 machine (docs/model_parameters.md, the
    co-simulation). A change that moves the physics fails here (and must re-record the bags)."""
    run = read_run(bag)
    accel, currents = resimulate(run)
    assert difference(run.accel.samples, accel) == (0.0, 0.0)
    assert (run.current is not None) == (bag.name in CURRENT_BAGS)
    if run.current is not None:
        assert difference(run.current.samples, currents) == (0.0, 0.0)


def test_accelerometer_stream_in_the_bags_has_no_gap():
    for bag in BAGS:
        firsts = [(m.message.first_sample_index, m.message.sample_count)
                  for m in read_messages(bag, BagReport(str(bag))) if m.topic == "/gear/acceleration"]
        assert all(a + n == b for (a, n), (b, _) in zip(firsts, firsts[1:])), bag


def test_bags_open_with_mcap_and_rosbags_custom_types_included():
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.highlevel import AnyReader

    bag = next(b for b in BAGS if b.name == "flank_fracture_2")
    with open(next(bag.glob("*.mcap")), "rb") as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        decoded = {}
        for schema, channel, message, ros_msg in reader.iter_decoded_messages():
            decoded.setdefault(channel.topic, ros_msg)
    accel = decoded["/gear/acceleration"]
    assert list(accel.channel_names) == ["pinion_accel_x", "pinion_accel_y", "gear_accel_x", "gear_accel_y"]
    assert len(accel.data) == accel.sample_count * 4 and accel.sample_rate == 20000.0
    assert decoded["/gear/fault_state"].fault_type == "flank_fracture"
    with AnyReader([bag]) as reader:  # the types come from the bag itself
        types = {c.topic: c.msgtype for c in reader.connections}
        connection = next(c for c in reader.connections if c.topic == "/gear/fault_state")
        state = reader.deserialize(next(reader.messages([connection]))[2], connection.msgtype)
    assert types["/gear/acceleration"] == "drivetrain_interfaces/msg/WaveformBlock"
    assert state.stage == 2
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert {t["topic_metadata"]["name"] for t in info["topics_with_message_count"]} >= {"/gear/acceleration"}


def run_replay(path) -> tuple[int, str]:
    run = subprocess.run([REPLAY, str(path)], capture_output=True, text=True, timeout=120)
    return run.returncode, run.stdout + run.stderr


def rewrite(source: Path, target: Path, compression: str) -> None:
    """The bag ``source`` written again through the project's writer with ``compression``."""
    report = BagReport(str(source))
    writer = BagWriter(target, compression=compression)
    for message in read_messages(source, report):
        writer.write(message.topic, message.msgtype, message.log_time_ns,
                     writer.typestore.serialize_cdr(message.message, message.msgtype))
    writer.close()
    assert not report.problems, report.problems


def listed_messages(bag: Path) -> int:
    """The messages the bag's metadata.yaml counts."""
    return sum(listed_counts(bag / "metadata.yaml").values())


# Bytes overwritten with zeros: more than the largest message (400 accelerometer samples, 12.8 kB), so that the
# damage reaches a record's framing wherever it falls. Damage inside one message's samples alone is not seen in
# an uncompressed chunk: the writer (rosbags) leaves its CRC out.
DAMAGE = 16384


def replay_with_zeros_in_the_middle(bag: Path) -> tuple[int, int, str]:
    """(messages metadata.yaml lists, messages the replay read, its output) after DAMAGE bytes of the bag's
    .mcap, in the middle, are overwritten with zeros."""
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    middle = len(data) // 2
    data[middle:middle + DAMAGE] = bytes(DAMAGE)
    mcap.write_bytes(bytes(data))
    code, out = run_replay(bag)
    assert "Traceback" not in out, out
    return listed_messages(bag), int(re.search(r"windows from (\d+) messages", out).group(1)), out


def test_damaged_bags_give_a_clear_message_and_what_can_be_recovered(tmp_path):
    source = next(b for b in BAGS if b.name == "healthy")
    no_meta = tmp_path / "no_metadata"
    shutil.copytree(source, no_meta)
    (no_meta / "metadata.yaml").unlink()
    code, out = run_replay(no_meta)
    assert "no metadata.yaml" in out and "healthy" in out and "Traceback" not in out, out

    # The recorder's default, uncompressed chunks: 16 KiB of zeros cost the messages they cover, not the chunk
    # (about a third of the bag) they are in
    uncompressed = tmp_path / "uncompressed"
    rewrite(source, uncompressed, "none")
    listed, read, out = replay_with_zeros_in_the_middle(uncompressed)
    assert "damaged bytes in all; the messages around them are read" in out, out
    assert listed - 10 <= read < listed, out
    assert re.search(r"problem: /gear/acceleration: \d of the \d+ messages metadata.yaml lists are lost", out), out
    # zstd chunks (the committed bags): the damaged chunk does not decompress and is lost; the others are read
    compressed = tmp_path / "compressed"
    rewrite(source, compressed, "zstd")
    listed, read, out = replay_with_zeros_in_the_middle(compressed)
    assert "damaged bytes in all; the messages around them are read" in out, out
    assert listed // 2 <= read <= listed - 100, out  # one of the bag's three chunks
    assert re.search(r"problem: /gear/acceleration: \d+ of the \d+ messages metadata.yaml lists are lost", out), out
    assert re.search(r"problem: gap of \d+ samples before sample \d+: the window restarts", out), out

    empty = tmp_path / "only_clock"
    writer = BagWriter(empty)
    writer.close()
    code, out = run_replay(empty)
    assert "the bag has no /gear/acceleration" in out and "Traceback" not in out, out

    code, out = run_replay(tmp_path / "missing")
    assert code == 2 and "no such bag" in out and "Traceback" not in out, out


def test_a_recorder_killed_mid_run_leaves_a_bag_that_replays_as_far_as_it_goes(tmp_path):
    domain = fresh_domain()
    collector = Collector(domain)
    bag = tmp_path / "killed"
    gear = start_node("gear_sim_node", domain)
    recorder = start_node("drivetrain_bags", domain, executable_name="recorder", bag=str(bag),
                          topics=[topics.GEAR_ACCELERATION, topics.MOTOR_SPEED, topics.GEAR_FAULT_STATE])
    motor = None
    try:
        assert collector.wait_for(lambda c: c.node.count_subscribers(topics.GEAR_ACCELERATION) >= 2, 30)
        motor = start_node("motor_node", domain, real_time_factor=0.0)
        # kill it once it has written a few 1 MiB chunks (rosbags flushes the .mcap chunk by chunk)
        written = lambda c: sum(f.stat().st_size for f in bag.glob("*.mcap")) > 3 * 2**20  # noqa: E731
        assert collector.wait_for(written, 120)
        recorder.kill()
        recorder.wait()
    finally:
        for proc in (motor, gear):
            if proc is not None:
                stop(proc)
        collector.close()
    assert not (bag / "metadata.yaml").exists()
    code, out = run_replay(bag)
    assert "no metadata.yaml" in out and "Traceback" not in out, out
    assert "healthy" in out  # windows were recovered and judged


def test_recording_a_60_s_run_loses_nothing(tmp_path):
    domain = fresh_domain()
    bag = tmp_path / "sixty"
    gear = start_node("gear_sim_node", domain)
    recorder = start_node("drivetrain_bags", domain, executable_name="recorder", bag=str(bag),
                          topics=[topics.GEAR_ACCELERATION, topics.GEAR_FAULT_STATE], stop_time=60.0)
    collector = Collector(domain)
    motor = None
    try:
        # the recorder has the gear node's latched ground truth: it has discovered the gear node
        assert collector.wait_for(lambda c: c.recorded(topics.GEAR_FAULT_STATE) >= 1, 60)
        time.sleep(1.0)
        motor = start_node("motor_node", domain, real_time_factor=0.0)
        recorder.wait(timeout=240)
    finally:
        for proc in (motor, gear, recorder):
            if proc is not None:
                stop(proc)
        collector.close()
    blocks = [(m.message.first_sample_index, m.message.sample_count)
              for m in read_messages(bag, BagReport(str(bag))) if m.topic == "/gear/acceleration"]
    assert blocks[0][0] == 0
    assert all(a + n == b for (a, n), (b, _) in zip(blocks, blocks[1:]))
    assert blocks[-1][0] + blocks[-1][1] == 60 * 20000
    assert np.isclose(sum(n for _, n in blocks), 1.2e6)


@pytest.mark.parametrize("namespace", [None, "/line1/drive2"])
def test_player_publishes_a_bag_back_into_a_live_detector(namespace):
    domain = fresh_domain()
    collector = Collector(domain, namespace or "/")
    reports = collector.reports
    detector = start_node("fault_detector_node", domain, namespace=namespace)
    bag = next(b for b in BAGS if b.name == "flank_fracture_2")
    player = None
    try:
        assert collector.wait_for(lambda c: c.publishers_of(topics.DETECTOR_REPORT) > 0, 30)
        # listeners: the detector and the collector, so that neither misses the bag's first blocks
        player = start_node("drivetrain_bags", domain, executable_name="player", bag=str(bag), rate=4.0,
                            listeners=2, namespace=namespace)
        assert player.wait(timeout=60) == 0
        assert collector.wait_for(lambda c: sum(r.verdict == VerdictKind.FAULT for r in reports) >= 3, 30), \
            [(r.verdict, r.summary) for r in reports]
    finally:
        code, out = stop(detector)
        player_out = stop(player)[1] if player is not None else ""
        collector.close()
    # TFF 2, 3 and 4 differ little where a tooth pair carries alone: the detector names the type and leaves the
    # stage undetermined rather than guess (docs/detector_evaluation.md)
    assert all(r.fault_type == "flank_fracture" and r.stage in (0, 2) for r in reports
               if r.verdict == VerdictKind.FAULT), reports
    assert reports[0].window_first_sample_index == 3 * 20000  # the bag's own timeline
    assert f"played {listed_messages(bag)} messages" in player_out and "Traceback" not in out + player_out


def test_zstd_chunk_compression_keeps_the_bag_readable(tmp_path):
    from mcap.reader import make_reader

    source = next(b for b in BAGS if b.name == "healthy")
    messages = [m for m in read_messages(source, BagReport(str(source)))][:300]
    writer = BagWriter(tmp_path / "zstd", compression="zstd")
    for m in messages:
        writer.write(m.topic, m.msgtype, m.log_time_ns, writer.typestore.serialize_cdr(m.message, m.msgtype))
    writer.close()
    with open(next((tmp_path / "zstd").glob("*.mcap")), "rb") as handle:
        reader = make_reader(handle)
        compressions = {c.compression for c in reader.get_summary().chunk_indexes}
    assert compressions == {"zstd"}
    again = list(read_messages(tmp_path / "zstd", report := BagReport("zstd")))
    assert len(again) == 300 and not report.problems


def test_a_recording_whose_streams_lack_blocks_is_told_incomplete():
    from drivetrain_lab.bag_recording import missing

    recorded = [topics.GEAR_ACCELERATION, topics.MOTOR_SPEED, topics.CLOCK, topics.GEAR_FAULT_STATE]
    full = {"/gear/acceleration": 175, "/motor/speed": 175, "/clock": 700, "/gear/fault_state": 1}
    assert missing(full, recorded) == []
    assert missing(dict(full, **{"/motor/speed": 23, "/clock": 91}), recorded) == [
        "/motor/speed: 23 of 175 blocks", "/clock: 91 ticks for 175 blocks"]
    assert missing({k: v for k, v in full.items() if k != "/motor/speed"}, recorded) == ["/motor/speed: none"]
