"""A sweep on Dask (drivetrain_lab.fleet): six runs on a LocalCluster of two workers, killed half-way and
restarted, finish without redoing a run; every bag replays through the detector with its ground truth; the
Parquet table has a row per window of every run."""
import json
import os
import re
import signal
import subprocess
import sys
import time

import pyarrow.dataset as ds
import pytest

from drivetrain_lab.fleet import SweepError, fault_schedule, read_sweep, write_bag
from drivetrain_model.faults import Fault
from fault_detector_node.labels import FaultLabel
from fault_detector_node.replay import change_fraction, replay, window_truth

SWEEP = """
drivetrains: [paper, small_50hz]
faults: [healthy, root_fracture_4, flank_fracture_2]
operating_points: [{load_fraction: 1.0}]
seeds: [3]
settle: 2.0
duration: 2.0
"""
WINDOWS_PER_RUN = 3  # 2 s in 1 s windows, 50 % overlap


def fleet(sweep, out):
    return subprocess.Popen([sys.executable, "-m", "drivetrain_lab.fleet", str(sweep), "--out", str(out),
                             "--workers", "2"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)


def manifest_rows(out):
    path = out / "manifest.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def test_a_killed_sweep_resumes_without_redoing_a_run_and_its_bags_and_table_are_whole(tmp_path):
    sweep, out = tmp_path / "sweep.yaml", tmp_path / "out"
    sweep.write_text(SWEEP)
    first = fleet(sweep, out)
    deadline = time.monotonic() + 300
    while len(manifest_rows(out)) < 3 and time.monotonic() < deadline and first.poll() is None:
        time.sleep(0.05)
    os.killpg(first.pid, signal.SIGKILL)  # the driver, the scheduler and both workers, mid-sweep
    first.wait()
    done_before = {row["run_id"]: (out / row["features"]).stat().st_mtime_ns for row in manifest_rows(out)}
    assert 3 <= len(done_before) < 6, first.stdout.read()

    second = fleet(sweep, out)
    text, _ = second.communicate(timeout=300)
    assert second.returncode == 0, text
    said = re.search(r"6 runs, (\d+) done already, (\d+) to run", text)
    assert said and int(said.group(1)) == len(done_before) and int(said.group(2)) == 6 - len(done_before), text
    rows = manifest_rows(out)
    assert len(rows) == 6 and len({row["run_id"] for row in rows}) == 6  # each run once: none redone
    for run_id, mtime in done_before.items():
        assert (out / "features" / f"{run_id}.parquet").stat().st_mtime_ns == mtime

    for row in rows:
        result = replay(str(out / row["bag"]))
        assert not result.bag.problems, (row, result.bag.problems)
        assert [label for _, label in result.truth] == [FaultLabel.parse(row["fault"])], row
        assert len(result.reports) == WINDOWS_PER_RUN and row["windows"] == WINDOWS_PER_RUN, row
        assert row["peak_rss_mb"] > 0
    table = ds.dataset(out / "features").to_table()
    assert table.num_rows == 6 * WINDOWS_PER_RUN
    per_run = table.group_by("run_id").aggregate([("window_first_sample_index", "count")]).to_pylist()
    assert sorted(r["window_first_sample_index_count"] for r in per_run) == [WINDOWS_PER_RUN] * 6
    assert set(zip(table.column("drivetrain").to_pylist(), table.column("true_fault").to_pylist())) == {
        (d, f) for d in ("paper", "small_50hz") for f in ("healthy", "root_fracture_4", "flank_fracture_2")}
    paper = [r for r in table.to_pylist() if r["drivetrain"] == "paper" and r["verdict"] != "no_data"]
    assert paper and all((r["verdict"] == "healthy") == (r["true_fault"] == "healthy") for r in paper)


def assert_refused(sweep, text: str, said: str) -> None:
    """The sweep file ``text`` is refused with a reason that says ``said``."""
    sweep.write_text(text)
    with pytest.raises(SweepError, match=said):
        read_sweep(sweep)


def test_a_sweep_file_crosses_its_lists_and_a_bad_one_is_refused_with_the_reason(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP.replace("seeds: [3]", "seeds: [3, 4]"))
    specs = read_sweep(sweep)
    assert len(specs) == 2 * 3 * 2 and len({s.run_id("v") for s in specs}) == 12
    assert {s.fault for s in specs} == {f.label for f in (Fault(), Fault("root_fracture", 4),
                                                          Fault("flank_fracture", 2))}
    assert specs[0].run_id("v") != specs[0].run_id("w")  # another code version is another run
    for text, said in (("faults: [pitting_1]\n", "a fault is one of"),
                       ("drivetrains: [nowhere]\n", "neither a preset"),
                       ("seeds: [-1]\n", "seeds are whole numbers"), ("colour: red\n", "unknown keys"),
                       ("operating_points: [{speed: 3}]\n", "an operating point is a mapping")):
        assert_refused(sweep, text, said)


def test_an_operating_point_a_run_cannot_take_is_refused_before_the_sweep_starts(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    for point, said in (("{load_fraction: -1}", "load_fraction must be >= 0"),
                        ("{supply_profile: 'soon'}", "a supply profile is 'time:frequency' pairs"),
                        ("{load_fluctuation: {random_bandwidth: 0.0}}", "random_bandwidth must be positive"),
                        ("{load_fluctuation: {colour: 1}}", "unexpected keyword")):
        assert_refused(sweep, f"operating_points: [{point}]\n", said)


def test_a_fault_entry_may_change_during_the_recording_and_a_bad_change_is_refused(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("faults: ['healthy -> root_fracture_2 @ 1.0 -> root_fracture_3 @ 2.5']\nduration: 3.0\n")
    (spec,) = read_sweep(sweep)
    assert fault_schedule(spec.fault) == [(0.0, "healthy"), (1.0, "root_fracture_2"), (2.5, "root_fracture_3")]
    for entry, said in (("healthy -> root_fracture_2", "a change is 'label @ seconds"),
                        ("healthy -> root_fracture_2 @ soon", "a change is 'label @ seconds"),
                        ("healthy -> root_fracture_2 @ 2 -> healthy @ 1", "each change comes after the one before"),
                        ("healthy -> pitting_1 @ 1", "a fault is one of"),
                        ("healthy -> root_fracture_2 @ 3", "after the 3 s recorded")):
        assert_refused(sweep, f"faults: ['{entry}']\nduration: 3.0\n", said)


def test_a_run_whose_fault_changes_records_the_change_and_the_windows_it_falls_in_are_marked(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("drivetrains: [paper]\nfaults: ['healthy -> root_fracture_4 @ 1.25']\nsettle: 2.0\n"
                     "duration: 3.0\n")
    (spec,) = read_sweep(sweep)
    write_bag(spec, tmp_path / "bag")
    result = replay(str(tmp_path / "bag"))
    assert not result.bag.problems
    assert [(first, str(label)) for first, label in result.truth] == [(0, "healthy"),
                                                                       (65000, "root_fracture_4")]
    straddling = [r for r in result.reports if "->" in window_truth(r, result.truth)]
    assert [r["time_s"] for r in straddling] == [2.5, 3.0]
    for report in result.reports:
        truth = change_fraction(report, result.truth)
        if truth != truth:
            assert report["change_score"] < report["change_threshold"], report
            assert report["change_fraction"] != report["change_fraction"] and report["consistent_fraction"] == 1.0
            continue
        assert report["change_score"] >= report["change_threshold"], report
        assert report["change_fraction"] == pytest.approx(truth, abs=0.07)  # two pinion turns of 29
        faulty_share = 1.0 - truth
        named = faulty_share if report["verdict"] != "healthy" else truth
        assert report["consistent_fraction"] == pytest.approx(named, abs=0.07), report
