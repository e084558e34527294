"""The fault the last judged windows agree on: a window's fault type and stage voted over the recent windows.

Signals only. A window names a type by its own evidence: its tooth's departure shape (``tooth_trend``), or its
features. Under a supply sweep that evidence changes with the speed: a departure's shape is read from the few
recent windows at the latest window's speed, and the structure's resonances ring differently at each, so one
window names the right type and the next another (paper_realistic under the 60-50-60 Hz sweep: stages 2-4 typed
right by each window alone in 76 % of their windows, another type named in 18 %; docs/model_parameters.md). A
tooth fault does not change its type from one second to the next, so a fault is reported with the type most of
the last ``VOTED_WINDOWS`` judged windows that named one named, and the stage most of those of that type named.

The vote forgets what it held where the windows stop being one machine's consecutive state: where a window
cannot be judged (the stream broke, the speed is unusable), where a window straddles a tooth change
(``tooth_change``), and where the machine's baseline changes. A healthy window, or a fault of undetermined type,
names no type: it is reported as it is and holds a place among the judged windows, so that a type named
``VOTED_WINDOWS`` judged windows ago no longer counts.
"""
from __future__ import annotations

from collections import Counter, deque

from .classifier import Verdict
from .labels import VerdictKind

# The judged windows voted over (1 s windows half overlapping: 10.5 s). Chosen on the tooth signatures' calibration
# machines under the evaluation's supply sweep (sweeps/type_vote_*.yaml): stages 2-4 typed right in 84 % of their
# windows alone, 94 % over 10 windows, 95 % over 20 and 96 % over 28; the smallest within a point of the best.
# Those machines' own templates are among the signatures matched: against the other machines' only, as a new
# machine is typed, no length comes within a point of the best in both typing and TFF 3-4 staging, and 20 is 2.1
# and 1.3 points under them. What the others gave there and on the held-out machines is in docs/model_parameters.md.
VOTED_WINDOWS = 20


def most_named(names: list) -> object:
    """The value ``names`` holds most often; of those tied, the one named last."""
    counts = Counter(names)
    most = max(counts.values())
    return next(name for name in reversed(names) if counts[name] == most)


class TypeVote:
    """The fault types and stages the last ``windows`` judged windows named, and the verdict they agree on."""

    def __init__(self, windows: int = VOTED_WINDOWS):
        if windows < 1:
            raise ValueError(f"a type is voted over at least one window, got {windows}")
        self._named: deque = deque(maxlen=windows)  # (fault type, stage, confidence); None: a window naming none

    def clear(self) -> None:
        """Forget the windows so far (the state they held may not be the machine's now)."""
        self._named.clear()

    def __len__(self) -> int:
        return len(self._named)

    def voted(self, verdict: Verdict) -> Verdict:
        """Take one judged window's ``verdict``; returns it with the type and stage the recent windows agree on.
        A verdict that names no fault type is returned as it is; so is one that names what the vote names. A fault
        the vote names otherwise takes the vote's type and stage (0: no window of that type named a stage), its
        confidence the share of the typed windows that named that type times their mean confidence."""
        if verdict.verdict is not VerdictKind.FAULT:  # a fault verdict always names its type (Verdict)
            self._named.append(None)
            return verdict
        self._named.append((verdict.fault_type, verdict.stage, verdict.confidence))
        typed = [named for named in self._named if named is not None]
        fault_type = most_named([t for t, _, _ in typed])
        staged = [s for t, s, _ in typed if t == fault_type and s]
        stage = most_named(staged) if staged else 0
        if (fault_type, stage) == (verdict.fault_type, verdict.stage):
            return verdict
        agreeing = [c for t, _, c in typed if t == fault_type]
        confidence = sum(agreeing) / len(typed)  # the type's share of the typed windows times their mean confidence
        named = f"{fault_type} stage {stage}" if stage else f"{fault_type}, stage undetermined"
        of_type = f"{len(agreeing)} of the last {len(typed)} windows that named a type named {fault_type}"
        if stage:
            of_type += f", {staged.count(stage)} of them stage {stage}"
        return Verdict(VerdictKind.FAULT, fault_type, stage, confidence, verdict.healthy_distance,
                       f"{named} by the recent windows ({of_type}); this window alone: {verdict.summary}")
