"""A sensor's sampling: rates it can give, its anti-aliasing filter, block-wise processing, seeded noise."""
import math

import numpy as np
import pytest

from drivetrain_model.sampling import (PASSBAND, AntiAliasedSampler, allowed_output_rates, lowest_output_rate,
                                            output_rate_problem)

FINE = 100e3  # [Hz]


def tone(frequency: float, seconds: float = 1.0) -> np.ndarray:
    t = np.arange(int(seconds * FINE)) / FINE
    return np.sin(2 * math.pi * frequency * t)[:, None]


def test_the_output_rates_that_carry_the_inverter_line():
    assert PASSBAND == 0.4
    assert lowest_output_rate(2680.0) == pytest.approx(6700.0)
    assert allowed_output_rates(FINE, 2680.0) == [100000.0, 50000.0, 25000.0, 20000.0, 12500.0, 10000.0]
    assert allowed_output_rates(FINE, 4100.0) == [100000.0, 50000.0, 25000.0, 20000.0, 12500.0]
    assert output_rate_problem(FINE, 20000.0, 2680.0) is None
    for rate in (30000.0, 5000.0):
        problem = output_rate_problem(FINE, rate, 2680.0)
        assert problem.startswith(f"output_sample_rate {rate:g} Hz must divide the 100000 Hz integration rate")
        assert "at least 6700 Hz (to carry 2680 Hz)" in problem
        assert problem.endswith("allowed: 100000, 50000, 25000, 20000, 12500, 10000")


def test_rates_and_noise_it_cannot_work_with_are_refused():
    with pytest.raises(ValueError, match="must divide"):
        AntiAliasedSampler(FINE, 30e3, 4)
    with pytest.raises(ValueError, match="must divide"):
        AntiAliasedSampler(FINE, 200e3, 4)
    with pytest.raises(ValueError, match="non-negative"):
        AntiAliasedSampler(FINE, 20e3, 4, noise_std=-1.0)


def test_at_the_integration_rate_the_samples_pass_unchanged():
    fine = np.random.default_rng(2).normal(size=(1000, 2))
    sensor = AntiAliasedSampler(FINE, FINE, 2)
    assert sensor.decimation == 1
    np.testing.assert_array_equal(sensor.process(fine), fine)


def test_the_passband_is_flat_to_0_4_of_the_output_rate_and_the_stopband_80_db_down():
    for frequency in (3e3, 7.9e3):
        out = AntiAliasedSampler(FINE, 20e3, 1).process(tone(frequency))[2000:, 0]
        amplitude = math.sqrt(2 * np.mean(out ** 2))
        assert amplitude == pytest.approx(1.0, abs=1e-3), frequency
    for frequency in (10.5e3, 12e3, 30e3):  # would fold into the band below 10 kHz
        out = AntiAliasedSampler(FINE, 20e3, 1).process(tone(frequency))[2000:, 0]
        assert np.abs(out).max() < 1e-4, frequency


def test_the_output_keeps_every_decimation_th_filtered_sample():
    sensor = AntiAliasedSampler(FINE, 20e3, 1)
    assert sensor.decimation == 5
    assert len(sensor.taps) % 2 == 1 and np.allclose(sensor.taps, sensor.taps[::-1])
    assert sensor.taps.sum() == pytest.approx(1.0, abs=1e-3)
    fine = np.random.default_rng(3).normal(size=4000)
    out = sensor.process(fine[:, None])[:, 0]
    assert out.shape == (800,)
    # output j is the filter's output at fine sample 5 j (the filter starts from rest)
    np.testing.assert_allclose(out, np.convolve(fine, sensor.taps)[:4000:5], rtol=1e-12, atol=1e-12)


def test_accelerometer_in_blocks_equals_one_long_run_and_noise_is_seeded():
    rng = np.random.default_rng(1)
    fine = rng.normal(size=(10000, 4))
    whole = AntiAliasedSampler(100e3, 20e3, 4).process(fine)
    sensor = AntiAliasedSampler(100e3, 20e3, 4)
    parts = np.concatenate([sensor.process(fine[a:b]) for a, b in ((0, 3), (3, 4001), (4001, 10000))])
    np.testing.assert_allclose(parts, whole, rtol=1e-12, atol=1e-15)
    assert whole.shape == (2000, 4)
    noisy = [AntiAliasedSampler(100e3, 20e3, 4, noise_std=0.5, seed=7).process(fine) for _ in range(2)]
    np.testing.assert_array_equal(noisy[0], noisy[1])
    assert np.std(noisy[0] - whole) == pytest.approx(0.5, rel=0.05)


def test_accelerometer_filter_rejects_what_would_alias():
    sensor = AntiAliasedSampler(100e3, 20e3, 1)
    t = np.arange(100000) / 100e3
    aliased = sensor.process(np.sin(2 * math.pi * 12e3 * t)[:, None])  # would fold to 8 kHz
    passed = AntiAliasedSampler(100e3, 20e3, 1).process(np.sin(2 * math.pi * 3e3 * t)[:, None])
    assert np.abs(aliased[2000:]).max() < 1e-3  # -60 dB
    assert np.abs(passed[2000:]).max() == pytest.approx(1.0, abs=0.01)




def test_the_filter_length_is_what_kaiser_s_formula_gives_for_80_db_over_the_transition_band():
    # N = (A - 7.95) / (2.285 dw) + 1 with A = 80 dB, dw = 2 pi (10 kHz - 8 kHz) / 100 kHz: 251.9 -> 252 -> odd 253
    assert len(AntiAliasedSampler(FINE, 20e3, 1).taps) == 253
    # 25 kHz output: transition 10-12.5 kHz -> 201.9 -> 202 -> 203
    assert len(AntiAliasedSampler(FINE, 25e3, 1).taps) == 203


def test_at_half_the_integration_rate_the_filter_still_works():
    out = AntiAliasedSampler(FINE, 50e3, 1).process(tone(30e3))[2000:, 0]  # would fold to 20 kHz
    assert np.abs(out).max() < 1e-4


def test_the_noise_is_the_seed_s_normal_sequence_scaled_and_starts_when_switched_on():
    fine = tone(3e3, 0.1)
    clean = AntiAliasedSampler(FINE, 20e3, 1).process(fine)
    noisy = AntiAliasedSampler(FINE, 20e3, 1, noise_std=0.5, seed=7).process(fine)
    np.testing.assert_allclose(noisy - clean, 0.5 * np.random.default_rng(7).normal(0.0, 1.0, clean.shape),
                               atol=1e-12)
    default = AntiAliasedSampler(FINE, 20e3, 1, noise_std=0.5).process(fine)
    np.testing.assert_allclose(default - clean, 0.5 * np.random.default_rng(0).normal(0.0, 1.0, clean.shape),
                               atol=1e-12)
    later = AntiAliasedSampler(FINE, 20e3, 1, seed=7)
    later.process(fine)  # quiet: draws nothing
    later.noise_std = 0.5
    second_block = AntiAliasedSampler(FINE, 20e3, 1).process(np.concatenate([fine, fine]))[clean.shape[0]:]
    np.testing.assert_allclose(later.process(fine) - second_block,
                               0.5 * np.random.default_rng(7).normal(0.0, 1.0, clean.shape), atol=1e-12)
