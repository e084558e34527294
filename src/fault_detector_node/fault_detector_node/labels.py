"""The detector's contracts: the verdicts and the fault labels, defined once, from the message constants.

A label names a class the detector tells apart: ``healthy`` or ``<fault_type>_<stage>`` with the fault types
of ``FaultState`` (the simulator's ground truth uses the same names). Stage 0 with a fault type is the
detector's "type known, stage undetermined".
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

from drivetrain_interfaces.msg import FaultReport, FaultState


class VerdictKind(str, enum.Enum):
    HEALTHY = FaultReport.VERDICT_HEALTHY
    FAULT = FaultReport.VERDICT_FAULT
    UNDETERMINED = FaultReport.VERDICT_UNDETERMINED
    NO_DATA = FaultReport.VERDICT_NO_DATA


FAULT_TYPES = (FaultState.ROOT_FRACTURE, FaultState.FLANK_FRACTURE, FaultState.INTERIOR_FATIGUE)


@dataclass(frozen=True, order=True)
class FaultLabel:
    fault_type: str = FaultState.HEALTHY
    stage: int = 0

    def __post_init__(self):
        if self.fault_type != FaultState.HEALTHY and self.fault_type not in FAULT_TYPES:
            raise ValueError(f"unknown fault type {self.fault_type!r}; known: {FaultState.HEALTHY}, "
                             f"{', '.join(FAULT_TYPES)}")
        if self.healthy and self.stage != 0:
            raise ValueError(f"healthy has no stage, got {self.stage}")

    @property
    def healthy(self) -> bool:
        return self.fault_type == FaultState.HEALTHY

    def __str__(self) -> str:
        return self.fault_type if self.healthy else f"{self.fault_type}_{self.stage}"

    @classmethod
    def parse(cls, text: str) -> "FaultLabel":
        """The label whose ``str`` is ``text``."""
        kind, _, stage = text.rpartition("_")
        label = cls() if text == FaultState.HEALTHY else cls(kind, int(stage)) if kind and stage.isdigit() else None
        if label is None or str(label) != text:
            raise ValueError(f"a fault label is 'healthy' or '<fault_type>_<stage>', got {text!r}")
        return label

    @classmethod
    def of_fault_state(cls, message) -> "FaultLabel":
        """The label of a FaultState message (or of anything with its fault_type and stage fields)."""
        kind = message.fault_type or FaultState.HEALTHY
        return cls(kind, 0 if kind == FaultState.HEALTHY else int(message.stage))
