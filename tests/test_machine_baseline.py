"""A machine's own healthy baseline: declared by the operator, learned, saved, loaded at start, judged against."""
import dataclasses
import json
import subprocess
from pathlib import Path

import pytest
from std_srvs.srv import Trigger

from drivetrain_lab.fleet import read_sweep, write_bag
from drivetrain_lab.graph import Collector, executable, fresh_domain, start_node, stop
from drivetrain_ros import topics
from fault_detector_node.baseline import MachineBaseline
from fault_detector_node.labels import VerdictKind
from fault_detector_node.machine import read_nameplate
from fault_detector_node.monitor import WindowMonitor
from fault_detector_node.replay import replay
from fault_detector_node.tooth_trend import ALL_ORDERS, BAND_WINDOWS, HORIZONS, MESH_BAND

BAGS = Path(__file__).resolve().parents[1] / "bags"
REPLAY = executable("fault_detector_node", "replay_bag")


def verdicts(result):
    return [r["verdict"] for r in result.reports]


def test_a_rougher_machine_alarms_against_the_calibration_and_not_against_its_own_declared_baseline():
    bag = str(BAGS / "paper_realistic_healthy")
    calibration = verdicts(replay(bag))
    assert VerdictKind.FAULT.value in calibration  # its imperfections look like faults to the ideal calibration
    own = replay(bag, declare_healthy=3)
    assert own.baseline is not None and own.baseline.features is not None
    learning = [r["summary"] for r in own.reports if "learning this machine" in r["summary"]]
    assert [s.rsplit(": ", 1)[1] for s in learning] == ["window 1 of 3", "window 2 of 3", "window 3 of 3"]
    after = own.reports[own.reports.index(next(r for r in own.reports if r["summary"].endswith("3 of 3"))) + 1:]
    assert after and all(r["verdict"] == VerdictKind.HEALTHY.value for r in after)


def test_a_machine_outside_the_calibrated_speeds_is_judged_at_the_speeds_its_baseline_was_learned_at():
    bag = str(BAGS / "small_50hz_healthy")
    calibration = replay(bag).reports
    assert all(r["verdict"] == VerdictKind.NO_DATA.value for r in calibration)
    assert any("outside the calibrated" in r["summary"] for r in calibration)
    own = replay(bag, declare_healthy=3)
    low, high = own.baseline.features.shaft_frequency_range
    assert low == pytest.approx(12.02, abs=0.01) and high == pytest.approx(12.02, abs=0.01)  # 50 Hz, 8 poles, slip
    judged = [r for r in own.reports if r["verdict"] != VerdictKind.NO_DATA.value]
    assert judged and all(r["verdict"] == VerdictKind.HEALTHY.value for r in judged)


def test_a_machine_whose_resonance_fills_the_halfway_lines_is_judged_once_declared_healthy(tmp_path):
    """small_50hz_realistic's 3400 Hz housing mode lies between two mesh harmonics and lifts the lines halfway
    between them to within a few dB of the harmonics, as a speed stream at twice the truth would: the default
    check refuses its true speed. Declared healthy, the machine is held to its own halfway contrast."""
    from fault_detector_node.monitor import COMB_OVER_HALFWAY_DB
    bag = str(BAGS / "small_50hz_realistic_healthy")
    refused = replay(bag).reports
    assert refused and all("halfway between its mesh harmonics are as strong" in r["summary"] for r in refused)
    own = replay(bag, declare_healthy=3)
    assert own.baseline.features.comb_over_halfway_db < COMB_OVER_HALFWAY_DB
    judged = [r for r in own.reports if r["verdict"] != VerdictKind.NO_DATA.value]
    assert len(judged) == len(own.reports) - 3 and all(r["verdict"] == VerdictKind.HEALTHY.value for r in judged)
    path = tmp_path / "baseline.json"
    own.baseline.save(str(path))
    assert MachineBaseline.load(str(path)) == own.baseline
    data = json.loads(path.read_text())
    data["features"]["comb_over_halfway_db"] = "loud"
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="features are incomplete or malformed"):
        MachineBaseline.load(str(path))


def test_the_baseline_file_round_trips_and_a_damaged_one_is_refused_with_the_reason(tmp_path):
    learned = replay(str(BAGS / "healthy"), declare_healthy=3).baseline
    path = tmp_path / "baseline.json"
    learned.save(str(path))
    assert MachineBaseline.load(str(path)) == learned
    data = json.loads(path.read_text())
    data["features"]["feature_names"] = ["rms"]
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="learned on the features .* learn it again"):
        MachineBaseline.load(str(path))
    data["features"]["feature_names"] = learned.to_dict()["features"]["feature_names"]
    size = len(data["features"]["covariance"])
    for damaged in ([[0.0] * size] * size, [[1.0] * size] * size):  # singular: the detector inverts it per window
        data["features"]["covariance"] = damaged
        path.write_text(json.dumps(data))
        with pytest.raises(ValueError, match="covariance not symmetric positive definite: learn it again"):
            MachineBaseline.load(str(path))
    del data["features"]["covariance"]
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="incomplete or malformed"):
        MachineBaseline.load(str(path))


def test_replay_bag_learns_saves_and_judges_with_a_baseline(tmp_path):
    saved = tmp_path / "machine.json"
    learn = subprocess.run([REPLAY, str(BAGS / "paper_realistic_healthy"), "--declare-healthy", "3",
                            "--save-baseline", str(saved)], capture_output=True, text=True, timeout=120)
    assert learn.returncode == 0 and saved.exists(), learn.stdout + learn.stderr
    judged = subprocess.run([REPLAY, str(BAGS / "paper_realistic_root_fracture_4"), "--baseline", str(saved)],
                            capture_output=True, text=True, timeout=120)
    assert judged.returncode == 0 and "root_fracture_4" in judged.stdout, judged.stdout
    refused = subprocess.run([REPLAY, str(BAGS / "healthy"), "--save-baseline", str(saved)], capture_output=True,
                             text=True, timeout=60)
    assert refused.returncode == 2 and "give both" in refused.stderr and "Traceback" not in refused.stderr


def call(collector: Collector, service: str, timeout: float = 30.0) -> Trigger.Response:
    """What `ros2 service call <service> std_srvs/srv/Trigger` does."""
    client = collector.node.create_client(Trigger, service)
    assert client.wait_for_service(timeout_sec=timeout), f"{service} is not offered"
    future = client.call_async(Trigger.Request())
    assert collector.wait_for(lambda c: future.done(), timeout)
    return future.result()


def test_the_node_learns_when_declared_healthy_saves_and_loads_the_baseline_at_the_next_start(tmp_path):
    domain = fresh_domain()
    path = tmp_path / "machine.json"
    collector = Collector(domain)
    detector = start_node("fault_detector_node", domain, baseline_file=str(path), healthy_windows=3,
                          drivetrain="small_50hz")
    player = None
    try:
        assert collector.wait_for(lambda c: c.publishers_of(topics.DETECTOR_REPORT) > 0, 30)
        refused = call(collector, "/fault_detector_node/save_baseline")
        assert not refused.success and "declare the machine healthy" in refused.message
        declared = call(collector, "/fault_detector_node/declare_healthy")
        assert declared.success and "next 3 steady windows" in declared.message
        player = start_node("drivetrain_bags", domain, executable_name="player", bag=str(BAGS / "small_50hz_healthy"),
                            rate=4.0, listeners=2)
        assert player.wait(timeout=60) == 0
        assert collector.wait_for(lambda c: path.exists() and any(r.verdict == VerdictKind.HEALTHY
                                                                  for r in c.reports), 30), \
            [(r.verdict, r.summary) for r in collector.reports]
    finally:
        code, out = stop(detector)
        if player is not None:
            stop(player)
        collector.close()
    assert code == 0 and f"baseline saved to {path}" in out, out
    assert MachineBaseline.load(str(path)).features.shaft_frequency_range[0] == pytest.approx(12.02, abs=0.01)
    collector = Collector(domain)
    again = start_node("fault_detector_node", domain, baseline_file=str(path), drivetrain="small_50hz")
    try:
        assert collector.wait_for(lambda c: c.publishers_of(topics.DETECTOR_REPORT) > 0, 30)
    finally:
        code, out = stop(again)
        collector.close()
    assert code == 0 and f"this machine's baseline from {path}" in out, out


def test_a_stage_2_crack_too_small_for_the_features_departs_from_the_machine_s_own_healthy_average(tmp_path):
    """paper_realistic, one machine (seed 1, never used by the calibration): its healthy run declared healthy, then
    TRF 2 on the same gears. The features alone judge TRF 2 healthy against this machine's windows; the tooth
    trend finds it, and the departure's shape names it."""
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("drivetrains: [paper_realistic]\nfaults: [healthy, root_fracture_2]\nseeds: [1]\n"
                     "settle: 4.0\nduration: 16.0\n")
    bags = {}
    for spec in read_sweep(sweep):
        bags[spec.fault] = tmp_path / spec.fault
        write_bag(spec, bags[spec.fault])
    learned = replay(str(bags["healthy"]), declare_healthy=20)
    tooth = learned.baseline.tooth
    assert tooth is not None and tooth.windows == 20 and len(tooth.template) == 1008
    (_, threshold), = tooth.thresholds  # 20 windows learn the 5-window horizon only, in all orders only
    assert tooth.band_thresholds == ()
    after = [r for r in learned.reports if r["verdict"] != VerdictKind.NO_DATA.value]
    assert len(after) >= 8 and all(r["verdict"] == VerdictKind.HEALTHY.value for r in after)
    assert max(r["tooth_departure"] for r in after) < threshold
    assert {r["tooth_departure_threshold"] for r in after} == {threshold}
    judged = [r for r in replay(str(bags["root_fracture_2"]), baseline=learned.baseline).reports
              if r["verdict"] != VerdictKind.NO_DATA.value]
    found = [r for r in judged if r["verdict"] != VerdictKind.HEALTHY.value]
    assert len(found) >= 0.8 * len(judged), [(r["verdict"], r["tooth_departure"]) for r in judged]
    assert all("a tooth departs from this machine's healthy average" in r["summary"] for r in found)
    named = [r for r in found if (r["verdict"], r["fault_type"], r["stage"]) ==
             (VerdictKind.FAULT.value, "root_fracture", 2) and "by its tooth's departure" in r["summary"]]
    assert len(named) >= 0.9 * len(found), [(r["verdict"], r["fault_type"], r["stage"]) for r in found]
    without = replay(str(bags["root_fracture_2"]), baseline=dataclasses.replace(learned.baseline, tooth=None))
    assert all(r["verdict"] in (VerdictKind.HEALTHY.value, VerdictKind.NO_DATA.value) for r in without.reports)
    path = tmp_path / "machine.json"
    learned.baseline.save(str(path))
    assert MachineBaseline.load(str(path)) == learned.baseline  # the pinion average and its threshold too
    other = WindowMonitor(1.0, 0.5, topics.ACCELERATION_CHANNELS[1], read_nameplate("small_50hz").settings(), None)
    with pytest.raises(ValueError, match="1008 points a turn, this machine's analysis takes 1200"):
        other.use_baseline(learned.baseline)


def test_the_node_s_diagnostics_say_which_reading_and_horizon_a_tooth_is_judged_in(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("drivetrains: [small_50hz]\nfaults: [healthy]\nseeds: [1]\nsettle: 4.0\nduration: 22.0\n")
    spec, = read_sweep(sweep)
    write_bag(spec, tmp_path / "healthy")
    domain = fresh_domain()
    collector = Collector(domain)
    detector = start_node("fault_detector_node", domain, healthy_windows=BAND_WINDOWS, drivetrain="small_50hz")
    player = None

    def tooth_values(c: Collector) -> list[dict]:
        return [{v.key: v.value for v in s.values} for d in c.diagnostics for s in d.status
                if any(v.key == "tooth_departure_reading" for v in s.values)]
    try:
        assert collector.wait_for(lambda c: c.publishers_of(topics.DETECTOR_REPORT) > 0, 30)
        assert call(collector, "/fault_detector_node/declare_healthy").success
        player = start_node("drivetrain_bags", domain, executable_name="player", bag=str(tmp_path / "healthy"),
                            rate=2.0, listeners=2)
        assert player.wait(timeout=90) == 0
        assert collector.wait_for(lambda c: tooth_values(c), 30), [(r.verdict, r.summary) for r in collector.reports]
    finally:
        stop(detector)
        if player is not None:
            stop(player)
        collector.close()
    for values in tooth_values(collector):
        assert values["tooth_departure_reading"] in (ALL_ORDERS, MESH_BAND)
        assert values["tooth_departure_horizon_windows"] in (str(HORIZONS[0]), str(HORIZONS[1]))  # 30 learn two
        assert float(values["tooth_departure"]) < float(values["tooth_departure_threshold"]), values
