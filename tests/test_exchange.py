"""The lock-step motor/gear exchange rules, on the protocol objects themselves: no DDS, no processes."""
import numpy as np
import pytest

from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.drivetrain import GearPair
from drivetrain_model.exchange import (ADOPT_AFTER, MAX_SPEED_RATIO, MAX_TORQUE_RATIO, ExchangeError, GearExchange,
                                      MotorExchange, ShaftAnswer)
from drivetrain_model.faults import Fault
from drivetrain_model.induction_motor import MotorModel, ShaftMeasurement
from drivetrain_model.parameters import (CurrentSensorParameters, DrivetrainConfig, LoadFluctuation, SensorParameters,
                                         StructuralMode)
from drivetrain_model.sensor import CurrentProbes

CONFIG = DrivetrainConfig()
B = 500  # steps per block
DECIMATION = 5  # 100 kHz integration, 20 kHz accelerometers
RUN = 7  # the motor run every block belongs to
NO_CURRENTS = np.empty((0, 3))  # a block whose current probes took no sample


def torque_blocks(count: int) -> list[np.ndarray]:
    """Torque blocks of a motor starting up: a ramp with a ripple, different in every block."""
    steps = np.arange(count * B)
    torque = 200.0 * np.minimum(steps / 20000.0, 1.0) + 5.0 * np.sin(steps / 37.0)
    return [torque[i * B:(i + 1) * B] for i in range(count)]


def run(gear: GearExchange, blocks, first_block: int = 0):
    return [gear.on_torque(RUN, (first_block + i) * B, torque) for i, torque in enumerate(blocks)]


def test_a_resent_block_gets_the_same_answer_and_is_not_simulated_again():
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(3)
    first, second = run(gear, blocks[:2])
    state, next_sample = gear.gears.state.copy(), gear.next_sample
    repeat = gear.on_torque(RUN, B, blocks[1])
    assert repeat.answer == second.answer and not repeat.simulated and repeat.samples.shape[0] == 0
    np.testing.assert_array_equal(gear.gears.state, state)
    assert gear.next_sample == next_sample == 2 * B // DECIMATION
    assert gear.on_torque(RUN, 2 * B, blocks[2]).answer.block == 2


def test_a_stale_block_is_ignored():
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(4)
    run(gear, blocks)
    state = gear.gears.state.copy()
    stale = gear.on_torque(RUN, B, blocks[1])
    assert stale.answer is None and not stale.simulated and stale.fault_state is None
    np.testing.assert_array_equal(gear.gears.state, state)
    assert gear.next_step == 4 * B


def restart(gear: GearExchange, block: np.ndarray, run: int = RUN + 1):
    """A new motor run's first block, sent until the gear side follows it (the motor resends it)."""
    for _ in range(ADOPT_AFTER - 1):
        with pytest.raises(ExchangeError, match=f"^a torque block of run {run} while following run {gear.run}"):
            gear.on_torque(run, 0, block)
    return gear.on_torque(run, 0, block)


def test_a_new_run_at_step_0_restarts_the_gear_pair_from_rest_once_the_old_run_is_gone():
    blocks = torque_blocks(4)
    gear = GearExchange(CONFIG)
    run(gear, blocks)
    restarted = restart(gear, blocks[0])
    fresh = GearExchange(CONFIG).on_torque(RUN + 1, 0, blocks[0])
    assert restarted.notice == (f"run {RUN} is gone; motor_node started run {RUN + 1}: the gear pair starts from "
                                "rest at t = 0")
    assert restarted.fault_state.first_sample == 0 and restarted.fault_state.first_step == 0
    assert restarted.first_sample == 0 and restarted.answer == fresh.answer and restarted.answer.run == RUN + 1
    np.testing.assert_array_equal(restarted.samples, fresh.samples)
    assert gear.next_step == B and gear.run == RUN + 1


def test_a_stray_block_of_another_run_changes_nothing_while_the_run_goes_on():
    blocks = torque_blocks(8)
    gear, reference = GearExchange(CONFIG), GearExchange(CONFIG)
    for i, torque in enumerate(blocks):
        if i:  # one foreign block before every real one after the first, at step 0 or far ahead
            with pytest.raises(ExchangeError, match="^a torque block of run 99 while following run"):
                gear.on_torque(99, 0 if i % 2 else 10**12, torque)
        step = gear.on_torque(RUN, i * B, torque)
        np.testing.assert_array_equal(step.samples, reference.on_torque(RUN, i * B, torque).samples)
    assert gear.run == RUN and gear.next_step == 8 * B


def test_a_block_of_the_followed_run_ahead_of_the_expected_one_is_refused_unless_the_motor_insists():
    blocks = torque_blocks(3)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:2])
    with pytest.raises(ExchangeError, match=f"^a torque block of run {RUN} at step {10 * B}, ahead of the expected "
                                            f"step {2 * B}: refused"):
        gear.on_torque(RUN, 10 * B, blocks[2])
    assert gear.on_torque(RUN, 2 * B, blocks[2]).answer.block == 2
    # the same block again and again (a motor that took a stray answer resends its next block): followed
    for _ in range(ADOPT_AFTER - 1):
        with pytest.raises(ExchangeError, match="ahead of the expected step"):
            gear.on_torque(RUN, 10 * B, blocks[2])
    followed = gear.on_torque(RUN, 10 * B, blocks[2])
    assert followed.notice == (f"the motor of run {RUN} is at step {10 * B}, ahead of the expected {3 * B}: the gear "
                               "pair follows it from rest there")
    assert followed.answer.block == 10 and gear.next_step == 11 * B


def test_misfit_blocks_that_differ_never_add_up_to_a_switch():
    blocks = torque_blocks(2)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:1])
    for i in range(3 * ADOPT_AFTER):  # a stray publisher's blocks, each at another step
        with pytest.raises(ExchangeError):
            gear.on_torque(RUN + 1 + i % 2, (i + 5) * B, blocks[1])
    assert gear.run == RUN and gear.on_torque(RUN, B, blocks[1]).answer.block == 1


def test_run_id_0_and_steps_beyond_the_longest_run_are_refused():
    gear = GearExchange(CONFIG)
    with pytest.raises(ExchangeError, match="^a torque block of run id 0 belongs to no motor run$"):
        gear.on_torque(0, 0, np.zeros(B))
    with pytest.raises(ExchangeError, match="lies beyond the longest run"):
        gear.on_torque(RUN, 2**63, np.zeros(B))
    assert gear.run is None and gear.next_step == 0
    assert gear.on_torque(RUN, 0, np.zeros(B)).simulated


def test_a_torque_block_no_motor_gives_is_refused_and_the_run_goes_on_unharmed():
    # a stray block of 1e12 N m made the gear pair's state NaN for good, every later block with it
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(3)
    run(gear, blocks[:1])
    limit = MAX_TORQUE_RATIO * CONFIG.motor.rated_torque
    for stray in (np.full(B, 1e12), np.full(B, -1.01 * limit), np.where(np.arange(B) == 7, 1e300, 0.0)):
        with pytest.raises(ExchangeError, match=r"^a torque block reaching .* N m, beyond .* N m \(100 times the "
                                                r"motor's rated torque\): no motor gives that$"):
            gear.on_torque(RUN, B, stray)
    assert gear.next_step == B
    steps = [gear.on_torque(RUN, i * B, blocks[i]) for i in (1, 2)]
    reference = run(GearExchange(CONFIG), blocks)[1:]  # the same run with no stray: sample for sample the same
    for step, expected in zip(steps, reference):
        np.testing.assert_array_equal(step.samples, expected.samples)
        assert step.answer == expected.answer


def test_joining_a_running_motor_starts_the_gear_pair_from_rest_at_that_step():
    gear = GearExchange(CONFIG)
    torque = torque_blocks(12)[11]
    joined = gear.on_torque(RUN, 11 * B, torque)
    assert joined.notice == f"joining run {RUN} of a running motor at step 5500: the gear pair starts from rest there"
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
    step = gear.on_torque(RUN, 3 * B, blocks[3])
    assert step.fault_state.fault == broken
    assert step.fault_state.first_sample == step.first_sample == 3 * B // DECIMATION
    assert step.fault_state.first_step == 3 * B
    # the same as a gear pair switched to the fault exactly there
    reference = GearPair(CONFIG)
    for torque in blocks[:3]:
        reference.advance(torque)
    reference.set_fault(broken)
    np.testing.assert_array_equal(step.fine.data, reference.advance(blocks[3]).data)
    assert gear.on_torque(RUN, 4 * B, blocks[4]).fault_state is None  # announced once


def test_a_fault_requested_and_withdrawn_between_blocks_changes_nothing():
    blocks = torque_blocks(3)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:2])
    gear.request_fault(Fault("flank_fracture", 2))
    assert gear.request_fault(Fault())
    step = gear.on_torque(RUN, 2 * B, blocks[2])
    assert step.fault_state is None and gear.fault_state.fault == Fault()


def test_a_fault_requested_before_a_restart_holds_after_it():
    blocks = torque_blocks(3)
    gear = GearExchange(CONFIG)
    run(gear, blocks)
    gear.request_fault(Fault("interior_fatigue", 2))
    restarted = restart(gear, blocks[0])
    assert restarted.fault_state.fault == Fault("interior_fatigue", 2) and restarted.fault_state.first_sample == 0


def test_blocks_the_gear_pair_cannot_take_are_refused_with_the_reason():
    gear = GearExchange(CONFIG)
    with pytest.raises(ExchangeError, match="integrates at 100000 Hz"):
        gear.on_torque(RUN, 0, np.zeros(B), sample_rate=200e3)
    with pytest.raises(ExchangeError, match="at least one step"):
        gear.on_torque(RUN, 0, np.zeros(0))
    with pytest.raises(ExchangeError, match=">= 0"):
        gear.on_torque(RUN, -B, np.zeros(B))


def motor_exchange() -> MotorExchange:
    return MotorExchange(MotorModel(CONFIG.dt, pinion_inertia=CONFIG.dynamics.pinion_inertia), B, RUN)


def test_the_motor_s_blocks_carry_its_current_probes_samples_back_to_back():
    probes = CurrentSensorParameters(noise_std=0.1, seed=4)
    motor = MotorExchange(MotorModel(CONFIG.dt, pinion_inertia=CONFIG.dynamics.pinion_inertia), B, RUN, probes)
    shafts = (None, ShaftMeasurement(10.0, 5.0), ShaftMeasurement(12.0, 6.0))
    blocks = [motor.start()] + [motor.on_answer(ShaftAnswer(RUN, k, (k + 1) * B, shaft))
                                for k, shaft in enumerate(shafts[1:])]
    assert [b.first_current_sample for b in blocks] == [0, B // DECIMATION, 2 * B // DECIMATION]
    assert all(b.currents.shape == (B // DECIMATION, 3) for b in blocks)
    # what the probes make of the same motor's phase currents, block by block
    model = MotorModel(CONFIG.dt, pinion_inertia=CONFIG.dynamics.pinion_inertia)
    sampled = CurrentProbes(1.0 / CONFIG.dt, probes)  # at the motor model's rate, as the exchange takes it
    expected = [sampled.process(model.advance(B, shaft).stator_currents) for shaft in shafts]
    np.testing.assert_array_equal(np.concatenate([b.currents for b in blocks]), np.concatenate(expected))
    with pytest.raises(ValueError, match="must divide the integration rate"):
        MotorExchange(MotorModel(CONFIG.dt), B, RUN, CurrentSensorParameters(output_rate=30e3))


def test_the_motor_takes_only_the_answer_to_the_block_in_flight():
    motor = motor_exchange()
    first = motor.start()
    assert first.first_step == 0 and motor.unanswered is first and motor.block == 0
    at_rest = ShaftMeasurement(0.0, 0.0)
    assert motor.on_answer(ShaftAnswer(RUN, 1, 2 * B, at_rest)) is None  # an answer to another block
    assert motor.unanswered is first
    second = motor.on_answer(ShaftAnswer(RUN, 0, B, at_rest))
    assert second.first_step == B and motor.block == 1
    assert motor.on_answer(ShaftAnswer(RUN, 0, B, at_rest)) is None  # the same answer again
    assert motor.model.step_index == 2 * B
    with pytest.raises(ExchangeError, match="started"):
        motor.start()


def test_the_motor_speed_stream_is_decimated_on_global_step_indices():
    motor = motor_exchange()
    block = motor.start()
    first, samples = block.speed_samples(100)
    assert first == 1 and samples.shape == (5,)  # steps 99, 199, ... end samples 1 ... 5
    np.testing.assert_array_equal(samples, block.speed[99::100])
    nxt = motor.on_answer(ShaftAnswer(RUN, 0, B, ShaftMeasurement(0.0, 0.0)))
    assert nxt.speed_samples(100)[0] == 6


def test_the_cosimulation_is_the_two_exchange_objects_block_by_block():
    sim = Cosimulation(CONFIG, Fault("flank_fracture", 3))
    out = sim.advance(8)
    motor, gear = motor_exchange(), GearExchange(CONFIG, Fault("flank_fracture", 3))
    block, samples = motor.start(), []
    for _ in range(8):
        step = gear.on_torque(block.run, block.first_step, block.torque)
        samples.append(step.samples)
        block = motor.on_answer(step.answer)
    np.testing.assert_array_equal(out.samples, np.concatenate(samples))
    assert out.first_sample == 0 and out.fine.data.shape[0] == 8 * B


def test_indices_and_block_numbers_are_integers_as_the_messages_need():
    motor = motor_exchange()
    first, _ = motor.start().speed_samples(100)
    assert type(first) is int
    gear = GearExchange(CONFIG)
    step = gear.on_torque(RUN, 0, torque_blocks(1)[0])
    assert type(step.answer.block) is int and type(step.answer.end_step) is int
    assert type(gear.next_sample) is int and type(step.first_sample) is int
    joined = GearExchange(CONFIG).on_torque(RUN, 7 * B, torque_blocks(1)[0])
    assert type(joined.first_sample) is int and joined.first_sample == 700


def test_speed_samples_follow_the_global_step_index_whatever_the_block_start():
    speed = np.arange(250.0)
    from drivetrain_model.exchange import TorqueBlock

    block = TorqueBlock(RUN, first_step=130, torque=np.zeros(250), speed=speed, currents=NO_CURRENTS,
                        first_current_sample=0)
    first, samples = block.speed_samples(100)
    # steps 130 ... 379: those with (index + 1) a multiple of 100 are 199 and 299 (the 2nd and 3rd decimated)
    assert first == 2
    np.testing.assert_array_equal(samples, [69.0, 169.0])
    assert block.index == 0 and TorqueBlock(RUN, 750, np.zeros(250), speed, NO_CURRENTS, 0).index == 3


def test_a_fresh_gear_side_takes_block_0_without_a_notice():
    gear = GearExchange(CONFIG)
    assert gear.next_step == 0 and gear.next_sample == 0
    step = gear.on_torque(RUN, 0, torque_blocks(1)[0])
    assert step.notice == "" and step.fault_state is None and step.simulated
    assert step.first_sample == 0 and step.samples.shape == (B // DECIMATION, 4)


def test_stale_and_repeated_blocks_give_no_samples_at_the_next_sample_index():
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(3)
    run(gear, blocks)
    for step in (gear.on_torque(RUN, B, blocks[1]), gear.on_torque(RUN, 2 * B, blocks[2])):
        assert step.samples.shape == (0, 4) and step.first_sample == 3 * B // DECIMATION and step.notice == ""


def test_the_notices_say_what_happened():
    gear = GearExchange(CONFIG)
    assert gear.on_torque(RUN, 11 * B, torque_blocks(1)[0]).notice == (
        f"joining run {RUN} of a running motor at step 5500: the gear pair starts from rest there")
    with pytest.raises(ExchangeError, match="^a torque block holds at least one step$"):
        gear.on_torque(RUN, B, np.zeros(0))
    with pytest.raises(ExchangeError, match="^the run has started already$"):
        motor = motor_exchange()
        motor.start()
        motor.start()
    with pytest.raises(ValueError, match="^a run id is a positive integer, got 0$"):
        MotorExchange(MotorModel(CONFIG.dt), B, 0)


def test_the_motor_takes_no_answer_of_another_run():
    motor = motor_exchange()
    motor.start()
    assert motor.on_answer(ShaftAnswer(RUN + 1, 0, B, ShaftMeasurement(0.0, 0.0))) is None
    assert motor.on_answer(ShaftAnswer(RUN, 0, B, ShaftMeasurement(0.0, 0.0))).first_step == B


def test_the_load_is_kept_from_construction_through_a_restart_and_changes_from_the_next_block():
    gear = GearExchange(CONFIG, load_torque=150.0)
    assert gear.gears.load[1] == 150.0
    blocks = torque_blocks(3)
    run(gear, blocks[:2])
    gear.set_load(80.0)
    assert gear.gears.load[1] == 80.0
    restart(gear, blocks[0])
    assert gear.gears.load[1] == 80.0
    with pytest.raises(ValueError, match="non-negative brake torque"):
        gear.set_load(-1.0)
    assert GearExchange(CONFIG).gears.load[1] == pytest.approx(CONFIG.rated_load_torque)


def test_sensor_noise_is_seeded_changes_from_the_next_block_and_survives_a_restart():
    from drivetrain_model.parameters import SensorParameters

    blocks = torque_blocks(2)
    quiet = run(GearExchange(CONFIG), blocks)
    noisy = run(GearExchange(CONFIG, sensor=SensorParameters(noise_std=0.5, seed=4)), blocks)
    again = run(GearExchange(CONFIG, sensor=SensorParameters(noise_std=0.5, seed=4)), blocks)
    other = run(GearExchange(CONFIG, sensor=SensorParameters(noise_std=0.5, seed=5)), blocks)
    np.testing.assert_array_equal(noisy[1].samples, again[1].samples)
    assert not np.array_equal(noisy[1].samples, other[1].samples)
    assert np.std(noisy[1].samples - quiet[1].samples) == pytest.approx(0.5, rel=0.2)
    gear = GearExchange(CONFIG)
    first = gear.on_torque(RUN, 0, blocks[0])
    gear.set_noise(0.5)
    second = gear.on_torque(RUN, B, blocks[1])
    np.testing.assert_array_equal(first.samples, quiet[0].samples)
    assert np.std(second.samples - quiet[1].samples) == pytest.approx(0.5, rel=0.2)
    restarted = restart(gear, blocks[0])
    assert np.std(restarted.samples - quiet[0].samples) == pytest.approx(0.5, rel=0.2)
    with pytest.raises(ValueError, match="non-negative"):
        gear.set_noise(-0.1)


def test_the_motor_computes_each_block_from_the_answer_it_gets():
    at_rest = ShaftMeasurement(0.0, 0.0)
    turning = ShaftMeasurement(150.0, 60.0)
    a, b = motor_exchange(), motor_exchange()
    a.start(), b.start()
    next_a = a.on_answer(ShaftAnswer(RUN, 0, B, at_rest))
    next_b = b.on_answer(ShaftAnswer(RUN, 0, B, turning))
    assert not np.array_equal(next_a.torque, next_b.torque)
    reference = MotorModel(CONFIG.dt, pinion_inertia=CONFIG.dynamics.pinion_inertia)
    reference.advance(B, None)
    np.testing.assert_array_equal(next_b.torque, reference.advance(B, turning).torque)


def test_before_the_first_block_nothing_is_in_flight():
    motor = motor_exchange()
    assert motor.unanswered is None and motor.block == 0
    assert motor.on_answer(ShaftAnswer(RUN, 0, B, ShaftMeasurement(0.0, 0.0))) is None
    one = MotorExchange(MotorModel(CONFIG.dt), 1, RUN)
    assert one.start().torque.shape == (1,)
    with pytest.raises(ValueError, match="^a block holds at least one step, got 0$"):
        MotorExchange(MotorModel(CONFIG.dt), 0, RUN)


def test_the_answer_is_the_block_s_mean_shaft_speed_and_mesh_torque():
    gear = GearExchange(CONFIG)
    step = gear.on_torque(RUN, 0, torque_blocks(1)[0])
    assert step.answer.shaft == step.fine.shaft_measurement(CONFIG.pair.pinion.base_radius)
    gear.set_noise(0.0)  # no noise is a noise level too


def test_speed_samples_at_every_step():
    from drivetrain_model.exchange import TorqueBlock

    first, samples = TorqueBlock(RUN, 40, np.zeros(10), np.arange(10.0), NO_CURRENTS, 0).speed_samples(1)
    assert first == 41 and samples.tolist() == list(np.arange(10.0))


def test_copies_of_a_misfit_block_closer_than_the_copy_spacing_count_as_one():
    from drivetrain_model.exchange import COPY_SPACING

    blocks = torque_blocks(2)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:1])
    for i in range(3 * ADOPT_AFTER):  # a flood: the same foreign block every millisecond
        with pytest.raises(ExchangeError, match=r"\(1 in a row"):
            gear.on_torque(RUN + 1, 0, blocks[0], received=10.0 + 1e-3 * i)
    for i in range(1, ADOPT_AFTER - 1):  # resent the way a motor resends: counted
        with pytest.raises(ExchangeError, match=f"{i + 1} in a row"):
            gear.on_torque(RUN + 1, 0, blocks[0], received=10.0 + i * 2 * COPY_SPACING)
    assert gear.on_torque(RUN + 1, 0, blocks[0], received=10.0 + ADOPT_AFTER * 2 * COPY_SPACING).notice.startswith(
        f"run {RUN} is gone")


def test_misfit_copies_count_per_run_and_step_and_only_when_spaced():
    from drivetrain_model.exchange import COPY_SPACING

    blocks = torque_blocks(2)
    gear = GearExchange(CONFIG)
    run(gear, blocks[:1])
    clock = iter(np.arange(1, 1000) * 2 * COPY_SPACING)  # receive times as far apart as a motor's resends
    for i in range(3 * ADOPT_AFTER):  # two foreign runs taking turns at one step
        with pytest.raises(ExchangeError, match=r"\(1 in a row"):
            gear.on_torque(RUN + 1 + i % 2, 0, blocks[0], received=next(clock))
    for i in range(3 * ADOPT_AFTER):  # one foreign run at a new step each time
        with pytest.raises(ExchangeError, match=r"\(1 in a row"):
            gear.on_torque(RUN + 1, (i + 3) * B, blocks[0], received=next(clock))
    for i in range(3 * ADOPT_AFTER):  # blocks of the run ahead of it, each at a new step
        with pytest.raises(ExchangeError, match=r"\(1 in a row"):
            gear.on_torque(RUN, (i + 3) * B, blocks[0], received=next(clock))
    for i in range(3 * ADOPT_AFTER):  # a block of another run ahead, then one of this run at that step, in turn
        with pytest.raises(ExchangeError, match=r"\(1 in a row"):
            gear.on_torque(RUN + 1 if i % 2 else RUN, 40 * B, blocks[0], received=next(clock))
    late = next(clock)
    for i in range(3 * ADOPT_AFTER):  # a block ahead of the run, flooded within milliseconds
        with pytest.raises(ExchangeError, match=r"ahead of the expected step 500: refused \(1 in a row; in lock-step "
                                                r"the motor never skips a block, so only after 5 copies of it does "
                                                r"the gear pair follow it\)$"):
            gear.on_torque(RUN, 9 * B, blocks[0], received=late + 1e-3 * i)
    with pytest.raises(ExchangeError, match=r"\(2 in a row"):  # a copy without a receive time always counts
        gear.on_torque(RUN, 9 * B, blocks[0], received=None)
    step = gear.on_torque(RUN, B, blocks[1])
    assert gear.run == RUN and step.answer.block == 1 and step.notice == ""  # an ordinary block: no notice


def test_the_longest_run_ends_exactly_at_its_last_step():
    from drivetrain_model.exchange import MAX_SIMULATED_SECONDS

    last = int(MAX_SIMULATED_SECONDS * CONFIG.integration_rate)
    with pytest.raises(ExchangeError, match="lies beyond the longest run"):
        GearExchange(CONFIG).on_torque(RUN, last - B + 1, np.zeros(B))
    assert GearExchange(CONFIG).on_torque(RUN, last - B, np.zeros(B)).answer.end_step == last


def test_a_load_fluctuation_set_between_blocks_applies_from_the_next_and_survives_a_restart():
    fluctuation = LoadFluctuation(periodic_amplitude=50.0, periodic_frequency=80.0)
    steady, varied = GearExchange(CONFIG), GearExchange(CONFIG)
    blocks = torque_blocks(6)
    run(steady, blocks[:2]), run(varied, blocks[:2])
    varied.set_load_fluctuation(fluctuation)
    assert varied.gears.load_fluctuation.settings == fluctuation
    one, other = run(steady, blocks[2:4], 2), run(varied, blocks[2:4], 2)
    assert one[0].answer.shaft != other[0].answer.shaft
    # a new run restarts the gear pair from rest: with the fluctuation asked for, not the described one
    for _ in range(ADOPT_AFTER - 1):
        with pytest.raises(ExchangeError):
            varied.on_torque(RUN + 1, 0, blocks[0])
    restarted = varied.on_torque(RUN + 1, 0, blocks[0])
    assert restarted.simulated and varied.gears.config.load == fluctuation


def test_a_block_not_simulated_has_no_samples_and_no_key_phasor_and_every_simulated_one_has_both():
    gear = GearExchange(CONFIG)
    blocks = torque_blocks(2)
    first, second = run(gear, blocks)
    repeat = gear.on_torque(RUN, B, blocks[1])
    assert repeat.samples.shape == (0, 4) and repeat.keyphasor.shape == (0,) and repeat.fine is None
    assert first.keyphasor.shape == (B // DECIMATION,) == (first.samples.shape[0],)


def test_with_housing_modes_the_accelerometers_see_the_bearing_forces():
    sensor = SensorParameters(housing_modes=(StructuralMode(3000.0, 0.03, 0.05),))
    bare, housed = GearExchange(CONFIG), GearExchange(CONFIG, sensor=sensor)
    blocks = torque_blocks(4)
    a, b = run(bare, blocks)[-1], run(housed, blocks)[-1]
    assert np.abs(b.samples).max() > 0 and not np.allclose(a.samples, b.samples)


def test_the_gear_side_hands_over_a_simulated_block_s_answer_before_its_accelerometers_are_sampled():
    """``ready`` gets each simulated block's answer once, before the sensors take the block (so that a transport
    sends it while they work), and the steps are those of a run without it; a repeat's answer is only in the
    step."""
    handed, sampled_then = [], []
    gear, reference = GearExchange(CONFIG), GearExchange(CONFIG)

    def ready(answer):
        handed.append(answer)
        sampled_then.append(gear.next_sample)  # the accelerometer stream's length when the answer was out

    blocks = torque_blocks(3)
    steps = [gear.on_torque(RUN, i * B, torque, ready=ready) for i, torque in enumerate(blocks)]
    assert handed == [step.answer for step in steps]
    assert sampled_then == [step.first_sample for step in steps]  # the block's own samples not yet taken
    for step, expected in zip(steps, run(reference, blocks)):
        np.testing.assert_array_equal(step.samples, expected.samples)
        assert step.answer == expected.answer
    repeat = gear.on_torque(RUN, 2 * B, blocks[2], ready=ready)
    assert repeat.answer == steps[2].answer and len(handed) == 3


def test_the_motor_hands_over_a_block_s_torque_before_its_current_probes_are_sampled():
    """``ready`` gets each block's torque while the block is not yet complete (its currents not yet sampled: the
    block in flight is still the one before), and the blocks are those of a motor without it."""
    handed, in_flight = [], []
    motor, reference = motor_exchange(), motor_exchange()

    def ready(run, step, torque):
        handed.append((run, step, torque.copy()))
        in_flight.append(None if motor.unanswered is None else motor.unanswered.first_step)

    first = motor.start(ready=ready)
    answer = ShaftAnswer(RUN, 0, B, ShaftMeasurement(10.0, 5.0))
    second = motor.on_answer(answer, ready=ready)
    expected = [reference.start(), reference.on_answer(answer)]
    assert [(run, step) for run, step, _ in handed] == [(RUN, 0), (RUN, B)] and in_flight == [None, 0]
    for (_, _, torque), block, same in zip(handed, (first, second), expected):
        np.testing.assert_array_equal(torque, block.torque)
        np.testing.assert_array_equal(block.torque, same.torque)
        np.testing.assert_array_equal(block.currents, same.currents)
    assert motor.on_answer(answer, ready=lambda *_: handed.append("again")) is None and len(handed) == 2


def test_an_answer_no_gear_pair_gives_is_refused_and_the_run_goes_on_unharmed():
    # a stray answer of 1e12 N m to the block in flight would make the motor's speed prediction NaN for good
    motor, reference = motor_exchange(), motor_exchange()
    motor.start(), reference.start()
    top_speed = MAX_SPEED_RATIO * 2 * np.pi * CONFIG.inverter.max_frequency / CONFIG.motor.pole_pairs
    top_torque = MAX_TORQUE_RATIO * CONFIG.motor.rated_torque
    for stray in (ShaftMeasurement(0.0, 1e12), ShaftMeasurement(-1.01 * top_speed, 0.0),
                  ShaftMeasurement(1.01 * top_speed, 1.01 * top_torque)):
        with pytest.raises(ExchangeError, match=r"^an answer to block 0 of .* rad/s and .* N m, beyond .* rad/s "
                                                r"\(10 times the top synchronous speed\) or .* N m \(100 times the "
                                                r"motor's rated torque\): no gear pair gives that$"):
            motor.on_answer(ShaftAnswer(RUN, 0, B, stray))
    assert motor.block == 0 and motor.unanswered is not None  # still waiting for the real answer
    real = ShaftAnswer(RUN, 0, B, ShaftMeasurement(150.0, 200.0))
    np.testing.assert_array_equal(motor.on_answer(real).torque, reference.on_answer(real).torque)
