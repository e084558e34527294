"""Test helper: synthetic signals of a 21/57 pair resampled at whole samples per pinion pitch, as the tooth trend
and the tooth change take them."""
import numpy as np

ZP, ZW, PER_PITCH = 21, 57, 48
POINTS = ZP * PER_PITCH


def shaft_pattern(points: int, seed: int) -> np.ndarray:
    """A smooth once-per-turn pattern with a little of every low order (a shaft's pitch errors and runout)."""
    rng = np.random.default_rng(seed)
    angle = 2 * np.pi * np.arange(points) / points
    return sum(rng.normal() / k * np.cos(k * angle + rng.uniform(0, 2 * np.pi)) for k in range(1, 40))


def mesh(points: int) -> np.ndarray:
    return np.cos(2 * np.pi * ZP * np.arange(points) / points)


def window(turns: int, pinion: np.ndarray, wheel: np.ndarray, noise: float = 0.0, start: int = 0,
           rng: np.random.Generator | None = None) -> np.ndarray:
    """``turns`` pinion turns of a signal at POINTS per pinion turn: the pinion's pattern, the wheel's (at
    PER_PITCH * ZW per wheel turn, so ZP / ZW as fast) and white noise, from pinion sample ``start``."""
    i = start + np.arange(turns * POINTS)
    white = noise * rng.normal(size=i.shape[0]) if noise else 0.0
    return pinion[i % POINTS] + wheel[i % (PER_PITCH * ZW)] + white


def tooth_departure(points: int, teeth: int, tooth: int, frequency: float, decay: float) -> np.ndarray:
    """A departure on one tooth: a burst ringing at ``frequency`` [cycles per pitch] from the start of pitch
    ``tooth``, decaying by e every ``decay`` pitches, as a tooth's impact rings the mesh."""
    pitch = np.arange(points) / (points / teeth) - tooth
    pitch = np.where(pitch < -teeth / 2, pitch + teeth, pitch)
    return np.where(pitch >= 0, np.exp(-np.maximum(pitch, 0) / decay) * np.sin(2 * np.pi * frequency * pitch), 0.0)
