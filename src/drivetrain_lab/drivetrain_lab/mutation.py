"""Mutation testing of the pure cores with mutmut, module by module within a time budget; writes docs/mutation.md.

mutmut expects a package under ``src/<package>`` and imports it by that path, while the colcon packages here
live at ``src/<package>/<package>``. Each module is therefore run in a staging folder of its own
(``out/mutation/<package>.<module>``): the package's sources under ``src/<package>``, the repository's tests,
pytest.ini and a ``setup.cfg`` that tells mutmut which one file to mutate and which fast tests cover it.
mutmut puts the mutated copy first on sys.path, so the tests import it instead of the installed package.

The numba kernels (inverter, induction motor, gear dynamics) are mutated as plain Python: mutmut rewrites every
function into a Python trampoline, which numba cannot compile, so those modules run with NUMBA_DISABLE_JIT
against tests/test_kernels.py, whose calls are small enough for plain Python. The modules that only drive the
kernels over whole runs (drivetrain, cosimulation) are not mutated: their tests simulate seconds, hours in
plain Python.

Usage: make mutation, or python -m drivetrain_lab.mutation [--budget 900] [module ...]
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]  # the repository, from the source tree
STAGING = REPO / "out" / "mutation"
REPORT = REPO / "docs" / "mutation.md"
RESULTS = REPO / "docs" / "mutation.json"


@dataclass(frozen=True)
class Target:
    package: str
    module: str  # file name in the package
    tests: tuple[str, ...]  # pytest selections (paths relative to the repository, ::names allowed)
    plain_python: bool = False  # run the numba kernels as plain Python (NUMBA_DISABLE_JIT), so mutmut can mutate them

    @property
    def key(self) -> str:
        return f"{self.package}.{self.module[:-3]}"


STIFFNESS_TESTS = ("tests/test_mesh_stiffness.py", "tests/test_closed_forms.py", "tests/test_fault_geometry.py")
SIGNAL_TESTS = ("tests/test_detector_signals.py",)
DETECTOR_UNIT_TESTS = ("tests/test_detector_units.py",
                       "tests/test_detector.py::test_a_model_fitted_on_other_features_is_refused_on_load",
                       "tests/test_detector.py::test_the_verdicts_are_the_report_message_s_constants")
# the current signature's tests on synthetic currents (the co-simulated ones take seconds a mutant)
CURRENT_TESTS = tuple(f"tests/test_current_signature.py::{name}" for name in (
    "test_the_sidebands_of_a_known_current_read_their_levels_and_the_supply_line_its_frequency",
    "test_the_supply_line_is_the_strongest_in_its_band_whatever_lies_outside_it",
    "test_a_window_without_a_supply_line_or_a_shaft_frequency_gives_no_signature",
    "test_the_report_carries_the_current_s_evidence_under_its_field_names",
    "test_a_current_window_is_given_only_where_the_stream_covers_it_without_a_gap",
    "test_the_monitor_reports_the_current_s_sidebands_over_each_window_it_judges",
    "test_the_detector_s_current_history_keeps_two_windows_and_5_s_and_names_the_current"))
TARGETS = [
    Target("drivetrain_model", "geometry.py", STIFFNESS_TESTS),
    Target("drivetrain_model", "faults.py", STIFFNESS_TESTS),
    Target("drivetrain_model", "mesh_stiffness.py", STIFFNESS_TESTS),
    Target("drivetrain_model", "parameters.py", ("tests/test_model_parameters.py",)),
    Target("drivetrain_model", "description.py", ("tests/test_description.py",)),
    Target("drivetrain_description", "files.py", (
        "tests/test_description_files.py", "tests/test_description.py",
        "tests/test_machines.py::test_the_detector_reads_a_description_based_on_another_as_the_simulator_does",
        "tests/test_machines.py::test_the_detector_reads_a_partial_description_file_with_the_paper_s_values_for_the_rest")),
    Target("drivetrain_model", "sampling.py", ("tests/test_sampling.py",)),
    Target("drivetrain_model", "exchange.py", ("tests/test_exchange.py",)),
    Target("drivetrain_model", "inverter.py", ("tests/test_kernels.py",), plain_python=True),
    Target("drivetrain_model", "induction_motor.py", ("tests/test_kernels.py", "tests/test_closed_forms.py",
                                                      "tests/test_current_signature.py::"
                                                      "test_the_phase_currents_are_the_stationary_frame_s_inverse_"
                                                      "clarke_transform", "tests/test_exchange.py::"
                                                      "test_the_motor_s_blocks_carry_its_current_probes_samples_back_"
                                                      "to_back"),
           plain_python=True),
    Target("drivetrain_model", "gear_dynamics.py", ("tests/test_kernels.py",), plain_python=True),
    Target("fault_detector_node", "spectrum.py", SIGNAL_TESTS),
    Target("fault_detector_node", "analysis.py",
           SIGNAL_TESTS + ("tests/test_detector.py::test_entry_transient_deficit_of_a_synthetic_tsa",)),
    Target("fault_detector_node", "classifier.py", DETECTOR_UNIT_TESTS),
    Target("fault_detector_node", "monitor.py",
           DETECTOR_UNIT_TESTS + CURRENT_TESTS[3:] + ("tests/test_tooth_trend.py",)),
    Target("fault_detector_node", "order_tracking.py", DETECTOR_UNIT_TESTS),
    Target("fault_detector_node", "current_signature.py", CURRENT_TESTS),
    Target("fault_detector_node", "labels.py", DETECTOR_UNIT_TESTS),
    Target("fault_detector_node", "tooth_trend.py", ("tests/test_tooth_trend.py",)),
    Target("fault_detector_node", "stream_lag.py", ("tests/test_stream_lag.py",)),
    Target("fault_detector_node", "type_vote.py", DETECTOR_UNIT_TESTS),
]
STATUSES = ("killed", "survived", "no tests", "timeout", "suspicious", "skipped", "segfault",
            "check was interrupted by user", "not checked")


def stage(target: Target) -> Path:
    folder = STAGING / target.key
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(REPO / "src" / target.package / target.package, folder / "src" / target.package,
                    ignore=shutil.ignore_patterns("__pycache__"))
    if target.plain_python:
        # mutmut leaves decorated functions alone; with the jit disabled the decorator is the identity anyway
        module = folder / "src" / target.package / target.module
        module.write_text("".join(line for line in module.read_text().splitlines(keepends=True)
                                  if line.strip() != "@kernel"))
    shutil.copytree(REPO / "tests", folder / "tests", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pytest.ini", folder / "pytest.ini")
    selection = "\n    ".join(target.tests)
    (folder / "setup.cfg").write_text(f"""[mutmut]
source_paths = src/
only_mutate = src/{target.package}/{target.module}
pytest_add_cli_args_test_selection =
    {selection}
pytest_add_cli_args = -p no:cacheprovider -x -q
""")
    return folder


def run(target: Target, budget: float) -> dict:
    folder = stage(target)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(STAGING / "numba_cache"))
    if target.plain_python:
        env["NUMBA_DISABLE_JIT"] = "1"
    started = time.monotonic()
    try:
        subprocess.run([sys.executable, "-m", "mutmut", "run", "--max-children", "2"], cwd=folder, env=env,
                       timeout=budget, capture_output=True, text=True)
        complete = True
    except subprocess.TimeoutExpired:
        complete = False
    listing = subprocess.run([sys.executable, "-m", "mutmut", "results", "--all", "true"], cwd=folder, env=env,
                             capture_output=True, text=True).stdout
    mutants: dict[str, str] = {}
    for line in listing.splitlines():
        name, _, status = line.strip().rpartition(": ")
        if name and status in STATUSES:
            mutants[name] = status
    diffs = {}
    for name, status in mutants.items():
        if status != "killed":
            shown = subprocess.run([sys.executable, "-m", "mutmut", "show", name], cwd=folder, env=env,
                                   capture_output=True, text=True).stdout
            diffs[name] = [line for line in shown.splitlines()
                           if line[:1] in "-+" and not line.startswith(("---", "+++"))]
    return {"module": target.key, "tests": list(target.tests), "seconds": round(time.monotonic() - started),
            "complete": complete, "mutants": mutants, "diffs": diffs}


def write_report(results: dict) -> None:
    lines = ["# Mutation testing", "",
             "Generated by `make mutation` (`drivetrain_lab.mutation`, mutmut "
             f"{_mutmut_version()}): each module of the pure cores mutated on its own, against the fast tests "
             "listed for it. A mutant is *killed* when a test fails on it; the score is killed / all mutants "
             "(survivors and mutants no test reaches count against it). Each survivor is listed with its change "
             "and why no test can tell it from the original.", "",
             "| module | mutants | killed | survived | no tests | other | score | tests | time |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key in [t.key for t in TARGETS if t.key in results]:
        r = results[key]
        statuses = list(r["mutants"].values())
        total = len(statuses)
        killed, survived, untested = (statuses.count(s) for s in ("killed", "survived", "no tests"))
        score = f"{killed / total:.1%}" if total else "-"
        tests = ", ".join(f"`{t.replace('tests/', '')}`" for t in r["tests"])
        other = total - killed - survived - untested
        lines.append(f"| `{key}` | {total} | {killed} | {survived} | {untested} | {other}"
                     f" | {score}{'' if r['complete'] else ' (budget reached)'} | {tests} | {r['seconds']} s |")
    lines += ["", "The numba kernels (`inverter`, `induction_motor`, `gear_dynamics`) are mutated as plain Python "
              "(NUMBA_DISABLE_JIT: mutmut's trampolines cannot be compiled) against `test_kernels.py`, whose "
              "oracles are the paper's equations written out, RK4 written out and fine sampling of the PWM legs. "
              "Not mutated: the modules that only drive the kernels over whole runs (`drivetrain`, "
              "`cosimulation`) and the numba set-up (`jit`); their tests simulate seconds, which takes hours in "
              "plain Python. They are checked by the equivalent circuit (rated speed within 0.2 %), the step-halving "
              "test, the coupled reference, the solve_ivp oracle (`bench/dynamics.py`) and the committed bags, "
              "which the physics must reproduce sample for sample. Not mutated either: the imperfections "
              "(`transmission_error`, `load_fluctuation`, `sensor` and its filter kernels `filters`), whose tests "
              "(`test_imperfections.py`) check them against independent estimates over simulated seconds, and the "
              "detector's `machine` (`test_machines.py` reads every preset with it).", ""]
    for key in [t.key for t in TARGETS if t.key in results]:
        r = results[key]
        survivors = sorted((n for n, s in r["mutants"].items() if s != "killed"), key=mutant_order)
        # mutant numbers shift when a function changes: a reason that names no survivor may have been
        # written for another mutant, and one that does may now sit on the wrong one; both want a look
        stale = sorted(set(EXPLANATIONS.get(key.rsplit(".", 1)[1], {})) - {short_name(n) for n in survivors})
        if stale:
            print(f"[mutation] {key}: explanations naming no surviving mutant: {', '.join(stale)}", flush=True)
        if not survivors:
            continue
        lines += [f"## `{key}`: {len(survivors)} not killed", ""]
        for name in survivors:
            short = short_name(name)
            reason = EXPLANATIONS.get(key.rsplit(".", 1)[1], {}).get(short)
            change = " / ".join(line.strip() for line in r["diffs"].get(name, []))
            lines.append(f"- `{short}` ({r['mutants'][name]}): `{change}` — {reason or 'not yet killed'}")
        lines.append("")
    REPORT.write_text("\n".join(lines) + "\n")


def mutant_order(mutant: str) -> tuple[str, int]:
    """(function, mutant number): the report lists a module's survivors in this order, whatever order mutmut
    listed them in."""
    function, _, number = mutant.rpartition("__mutmut_")
    return function, int(number) if number.isdigit() else -1


def short_name(mutant: str) -> str:
    """``x.Class.method#3`` for mutmut's ``package.module.xǁClassǁmethod__mutmut_3``."""
    return mutant.rsplit(".", 1)[1].replace("ǁ", ".").replace("__mutmut_", "#")


def _mutmut_version() -> str:
    from importlib.metadata import version

    return version("mutmut")


# Why a surviving mutant cannot be told from the original, per module and mutant (short names).
FLOAT_INPUT = "equivalent: the input is a float array already, and numpy makes the same array without the dtype"
BOUNDARY = ("equivalent: the two differ only where two continuous quantities are exactly equal, which no "
            "input of the model reaches")


def _same(reason: str, *names: str) -> dict[str, str]:
    return {name: reason for name in names}


EXPLANATIONS: dict[str, dict[str, str]] = {
    "geometry": {
        **_same(BOUNDARY, "x.GearPairParameters.__post_init__#12"),
        **_same(FLOAT_INPUT, "x.MeshGeometry.contact_position#9", "x.MeshGeometry.contact_position#11"),
        **_same(BOUNDARY, "x.MeshGeometry.contact_position#24"),
        "x.ToothProfile.__init__#14": "equivalent: the root circle equals the base circle only for a non-integer "
                                      "tooth count (about 41.9 at 20 deg)",
        "x.ToothProfile.__init__#27": "equivalent: the root circle equals the base circle only for a non-integer "
                                      "tooth count (about 41.9 at 20 deg)",
        **_same("equivalent: the straight segment's start point (x = 0, R_b sin alpha_2) has the half thickness the "
                "involute starts with, and interpolation holds the end value outside the table, so prepending it "
                "or not changes no section", "x.ToothProfile.__init__#43"),
    },
    "faults": {
        **_same(BOUNDARY, "x__interior_fatigue_cases#4", "x__interior_fatigue_cases#5", "x__interior_fatigue_cases#6",
                "x__interior_fatigue_cases#19", "x__interior_fatigue_cases#22", "x_flank_fracture_points#77",
                "x__solve_crossing#5", "x__solve_crossing#20"),
        **_same("equivalent: at f = 0.5 both branches give the same crack tip (y = 0, x = h0 / tan(angle)) and "
                "the falling branch's rule spans nothing", "x__root_fracture_cases#35", "x__root_fracture_cases#87"),
        "x__solve_crossing#13": "equivalent: 60 bisections of an 18 mm bracket already resolve below the float "
                                "spacing of the result",
        **_same("equivalent: a quotient has the sign of the product", "x__solve_crossing#4", "x__solve_crossing#18"),
    },
    "mesh_stiffness": {
        **_same(FLOAT_INPUT, "x.PairStiffnessModel.stiffness#4", "x.PairStiffnessModel.stiffness#6",
                "x.ToothModel.compliance#3", "x.ToothModel.compliance#5"),
        **_same(BOUNDARY, "x_body_coefficients#7", "x_body_coefficients#8", "x_body_coefficients#11",
                "x_body_coefficients#12", "x.ToothModel.compliance#26"),
        **_same("equivalent: the warning's stack level only changes which caller line it names",
                "x_body_coefficients#19", "x_body_coefficients#20"),
        "x_iso6336_single_stiffness#16": "equivalent: a relative change of 1e-9 in a sanity anchor",
        "x__cumsum0#2": "equivalent: only the value at x = 0 changes, and every contact lies far above the first "
                        "section edge",
        **_same("equivalent: the default and a falsy value give the same branch", "x_mesh_stiffness#37",
                "x_mesh_stiffness#46", "x.PairStiffnessModel.stiffness#20"),
        "x_mesh_stiffness#61": "equivalent: a pair that touches carries at least 1e8 N/m, never between 0 and 1",
        "x.PairStiffnessModel.__init__#14": "equivalent: a tooth model built for the healthy fault is the healthy "
                                            "tooth model",
        **_same("equivalent: the section edges always include 0 and the tip from the uniform grid",
                "x.ToothModel.__init__#11", "x.ToothModel.__init__#19", "x.ToothModel.__init__#20"),
        **_same("equivalent: section midpoints never fall on a rule's edge, every edge being a section edge",
                "x.ToothModel.__init__#72", "x.ToothModel.__init__#73"),
        "x.ToothModel.__init__#96": "equivalent for the rules there are: the one shear thickness (TFF 1's "
                                    "2 h_x) does not depend on x",
        **_same(FLOAT_INPUT, "x_hanging_compliances#3", "x_hanging_compliances#5"),
        **_same("equivalent: the case index is already within [0, cases - 1] (contacts lie at d >= 0 and "
                "searchsorted returns at most the number of cases)", "x.ToothModel.compliance#15",
                "x.ToothModel.compliance#16", "x.ToothModel.compliance#31"),
        **_same("equivalent: a float mask of ones and zeros selects as the boolean one does",
                "x.ToothModel.compliance#39", "x.ToothModel.compliance#41", "x.ToothModel.compliance#49"),
    },
    "description": {
        "x__value#41": "equivalent: the items of a described tuple are numbers, which take no base value",
        **_same("equivalent: unreachable, every field type of the described dataclasses is handled above",
                "x__value#70"),
        "x_parse#46": "equivalent: the only leading character to strip is the root's '.', and field names are "
                      "lower case, so stripping X's too strips nothing more",
        "x__check_cracks#3": "equivalent: the root crack's cases refuse no geometry its dataclass takes "
                             "(RootCrackGeometry checks its own ranges), so its stage 1 adds no check",
        "x_to_yaml#2": "equivalent: PyYAML takes a falsy sort_keys as False",
        "x_to_yaml#6": "equivalent: PyYAML 6's default_flow_style is False already",
    },
    "sampling": {
        "x_allowed_output_rates#11": "equivalent: for positive rates int(a / b) equals int(a // b)",
        "x.AntiAliasedSampler.__init__#67": "equivalent: the linear-phase taps are symmetric, reversed or not",
        "x.AntiAliasedSampler.__init__#9": BOUNDARY,
    },
    "exchange": {
        "x.GearExchange.on_torque#51": "equivalent: a block ahead of the expected step belongs to the followed run, "
        "so counting its copies under None or under that run counts the same block",
        **_same("equivalent: any value that is not a misfit tuple starts the count at 1, as None does",
                "x.GearExchange.__init__#7", "x.GearExchange.on_torque#65"),
        **_same(BOUNDARY, "x.GearExchange._count_copies#12"),
    },
    "order_tracking": _same("equivalent: np.interp converts the integer sample indices to floats itself",
                            "x_angle_grid#48", "x_angle_grid#50"),
    "classifier": {
        **_same("equivalent: numpy takes a falsy rowvar as False", "x_fit#27", "x_fit#71"),
        "x_fit#47": "equivalent: upper-case einsum subscripts name the same contraction",
        "x.FaultClassifier.__init__#68": "equivalent: float('INF') is infinity",
        **_same(BOUNDARY, "x.FaultClassifier.classify#8", "x.FaultClassifier.classify#74",
                "x.FaultClassifier.classify#123"),
        "x.FaultClassifier.classify#28": "equivalent: 1 - distance / (2 threshold) never exceeds 1",
        "x.FaultClassifier.classify#83": "equivalent: the slice keeps the first two of at most two types with "
                                         "posterior in the tests; three types are named only when all three are "
                                         "close, which the summary does not print beyond two",
        "x.FaultClassifier.classify#127": "equivalent: the summary names two stages; three are listed only for "
                                          "a type with three stages close together, which no fitted model here has",
    },
    "monitor": {
        **_same("equivalent: float('NAN') is NaN", "x.WindowMonitor._analyse#46", "x.WindowMonitor._analyse#210",
                "x_current_fields#6", "x_current_fields#15"),
        **_same(BOUNDARY, "x_view_fields#12"),
        "x_view_fields#30": "not killed: taking every other point differs only for windows under 2 x PHASE_POINTS "
        "= 4000 samples (the node's windows are 0.2-10 s at 20 kHz, 4000 and more), where the view would carry "
        "half the points",
        **_same(BOUNDARY, "x.StreamHistory.add#18", "x.SpeedHistory.shaft_frequency#27",
                "x.WindowMonitor._analyse#62", "x.WindowMonitor._analyse#178", "x.WindowMonitor._analyse#179",
                "x.StreamHistory.window#33", "x.StreamHistory.window#37"),
        **_same("equivalent: skipping the blocks outside [t0, t1) only saves time; a block it keeps contributes "
                "no sample outside the window, and one starting at t1 or ending at t0 none at all; for a gap-free "
                "stream the first block _around gives covers t0, so stopping at a block outside stops nowhere",
                "x.SpeedHistory.shaft_frequency#7", "x.SpeedHistory.shaft_frequency#8",
                "x.SpeedHistory.shaft_frequency#10", "x.SpeedHistory.shaft_frequency#12",
                "x.SpeedHistory.shaft_frequency#13"),
        **_same("equivalent: more blocks around the window (from the first, or one more either side) only cost "
                "time: every caller keeps the samples inside the window", "x.StreamHistory._around#1",
                "x.StreamHistory._around#14", "x.StreamHistory._around#15", "x.StreamHistory._around#26",
                "x.StreamHistory.window#6", "x.StreamHistory.window#8", "x.StreamHistory.window#10",
                "x.StreamHistory.window#11", "x.StreamHistory.window#15"),
        "x.StreamHistory.samples#36": "equivalent: searchsorted's default side is 'left'",
        "x_current_history#8": "not killed: 2 / window is 2 window for the 1 s window the test takes",
        **_same("not killed: one rate throughout in every test stream (a block of another rate restarts the "
                "history's coverage in practice, since its span does not join)", "x.StreamHistory.window#16",
                "x.StreamHistory.window#20", "x.StreamHistory.window#23"),
        **_same("not killed: no test fills a history's 30 s or 12000 blocks", "x.StreamHistory.__init__#1",
                "x.StreamHistory.__init__#2"),
        "x.WindowMonitor.add#29": "equivalent: a monitor without a rate takes the block's rate on the next line",
        "x.WindowMonitor.add#40": "equivalent: the branch is reached only when the index differs from the "
        "expected one, so the difference is never 0",
        "x.WindowMonitor._analyse#258": "equivalent: once the learning list is full the baseline is set, which "
        "ends the learning; with baseline_windows 0 the one extra window kept is never used",
        **_same("equivalent: the start index is set from the first block whenever the buffer is empty",
                "x.WindowMonitor._reset#3", "x.WindowMonitor._reset#4"),
    },
    "current_signature": {
        **_same(FLOAT_INPUT, "x_current_signature#3", "x_current_signature#5"),
        **_same(BOUNDARY, "x_current_signature#22", "x_current_signature#24", "x_current_signature#60",
                "x_current_signature#71", "x_current_signature#74"),
        **_same("equivalent: a window of two or three samples is refused a few lines on as holding under four "
                "supply periods", "x_current_signature#11", "x_current_signature#12"),
        "x_current_signature#9": "not killed: no test has a shaft under 1 Hz, whose sidebands would fall inside "
        "the supply line's lobe",
        **_same("equivalent within what the lobe's centroid resolves: other bins carry the other lines, 1e-5 of "
                "the supply line's power and less, and any power of the symmetric lobe centres it on the line "
                "(f_1 moves by under 0.001 Hz)", "x_current_signature#34",
                "x_current_signature#36", "x_current_signature#43", "x_current_signature#46",
                "x_current_signature#48", "x_current_signature#49"),
        "x_current_signature#70": "equivalent for 1 s windows, whose 1 Hz resolution makes 5 bins 5 Hz either "
        "way; not killed: no test takes another window length",
        **_same("equivalent: the sidebands read lie under 400 Hz, far below the 10 kHz Nyquist frequency of the "
                "20 kHz probes (and a third of it)", "x_current_signature#75", "x_current_signature#76"),
    },
    "analysis": {
        "x_time_domain_features#40": "equivalent: scipy's kurtosis of a constant signal is NaN already (and it "
        "does not warn), which the guard gives too",
        "x_time_domain_features#44": "equivalent: scipy takes a falsy fisher as False (the Pearson kurtosis)",
        **_same(BOUNDARY, "x_local_floor#20", "x_analyse_window#138", "x_analyse_window#169",
                "x_analyse_window#99", "x_analyse_window#255", "x_analyse_window#265", "x_local_floor#5",
                "x_speed_fit#104", "x_speed_fit#98"),
        "x_speed_fit#34": "equivalent: 1e-300 is below every amplitude's float spacing",
        **_same("equivalent: float('NAN') is NaN", "x_local_floor#29", "x_analyse_window#198",
                "x_time_domain_features#15", "x_analyse_window#260"),
        "x_analyse_window#123": "equivalent: order 0 compares the mesh line with itself, always above the floor",
        "x_analyse_window#263": "equivalent: the orders run over both signs, so f_m - k f_r and f_m + k f_r are the "
        "same set of lines",
        **_same(FLOAT_INPUT, "x_analyse_window#3", "x_analyse_window#5"),
        "x_speed_fit#21": "equivalent: for positive numbers int(a / b) equals a // b",
        **_same("equivalent: a window analyse_window takes has room for at least one harmonic with its "
                "sidebands below Nyquist (it refuses 'sample rate too low' otherwise), and every comb member, "
                "halfway ones included, lies at least 0.5 f_m from 0 and 7 f_r below the top bin, so neither a "
                "floor of one harmonic nor a top one bin lower changes a member", "x_speed_fit#24", "x_speed_fit#29"),
        **_same("equivalent at 1 Hz resolution, the resolution of every 1 s window: dividing or multiplying by "
                "the bin width is the same there", "x_speed_fit#53"),
        **_same("equivalent within what the offset resolves: a coarser search step (1.25 bin at the highest harmonic, "
                "or a quarter bin at the second or the last but one) still lands on the plateau, whose middle moves "
                "by less than 1e-4", "x_speed_fit#54", "x_speed_fit#57", "x_speed_fit#58"),
        **_same("equivalent: the candidate grid is symmetric about f_r, so mirrored it holds the same candidates, "
                "and 1 / (1 + x) differs from 1 - x by x^2 < 1e-3 of a 3 % span, below one step",
                "x_speed_fit#60", "x_speed_fit#61"),
        **_same("equivalent: whether the last candidate, at +3 %, is in the grid changes nothing the plateau "
                "search can see", "x_speed_fit#70", "x_speed_fit#71", "x_speed_fit#72"),
        "x_tsa_signals#16": "equivalent: m - s and m + s over s = -1, 1 are the same two sidebands",
        **_same("equivalent: minlength only pads the count with zeros, which are unoccupied cells",
                "x_phase_area#42", "x_phase_area#46", "x_phase_area#47"),
        "x_entry_transient_deficit#36": "equivalent: the search takes the earliest sample over the threshold, and "
                                        "one more sample after the peak comes last",
        "x_entry_transient_deficit#43": BOUNDARY,
        "x_estimate_shaft_frequency#77": "equivalent: a mesh harmonic's bin is far above bin 3",
        "x__remove_orders#7": "equivalent: the removed orders lie below half the TSA length by construction",
        "x_integrate#5": "equivalent: the mean sits in bin 0, which the highpass removes anyway",
        "x_estimate_shaft_frequency#5": "not killed, equivalent above 5.04 kHz: the search's top is min(40 Hz, "
        "Nyquist / 3 z), and Nyquist / 3 z is below 40 Hz only under 2 x 3 x 21 x 40 Hz; there, taking the "
        "last bin but one as Nyquist drops the one candidate whose third mesh harmonic lies in the top bin, which "
        "changes the estimate only when that harmonic is the strongest and another line lies 4 bins below it",
        "x_estimate_shaft_frequency#22": "not killed: a coarse grid of 1/4 instead of 1/3 bin at the third "
        "harmonic moves the refined estimate by less than 1e-6 (relative) in 49 of 300 random three-harmonic "
        "signals at 20 kHz, where the refined harmonic's nearest bin flips, and neither grid is the closer to the "
        "true frequency; a test could only pin the grid's rounding, not an accuracy",
    },
    "inverter": {
        "x.SupplyProfile.parse#6": "equivalent: an item with two colons is refused either way, the part on the other "
                                   "side of the colon being no number",
        **_same(BOUNDARY, "x__fraction_positive#2", "x__fraction_positive#4", "x__fraction_positive#18",
                "x__leg_high_time#2"),
        **_same("equivalent: the values are floats already", "x_inverter_array#2", "x_inverter_array#4"),
        "x_inverter_array#7": "equivalent: the PWM flag is read as > 0.5 and is 0 or 1",
        **_same("equivalent to rounding: for rotations up to _SERIES_LIMIT the series' last factor moves the "
                "cosine by under half an ulp, so the mutants change no bit", "x__rotation#42", "x__rotation#45",
                "x__rotation#48"),
    },
    "induction_motor": {
        "x_steady_state_slip#58": "equivalent: brentq's default xtol (2e-12) already places a slip of about "
                                  "0.014 within 1e-10 of itself, far below what any use of it resolves",
        **_same(BOUNDARY, "x.StallWatch.update#4"),
        **_same("equivalent: the values are floats already (the pole-pair count becomes 2.0 either way)",
                "x_motor_array#2", "x_motor_array#4"),
        **_same("equivalent: the first measured block sets the filtered load before it is read",
                "x.MotorModel.__post_init__#26"),
        "x.MotorModel.__post_init__#16": "equivalent: set_supply_frequency, called next, sets it to None again",
        "x.MotorModel.advance#30": "equivalent: n dt / 50 ms stays below 1 for blocks up to the 50 ms the motor "
                                   "node allows",
    },
    "gear_dynamics": {
        **_same("equivalent: the values are floats already", "x_gear_parameter_array#3", "x_gear_parameter_array#5"),
        **_same("equivalent: the stiffness and error lookups are periodic, so any whole turns taken off the angles "
                "give the same derivatives (a multiple of 2 pi in any case: 2 pi times a floor); the step's own "
                "turns only keep the lookups on their fast path", "x__whole_turns#3", "x__whole_turns#4",
                "x__whole_turns#5", "x__whole_turns#8", "x__whole_turns#9", "x__whole_turns#10",
                "x__whole_turns#11", "x_drivetrain_block#168", "x_drivetrain_block#169"),
        **_same("equivalent: the kernel uses the first two auxiliary outputs and the first four stages only",
                "x_drivetrain_block#4", "x_drivetrain_block#9"),
        **_same("equivalent: stage 0 again at a later step evaluates the derivative the step before ended with, at "
                "the same state and inputs (only slower)", "x_drivetrain_block#60", "x_drivetrain_block#63"),
        **_same("equivalent: stage 0 weighs k4, which is all zeros before the first step", "x_drivetrain_block#73",
                "x_drivetrain_block#75"),
        **_same("equivalent: at the setpoint the min (or max) leaves the load where it is", "x_drivetrain_block#109",
                "x_drivetrain_block#121"),
        **_same("equivalent: index 0 taken through the remainder stays 0", "x_table_position#14",
                "x_table_position#15"),
    },
    "spectrum": {
        **_same(FLOAT_INPUT, "x_amplitude_spectrum#5", "x_amplitude_spectrum#7"),
        "x.AmplitudeSpectrum.peak_frequency#12": "equivalent: bin 0 holds the removed mean, about zero, so "
                                                 "leaving it out of a search at the lowest bins finds the same "
                                                 "maximum",
        "x.AmplitudeSpectrum.lines#18": "equivalent: numpy takes any negative size in reshape as the one to infer",
        "x.AmplitudeSpectrum.lines#28": "equivalent: the offsets are symmetric about 0, so subtracting them "
                                        "gives the same bins",
    },
    "tooth_trend": {
        **_same("equivalent: the signatures are 384 points, zero-padded to 576 (even), the default length of "
                "the inverse real FFT of their 289 bins", "x_similarities#9", "x_similarities#12"),
        **_same("equivalent: numpy's FFTs, median and max take the last axis unless told, and every caller passes "
                "2-D rows, whose axis 1 is the last", "x_correlation_spectra#7", "x_correlation_spectra#9",
                "x_correlation_spectra#11", "x_similarities#13", "x_similarities#19", "x_similarities#21",
                "x_departures_of#10", "x_departures_of#11", "x_departures_of#15", "x_weighted#7", "x_weighted#12",
                "x_healthy_spread#15", "x_healthy_spread#16", "x_band_weights#17", "x_band_weights#18",
                "x_learn_tooth_baseline#214", "x_learn_tooth_baseline#215", "x_learn_tooth_baseline#232",
                "x_gaussian_departure#27", "x_gaussian_departure#28"),
        **_same("equivalent: numpy takes any negative size in reshape as the one to infer", "x_span_energies#12",
                "x_wheel_sums#12", "x_pinion_turns#60"),
        "x_order_weights#15": "equivalent: a constant factor on the weights cancels in their rms normalisation",
        "x_gaussian_departure#5": "equivalent: a constant factor on the draws' power leaves their departures, "
                                  "ratios of energies, as they are",
        "x_gaussian_departure#6": "equivalent: the conjugate spectrum turns each draw back in time, which gives "
                                  "the same span energies in the reverse order and so the same departure",
        "x_learn_tooth_baseline#138": "equivalent: a column per order instead of per reading; only the readings' "
                                     "columns are filled and read",
        **_same("not told apart by a test: without `out`, numpy leaves the quotient uninitialised where the "
                "spread is 0, which the median floor leaves only on a machine silent at more than half of the "
                "orders, as no recording with noise is; numpy's new array held zeros there in every run of the "
                "silent machine's test", "x_order_weights#9", "x_order_weights#13"),
        **_same("equivalent: the declared shaft frequencies are floats, and the speeds take part only in float "
                "arithmetic", "x_learn_tooth_baseline#17", "x_learn_tooth_baseline#19"),
        "x_learn_tooth_baseline#29": "equivalent: a declared window was judged, so its shaft made at least "
                                     "MIN_REVOLUTIONS turns in it: no declared speed is 0",
        **_same(BOUNDARY, "x_learn_tooth_baseline#32", "x.ToothTrend.add#16"),
        "x_aligned#50": "equivalent: at the correlation's largest value the curvature is negative unless the "
                        "correlation is flat there, as only a silent or constant average makes it, which no "
                        "rotation changes",
        "x_speed_weights#24": "equivalent: the determinant is either rounding (every window at one distance) or, "
                              "for declared speeds spread over SPEED_SPAN, orders of magnitude over either bound",
        "x_speed_weights#25": "equivalent: the determinant is either rounding (every window at one distance) or, "
                              "for declared speeds spread over SPEED_SPAN, orders of magnitude over either bound",
        "x.ToothTrend.__init__#33": "equivalent in what it returns: the last horizon's speeds are the same with the "
                                    "longer history (the bound keeps the memory of a long run)",
        "x.ToothTrend.add#41": "equivalent: where every window is at the speed, the shape is the mean of the same "
                               "windows either way",
        "x.ToothSignatures.match#16": "equivalent: every type with a voter starts at the same value, so adding one "
                                      "to each leaves the largest tally where it is",
    },
    "stream_lag": {
        "x_learn_lag#11": "not told apart by a test: reading 50 of more than 30 declared windows instead of 30 "
                          "changes the cost, and the lag only by the spread of the windows' shares; the tests' "
                          "machines give the same lag from any of their windows",
        "x_learn_lag#24": "a timeout: a grid of half a million lags, stopped by the run's time limit",
        **_same(BOUNDARY, "x_learn_lag#46"),
        **_same("equivalent: at the largest share the curvature is never positive (neither neighbour is larger), "
                "and zero only where three neighbouring shares are equal, which no window of a turning shaft "
                "gives", "x_learn_lag#67", "x_learn_lag#68"),
    },
}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("modules", nargs="*", help="keys such as fault_detector_node.spectrum (default: all)")
    parser.add_argument("--budget", type=float, default=900.0, help="seconds per module at most")
    parser.add_argument("--report-only", action="store_true", help="write docs/mutation.md from docs/mutation.json")
    args = parser.parse_args(argv)
    results = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    for target in [t for t in TARGETS if not args.modules or t.key in args.modules] if not args.report_only else []:
        result = run(target, args.budget)
        results[target.key] = result
        counts = {s: list(result["mutants"].values()).count(s) for s in ("killed", "survived")}
        print(f"[mutation] {target.key}: {len(result['mutants'])} mutants, {counts} in {result['seconds']} s"
              f"{'' if result['complete'] else ' (budget reached)'}", flush=True)
        RESULTS.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")
    write_report(results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
