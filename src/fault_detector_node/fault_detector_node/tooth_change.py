"""A tooth that changes within one window: the mark of a window that straddles a fault change.

Signals only. A tooth fault that appears, grows or goes while a window is taken changes the pinion's turns of that
window at one tooth: the turns before the change differ from those after it there and nowhere else. The window's
whole turns (``tooth_trend.pinion_turns``, the wheel's part taken out) are first steadied: each turn's size and
angle, read from the mesh pattern (alike at every tooth, so a faulty tooth that outweighs the mesh does not pull
the fit), are taken out of the whole turn, since the load and the angle the speed stream gives wander over a
window and scale and shift every tooth's response with them; then what is left of the mesh pattern at each pitch.
The turns are split in two at every turn that leaves ``MIN_TURNS`` either side; at each split, each span of
``tooth_trend.SPAN`` adjacent pitches weighs the energy of the difference between the two parts' averages
against the turns' spread about them there. A change at one tooth stands over the other spans; noise, and what
changes at every tooth alike, does not: the score is the largest span's contrast (at its best split) over the
median span's, less one.

Where the score reaches ``CHANGE_THRESHOLD`` the window straddles a change at that span's split, and the part whose
average departs more there from the mesh pattern is taken for the faulty one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .spectrum import median
from .tooth_trend import span_energies

MIN_TURNS = 5  # either side of a split: fewer turns average too little of the noise away
# A window of fewer turns is not searched: on small_50hz (12 turns a window) the score of windows without a change
# reached 4.4-5.3 at its 99th percentile, against 2.3-3.1 on paper_realistic (29 turns).
SEARCHED_TURNS = 4 * MIN_TURNS
# The score at which a window straddles a change: the 99th percentile of the calibration machines' windows that no
# change falls in (docs/change_evaluation.md, where it is chosen and how often it marks held-out windows).
CHANGE_THRESHOLD = 2.8


@dataclass(frozen=True)
class ToothChange:
    statistic: float  # the score: the changed span's contrast over the median span's, less one [-]
    fraction: float  # where that split falls, as a fraction of the window's whole turns [-]
    later_faulty: bool  # the turns after the split depart more at the changed tooth than those before it

    @property
    def found(self) -> bool:
        return self.statistic >= CHANGE_THRESHOLD

    def consistent_fraction(self, faulty: bool) -> float:
        """The share of the window in the state a verdict names: the faulty part's for a fault (``faulty``), the
        other part's for a healthy verdict; the whole window where no change is found."""
        if not self.found:
            return 1.0
        return 1.0 - self.fraction if faulty == self.later_faulty else self.fraction


def projection_coefficients(rows: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """The least-squares coefficients of the rows of ``basis`` that fit each of ``rows`` (2-d), whether the basis
    rows are independent or not (zero: a silent window)."""
    return rows @ basis.T @ np.linalg.pinv(basis @ basis.T)


def projection(rows: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """The least-squares fit of each of ``rows`` (along the last axis) by the rows of ``basis``."""
    return (projection_coefficients(rows.reshape(-1, rows.shape[-1]), basis) @ basis).reshape(rows.shape)


def tooth_change(turns: np.ndarray, pinion_teeth: int) -> ToothChange | None:
    """The window's most likely tooth change, from its whole pinion turns (turns x points a turn); None where it
    holds fewer than SEARCHED_TURNS."""
    count, points = turns.shape
    if count < SEARCHED_TURNS:
        return None
    per_pitch = points // pinion_teeth
    pitches = turns.reshape(count, pinion_teeth, per_pitch)
    mesh = pitches.mean(axis=(0, 1))  # the mesh pattern, alike at every pitch
    # each turn's size and angle, read from the mesh pattern over the turn, taken out of the whole turn: the load
    # and the angle the speed stream gives wander over a window; a faulty tooth may outweigh the mesh in a turn,
    # and would pull a fit of the whole turn
    along = np.tile(mesh, pinion_teeth)
    fit = projection_coefficients(turns, np.stack([along, np.gradient(along)]))
    gain = np.where(np.abs(fit[:, 0]) > 1e-12 * np.abs(fit[:, 0]).max(initial=0.0) + 1e-300, fit[:, 0], 1.0)
    steadied = turns / gain[:, None] - (fit[:, 1] / gain)[:, None] * np.gradient(turns.mean(axis=0))[None, :]
    pitches = steadied.reshape(count, pinion_teeth, per_pitch)
    varying = (pitches - projection(pitches, np.stack([mesh, np.gradient(mesh), np.ones(per_pitch)]))).reshape(
        count, points)
    splits = np.arange(MIN_TURNS, count - MIN_TURNS + 1)
    earlier = (np.arange(count)[None, :] < splits[:, None]).astype(float)  # splits x turns: the turns before
    summed = earlier @ varying
    before = summed / splits[:, None]
    after = (varying.sum(axis=0) - summed) / (count - splits)[:, None]
    # each span's spread over the turns about its part's average, and the difference's energy against it
    energies = span_energies(varying, pinion_teeth)  # turns x spans
    spread = (energies.sum(axis=0) - splits[:, None] * span_energies(before, pinion_teeth)
              - (count - splits)[:, None] * span_energies(after, pinion_teeth)) / (count - 2)
    weight = (splits * (count - splits) / count)[:, None]
    contrast = np.divide(weight * span_energies(after - before, pinion_teeth), spread, out=np.zeros_like(spread),
                         where=spread > 0)  # splits x spans
    split_of = np.argmax(contrast, axis=0)
    peak = contrast[split_of, np.arange(pinion_teeth)]
    middle = float(median(peak))
    if not middle > 0:
        return ToothChange(0.0, 0.5, False)
    changed = int(np.argmax(peak))
    split = int(split_of[changed])
    # each part's departure at the changed span from the mesh pattern, against its median span
    parts = span_energies(np.stack([before[split], after[split]]), pinion_teeth)
    departs = parts[:, changed] / np.maximum(median(parts, axis=1), 1e-300)
    return ToothChange(float(peak[changed] / middle - 1.0), float(splits[split] / count), bool(departs[1] > departs[0]))
