"""What bad input, stalls, lost peers and restarts do to the graph, as real processes with real messages: no
traceback, the graph advancing where it should, and /diagnostics at the level and with the words the case
calls for."""
import os
import signal
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from hypothesis import HealthCheck, given, settings, strategies as st

from drivetrain_bags.bag import BagWriter
from drivetrain_interfaces.msg import FaultState, WaveformBlock
from drivetrain_lab.graph import executable, get_parameters, set_parameters, start_node, stop
from drivetrain_model.parameters import DrivetrainConfig
from drivetrain_ros import topics
from drivetrain_ros.waveform import Waveform, to_msg
from helpers.plant import Graph

RATED_LOAD = DrivetrainConfig().rated_load_torque


def statuses(collector, node: str):
    """(level, message) of every /diagnostics status of ``node`` so far."""
    with collector.lock:
        return [(s.level, s.message) for d in collector.diagnostics for s in d.status if s.name.startswith(node)]


def said(collector, node: str, level: int, words: str, since: int = 0) -> bool:
    return any(lv == level and words in m for lv, m in statuses(collector, node)[since:])


def reports(collector, since: int = 0):
    with collector.lock:
        return list(collector.reports[since:])


def assert_clean_exit(results):
    for name, (code, out) in results.items():
        assert code == 0, f"{name} exited {code}:\n{out}"
        assert "Traceback" not in out, out


def test_a_stopped_and_a_stalled_machine_give_no_verdict_and_the_detector_resumes():
    g = Graph(detector={})
    try:
        judged = lambda c: any(r.verdict == "healthy" for r in reports(c, mark))  # noqa: E731
        mark = 0
        assert g.collector.wait_for(judged, 90), "no healthy verdict after the start"
        # each analysed window's view comes with its report, stamped alike
        assert g.collector.wait_for(lambda c: len(c.windows) > 0, 10)
        with g.collector.lock:
            view, stamps = g.collector.windows[-1], {(r.header.stamp.sec, r.header.stamp.nanosec)
                                                     for r in g.collector.reports}
        assert (view.header.stamp.sec, view.header.stamp.nanosec) in stamps and len(view.tsa) == 1008
        # whole numbers for floating-point parameters, as `ros2 param set ... 0` types them
        assert set_parameters("/motor_node", g.domain, supply_frequency=0)["successful"]
        mark, since = len(reports(g.collector)), len(statuses(g.collector, "fault_detector_node"))
        slow = lambda c: any(r.summary.startswith("no verdict: shaft too slow") for r in reports(c, mark))  # noqa
        assert g.collector.wait_for(slow, 90), ([r.summary for r in reports(g.collector, mark)], g.exited())
        assert g.collector.wait_for(lambda c: said(c, "fault_detector_node", DiagnosticStatus.WARN,
                                                   "no verdict: shaft too slow", since), 10)
        assert g.collector.wait_for(lambda c: said(c, "motor_node", DiagnosticStatus.OK, "stopped: supply "
                                                   "frequency 0 Hz"), 10)
        assert set_parameters("/motor_node", g.domain, supply_frequency=60)["successful"]
        mark = len(reports(g.collector))
        assert g.collector.wait_for(judged, 90), "the detector did not resume when the shaft turned again"
        # a load beyond the breakdown torque (inside the parameter's range) stalls the motor
        assert set_parameters("/gear_sim_node", g.domain, load_torque=2000)["successful"]
        assert g.collector.wait_for(lambda c: said(c, "motor_node", DiagnosticStatus.WARN, "stalled: rotor at"),
                                    120), statuses(g.collector, "motor_node")[-3:]
        mark = len(reports(g.collector))
        assert g.collector.wait_for(lambda c: any(r.verdict == "no_data" for r in reports(c, mark)), 60)
        assert get_parameters("/gear_sim_node", ["load_torque"], g.domain) == {"load_torque": 2000.0}
        alive = [p.poll() is None for p in (g.motor, g.gear, g.detector)]
    finally:
        results = g.close()
    assert all(alive), results
    assert_clean_exit(results)
    # once per state (stopped, then stalled, judged windows between them), not once per window
    assert results["detector"][1].count("no verdict: shaft too slow") == 2, results["detector"][1]
    assert "RuntimeWarning" not in results["detector"][1]  # start-up, stop and stall leave numpy nothing to warn of


def waveform(samples, rate, first, names, run=0, stamp=0) -> WaveformBlock:
    samples = np.asarray(samples, dtype=float)
    return to_msg(Waveform(samples, rate, first, tuple(names), ("-",) * len(names), stamp, "test", run))


def test_blocks_that_do_not_fit_the_run_are_refused_and_the_run_goes_on():
    g = Graph(detector={})
    torque = g.collector.node.create_publisher(WaveformBlock, topics.MOTOR_TORQUE,
                                               topics.GRAPH_TOPICS[topics.MOTOR_TORQUE].qos)
    accel = g.collector.node.create_publisher(WaveformBlock, topics.GEAR_ACCELERATION,
                                              topics.GRAPH_TOPICS[topics.GEAR_ACCELERATION].qos)
    speed = g.collector.node.create_publisher(WaveformBlock, topics.MOTOR_SPEED,
                                              topics.GRAPH_TOPICS[topics.MOTOR_SPEED].qos)
    try:
        g.until_samples(20000)
        assert g.collector.wait_for(lambda c: torque.get_subscription_count() > 0 and
                                    accel.get_subscription_count() > 1, 30)
        run = g.collector.accel[-1].run_id
        block = np.full((500, 1), 100.0)
        strays = [waveform(block, 100e3, 0, topics.TORQUE_CHANNELS, run=0),  # no run
                  waveform(block, 100e3, 2**63, topics.TORQUE_CHANNELS, run=run),  # beyond any run
                  waveform(block, 100e3, 10**12, topics.TORQUE_CHANNELS, run=run),  # far ahead in the run
                  waveform(block, 100e3, 10**12, topics.TORQUE_CHANNELS, run=run + 1),  # another run, joined late
                  waveform(block, 100e3, 0, topics.TORQUE_CHANNELS, run=run + 1)]  # another run's start
        slow_rates = [waveform(np.zeros((10, 4)), rate, 0, topics.ACCELERATION_CHANNELS, run=run)
                      for rate in (1.0, 1e-3)]
        bogus_speed = waveform(np.full((5, 1), 180.0), 1000.0, 10**12, topics.SPEED_CHANNELS, run=run)
        # paced while the strays go out: the exchange topic keeps only the latest block, and at full speed the
        # motor's next block overwrites a stray before the gear pair has taken it
        assert set_parameters("/motor_node", g.domain, real_time_factor=1.0)["successful"]
        for _ in range(3):  # one at a time
            for publisher, msg in [(torque, m) for m in strays] + [(accel, m) for m in slow_rates] + [
                    (speed, bogus_speed)]:
                publisher.publish(msg)
                time.sleep(0.05)
        for _ in range(10):  # the same trouble again and again: one state
            accel.publish(slow_rates[0])
        assert set_parameters("/motor_node", g.domain, real_time_factor=0.0)["successful"]
        before = g.collector.accel_samples_after()
        g.until_samples(before + 40000)  # two more seconds of simulated time
        refused = said(g.collector, "gear_sim_node", DiagnosticStatus.WARN, "refused: a torque block") or said(
            g.collector, "gear_sim_node", DiagnosticStatus.ERROR, "refused")
        ignored = said(g.collector, "fault_detector_node", DiagnosticStatus.WARN, "samples per 1 s window")
        with g.collector.lock:
            blocks = list(g.collector.accel)
        alive = [p.poll() is None for p in (g.motor, g.gear, g.detector)]
        assert g.collector.wait_for(lambda c: any(r.verdict == "healthy" for r in reports(c, -2)), 30)
    finally:
        results = g.close()
    assert all(alive), results
    assert_clean_exit(results)
    assert refused and ignored
    real = [b for b in blocks if b.frame_id != "test"]
    assert {b.run_id for b in real} == {run}  # the gear pair never followed a stray run
    assert all(b.first_sample_index == a.next_sample_index for a, b in zip(real, real[1:]))  # never restarted
    gear_out, detector_out = results["gear"][1], results["detector"][1]
    for words in ("run id 0 belongs to no motor run", "lies beyond the longest run", "ahead of the expected step",
                  f"of run {run + 1} while following run {run}"):
        assert words in gear_out, (words, gear_out)
    # once per change of the stream's state (3 rounds between other troubles, then the 10 copies in a row as one
    # more), not once per block (13)
    assert detector_out.count("a 1 Hz stream gives 1 samples per 1 s window") == 4, detector_out
    assert "speed stream went back" in detector_out or "speed history restarts" in detector_out


def test_lost_and_frozen_peers_are_named_on_diagnostics():
    g = Graph(detector={})
    try:
        g.until_samples(20000)
        os.kill(g.gear.pid, signal.SIGSTOP)
        since = len(statuses(g.collector, "motor_node"))
        try:
            assert g.collector.wait_for(lambda c: said(c, "motor_node", DiagnosticStatus.WARN,
                                                       "gear_sim_node does not answer", since), 15)
            assert g.collector.wait_for(lambda c: said(c, "fault_detector_node", DiagnosticStatus.STALE,
                                                       "no accelerometer data"), 15)
        finally:
            os.kill(g.gear.pid, signal.SIGCONT)
        since = len(statuses(g.collector, "motor_node"))
        assert g.collector.wait_for(lambda c: said(c, "motor_node", DiagnosticStatus.OK, "running", since), 15)
        resumed = g.collector.accel_samples_after()
        g.until_samples(resumed + 20000)
        g.gear.kill()
        g.gear.wait()
        assert g.collector.wait_for(lambda c: said(c, "motor_node", DiagnosticStatus.ERROR, "gear_sim_node",
                                                   since), 30), statuses(g.collector, "motor_node")[-3:]
    finally:
        results = g.close()
    results.pop("gear")
    assert_clean_exit(results)


def test_the_recorder_names_a_late_start_and_a_restart_keeps_the_runs_in_order(tmp_path):
    from drivetrain_bags.bag import BagReport, read_messages

    g = Graph()
    bag = tmp_path / "restart"
    try:
        g.until_samples(20000)  # one simulated second before the recorder starts
        recorder = start_node("drivetrain_bags", g.domain, executable_name="recorder", bag=str(bag),
                              topics=[topics.GEAR_ACCELERATION, topics.MOTOR_SPEED])
        assert g.collector.wait_for(lambda c: c.recorded(topics.GEAR_ACCELERATION) > 100, 60)
        g.motor.kill()
        g.motor.wait()
        g.motor = g.start_motor()
        assert g.collector.wait_for(lambda c: len({b.run_id for b in c.accel}) == 2 and
                                    c.accel[-1].next_sample_index > 20000, 90)
        code, out = stop(recorder)
    finally:
        results = g.close()
    assert code == 0 and "Traceback" not in out, out
    assert "recording starts" in out and "it missed its beginning" in out, out
    assert "the drivetrain started run" in out, out
    report = BagReport(str(bag))
    accel = [m for m in read_messages(bag, report) if m.topic == "/gear/acceleration"]
    runs = [m.message.run_id for m in accel]
    assert len(set(runs)) == 2 and runs == sorted(runs, key=runs.index)  # one run after the other
    assert all(b.log_time_ns > a.log_time_ns for a, b in zip(accel, accel[1:]))
    replay = executable("fault_detector_node", "replay_bag")
    import subprocess

    run = subprocess.run([replay, str(bag)], capture_output=True, text=True, timeout=120)
    assert "Traceback" not in run.stdout + run.stderr and "the drivetrain started run" in run.stdout, run.stdout
    results.pop("motor")
    assert_clean_exit(results)


def test_a_bag_whose_topic_holds_another_type_replays_with_a_clear_line(tmp_path):
    import subprocess

    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    bag = tmp_path / "wrong_type"
    writer = BagWriter(bag)
    for i in range(5):
        writer.write("/gear/acceleration", "std_msgs/msg/String", i * 10**8, serialize_message(String(data="x")))
    writer.close()
    run = subprocess.run([executable("fault_detector_node", "replay_bag"), str(bag)], capture_output=True,
                         text=True, timeout=120)
    out = run.stdout + run.stderr
    assert "Traceback" not in out, out
    assert ("/gear/acceleration holds std_msgs/msg/String messages, not drivetrain_interfaces/msg/WaveformBlock: "
            "they are skipped") in out, out


# --- fuzzing every subscription ----------------------------------------------------------------------------
NAMES = st.sampled_from([*topics.ACCELERATION_CHANNELS, *topics.TORQUE_CHANNELS, *topics.SPEED_CHANNELS,
                         *topics.SHAFT_CHANNELS, *topics.CURRENT_CHANNELS, "", "banana"])
FLOATS = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, 1e-3, 1.0, 1000.0, 20000.0, 1e5])
INDICES = st.integers(0, 2**64 - 1) | st.integers(0, 10**6)
# what each stream's blocks look like: channel names, rate [Hz]; a drawn block keeps or breaks each field
STREAMS = {topics.MOTOR_TORQUE: (topics.TORQUE_CHANNELS, 1e5), topics.GEAR_SHAFT_SPEED: (topics.SHAFT_CHANNELS, 200.0),
           topics.GEAR_ACCELERATION: (topics.ACCELERATION_CHANNELS, 20000.0),
           topics.MOTOR_SPEED: (topics.SPEED_CHANNELS, 1000.0),
           topics.MOTOR_CURRENT: (topics.CURRENT_CHANNELS, 20000.0)}


@st.composite
def waveform_blocks(draw, topic: str, run: int):
    """A block of ``topic`` with every field either as the stream has it or drawn at random (the run id that
    of the graph's run or any other)."""
    names, rate = STREAMS[topic]
    msg = WaveformBlock()
    msg.header.stamp.sec = draw(st.integers(-2**31, 2**31 - 1))
    msg.header.stamp.nanosec = draw(st.integers(0, 2**32 - 1))
    msg.run_id = draw(st.just(run) | INDICES)
    msg.sample_rate = draw(st.just(rate) | FLOATS)
    msg.first_sample_index = draw(INDICES)
    channels = draw(st.just(list(names)) | st.lists(NAMES, max_size=5))
    msg.channel_names = channels
    msg.channel_units = draw(st.just(["-"] * len(channels)) | st.lists(st.just("-"), max_size=5))
    count = draw(st.integers(0, 600))
    values = st.floats(-1e3, 1e3) | FLOATS
    data = draw(st.lists(values, min_size=count * len(channels), max_size=count * len(channels)) |
                st.lists(values, max_size=40))
    msg.data = data
    msg.sample_count = draw(st.just(count) | st.sampled_from([0, 2**32 - 1, len(data)]))
    return msg


@st.composite
def fault_states(draw):
    msg = FaultState()
    msg.fault_type = draw(st.sampled_from(["healthy", "root_fracture", "banana", ""]))
    msg.stage = draw(st.integers(0, 255))
    msg.first_sample_index = draw(INDICES)
    return msg


WAVEFORM_TOPICS = list(STREAMS)


@pytest.fixture(scope="module")
def fuzzed_graph(tmp_path_factory):
    g = Graph(gear={"fault_type": "root_fracture", "fault_stage": 2}, detector={})
    recorder = start_node("drivetrain_bags", g.domain, executable_name="recorder",
                          bag=str(tmp_path_factory.mktemp("fuzz") / "bag"))
    publishers = {name: g.collector.node.create_publisher(WaveformBlock, name, topics.GRAPH_TOPICS[name].qos)
                  for name in WAVEFORM_TOPICS}
    publishers[topics.GEAR_FAULT_STATE] = g.collector.node.create_publisher(
        FaultState, topics.GEAR_FAULT_STATE, topics.GRAPH_TOPICS[topics.GEAR_FAULT_STATE].qos)
    g.until_samples(10000)
    assert g.collector.wait_for(lambda c: all(p.get_subscription_count() > 0 for p in publishers.values()), 30)
    yield g, publishers, recorder
    recorder_result = stop(recorder)
    results = g.close()
    assert_clean_exit({**results, "recorder": recorder_result})


# A fixed set of examples in the suite; FUZZ_EXAMPLES=3000 FUZZ_RANDOM=1 explores further (about a minute per
# thousand).
@settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "400")), derandomize=not os.environ.get("FUZZ_RANDOM"),
          deadline=None, database=None, suppress_health_check=list(HealthCheck))
@given(st.data())
def test_fuzzed_messages_on_every_subscription(fuzzed_graph, data):
    """Random WaveformBlock and FaultState messages, each field as the stream has it or anything, on every
    topic a node subscribes to; the next test checks what they left behind."""
    g, publishers, _ = fuzzed_graph
    name = data.draw(st.sampled_from([*WAVEFORM_TOPICS, topics.GEAR_FAULT_STATE]))
    run = gear_blocks(g.collector)[-1].run_id
    message = data.draw(fault_states() if name == topics.GEAR_FAULT_STATE else waveform_blocks(name, run))
    publishers[name].publish(message)


def gear_blocks(collector):
    """The accelerometer blocks gear_sim_node published (the fuzzed ones on the topic aside)."""
    with collector.lock:
        return [b for b in collector.accel if b.frame_id == "gearbox"]


def test_after_the_fuzzing_the_nodes_are_up_and_keep_their_state(fuzzed_graph):
    g, _, recorder = fuzzed_graph
    before = gear_blocks(g.collector)[-1].next_sample_index
    assert g.collector.wait_for(lambda c: gear_blocks(c)[-1].next_sample_index >= before + 20000, 90), (
        "the graph stopped advancing")
    assert all(p.poll() is None for p in (g.motor, g.gear, g.detector, recorder))
    assert get_parameters("/gear_sim_node", ["fault_type", "fault_stage"], g.domain) == {
        "fault_type": "root_fracture", "fault_stage": 2}
    real = gear_blocks(g.collector)
    assert len({b.run_id for b in real}) == 1
    assert all(b.first_sample_index == a.next_sample_index for a, b in zip(real, real[1:]))
