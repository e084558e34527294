"""The tooth change: a window whose pinion turns change at one tooth straddles a fault change."""
import numpy as np
import pytest

from fault_detector_node.tooth_change import CHANGE_THRESHOLD, MIN_TURNS, SEARCHED_TURNS, ToothChange, tooth_change
from fault_detector_node.tooth_trend import pinion_turns
from helpers.pinion import PER_PITCH, POINTS, ZP, ZW, mesh, shaft_pattern, tooth_departure, window

TURNS = 29  # a 1 s window of the paper machine at 60 Hz
BURST = 2.0 * tooth_departure(POINTS, ZP, 7, 2.3, 0.8)  # about 9 times the noise energy of its two pitches


def turns_of(burst_gains: np.ndarray, seed: int, load_swing: float = 0.1) -> np.ndarray:
    """The wheel-free turns of a window: mesh, pinion and wheel errors and noise, the vibration swinging with a
    load over the window, and the burst on tooth 7 at ``burst_gains[turn]`` of its size in each turn."""
    rng = np.random.default_rng(seed)
    pinion = mesh(POINTS) + 0.3 * shaft_pattern(POINTS, 4)
    wheel = 0.3 * shaft_pattern(PER_PITCH * ZW, 5)
    signal = window(TURNS, pinion, wheel, 0.3, int(rng.integers(POINTS)), rng).reshape(TURNS, POINTS)
    load = 1.0 + load_swing * np.sin(2 * np.pi * np.arange(TURNS) / TURNS + rng.uniform(0, 2 * np.pi))
    signal = load[:, None] * (signal + burst_gains[:, None] * BURST)
    return pinion_turns(signal.ravel(), POINTS, ZP, ZW)


def step(first: int, before: float = 0.0, after: float = 1.0) -> np.ndarray:
    return np.where(np.arange(TURNS) >= first, after, before)


@pytest.mark.parametrize("first", [MIN_TURNS, 12, 20, TURNS - MIN_TURNS])
def test_a_fault_appearing_at_one_tooth_is_found_where_it_appears(first):
    found = tooth_change(turns_of(step(first), seed=first), ZP)
    assert found.found
    assert found.fraction * TURNS == pytest.approx(first, abs=1)
    assert found.later_faulty
    assert found.consistent_fraction(faulty=True) == pytest.approx(1 - found.fraction)
    assert found.consistent_fraction(faulty=False) == pytest.approx(found.fraction)


def test_a_fault_that_goes_is_found_with_the_earlier_part_faulty():
    found = tooth_change(turns_of(step(17, before=1.0, after=0.0), seed=3), ZP)
    assert found.found and not found.later_faulty
    assert found.fraction * TURNS == pytest.approx(17, abs=1)
    assert found.consistent_fraction(faulty=True) == pytest.approx(found.fraction)


@pytest.mark.parametrize("seed", range(6))
def test_no_change_is_found_in_noise_a_swinging_load_or_a_steady_fault_whose_size_wanders(seed):
    rng = np.random.default_rng(seed)
    healthy = tooth_change(turns_of(np.zeros(TURNS), seed, load_swing=0.2), ZP)
    steady = tooth_change(turns_of(1.0 + 0.2 * rng.normal(size=TURNS), seed), ZP)
    assert healthy.statistic < CHANGE_THRESHOLD and steady.statistic < CHANGE_THRESHOLD
    assert healthy.consistent_fraction(faulty=False) == 1.0 and steady.consistent_fraction(faulty=True) == 1.0


def test_a_window_of_too_few_turns_is_not_searched_and_a_silent_one_finds_none():
    assert tooth_change(turns_of(step(10), 0)[:SEARCHED_TURNS - 1], ZP) is None
    assert tooth_change(turns_of(step(10), 0)[:SEARCHED_TURNS], ZP).found
    silent = tooth_change(np.zeros((TURNS, POINTS)), ZP)
    assert isinstance(silent, ToothChange) and not silent.found
