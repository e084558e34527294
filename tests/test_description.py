"""One YAML file describes a drivetrain (drivetrain_model.description): presets, defaults, errors that name the
field."""
import dataclasses
import math

import pytest

from drivetrain_model.description import (DescriptionError, DrivetrainDescription, load, parse, preset_names,
                                          to_yaml)
from drivetrain_model.faults import Fault, FaultType
from drivetrain_model.parameters import DrivetrainConfig, SensorParameters


def test_the_paper_preset_is_the_paper_machine_value_for_value():
    assert "paper" in preset_names()
    paper = load("paper")
    assert paper == DrivetrainDescription()
    assert paper.drivetrain == DrivetrainConfig() and paper.sensor == SensorParameters()


def test_a_description_written_out_reads_back_the_same():
    base = DrivetrainDescription()
    pinion = dataclasses.replace(base.drivetrain.pair.pinion, teeth=23, bore_radius=0.03)
    pair = dataclasses.replace(base.drivetrain.pair, pinion=pinion, face_width=0.025)
    motor = dataclasses.replace(base.drivetrain.motor, pole_pairs=3, rated_power=7.5e3)
    changed = dataclasses.replace(base, drivetrain=dataclasses.replace(base.drivetrain, pair=pair, motor=motor),
                                  sensor=SensorParameters(output_rate=25.6e3, noise_std=0.1, seed=7))
    assert parse(to_yaml(changed)) == changed


def test_fields_left_out_keep_their_defaults():
    described = parse("drivetrain:\n  motor:\n    pole_pairs: 3\n")
    assert described.drivetrain.motor.pole_pairs == 3
    assert dataclasses.replace(described.drivetrain.motor, pole_pairs=2) == DrivetrainConfig().motor
    assert described.drivetrain.pair == DrivetrainConfig().pair and parse("") == DrivetrainDescription()


def test_a_description_based_on_another_keeps_its_values_for_the_fields_it_leaves_out(tmp_path):
    small = load("small_50hz")
    realistic = load("small_50hz_realistic")
    assert realistic.drivetrain.pair == small.drivetrain.pair and realistic.drivetrain.motor == small.drivetrain.motor
    assert realistic.cracks == small.cracks and realistic.drivetrain.inverter == small.drivetrain.inverter
    assert realistic.drivetrain.errors.accuracy_grade == 6 and realistic.sensor.noise_std > 0
    first = tmp_path / "first.yaml"
    first.write_text("based_on: small_50hz_realistic\ndrivetrain:\n  motor:\n    friction: 0.002\n")
    second = tmp_path / "second.yaml"
    second.write_text(f"based_on: {first}\nsensor:\n  noise_std: 0.01\n")
    described = load(str(second))
    assert described.drivetrain.motor.friction == 0.002 and described.sensor.noise_std == 0.01
    assert described.drivetrain.errors == realistic.drivetrain.errors
    assert described.drivetrain.pair == small.drivetrain.pair
    (tmp_path / "third.yaml").write_text("based_on: second.yaml\n")  # a file beside it, wherever the reader runs
    assert load(str(tmp_path / "third.yaml")) == described


@pytest.mark.parametrize("text, said", [
    ("based_on: no_such_machine\n", "file: based_on: no_such_machine: neither a preset (paper, "),
    ("based_on: [small_50hz]\n", "file: based_on: expected a preset's name or a file, got ['small_50hz']"),
    ("based_on: small_50hz\ndrivetrain:\n  motor:\n    pole_pairs: four\n",
     "file: drivetrain.motor.pole_pairs: expected a whole number, got 'four'"),
    ("drivetrain:\n  motor:\n    pole_paris: 3\n", "file: drivetrain.motor.pole_paris: no such field; "
                                                  "MotorParameters has stator_resistance"),
    ("drivetrain:\n  pair:\n    pinion:\n      teeth: 21.5\n",
     "file: drivetrain.pair.pinion.teeth: expected a whole number, got 21.5"),
    ("drivetrain:\n  pair:\n    face_width: thirty\n",
     "file: drivetrain.pair.face_width: expected a finite number (SI units), got 'thirty'"),
    ("drivetrain:\n  dynamics:\n    gear_mass: .nan\n",
     "file: drivetrain.dynamics.gear_mass: expected a finite number (SI units), got nan"),
    ("drivetrain:\n  inverter:\n    pwm: 1\n", "file: drivetrain.inverter.pwm: expected true or false, got 1"),
    ("drivetrain:\n  dynamics:\n    pinion_mass: -1.6\n",
     "file: drivetrain.dynamics: pinion_mass must be positive, got -1.6"),
    ("drivetrain:\n  pair:\n    pinion:\n      bore_radius: 0.2\n",
     "file: drivetrain.pair.pinion: bore radius 0.2 m must be below the root radius"),
    ("cracks:\n  root_crack:\n    path_fractions: [0.25, 0.5]\n",
     "file: cracks.root_crack.path_fractions: expected a list of 3 numbers, got [0.25, 0.5]"),
    ("sensor: 20000\n", "file: sensor: expected a mapping of SensorParameters's fields, got 20000"),
    ("drivetrain: [\n", "file: not YAML"),
])
def test_a_bad_description_is_refused_with_the_field_named(text, said):
    with pytest.raises(DescriptionError) as refusal:
        parse(text, "file")
    assert str(refusal.value).startswith(said), str(refusal.value)
    assert "\n" not in str(refusal.value)


def test_a_description_based_on_itself_is_refused_with_the_chain(tmp_path):
    first, second = tmp_path / "first.yaml", tmp_path / "second.yaml"
    first.write_text(f"based_on: {second}\n")
    second.write_text(f"based_on: {first}\n")
    with pytest.raises(DescriptionError, match=rf"^{first}: based_on: {second}: based_on: {first} -> {second} -> "
                                               rf"{first} does not end in a machine described without a base$"):
        load(str(first))


def test_an_unknown_name_is_neither_preset_nor_file(tmp_path):
    presets = r"\(paper, paper_realistic, small_50hz, small_50hz_realistic\)"
    with pytest.raises(DescriptionError, match=rf"^no_such: neither a preset {presets} nor a file$"):
        load("no_such")
    path = tmp_path / "machine.yaml"
    path.write_text("drivetrain:\n  pair:\n    pinion:\n      teeth: 23\n")
    assert load(str(path)).drivetrain.pair.pinion.teeth == 23
    assert math.isclose(load(str(path)).drivetrain.pair.face_width, DrivetrainConfig().pair.face_width)


def test_errors_say_where_and_what_exactly(tmp_path):
    with pytest.raises(DescriptionError) as refusal:
        parse("drivetrain:\n  inverter:\n    carrier: 2500\n", "file")
    assert str(refusal.value) == ("file: drivetrain.inverter.carrier: no such field; InverterParameters has "
                                  "rated_voltage, rated_frequency, boost_voltage, carrier_amplitude, "
                                  "carrier_frequency, frequency_ramp, pwm")
    with pytest.raises(DescriptionError, match=r"^file: cracks\.root_crack\.path_fractions\[1\]: expected a finite"):
        parse("cracks:\n  root_crack:\n    path_fractions: [0.25, x, 0.75]\n", "file")
    with pytest.raises(DescriptionError, match=r"^description: not YAML \(while parsing a flow node\)$"):
        parse("drivetrain: [\n")
    broken = tmp_path / "machine"  # a file without a suffix is a file, not a preset name
    broken.write_text("sensor:\n  seed: 1.5\n")
    with pytest.raises(DescriptionError, match=rf"^{broken}: sensor\.seed: expected a whole number, got 1\.5$"):
        load(str(broken))


def test_the_committed_paper_preset_is_what_to_yaml_writes_for_the_paper_machine():
    from drivetrain_model.description import PRESETS
    committed = (PRESETS / "paper.yaml").read_text()
    body = "".join(line for line in committed.splitlines(keepends=True) if not line.startswith("#"))
    assert body == to_yaml(DrivetrainDescription())


@pytest.mark.parametrize("text, said", [
    ("drivetrain:\n  motor: {stator_resistance: 0.0}\n", "drivetrain.motor: stator_resistance must be positive"),
    ("drivetrain:\n  motor: {pole_pairs: 0}\n", "drivetrain.motor: pole_pairs must be at least 1"),
    ("drivetrain:\n  inverter: {boost_voltage: 500.0}\n", "drivetrain.inverter: the V/f law needs 0 <= boost_voltage"),
    ("drivetrain:\n  pair:\n    material: {poisson_ratio: 0.5}\n", "drivetrain.pair.material: a material needs"),
    ("drivetrain:\n  pair:\n    pinion: {pressure_angle: 20.0}\n", "drivetrain.pair.pinion: pressure angle must lie"),
    ("drivetrain:\n  pair:\n    pinion: {addendum_coefficient: 0.5}\n    gear: {addendum_coefficient: 0.5}\n",
     "drivetrain.pair: contact ratio 0.897 below 1"),
    ("drivetrain:\n  dynamics: {mesh_damping: -1.0}\n", "drivetrain.dynamics: mesh_damping must be non-negative"),
    ("drivetrain:\n  errors: {accuracy_grade: 12}\n", "drivetrain.errors: accuracy_grade is an ISO 1328-1 class"),
    ("sensor:\n  housing_modes: [{natural_frequency: 3000.0, damping_ratio: 0.02}]\n",
     "sensor.housing_modes[0]: StructuralMode needs gain"),
    ("sensor:\n  housing_modes: [{natural_frequency: 3000.0, damping_ratio: 1.5, gain: 0.1}]\n",
     "sensor.housing_modes[0]: a structural mode needs"),
    ("cracks:\n  flank_fracture: {d2: 0.02}\n",
     "cracks.flank_fracture: flank_fracture_1 does not fit the pinion's tooth"),
])
def test_a_value_out_of_its_range_is_refused_with_the_field_named(text, said):
    with pytest.raises(DescriptionError) as refusal:
        parse(text, "file")
    assert str(refusal.value).startswith(f"file: {said}"), str(refusal.value)


@pytest.mark.parametrize("text, said", [
    ("sensor:\n  housing_modes: 5\n", "file: sensor.housing_modes: expected a list of StructuralMode, got 5"),
    ("sensor:\n  housing_modes: [5]\n",
     "file: sensor.housing_modes[0]: expected a mapping of StructuralMode's fields, got 5"),
    ("sensor:\n  housing_modes: [{natural_frequency: 3000.0}]\n",
     "file: sensor.housing_modes[0]: StructuralMode needs damping_ratio, gain"),
    ("sensor:\n  housing_modes: [{natural_frequency: 3000.0, damping_ratio: 0.02, gain: 0.1, colour: 1}]\n",
     "file: sensor.housing_modes[0].colour: no such field; StructuralMode has natural_frequency, damping_ratio, "
     "gain"),
    ("sensor:\n  housing_modes: [{natural_frequency: 3000.0, damping_ratio: 0.02, gain: 0.1},\n"
     "                  {natural_frequency: 6000.0, damping_ratio: 0.02, gain: loud}]\n",
     "file: sensor.housing_modes[1].gain: expected a finite number (SI units), got 'loud'"),
    ("cracks:\n  root_crack: {path_fractions: [0.5, 0.25, 0.75]}\n",
     "file: cracks.root_crack: path_fractions must rise within (0, 1) from stage 1 to 3"),
    ("cracks:\n  root_crack: {angle: 1.6}\n", "file: cracks.root_crack: the crack and spread angles must lie in"),
])
def test_a_bad_list_of_modes_or_crack_is_refused_with_its_place_named(text, said):
    with pytest.raises(DescriptionError) as refusal:
        parse(text, "file")
    assert str(refusal.value).startswith(said), str(refusal.value)


def test_housing_modes_read_in_order_and_the_cracks_reach_every_fault():
    described = parse("sensor:\n  housing_modes:\n    - {natural_frequency: 1000.0, damping_ratio: 0.05, gain: 0.2}\n"
                      "    - {natural_frequency: 2.0e3, damping_ratio: 0.01, gain: 0.1}\n"
                      "cracks:\n  root_crack: {angle: 0.7}\n  flank_fracture: {d2: 0.0072}\n"
                      "  interior_fatigue: {h0: 0.004}\n")
    assert [m.natural_frequency for m in described.sensor.housing_modes] == [1000.0, 2000.0]
    assert parse(to_yaml(described)) == described
    fault = described.cracks.of(Fault(FaultType.FLANK_FRACTURE, 2))
    assert (fault.type, fault.stage) == (FaultType.FLANK_FRACTURE, 2)
    assert fault.root_crack.angle == 0.7 and fault.flank_fracture.d2 == 0.0072 and fault.interior_fatigue.h0 == 0.004
