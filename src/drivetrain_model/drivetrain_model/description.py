"""A drivetrain described in one YAML file: the gear pair, its dynamics, the motor, the inverter, the sensors and
each fault's crack geometry, in SI units, read into the frozen parameter dataclasses the models take.

The file mirrors the dataclasses field for field (``docs/model_parameters.md`` says where each value comes
from): a missing field keeps the value of the machine it is ``based_on`` (a preset or another file), or the paper
machine's (the dataclasses' defaults); an unknown one, a value of the wrong kind or one the dataclass refuses is
an error that names the field (``DescriptionError``). Presets ship with the package (``presets/<name>.yaml``);
``paper`` is the paper's machine, value for value ``DrivetrainConfig()``.
"""
from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from drivetrain_description.files import BASED_ON, base_of, description_file, read_mapping, yaml11_number

from .faults import (ALL_FAULTS, Fault, FaultType, FlankFractureGeometry, InteriorFatigueGeometry, RootCrackGeometry,
                     meshing_cases)
from .geometry import ToothProfile
from .parameters import CurrentSensorParameters, DrivetrainConfig, SensorParameters

PRESETS = Path(__file__).with_name("presets")


class DescriptionError(ValueError):
    """A description that cannot be read; the message names the field (``drivetrain.motor.pole_pairs: ...``)."""


@dataclass(frozen=True)
class CrackGeometries:
    """The crack geometry of each fault type (the stages' cracks are built from these)."""

    root_crack: RootCrackGeometry = field(default_factory=RootCrackGeometry)
    flank_fracture: FlankFractureGeometry = field(default_factory=FlankFractureGeometry)
    interior_fatigue: InteriorFatigueGeometry = field(default_factory=InteriorFatigueGeometry)

    def of(self, fault: Fault) -> Fault:
        """``fault`` (its type and stage) with these crack geometries."""
        return dataclasses.replace(fault, root_crack=self.root_crack, flank_fracture=self.flank_fracture,
                                   interior_fatigue=self.interior_fatigue)


@dataclass(frozen=True)
class DrivetrainDescription:
    """Everything one description file holds."""

    drivetrain: DrivetrainConfig = field(default_factory=DrivetrainConfig)
    sensor: SensorParameters = field(default_factory=SensorParameters)
    cracks: CrackGeometries = field(default_factory=CrackGeometries)
    current_sensor: CurrentSensorParameters = field(default_factory=CurrentSensorParameters)


def _build(kind, data: object, path: str, base=None):
    """A ``kind`` (a dataclass) from the mapping ``data``: the fields it lacks keep ``base``'s (an instance), or
    with no base (a dataclass whose fields have no defaults) must all be given."""
    if not isinstance(data, dict):
        raise DescriptionError(f"{path}: expected a mapping of {kind.__name__}'s fields, got {data!r}")
    fields = [f.name for f in dataclasses.fields(kind)]
    missing = [name for name in fields if name not in data] if base is None else []
    if missing:
        raise DescriptionError(f"{path}: {kind.__name__} needs {', '.join(missing)}")
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise DescriptionError(f"{path}.{unknown[0]}: no such field; {kind.__name__} has {', '.join(fields)}")
    hints = typing.get_type_hints(kind)
    values = {name: _value(hints[name], data[name], f"{path}.{name}", getattr(base, name, None)) for name in data}
    try:
        return kind(**values) if base is None else dataclasses.replace(base, **values)
    except (TypeError, ValueError) as refusal:
        raise DescriptionError(f"{path}: {refusal}") from None


def _value(hint, value, path: str, base):
    if dataclasses.is_dataclass(hint):
        return _build(hint, value, path, base)
    origin = typing.get_origin(hint)
    if origin is tuple and typing.get_args(hint)[1:] == (Ellipsis,):
        item = typing.get_args(hint)[0]
        if not isinstance(value, list):
            raise DescriptionError(f"{path}: expected a list of {item.__name__}, got {value!r}")
        return tuple(_build(item, v, f"{path}[{i}]") for i, v in enumerate(value))
    if origin is tuple:
        items = typing.get_args(hint)
        if not isinstance(value, list) or len(value) != len(items):
            raise DescriptionError(f"{path}: expected a list of {len(items)} numbers, got {value!r}")
        return tuple(_value(item, v, f"{path}[{i}]", b) for i, (item, v, b) in enumerate(zip(items, value, base)))
    if hint is bool:
        if not isinstance(value, bool):
            raise DescriptionError(f"{path}: expected true or false, got {value!r}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise DescriptionError(f"{path}: expected a whole number, got {value!r}")
        return value
    if hint is float:
        number = yaml11_number(value)
        if isinstance(number, bool) or not isinstance(number, (int, float)) or not math.isfinite(number):
            raise DescriptionError(f"{path}: expected a finite number (SI units), got {value!r}")
        return float(number)
    raise DescriptionError(f"{path}: a field of type {hint!r} cannot be described")  # pragma: no cover


def parse(text: str, source: str = "description", _bases: tuple[str, ...] = (),
          directory: Path | None = None) -> DrivetrainDescription:
    """The description in YAML ``text``; ``source`` names it in errors. A ``based_on`` machine (a preset's name,
    or a file's path, relative to ``directory``, the describing file's, or else the working directory) is read
    first, with its own base before it."""
    chain = _bases + (source,)
    try:
        data = read_mapping(text, source)
        name = base_of(data, source, chain, directory)
    except ValueError as error:
        raise DescriptionError(str(error)) from None
    base = DrivetrainDescription()
    if name is not None:
        data = {key: value for key, value in data.items() if key != BASED_ON}
        try:
            base = load(name, chain)
        except DescriptionError as error:
            raise DescriptionError(f"{source}: {BASED_ON}: {error}") from None
    try:
        description = _build(DrivetrainDescription, data, "", base)
        _check_cracks(description)
    except DescriptionError as error:
        raise DescriptionError(f"{source}: {str(error).lstrip('.')}") from None
    return description


CRACK_FIELDS = {FaultType.ROOT_FRACTURE: "root_crack", FaultType.FLANK_FRACTURE: "flank_fracture",
                FaultType.INTERIOR_FATIGUE: "interior_fatigue"}


def _check_cracks(description: DrivetrainDescription) -> None:
    """Every stage's crack must fit the pinion's tooth: each fault's meshing cases are built once here."""
    profile = ToothProfile(description.drivetrain.pair.pinion)
    for fault in ALL_FAULTS[1:]:
        try:
            meshing_cases(description.cracks.of(fault), profile)
        except ValueError as error:
            raise DescriptionError(f"cracks.{CRACK_FIELDS[fault.type]}: {fault.label} does not fit the pinion's "
                                   f"tooth: {error}") from None


def load(name_or_path: str, _bases: tuple[str, ...] = ()) -> DrivetrainDescription:
    """A packaged preset by name (``paper``) or a description file by path."""
    try:
        path = description_file(name_or_path, PRESETS)
    except ValueError as error:
        raise DescriptionError(str(error)) from None
    return parse(path.read_text(), str(name_or_path), _bases, path.parent)


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESETS.glob("*.yaml"))


def to_yaml(description: DrivetrainDescription) -> str:
    """The description as YAML, every field written (floats by repr, so that parse(to_yaml(d)) == d)."""
    return yaml.safe_dump(_plain(description), sort_keys=False, default_flow_style=False)


def _plain(value):
    if dataclasses.is_dataclass(value):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value
