"""Draw the mesh stiffness figures: the equivalents of the paper's Figs. 7a, 8, 12a and 13, plus TRF.

Usage: make figures, or python -m drivetrain_lab.figures --out out/figures
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drivetrain_model.faults import STAGES, Fault, FaultType  # noqa: E402
from drivetrain_model.geometry import GearPairParameters, MeshGeometry  # noqa: E402
from drivetrain_model.mesh_stiffness import PairStiffnessModel, mesh_stiffness  # noqa: E402



def single_tooth_figure(pair, fault_type, path):
    mesh = MeshGeometry(pair)
    s = np.linspace(mesh.s_start, mesh.s_end, 3000)
    angle = np.degrees((s - mesh.s_start) / pair.pinion.base_radius)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(angle, PairStiffnessModel(pair).stiffness(s) / 1e8, "k-", lw=2, label="healthy")
    for stage in STAGES[fault_type]:
        k = PairStiffnessModel(pair, Fault(fault_type, stage)).stiffness(s)
        ax.plot(angle, k / 1e8, label=f"{fault_type.abbreviation} stage {stage}")
    ax.set(xlabel="pinion rotation since the tooth entered mesh [deg]", ylabel="single-pair stiffness [1e8 N/m]",
           title=f"{fault_type.abbreviation}: stiffness of the faulty tooth pair (PEM)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def synthesised_figure(pair, fault_type, path):
    mesh = MeshGeometry(pair)
    periods = 4
    window = np.linspace(-1.0, periods - 1.0, 2000) * mesh.mesh_angle
    stages = STAGES[fault_type]
    fig, axes = plt.subplots(len(stages), 1, figsize=(7, 1.9 * len(stages) + 0.6), sharex=True)
    healthy = mesh_stiffness(pair)(window)
    for ax, stage in zip(np.atleast_1d(axes), stages):
        ax.plot(np.degrees(window), healthy / 1e8, color="0.6", lw=1, label="healthy")
        ax.plot(np.degrees(window), mesh_stiffness(pair, Fault(fault_type, stage))(window) / 1e8, lw=1.3,
                label=f"stage {stage}")
        ax.set_ylabel("k [1e8 N/m]")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=8)
    np.atleast_1d(axes)[-1].set_xlabel("pinion angle [deg] (0: the faulty tooth enters mesh)")
    fig.suptitle(f"{fault_type.abbreviation}: synthesised mesh stiffness")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("out/figures"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    pair = GearPairParameters()
    # The paper's figure numbers where it has the figure; TRF has none (its stiffness comes from ref. [29]).
    names = {FaultType.FLANK_FRACTURE: ("fig07a_", "fig08_"), FaultType.INTERIOR_FATIGUE: ("fig12a_", "fig13_"),
             FaultType.ROOT_FRACTURE: ("", "")}
    for fault_type, (single, synthesised) in names.items():
        tag = fault_type.abbreviation.lower()
        single_tooth_figure(pair, fault_type, args.out / f"{single}{tag}_single_tooth.png")
        synthesised_figure(pair, fault_type, args.out / f"{synthesised}{tag}_synthesised.png")
    for path in sorted(args.out.glob("*.png")):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
