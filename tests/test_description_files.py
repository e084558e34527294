"""The description's file format both readers share (drivetrain_description.files): where a description is found
and how deep a chain of bases may go."""
import pytest

from drivetrain_description.files import MAX_BASES, base_of, description_file
from drivetrain_model.description import DescriptionError, load


def test_a_chain_of_max_bases_machines_is_read_and_one_more_is_refused(tmp_path):
    files = [tmp_path / f"m{i}.yaml" for i in range(MAX_BASES + 2)]
    files[0].write_text("drivetrain:\n  motor:\n    pole_pairs: 3\n")
    for i in range(1, len(files)):
        files[i].write_text(f"based_on: m{i - 1}.yaml\n")
    assert load(str(files[MAX_BASES])).drivetrain.motor.pole_pairs == 3  # stands on MAX_BASES machines
    with pytest.raises(DescriptionError, match="does not end in a machine described without a base$"):
        load(str(files[MAX_BASES + 1]))
    chain = tuple(f"m{i}" for i in range(MAX_BASES + 1))
    assert base_of({"based_on": "paper"}, "x", chain[:MAX_BASES], None) == "paper"
    with pytest.raises(ValueError, match=f"^x: based_on: {' -> '.join(chain)} -> paper does not end"):
        base_of({"based_on": "paper"}, "x", chain, None)


def test_without_installed_presets_only_a_file_is_found_and_the_refusal_says_none_are_installed(tmp_path):
    machine = tmp_path / "machine.yaml"
    machine.write_text("{}\n")
    assert description_file(str(machine), None) == machine
    with pytest.raises(ValueError, match=r"^paper: neither a preset \(none installed\) nor a file$"):
        description_file("paper", None)
    (tmp_path / "paper.yaml").write_text("{}\n")
    assert description_file("paper", tmp_path) == tmp_path / "paper.yaml"
    with pytest.raises(ValueError, match=r"^small: neither a preset \(machine, paper\) nor a file$"):
        description_file("small", tmp_path)
