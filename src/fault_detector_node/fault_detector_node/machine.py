"""What the detector knows of the machine it monitors: its kinematic nameplate, read from the drivetrain's
description file.

A condition-monitoring system is configured with the kinematics of the machine it watches (both tooth counts, the
motor's pole pairs, the inverter's carrier), not with its physics. The detector reads these few fields from the
same description file (or packaged preset) the simulator nodes are started with, and nothing else of it: the
file is the machine's data sheet, shared as a document, not code. Fields a file leaves out keep the values of the
machine it is ``based_on`` (a preset or another file), or the paper machine's, as for the simulator. Packaged
presets are found in drivetrain_model's share directory.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

from drivetrain_description.files import BASED_ON, base_of, description_file, read_mapping, yaml11_number

from .analysis import AnalysisSettings

PRESET_PACKAGE = "drivetrain_model"  # whose share/<package>/presets holds the packaged descriptions
TSA_POINTS_PER_TOOTH = 48  # the time-synchronous average's samples per pinion pitch
SHAFT_RANGE = (8.0 / 30.0, 40.0 / 30.0)  # [-] of the synchronous speed at the rated supply


@dataclass(frozen=True)
class Nameplate:
    """The machine's kinematics in the description's field paths; the defaults are the paper's machine."""

    pinion_teeth: int = 21  # drivetrain.pair.pinion.teeth
    wheel_teeth: int = 57  # drivetrain.pair.gear.teeth
    pole_pairs: int = 2  # drivetrain.motor.pole_pairs
    carrier_frequency: float = 2500.0  # [Hz] drivetrain.inverter.carrier_frequency
    rated_frequency: float = 60.0  # [Hz] drivetrain.inverter.rated_frequency

    def settings(self, base: AnalysisSettings = AnalysisSettings()) -> AnalysisSettings:
        """The analysis settings for this machine: the shaft frequency is searched over the same span around the
        synchronous speed at the rated supply as for the paper's machine (8-40 Hz at 30 Hz)."""
        synchronous = self.rated_frequency / self.pole_pairs
        return dataclasses.replace(base, pinion_teeth=self.pinion_teeth, wheel_teeth=self.wheel_teeth,
                                   carrier_frequency=self.carrier_frequency,
                                   pole_pairs=self.pole_pairs, tsa_points=TSA_POINTS_PER_TOOTH * self.pinion_teeth,
                                   shaft_range=(SHAFT_RANGE[0] * synchronous, SHAFT_RANGE[1] * synchronous))


FIELDS = {"pinion_teeth": ("drivetrain", "pair", "pinion", "teeth"),
          "wheel_teeth": ("drivetrain", "pair", "gear", "teeth"),
          "pole_pairs": ("drivetrain", "motor", "pole_pairs"),
          "carrier_frequency": ("drivetrain", "inverter", "carrier_frequency"),
          "rated_frequency": ("drivetrain", "inverter", "rated_frequency")}


def preset_directory() -> Path | None:
    try:
        return Path(get_package_share_directory(PRESET_PACKAGE)) / "presets"
    except PackageNotFoundError:
        return None


def read_nameplate(name_or_path: str, _bases: tuple[str, ...] = ()) -> Nameplate:
    """The nameplate of a packaged preset (by name) or of a description file; ValueError says why not."""
    try:
        path = description_file(name_or_path, preset_directory())
    except ValueError as error:
        raise ValueError(f"drivetrain {error}") from None
    return nameplate_of(path.read_text(), f"drivetrain {name_or_path}", _bases + (name_or_path,), path.parent)


def nameplate_of(text: str, source: str = "drivetrain description", _bases: tuple[str, ...] = (),
                 directory: Path | None = None) -> Nameplate:
    """The nameplate in a description's YAML ``text`` (a file's, or the one a bag holds); ``source`` names it in
    errors. A ``based_on`` file is found relative to ``directory`` (the describing file's), or else the working
    directory."""
    data = read_mapping(text, source)
    base_name = base_of(data, source, _bases, directory)
    base = Nameplate()
    if base_name is not None:
        try:
            base = read_nameplate(base_name, _bases)
        except ValueError as error:
            raise ValueError(f"{source}: {BASED_ON}: {error}") from None
    values = {}
    for name, keys in FIELDS.items():
        node = data
        for key in keys:
            node = node.get(key) if isinstance(node, dict) else None
        if node is None:
            continue
        node = yaml11_number(node)
        kind = type(getattr(Nameplate, name))
        if isinstance(node, bool) or not isinstance(node, (int, float)) or (kind is int and node != int(node)):
            raise ValueError(f"{source}: {'.'.join(keys)}: expected a number, got {node!r}")
        values[name] = kind(node)
    return dataclasses.replace(base, **values)
