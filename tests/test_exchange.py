"""The lock-step motor/gear exchange rules, on the protocol objects themselves: no DDS, no processes."""
import numpy as np
import pytest

from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.drivetrain import GearPair
from drivetrain_model.exchange import ExchangeError, GearExchange, MotorExchange, ShaftAnswer
from drivetrain_model.faults import Fault
from drivetrain_model.induction_motor import MotorModel, ShaftMeasurement
from drivetrain_model.parameters import DrivetrainConfig

CONFIG = DrivetrainConfig()
B = 500  # steps per block
DECIMATION = 5  # 100 kHz integration, 20 kHz accelerometers


def torque_blocks(count: int) -> list[np.ndarray]:
    """Torque blocks of a motor starting up: a ramp with a ripple, different in every block."""
    steps = np.arange(count * B)
    torque = 200.0 * np.minimum(steps / 20000.0, 1.0) + 5.0 * np.sin(steps / 37.0)
    return [torque[i * B:(i + 1) * B] for i in range(count)]


def run(gear: GearExchange, blocks, first_block: int = 0):
    return [gear.on_torque((first_block + i) * B, torque) for i, torque in enumerate(blocks)]


def test_a_resent_block_gets_the_same_answer_and_is_not_simulated_again():
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(3)
    first, second = run(gear, blocks[:2])
    state, next_sample = gear.gears.state.copy(), gear.next_sample
    repeat = gear.on_torque(B, blocks[1])
    assert repeat.answer == second.answer and not repeat.simulated and repeat.samples.shape[0] == 0
    np.testing.assert_array_equal(gear.gears.state, state)
    assert gear.next_sample == next_sample == 2 * B // DECIMATION
    assert gear.on_torque(2 * B, blocks[2]).answer.block == 2


def test_a_stale_block_is_ignored():
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(4)
    run(gear, blocks)
    state = gear.gears.state.copy()
    stale = gear.on_torque(B, blocks[1])
    assert stale.answer is None and not stale.simulated and stale.fault_state is None
    np.testing.assert_array_equal(gear.gears.state, state)
    assert gear.next_step == 4 * B


def test_a_block_at_step_0_restarts_the_gear_pair_from_rest():
    blocks = torque_blocks(4)
    gear = GearExchange(CONFIG)
    run(gear, blocks)
    restarted = gear.on_torque(0, blocks[0])
    fresh = GearExchange(CONFIG).on_torque(0, blocks[0])
    assert "restarted" in restarted.notice
    assert restarted.fault_state.first_sample == 0 and restarted.fault_state.first_step == 0
    assert restarted.first_sample == 0 and restarted.answer == fresh.answer
    np.testing.assert_array_equal(restarted.samples, fresh.samples)
    assert gear.next_step == B


def test_joining_a_running_motor_starts_the_gear_pair_from_rest_at_that_step():
    gear = GearExchange(CONFIG)
    torque = torque_blocks(12)[11]
    joined = gear.on_torque(11 * B, torque)
    assert "joining a running motor at step 5500" in joined.notice
    assert joined.first_sample == 11 * B // DECIMATION and joined.answer.block == 11
    assert joined.fault_state.first_sample == joined.first_sample
    reference = GearPair(CONFIG)
    reference.step_index = 11 * B
    assert joined.fine.data.tolist() == reference.advance(torque).data.tolist()
    assert gear.next_step == 12 * B


def test_a_requested_fault_applies_from_the_next_block_boundary():
    blocks = torque_blocks(6)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:3])
    broken = Fault("root_fracture", 4)
    assert gear.request_fault(broken) and not gear.request_fault(broken)
    assert gear.fault_state.fault == Fault()  # nothing changes between blocks
    step = gear.on_torque(3 * B, blocks[3])
    assert step.fault_state.fault == broken
    assert step.fault_state.first_sample == step.first_sample == 3 * B // DECIMATION
    assert step.fault_state.first_step == 3 * B
    # the same as a gear pair switched to the fault exactly there
    reference = GearPair(CONFIG)
    for torque in blocks[:3]:
        reference.advance(torque)
    reference.set_fault(broken)
    np.testing.assert_array_equal(step.fine.data, reference.advance(blocks[3]).data)
    assert gear.on_torque(4 * B, blocks[4]).fault_state is None  # announced once


def test_a_fault_requested_and_withdrawn_between_blocks_changes_nothing():
    blocks = torque_blocks(3)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:2])
    gear.request_fault(Fault("flank_fracture", 2))
    assert gear.request_fault(Fault())
    step = gear.on_torque(2 * B, blocks[2])
    assert step.fault_state is None and gear.fault_state.fault == Fault()


def test_a_fault_requested_before_a_restart_holds_after_it():
    blocks = torque_blocks(3)
    gear = GearExchange(CONFIG)
    run(gear, blocks)
    gear.request_fault(Fault("interior_fatigue", 2))
    restarted = gear.on_torque(0, blocks[0])
    assert restarted.fault_state.fault == Fault("interior_fatigue", 2) and restarted.fault_state.first_sample == 0


def test_blocks_the_gear_pair_cannot_take_are_refused_with_the_reason():
    gear = GearExchange(CONFIG)
    with pytest.raises(ExchangeError, match="integrates at 100000 Hz"):
        gear.on_torque(0, np.zeros(B), sample_rate=200e3)
    with pytest.raises(ExchangeError, match="at least one step"):
        gear.on_torque(0, np.zeros(0))
    with pytest.raises(ExchangeError, match=">= 0"):
        gear.on_torque(-B, np.zeros(B))


def motor_exchange() -> MotorExchange:
    return MotorExchange(MotorModel(CONFIG.dt, pinion_inertia=CONFIG.dynamics.pinion_inertia), B)


def test_the_motor_takes_only_the_answer_to_the_block_in_flight():
    motor = motor_exchange()
    first = motor.start()
    assert first.first_step == 0 and motor.unanswered is first and motor.block == 0
    at_rest = ShaftMeasurement(0.0, 0.0)
    assert motor.on_answer(ShaftAnswer(1, 2 * B, at_rest)) is None  # an answer to another block
    assert motor.unanswered is first
    second = motor.on_answer(ShaftAnswer(0, B, at_rest))
    assert second.first_step == B and motor.block == 1
    assert motor.on_answer(ShaftAnswer(0, B, at_rest)) is None  # the same answer again
    assert motor.model.step_index == 2 * B
    with pytest.raises(ExchangeError, match="started"):
        motor.start()


def test_the_motor_speed_stream_is_decimated_on_global_step_indices():
    motor = motor_exchange()
    block = motor.start()
    first, samples = block.speed_samples(100)
    assert first == 1 and samples.shape == (5,)  # steps 99, 199, ... end samples 1 ... 5
    np.testing.assert_array_equal(samples, block.speed[99::100])
    nxt = motor.on_answer(ShaftAnswer(0, B, ShaftMeasurement(0.0, 0.0)))
    assert nxt.speed_samples(100)[0] == 6


def test_the_cosimulation_is_the_two_exchange_objects_block_by_block():
    sim = Cosimulation(CONFIG, Fault("flank_fracture", 3))
    out = sim.advance(8)
    motor, gear = motor_exchange(), GearExchange(CONFIG, Fault("flank_fracture", 3))
    block, samples = motor.start(), []
    for _ in range(8):
        step = gear.on_torque(block.first_step, block.torque)
        samples.append(step.samples)
        block = motor.on_answer(step.answer)
    np.testing.assert_array_equal(out.samples, np.concatenate(samples))
    assert out.first_sample == 0 and out.fine.data.shape[0] == 8 * B
