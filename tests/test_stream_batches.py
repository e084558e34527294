"""The sample streams' messages: blocks gathered into messages that line up on the stream's index, never across a
gap or a new run, with every sample passed on once and in order."""
import numpy as np
import pytest

from drivetrain_ros.streams import STREAM_PERIOD, StreamBatcher


def blocks(first: int, count: int, size: int, channels: int = 2):
    """``count`` consecutive blocks of ``size`` samples from stream index ``first``; sample i holds i."""
    for start in range(first, first + count * size, size):
        index = np.arange(start, start + size, dtype=float)
        yield start, np.repeat(index[:, None], channels, axis=1), index


def test_blocks_are_gathered_into_messages_that_end_on_whole_multiples():
    batcher = StreamBatcher(400)
    out = [b for start, samples, pulses in blocks(0, 12, 100) for b in batcher.add(start, 7, samples, pulses)]
    assert [(b.first_sample, b.parts[0].shape[0]) for b in out] == [(0, 400), (400, 400), (800, 400)]
    for batch in out:
        samples, pulses = batch.parts
        np.testing.assert_array_equal(samples[:, 0], batch.first_sample + np.arange(400))
        np.testing.assert_array_equal(pulses, samples[:, 1])
        assert batch.run == 7
    assert batcher.flush() == []


def test_a_stream_joined_between_boundaries_lines_up_at_the_next_one():
    batcher = StreamBatcher(400)
    out = [b for start, samples, pulses in blocks(150, 10, 100) for b in batcher.add(start, 3, samples, pulses)]
    out += batcher.flush()
    assert [(b.first_sample, b.parts[0].shape[0]) for b in out] == [(150, 250), (400, 400), (800, 350)]
    np.testing.assert_array_equal(np.concatenate([b.parts[0][:, 0] for b in out]), 150 + np.arange(1000))


def test_blocks_longer_than_a_message_are_cut_at_the_boundaries():
    batcher = StreamBatcher(400)
    out = [b for start, samples, pulses in blocks(0, 3, 500) for b in batcher.add(start, 1, samples, pulses)]
    out += batcher.flush()
    assert [(b.first_sample, b.parts[0].shape[0]) for b in out] == [(0, 400), (400, 400), (800, 400), (1200, 300)]


def test_a_gap_or_a_new_run_sends_what_is_held_first_on_its_own():
    batcher = StreamBatcher(400)
    (start, samples, pulses), = blocks(0, 1, 100)
    assert batcher.add(start, 1, samples, pulses) == []
    # a gap: samples 100-199 never came
    (start, samples, pulses), = blocks(200, 1, 100)
    held = batcher.add(start, 1, samples, pulses)
    assert [(b.first_sample, b.parts[0].shape[0], b.run) for b in held] == [(0, 100, 1)]
    # a new run from index 0 again
    (start, samples, pulses), = blocks(0, 1, 100)
    held = batcher.add(start, 2, samples, pulses)
    assert [(b.first_sample, b.parts[0].shape[0], b.run) for b in held] == [(200, 100, 1)]
    assert [(b.first_sample, b.run) for b in batcher.flush()] == [(0, 2)]


def test_an_empty_block_holds_nothing_and_one_sample_messages_pass_every_block_on():
    batcher = StreamBatcher(400)
    assert batcher.add(0, 1, np.empty((0, 2)), np.empty(0)) == []
    assert batcher.flush() == []
    every = StreamBatcher.for_period(0.0, 20000.0)
    assert every.samples_per_message == 1
    out = [b for start, samples, pulses in blocks(0, 3, 100) for b in every.add(start, 1, samples, pulses)]
    assert [(b.first_sample, b.parts[0].shape[0]) for b in out] == [(0, 100), (100, 100), (200, 100)]


def test_the_default_period_in_samples_of_each_stream():
    assert STREAM_PERIOD == 0.02
    assert StreamBatcher.for_period(STREAM_PERIOD, 20000.0).samples_per_message == 400
    assert StreamBatcher.for_period(STREAM_PERIOD, 1000.0).samples_per_message == 20
    with pytest.raises(ValueError, match="at least one sample"):
        StreamBatcher(0)
