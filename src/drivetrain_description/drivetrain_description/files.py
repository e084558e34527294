"""The drivetrain description's file format: what the simulator (``drivetrain_model.description``, every field)
and the detector (``fault_detector_node.machine``, the kinematic nameplate) both read, neither importing the other.

A description is a YAML mapping of nested fields in SI units. Its top-level ``based_on`` names the machine whose
values the fields it leaves out keep: a packaged preset by name, or another description file by path (relative to
the describing file's folder). Each reader builds its own values from the mapping over those of its base; this
module finds the files, reads the mappings and follows the chain of bases.
"""
from __future__ import annotations

from pathlib import Path

import yaml

BASED_ON = "based_on"  # the top-level key naming the machine whose values the fields left out keep
MAX_BASES = 8  # machines a description may stand on, one on another


def description_file(name_or_path: str, presets: Path | None) -> Path:
    """The file of a preset (a name without a suffix, found in the folder ``presets``; None: none installed) or of
    a description by path. ValueError where it is neither."""
    path = Path(name_or_path)
    if not path.suffix and presets is not None and (presets / f"{name_or_path}.yaml").is_file():
        return presets / f"{name_or_path}.yaml"
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in presets.glob("*.yaml"))) if presets is not None else \
            "none installed"
        raise ValueError(f"{name_or_path}: neither a preset ({known}) nor a file")
    return path


def read_mapping(text: str, source: str):
    """The YAML document in ``text`` (an empty one: an empty mapping); ``source`` names it in the ValueError of a
    text that is not YAML."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ValueError(f"{source}: not YAML ({str(error).splitlines()[0]})") from None
    return {} if data is None else data


def base_of(data, source: str, chain: tuple[str, ...], directory: Path | None) -> str | None:
    """The machine the description ``data`` (named ``source`` in errors) stands on: the preset's name or the
    file's path (a relative one taken from ``directory``, the describing file's folder, where given); None where it
    names none. ``chain``: the descriptions read to reach this one, this one's name included. ValueError for a
    ``based_on`` that is not a name, or one that leads back into the chain or beyond MAX_BASES machines."""
    if not isinstance(data, dict) or BASED_ON not in data:
        return None
    name = data[BASED_ON]
    if not isinstance(name, str) or not name:
        raise ValueError(f"{source}: {BASED_ON}: expected a preset's name or a file, got {name!r}")
    if directory is not None and Path(name).suffix and not Path(name).is_absolute():
        name = str(directory / name)
    if name in chain or len(chain) > MAX_BASES:
        raise ValueError(f"{source}: {BASED_ON}: {' -> '.join(chain + (name,))} does not end in a machine "
                         "described without a base")
    return name


def yaml11_number(value):
    """``value``, or the number a string spells: YAML 1.1 (PyYAML) reads 5.0e8, without the exponent's sign, as a
    string."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value
