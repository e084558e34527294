"""motor_node and gear_sim_node as real processes on Fast DDS, with runtime fault parameters."""
import math
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus

from drivetrain_lab.graph import fresh_domain, set_parameters, start_node, stop
from drivetrain_lab.reproduction import RecordedRun, Stream, resimulate
from drivetrain_model.description import DrivetrainDescription
from drivetrain_model.faults import Fault
from drivetrain_model.parameters import DrivetrainConfig, SensorParameters
from drivetrain_ros import topics
from fault_detector_node.analysis import sideband_levels_db
from fault_detector_node.spectrum import amplitude_spectrum
from helpers.plant import Graph

RATE = int(SensorParameters().output_rate)
Z1 = DrivetrainConfig().pair.pinion.teeth


def stream(blocks, from_start: bool = True) -> np.ndarray:
    """The blocks as one gap-free array of samples, checked by their first-sample indices (and to start at the
    stream's first sample, ``from_start``)."""
    for a, b in zip(blocks, blocks[1:]):
        assert b.first_sample_index == a.next_sample_index, "gap or overlap in the stream"
    assert blocks[0].first_sample_index == 0 or not from_start
    return np.concatenate([b.samples for b in blocks])


def shaft_frequency(collector, t0, t1) -> float:
    """Mean shaft rotation frequency over [t0, t1) from motor/speed, located by its sample indices."""
    with collector.lock:
        blocks = list(collector.motor_speed)
    index = np.concatenate([b.first_sample_index + np.arange(b.samples.shape[0]) for b in blocks])
    speed = np.concatenate([b.samples[:, 0] for b in blocks])
    t = index / blocks[0].sample_rate
    inside = (t >= t0) & (t < t1)
    assert inside.sum() > 0.9 * (t1 - t0) * blocks[0].sample_rate, "speed samples missing in the window"
    return float(speed[inside].mean() / (2 * math.pi))


@pytest.fixture(scope="class")
def graph():
    g = Graph()
    yield g
    for name, (code, out) in g.close().items():
        assert code == 0, f"{name} did not exit cleanly on SIGINT:\n{out}"
        assert "Traceback" not in out, out


def runtime_fault_change(graph):
    graph.until_samples(5 * RATE)
    result = graph.set_gear_parameters(fault="root_fracture_4")
    assert result["successful"], result
    c = graph.collector
    assert c.wait_for(lambda c: any(f.fault_type == "root_fracture" for f in c.fault_states), 30)
    change = next(f for f in c.fault_states if f.fault_type == "root_fracture")
    assert change.stage == 4
    k = change.first_sample_index
    assert k >= 5 * RATE
    # a change applies from the first sample of an exchange block (the motor's 5 ms by default); the samples
    # reach the collector in messages of 20 ms, which need not start there
    assert k % round(0.005 * RATE) == 0, "the change applies from a block's first sample"
    graph.until_samples(k + 1)
    graph.until_samples(k + 2 * RATE)
    with c.lock:
        y = stream(list(c.accel))[:, 1]
    levels = []
    for start in (k - RATE, k + RATE // 2):
        fr = shaft_frequency(c, start / RATE, start / RATE + 1.0)
        levels.append(sideband_levels_db(amplitude_spectrum(y[start:start + RATE], RATE), Z1 * fr, fr, 5))
    for order in levels[0]:
        assert levels[1][order] > levels[0][order] + 20.0, (order, levels[0][order], levels[1][order])
    # The broken tooth's first full impact comes within a revolution and two mesh periods of the reported
    # sample: a change that lands in or just after the broken tooth's contact-loss zone sees its first full
    # impact about one revolution later (offline: up to 0.99 revolution to the impact's start), none before.
    revolution = int(RATE / shaft_frequency(c, k / RATE - 1, k / RATE))
    after = y[k:k + revolution + 2 * revolution // Z1]
    assert np.abs(after).max() > 3 * np.abs(y[k - revolution:k]).max()


def impossible_parameters(graph):
    refused = graph.set_gear_parameters(fault="interior_fatigue_3")
    assert not refused["successful"]
    assert "a fault is one of healthy, root_fracture_1" in refused["reason"] and "interior_fatigue_2;" in refused[
        "reason"]
    negative = graph.set_gear_parameters(load_torque=-5.0)
    assert not negative["successful"] and "out of range" in negative["reason"].lower(), negative
    unknown = graph.set_gear_parameters(fault="pitting_1")
    assert not unknown["successful"] and "got 'pitting_1'" in unknown["reason"]
    before = graph.collector.accel_samples_after()
    graph.until_samples(before + RATE)
    assert graph.gear.poll() is None and graph.motor.poll() is None


def offline_equivalent(collector, sensor=SensorParameters()) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                                       np.ndarray]:
    """The graph's accelerometer and stator current streams so far and what the offline co-simulation gives for
    the same run (the fault schedule the graph announced on gear/fault_state)."""
    with collector.lock:
        graph = stream(list(collector.accel))
        # the motor publishes its first blocks as it starts: a subscriber that matched later has missed them
        currents = stream(list(collector.currents), from_start=False)
        first_current = collector.currents[0].first_sample_index
        schedule = sorted((f.first_sample_index, Fault(f.fault_type, f.stage)) for f in collector.fault_states)
    run = RecordedRun(Stream(0, graph, RATE, topics.ACCELERATION_CHANNELS),
                      Stream(first_current, currents, RATE, topics.CURRENT_CHANNELS), schedule,
                      DrivetrainDescription(sensor=sensor))
    accel, offline_currents = resimulate(run)
    return graph, accel, currents, offline_currents


class TestOneRunningGraph:
    """Three tests on one graph; it stops when they are done (it runs as fast as it can meanwhile)."""

    def test_runtime_fault_change_changes_the_sidebands_from_the_reported_sample(self, graph):
        runtime_fault_change(graph)

    def test_impossible_parameters_are_refused_with_the_reason_and_publishing_goes_on(self, graph):
        impossible_parameters(graph)

    def test_the_graph_gives_the_offline_cosimulation_s_streams_healthy_and_after_the_change(self, graph):
        graph_samples, offline, graph_currents, offline_currents = offline_equivalent(graph.collector)
        assert len({f.fault_type for f in graph.collector.fault_states}) == 2  # healthy, then TRF 4
        assert graph_samples.shape[0] > 7 * RATE and graph_currents.shape[0] > 7 * RATE
        np.testing.assert_array_equal(graph_samples, offline)
        np.testing.assert_array_equal(graph_currents, offline_currents)


def test_a_noisy_run_with_a_runtime_change_equals_the_offline_cosimulation_sample_for_sample():
    """Lock-step and seeded: the same samples, bit for bit, as the offline run of the same schedule."""
    sensor = SensorParameters(noise_std=0.5, seed=3)
    g = Graph(gear={"noise_std": sensor.noise_std, "random_seed": sensor.seed})
    try:
        g.until_samples(2 * RATE)
        assert g.set_gear_parameters(fault="flank_fracture_2")["successful"]
        assert g.collector.wait_for(lambda c: len(c.fault_states) == 2, 30)
        g.until_samples(g.collector.fault_states[-1].first_sample_index + RATE)
        graph_samples, offline, graph_currents, offline_currents = offline_equivalent(g.collector, sensor)
    finally:
        g.close()
    np.testing.assert_array_equal(graph_samples, offline)
    np.testing.assert_array_equal(graph_currents, offline_currents)


def test_killing_the_motor_is_reported_and_a_restarted_motor_restarts_the_run():
    g = Graph()
    try:
        g.until_samples(RATE)
        g.motor.kill()
        g.motor.wait()
        lost = g.collector.wait_for(lambda c: any(s.level == DiagnosticStatus.ERROR and "silent" in s.message
                                                  for d in c.diagnostics for s in d.status), 15)
        assert lost, "no ERROR diagnostic after the motor died"
        assert g.gear.poll() is None, "gear_sim_node died with its peer"
        samples_before = g.collector.accel_samples_after()
        time.sleep(1.0)
        assert g.collector.accel_samples_after() == samples_before  # not advancing without torque
        # every sample the gear pair simulated went out, those gathered for an unfinished message too
        with g.collector.lock:
            simulated = [int(v.value) for d in g.collector.diagnostics for s in d.status if "silent" in s.message
                         for v in s.values if v.key == "next_sample_index"]
            assert simulated and g.collector.accel[-1].next_sample_index == simulated[-1]
        blocks_before = len(g.collector.accel)
        g.motor = g.start_motor()
        restarted = g.collector.wait_for(
            lambda c: any(b.first_sample_index == 0 for b in c.accel[blocks_before:]) and
            c.accel[-1].next_sample_index > RATE // 2, 60)
        assert restarted, "the exchange did not restart from t = 0 with the new motor"
    finally:
        results = g.close()
    code, out = results["gear"]
    assert code == 0 and "motor_node started run" in out and "silent" in out, out
    runs = {b.run_id for b in g.collector.accel}
    assert len(runs) == 2 and 0 not in runs  # the restarted motor's run carries a new id


def test_gear_refuses_an_output_rate_that_cannot_carry_the_inverter_lines():
    domain = fresh_domain()
    proc = start_node("gear_sim_node", domain, output_sample_rate=5000.0)
    out, _ = proc.communicate(timeout=60)  # it must exit by itself
    code = proc.returncode
    assert code == 2
    assert "refused to start" in out and "output_sample_rate out of range Min: 6700.0" in out, out
    assert "Traceback" not in out
    proc = start_node("gear_sim_node", domain, output_sample_rate=30000.0)  # in range, but no divisor
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "must divide the 100000 Hz integration rate and be at least 6700 Hz" in out, out
    assert "allowed: 100000, 50000, 25000, 20000, 12500, 10000" in out, out
    assert "Traceback" not in out
    running = start_node("gear_sim_node", domain)
    try:
        refused = set_parameters("/gear_sim_node", domain, output_sample_rate=25000.0)
    finally:
        code, out = stop(running)
    assert not refused["successful"] and "read-only" in refused["reason"], refused
    assert code == 0, out


def test_a_paced_motor_publishes_every_block_once():
    # Paced close to what the graph can do, many blocks fall due within a fraction of a millisecond, where a
    # periodic pace timer can fire twice before its first event has run.
    g = Graph()
    try:
        assert set_parameters("/motor_node", g.domain, real_time_factor=2.5)["successful"]
        g.until_samples(10 * RATE)
    finally:
        results = g.close()
    starts = [b.first_sample_index for b in g.collector.motor_speed]
    assert all(b > a for a, b in zip(starts, starts[1:])), [(a, b) for a, b in zip(starts, starts[1:]) if b <= a]
    assert all(code == 0 for code, _ in results.values())
