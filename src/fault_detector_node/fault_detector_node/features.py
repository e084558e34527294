"""Gear condition features computed from signals alone (no simulator imports)."""
from __future__ import annotations

import numpy as np

from .spectrum import AmplitudeSpectrum


def sideband_levels_db(spectrum: AmplitudeSpectrum, mesh_frequency: float, shaft_frequency: float,
                       orders=range(1, 7)) -> dict[int, float]:
    """Levels of the sidebands f_m + k f_r (k = +-orders) relative to the mesh line [dB]."""
    mesh = spectrum.line(mesh_frequency)
    return {sign * k: 20.0 * np.log10(spectrum.line(mesh_frequency + sign * k * shaft_frequency) / mesh)
            for k in orders for sign in (-1, 1)}
