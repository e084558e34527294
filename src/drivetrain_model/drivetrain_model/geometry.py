"""Spur gear geometry for the potential-energy tooth model (the cantilever of the paper's Fig. 1).

Coordinates of one tooth: ``x`` runs along the tooth centre line from the root circle (x = 0, at the chord
height ``R_r cos(alpha_3)``) to the tip; the half thickness ``h_x`` is measured from the centre line. Below the
base circle the profile is the paper's "simplified straight line" of constant half thickness
``R_b sin(alpha_2)`` (length ``d_1``); above it, the involute.

A point of the involute is labelled, as in the paper, by ``alpha``: the angle between the contact force (the
normal to the involute) and the normal to the centre line. It runs from ``-alpha_2`` at the base circle; the
roll angle of that point is ``alpha + alpha_2``. Then (eq. 6)

    h(alpha) = R_b [(alpha + alpha_2) cos(alpha) - sin(alpha)]
    x(alpha) = R_b [(alpha + alpha_2) sin(alpha) + cos(alpha)] - R_r cos(alpha_3)

The paper prints h_x with (alpha_2 - alpha) for the integration variable: the same curve with alpha -> -alpha.

All lengths in metres, angles in radians.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def involute(angle):
    return np.tan(angle) - angle


@dataclass(frozen=True)
class Material:
    """Linear-elastic gear steel; the values usual in this literature (the paper gives none)."""

    youngs_modulus: float = 2.068e11  # [Pa]
    poisson_ratio: float = 0.3  # [-]

    def __post_init__(self):
        if not (self.youngs_modulus > 0 and 0.0 <= self.poisson_ratio < 0.5):
            raise ValueError(f"a material needs a positive Young's modulus and a Poisson ratio in [0, 0.5), got "
                             f"{self.youngs_modulus} Pa, {self.poisson_ratio}")

    @property
    def shear_modulus(self) -> float:
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


@dataclass(frozen=True)
class GearParameters:
    """One standard (unshifted) involute spur gear."""

    teeth: int
    module: float  # [m]
    bore_radius: float  # [m] shaft hole: the inner boundary of the gear body term (eq. 7)
    pressure_angle: float = math.radians(20.0)  # [rad] not in Table 2; 20 deg is the standard
    addendum_coefficient: float = 1.0  # [-] addendum = coefficient * module
    dedendum_coefficient: float = 1.25  # [-] dedendum = coefficient * module

    def __post_init__(self):
        if self.teeth < 8:
            raise ValueError(f"a spur gear needs at least 8 teeth here, got {self.teeth}")
        if not self.module > 0 or not self.bore_radius > 0:
            raise ValueError("module and bore radius must be positive lengths in metres")
        if not math.radians(10.0) <= self.pressure_angle <= math.radians(35.0):
            raise ValueError(f"pressure angle must lie in 10..35 deg (in rad), got {self.pressure_angle} rad")
        if not 0.0 < self.addendum_coefficient < self.dedendum_coefficient <= 2.0:
            raise ValueError("addendum and dedendum coefficients must satisfy 0 < addendum < dedendum <= 2, got "
                             f"{self.addendum_coefficient}, {self.dedendum_coefficient}")
        if self.bore_radius >= self.root_radius:
            raise ValueError(f"bore radius {self.bore_radius} m must be below the root radius {self.root_radius} m")

    @property
    def pitch_radius(self) -> float:
        return 0.5 * self.module * self.teeth

    @property
    def base_radius(self) -> float:
        return self.pitch_radius * math.cos(self.pressure_angle)

    @property
    def root_radius(self) -> float:
        return self.pitch_radius - self.dedendum_coefficient * self.module

    @property
    def tip_radius(self) -> float:
        return self.pitch_radius + self.addendum_coefficient * self.module

    @property
    def base_half_angle(self) -> float:
        """alpha_2: half tooth angle on the base circle (tooth thickness pi*m/2 on the pitch circle)."""
        return math.pi / (2 * self.teeth) + float(involute(self.pressure_angle))

    @property
    def root_half_angle(self) -> float:
        """alpha_3: half tooth angle on the root circle.

        Below the base circle (z <= 41 for 20 deg) the straight segment of half thickness R_b sin(alpha_2)
        meets the root circle; above it (the 57-tooth gear) the involute itself does.
        """
        rb, rr, a2 = self.base_radius, self.root_radius, self.base_half_angle
        if rr <= rb:
            return math.asin(rb * math.sin(a2) / rr)
        return a2 - float(involute(math.acos(rb / rr)))


@dataclass(frozen=True)
class GearPairParameters:
    """Table 2 of the paper plus the choices it leaves open (docs/model_parameters.md)."""

    pinion: GearParameters = field(default_factory=lambda: GearParameters(teeth=21, module=8e-3, bore_radius=25e-3))
    gear: GearParameters = field(default_factory=lambda: GearParameters(teeth=57, module=8e-3, bore_radius=50e-3))
    face_width: float = 30e-3  # [m] not in Table 2; b/m = 3.75
    material: Material = field(default_factory=Material)

    def __post_init__(self):
        if self.pinion.module != self.gear.module or self.pinion.pressure_angle != self.gear.pressure_angle:
            raise ValueError("pinion and gear must share module and pressure angle")
        if not self.face_width > 0:
            raise ValueError(f"face width must be positive, got {self.face_width} m")
        if MeshGeometry(self).contact_ratio < 1.0:
            raise ValueError(f"contact ratio {MeshGeometry(self).contact_ratio:.3f} below 1: the teeth lose mesh "
                             "between pairs")


class ToothProfile:
    """The cantilever of one tooth, sampled along x, and the contact geometry at any load angle."""

    def __init__(self, gear: GearParameters, samples: int = 1200):
        self.gear = gear
        rb, rr = gear.base_radius, gear.root_radius
        self.alpha2 = gear.base_half_angle
        self.alpha3 = gear.root_half_angle
        self.root_chord_height = rr * math.cos(self.alpha3)
        self.alpha_tip = math.tan(math.acos(rb / gear.tip_radius)) - self.alpha2
        if rr <= rb:
            self.alpha_start = -self.alpha2
        else:
            self.alpha_start = math.tan(math.acos(rb / rr)) - self.alpha2
        # the straight segment's length (none when the root circle is above the base circle; x_of_alpha would
        # give a round-off length there that puts a wrong root thickness at x = 0)
        self.d1 = float(self.x_of_alpha(self.alpha_start)) if rr < rb else 0.0
        self.x_tip = float(self.x_of_alpha(self.alpha_tip))
        # Section table x -> h_x; the involute part sampled uniformly in alpha (dense where h changes fast).
        alphas = np.linspace(self.alpha_start, self.alpha_tip, samples)
        x_inv, h_inv = self.x_of_alpha(alphas), self.h_of_alpha(alphas)
        if self.d1 > 0:
            self._x = np.concatenate([[0.0], x_inv])
            self._h = np.concatenate([[rb * math.sin(self.alpha2)], h_inv])
        else:
            self._x, self._h = x_inv, h_inv

    def x_of_alpha(self, alpha):
        rb = self.gear.base_radius
        return rb * ((alpha + self.alpha2) * np.sin(alpha) + np.cos(alpha)) - self.root_chord_height

    def h_of_alpha(self, alpha):
        rb = self.gear.base_radius
        return rb * ((alpha + self.alpha2) * np.cos(alpha) - np.sin(alpha))

    def half_thickness(self, x):
        """h_x at distance x from the root (the straight segment below d_1)."""
        return np.interp(x, self._x, self._h)

    @property
    def root_thickness(self) -> float:
        """s_f of eq. (7): chordal tooth thickness on the root circle."""
        return 2.0 * self.gear.root_radius * math.sin(self.alpha3)


@dataclass(frozen=True)
class MeshGeometry:
    """Kinematics of the pair along the line of action.

    ``s`` is the contact position on the line of action measured from the pinion's base-circle tangent
    point. A pinion tooth enters mesh at ``s_start`` (gear tip circle) and leaves at ``s_end`` (pinion tip
    circle); the pinion turning by ``dtheta`` moves every contact by ``R_b1 * dtheta``. Pinion angle 0 is the
    instant the faulty tooth (tooth 0) enters mesh; tooth j enters at ``j * 2 pi / z1``.
    """

    pair: GearPairParameters

    @property
    def centre_distance(self) -> float:
        return self.pair.pinion.pitch_radius + self.pair.gear.pitch_radius

    @property
    def line_of_action_length(self) -> float:
        """Distance between the two base-circle tangent points."""
        return self.centre_distance * math.sin(self.pair.pinion.pressure_angle)

    @property
    def s_start(self) -> float:
        g = self.pair.gear
        return self.line_of_action_length - math.sqrt(g.tip_radius ** 2 - g.base_radius ** 2)

    @property
    def s_end(self) -> float:
        p = self.pair.pinion
        return math.sqrt(p.tip_radius ** 2 - p.base_radius ** 2)

    @property
    def base_pitch(self) -> float:
        return 2.0 * math.pi * self.pair.pinion.base_radius / self.pair.pinion.teeth

    @property
    def contact_ratio(self) -> float:
        return (self.s_end - self.s_start) / self.base_pitch

    @property
    def mesh_angle(self) -> float:
        """Pinion rotation of one mesh period [rad]."""
        return 2.0 * math.pi / self.pair.pinion.teeth

    def contact_position(self, pinion_angle, tooth: int):
        """s of pinion tooth ``tooth`` at ``pinion_angle`` (NaN when that tooth is out of mesh)."""
        rb1 = self.pair.pinion.base_radius
        phase = np.mod(np.asarray(pinion_angle, dtype=float) - tooth * self.mesh_angle, 2.0 * math.pi)
        s = self.s_start + rb1 * phase
        return np.where(s <= self.s_end, s, np.nan)

    def load_angle(self, s, on_pinion: bool):
        """alpha_1 of the contact at s on the pinion tooth (or on the gear tooth meshing with it)."""
        if on_pinion:
            gear, roll_length = self.pair.pinion, np.asarray(s)
        else:
            gear, roll_length = self.pair.gear, self.line_of_action_length - np.asarray(s)
        return roll_length / gear.base_radius - gear.base_half_angle
