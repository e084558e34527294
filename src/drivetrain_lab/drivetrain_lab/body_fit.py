"""The gear-body term refitted on the project's finite elements: writes drivetrain_model/body_fit.py and
docs/body_compliance.{md,json}.

Usage: make body-fit, or python -m drivetrain_lab.body_fit [--out docs] [--workers 2] [--refit]

Eq. (7) (Sainsot et al. 2004) gives the deflection the gear body adds to a tooth as
cos^2(alpha) / E [L* (u_f/s_f)^2 + M* (u_f/s_f) + P* (1 + Q* tan^2 alpha)], each coefficient a six-term polynomial
in h_f = r_f / r_int and theta_f. This script keeps the formula and refits its 24 coefficients on what the FEM
tooth on its ring (drivetrain_model.tooth_fem, bore fixed) adds to the PEM's own cantilever, for a family of
gears: 7 tooth numbers x 5 rim ratios, 12 contacts each from the start of the active profile against a rack to
the tip. Compliance per unit width times E is scale-free in 2D, so one module serves every size. The
drivetrains' own gears (the presets' pinions and gears) are not in the family; the report checks the PEM on
them against the FEM. About 4 minutes on 2 cores.
"""
from __future__ import annotations

import argparse
import json
import math
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from drivetrain_model.description import load as load_description
from drivetrain_model.faults import Fault
from drivetrain_model.geometry import GearParameters, Material, ToothProfile
from drivetrain_model.mesh_stiffness import (SAINSOT_BODY_COEFFICIENTS, BodyTable, ToothModel, body_compliance,
                                             body_ratio)
from drivetrain_model.tooth_fem import FemSettings, ToothFEM

FAMILY_TEETH = (15, 18, 24, 32, 45, 65, 90)
FAMILY_RIM_RATIOS = (1.5, 2.2, 3.3, 5.0, 7.5)  # h_f = r_f / r_int
FAMILY_MODULE = 8e-3  # [m] any module: the fit is scale-free
CONTACTS = 12
HELD_OUT_PRESETS = ("paper", "small_50hz")
MODULE_PATH = Path("src") / "drivetrain_model" / "drivetrain_model" / "body_fit.py"  # from the project root


def contact_angles(gear: GearParameters, count: int = CONTACTS) -> np.ndarray:
    """Load angles alpha_1 of ``count`` contacts evenly along the roll length, from where a standard rack's
    addendum line starts the active profile (or 15 % of the way up, for a gear the rack would undercut) to the
    tip."""
    rb, a = gear.base_radius, gear.pressure_angle
    tip_roll = math.sqrt(gear.tip_radius ** 2 - rb ** 2)
    start = max(gear.pitch_radius * math.sin(a) - gear.addendum_coefficient * gear.module / math.sin(a),
                0.15 * tip_roll)
    roll = start + (np.arange(count) + 0.5) / count * (tip_roll - start)
    return roll / rb - gear.base_half_angle


def family_gear(teeth: int, rim_ratio: float) -> GearParameters:
    root = GearParameters(teeth=teeth, module=FAMILY_MODULE, bore_radius=1e-3).root_radius
    return GearParameters(teeth=teeth, module=FAMILY_MODULE, bore_radius=root / rim_ratio)


def fem_body(teeth: int, material: Material = Material()) -> list[dict]:
    """FEM body compliances [m per N/m] of one tooth number at every rim ratio of the family."""
    tooth = family_gear(teeth, FAMILY_RIM_RATIOS[0])  # the tooth alone does not depend on the rim
    alpha = contact_angles(tooth)
    clamped = ToothFEM(tooth, material, Fault(), FemSettings(support="root")).solve(alpha)[1]
    rows = []
    for rim_ratio in FAMILY_RIM_RATIOS:
        bore = ToothFEM(family_gear(teeth, rim_ratio), material, Fault(), FemSettings()).solve(alpha)[1]
        rows.append({"teeth": teeth, "rim_ratio": rim_ratio, "alpha": alpha.tolist(), "bore": bore.tolist(),
                     "clamped": clamped.tolist()})
    return rows


# What the body term is fitted to: the FEM tooth on its ring less the PEM's own cantilever (used), or less the
# FEM tooth clamped on its root chord (reported beside it; see the report's "Which body").
DEFINITIONS = ("beam", "clamped")


def pem_cantilever(gear: GearParameters, alpha: np.ndarray, material: Material) -> np.ndarray:
    """The PEM's bending + shear + axial compliance [m per N/m] of the healthy tooth (no body, no Hertz)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the body coefficients are not used here
        c = ToothModel(gear, material.youngs_modulus, material.shear_modulus).compliance(alpha)
    return c.bending + c.shear + c.axial


def _design(rows: list[dict], material: Material, definition: str):
    """(h_f, theta_f, u_f/s_f, alpha_1, the FEM's body compliance) over every contact of ``rows``."""
    columns = []
    for row in rows:
        gear = family_gear(row["teeth"], row["rim_ratio"])
        profile = ToothProfile(gear)
        alpha = np.asarray(row["alpha"])
        rest = (pem_cantilever(gear, alpha, material) if definition == "beam" else np.asarray(row["clamped"]))
        columns.append(np.vstack([np.full(alpha.shape, row["rim_ratio"]), np.full(alpha.shape, profile.alpha3),
                                  body_ratio(profile, alpha), alpha, np.asarray(row["bore"]) - rest]))
    return np.hstack(columns)


def _relative_error(table: BodyTable, design: np.ndarray, material: Material) -> np.ndarray:
    hf, theta, ratio, alpha, fem = design
    return body_compliance(table.at(hf, theta), ratio, alpha, material.youngs_modulus) / fem - 1.0


def fit(design: np.ndarray, material: Material) -> BodyTable:
    """The 24 coefficients by least squares on the relative error, started from Sainsot's."""
    names = "LMPQ"

    def table_of(x):
        return BodyTable({n: tuple(float(v) for v in x[6 * i:6 * i + 6]) for i, n in enumerate(names)},
                         hf_range=(min(FAMILY_RIM_RATIOS), max(FAMILY_RIM_RATIOS)),
                         theta_range=(float(design[1].min()), float(design[1].max())))

    start = np.concatenate([SAINSOT_BODY_COEFFICIENTS.coefficients[n] for n in names])
    solution = least_squares(lambda x: _relative_error(table_of(x), design, material), start, x_scale="jac")
    return table_of(solution.x)


def held_out(tables: dict[str, BodyTable]) -> list[dict]:
    """The presets' gears: PEM (cantilever + body, each table) against the FEM on its ring, per contact."""
    out = []
    for preset in HELD_OUT_PRESETS:
        pair = load_description(preset).drivetrain.pair
        for name, gear in (("pinion", pair.pinion), ("gear", pair.gear)):
            alpha = contact_angles(gear)
            fem = ToothFEM(gear, pair.material, Fault(), FemSettings()).solve(alpha)[1]
            row = {"preset": preset, "gear": name, "teeth": gear.teeth,
                   "rim_ratio": gear.root_radius / gear.bore_radius,
                   "theta_f": ToothProfile(gear).alpha3, "alpha": alpha.tolist()}
            for label, body in tables.items():
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    pem = ToothModel(gear, pair.material.youngs_modulus, pair.material.shear_modulus,
                                     body=body).compliance(alpha).total
                row[label] = (100.0 * (fem / pem - 1.0)).tolist()  # stiffness difference PEM vs FEM [%]
            out.append(row)
    return out


def module_text(table: BodyTable) -> str:
    lines = ['"""The gear-body coefficients of eq. (7) refitted on the project\'s FEM: generated by',
             "``python -m drivetrain_lab.body_fit`` (make body-fit); do not edit. The fit, its family of gears and",
             'its errors: docs/body_compliance.md."""', "",
             f"# fitted on {len(FAMILY_TEETH)} tooth numbers x {len(FAMILY_RIM_RATIOS)} rim ratios x {CONTACTS} "
             "contacts each",
             "# X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F, as Sainsot et al.'s Table 1",
             "COEFFICIENTS = {"]
    for name, values in table.coefficients.items():
        numbers = [repr(float(v)) for v in values]
        lines += [f'    "{name}": ({", ".join(numbers[:3])},', f'          {", ".join(numbers[3:])}),']
    lines += ["}", f"HF_RANGE = {tuple(float(v) for v in table.hf_range)!r}",
              f"THETA_F_RANGE = {tuple(float(v) for v in table.theta_range)!r}  # [rad]", ""]
    return "\n".join(lines)


def markdown(data: dict) -> str:
    used, other = (data["definitions"][d] for d in DEFINITIONS)
    md = ["# The gear-body term refitted on finite elements", "",
          (f"Generated by `make body-fit` (`drivetrain_lab.body_fit`) in {data['seconds']:.0f} s"
           + (" (`--refit`: the fit on the family's FEM results of an earlier full run, which takes about 3 min)"
              if data.get("refit") else "")
           + "; the coefficients it fits are `drivetrain_model/body_fit.py`, which `mesh_stiffness` uses for "
             "every gear."), "",
          "## Why", "",
          "Eq. (7) of the paper takes the body's share of a tooth's deflection from Sainsot et al. (2004): "
          "cos^2(alpha) / E [L* (u_f/s_f)^2 + M* (u_f/s_f) + P* (1 + Q* tan^2 alpha)], each coefficient a "
          "polynomial in h_f = r_f / r_int and theta_f, fitted by Sainsot et al. on their own body model. Against "
          "this project's FEM (`docs/stiffness_fem.md`: the paper's tooth outline, straight segment below the base "
          "circle, sharp root corner, plane stress) it is off by the amounts in the tables below, most on thin "
          "rims and toward the tip; on the paper's pinion it made the healthy tooth up to 10 % softer than the "
          "FEM at the tip, the largest share of the healthy offset. The formula stays; its 24 coefficients are "
          "refitted here on the FEM.", "",
          "## The fit", "",
          f"- The family: {', '.join(str(z) for z in FAMILY_TEETH)} teeth (theta_f "
          f"{data['theta_range'][0]:.4f}-{data['theta_range'][1]:.4f} rad) x h_f = "
          f"{', '.join(str(h) for h in FAMILY_RIM_RATIOS)}; 20 deg, addendum 1 m, dedendum 1.25 m, steel "
          "(E = 206 GPa, nu = 0.3: the fit is for nu = 0.3, as Sainsot's), module 8 mm (the compliance per unit "
          "width times E does not depend on size).",
          f"- {CONTACTS} contacts per gear from the start of the active profile against a standard rack (15 % of "
          "the roll length up for a gear the rack would undercut) to the tip; the load along the line of action; "
          "the FEM compliance measured as in the stiffness report (the plane-section motion of the section "
          "through the contact; 0.2 mm elements).",
          "- Least squares on the relative error of the body compliance, started from Sainsot's coefficients "
          "(scipy `least_squares`). Outside the family's h_f and theta_f the model warns.", "",
          "## Which body", "",
          "The body term is what the gear body adds to the PEM's cantilever, so it is fitted to the FEM tooth on "
          "its ring (bore fixed) less the PEM's own bending + shear + axial compliance ('beam', used). The other "
          "reading, the FEM tooth on its ring less the FEM tooth clamped on its root chord ('clamped'), is the "
          "body as the FEM alone would define it, but the clamp it subtracts is not the beam's: it holds every "
          "point of the root chord, so the short, deep tooth (its load 5-18 mm above a 14 mm root) comes out "
          "8-10 % stiffer than a beam with the same root, and the 'clamped' body added to the PEM's beam counts "
          "that freedom twice (the tables below: the PEM with it stays 2-7 % soft toward the tip). The "
          "'beam' body therefore also carries the beam model's error on teeth of these proportions; teeth of "
          "another rack (pressure angle, addendum) are outside what it was fitted on.",
          f"- 'beam' (used): largest relative error {100 * used['fit_max']:.1f} %, rms {100 * used['fit_rms']:.1f} "
          f"%; Sainsot's on the same points: largest {100 * used['sainsot_max']:.1f} %, rms "
          f"{100 * used['sainsot_rms']:.1f} %.",
          f"- 'clamped': largest {100 * other['fit_max']:.1f} %, rms {100 * other['fit_rms']:.1f} %; Sainsot's "
          f"largest {100 * other['sainsot_max']:.1f} %, rms {100 * other['sainsot_rms']:.1f} %.", "",
          "Body compliance, relative error at the family's contacts (min..max over the tooth, %):", "",
          "| teeth | h_f | theta_f [rad] | Sainsot, 'beam' | fit, 'beam' | Sainsot, 'clamped' | fit, 'clamped' |",
          "|---|---|---|---|---|---|---|"]

    def span(values):
        v = 100 * np.asarray(values)
        return f"{v.min():+.1f}..{v.max():+.1f}"

    for row in data["family"]:
        md.append(f"| {row['teeth']} | {row['rim_ratio']} | {row['theta_f']:.4f} | "
                  + " | ".join(span(row[f"{kind}_error_{d}"]) for d in DEFINITIONS for kind in ("sainsot", "fit"))
                  + " |")
    md += ["", "Coefficients used ('beam'; Sainsot's Table 1 form, X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + "
           "D/theta_f + E h_f + F):", "", "| | A | B | C | D | E | F |", "|---|---|---|---|---|---|---|"]
    for name, values in data["coefficients"].items():
        md.append(f"| {name}* | " + " | ".join(f"{v:.5g}" for v in values) + " |")
    md += ["", "## The drivetrains' own gears, not in the family", "",
           "Whole tooth (bending + shear + axial + body, no Hertz), PEM stiffness against the FEM on its ring, "
           f"(PEM - FEM) / FEM in % at the {CONTACTS} contacts (root to tip), with each body:", "",
           "| preset | gear | teeth | h_f | body | difference, root to tip | max abs |",
           "|---|---|---|---|---|---|---|"]
    for row in data["held_out"]:
        for label in ("sainsot",) + DEFINITIONS:
            values = np.asarray(row[label])
            md.append(f"| {row['preset']} | {row['gear']} | {row['teeth']} | {row['rim_ratio']:.2f} | {label} | "
                      + " ".join(f"{v:+.1f}" for v in values) + f" | {np.abs(values).max():.1f} % |")
    md.append("")
    return "\n".join(md)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--refit", action="store_true",
                        help="fit again on the FEM results in --out/body_compliance.json, without the family's FEM")
    args = parser.parse_args()
    start = time.perf_counter()
    material = Material()
    if args.refit:
        rows = json.loads((args.out / "body_compliance.json").read_text())["family"]
    else:
        rows = []
        with ProcessPoolExecutor(args.workers) as pool:
            for teeth, result in zip(FAMILY_TEETH, pool.map(fem_body, FAMILY_TEETH)):
                rows += result
                print(f"{teeth} teeth: FEM done at {time.perf_counter() - start:.0f} s", flush=True)
    data = {"definitions": {}, "refit": args.refit}
    tables = {"sainsot": SAINSOT_BODY_COEFFICIENTS}
    for definition in DEFINITIONS:
        design = _design(rows, material, definition)
        table = fit(design, material)
        tables[definition] = table
        sainsot_error = _relative_error(SAINSOT_BODY_COEFFICIENTS, design, material)
        fit_error = _relative_error(table, design, material)
        data["definitions"][definition] = {
            "coefficients": {n: list(v) for n, v in table.coefficients.items()},
            "fit_max": float(np.abs(fit_error).max()), "fit_rms": float(np.sqrt(np.mean(fit_error ** 2))),
            "sainsot_max": float(np.abs(sainsot_error).max()),
            "sainsot_rms": float(np.sqrt(np.mean(sainsot_error ** 2)))}
        for i, row in enumerate(rows):
            part = slice(i * CONTACTS, (i + 1) * CONTACTS)
            row["theta_f"] = float(design[1, part][0])
            row[f"sainsot_error_{definition}"] = sainsot_error[part].tolist()
            row[f"fit_error_{definition}"] = fit_error[part].tolist()
    used = tables[DEFINITIONS[0]]
    data.update({"coefficients": {n: list(v) for n, v in used.coefficients.items()}, "hf_range": list(used.hf_range),
                 "theta_range": list(used.theta_range), "family": rows})
    data["held_out"] = held_out(tables)
    data["seconds"] = time.perf_counter() - start
    MODULE_PATH.write_text(module_text(used))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "body_compliance.json").write_text(json.dumps(data, indent=1) + "\n")
    (args.out / "body_compliance.md").write_text(markdown(data))
    fits = ", ".join(f"{d}: max {100 * v['fit_max']:.1f} %" for d, v in data["definitions"].items())
    print(f"wrote {MODULE_PATH} and {args.out / 'body_compliance.md'} in {data['seconds']:.0f} s ({fits})")


if __name__ == "__main__":
    main()
