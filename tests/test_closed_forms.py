"""The model against numbers worked out independently of the code: closed forms and hand-computed values."""
import math

import numpy as np
import pytest

from drivetrain_model.geometry import GearPairParameters
from drivetrain_model.mesh_stiffness import PairStiffnessModel, beam_compliances, section_integrals

E, G = 2.068e11, 2.068e11 / 2.6  # [Pa] steel, nu = 0.3


def uniform_beam(thickness: float, length: float, cells: int = 4000):
    edges = np.linspace(0.0, length, cells + 1)
    return edges, section_integrals(edges, np.full(cells, thickness))


def test_a_uniform_cantilever_loaded_at_its_end_bends_as_d3_over_3ei_and_shears_as_1_2_d_over_ga():
    t, d = 8e-3, 12e-3
    edges, integrals = uniform_beam(t, d)
    bending, shear = beam_compliances(np.array([d]), np.array([0.0]), np.array([0.0]), edges, integrals, E, G)
    inertia = t ** 3 / 12  # per unit face width
    assert bending[0] == pytest.approx(d ** 3 / (3 * E * inertia), rel=1e-6)
    assert shear[0] == pytest.approx(1.2 * d / (G * t), rel=1e-9)


def test_an_inclined_offset_load_on_a_uniform_cantilever_matches_the_expanded_integral():
    """eq. (3) with cos a (d - x) - sin a h integrated by hand over a constant section."""
    t, d, h, alpha = 6e-3, 10e-3, 2.5e-3, math.radians(25.0)
    edges, integrals = uniform_beam(t, d)
    bending, shear = beam_compliances(np.array([d]), np.array([alpha]), np.array([h]), edges, integrals, E, G)
    c, s = math.cos(alpha), math.sin(alpha)
    by_hand = 12 / (E * t ** 3) * (c ** 2 * d ** 3 / 3 - c * s * h * d ** 2 + s ** 2 * h ** 2 * d)
    assert bending[0] == pytest.approx(by_hand, rel=1e-6)
    assert shear[0] == pytest.approx(1.2 * c ** 2 * d / (G * t), rel=1e-9)


def test_a_load_part_way_along_sees_only_the_sections_below_it():
    t, length, d = 8e-3, 18e-3, 7e-3
    edges, integrals = uniform_beam(t, length)
    bending, _ = beam_compliances(np.array([d]), np.array([0.0]), np.array([0.0]), edges, integrals, E, G)
    assert bending[0] == pytest.approx(4 * d ** 3 / (E * t ** 3), rel=1e-6)


def test_the_hertz_stiffness_of_eq_2_for_the_chosen_steel_and_a_30_mm_face():
    """k_h = pi E L / (4 (1 - nu^2)) = pi 2.068e11 0.03 / 3.64 = 5.3546e9 N/m, worked out by hand."""
    pair = GearPairParameters()
    model = PairStiffnessModel(pair)
    assert pair.face_width / model.hertz_compliance == pytest.approx(5.3546e9, rel=1e-4)

