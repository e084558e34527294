"""Single-tooth stiffness by 2D linear-elastic finite elements: an independent check of the potential-energy model.

Optional: needs the ``fem`` extra of drivetrain_model (``gmsh`` to mesh, ``scikit-fem`` to solve); the nodes
never import this module.

The model shares its *inputs* with ``mesh_stiffness`` and nothing else: the gear (``GearParameters``, through
the same ``ToothProfile`` outline: involute above the base circle, the paper's straight segment below it) and the
crack geometry dataclasses of ``faults``. From them it builds a 2D body:

- one tooth on the full gear ring, down to the bore, the bore fixed (the boundary the body term of eq. (7),
  Sainsot et al., was derived for); the neighbouring teeth are left out, as the cantilever model leaves them out;
- an optional root fillet (a circular arc tangent to the straight segment and the root circle). The potential
  energy method has a sharp corner there; ``fillet_radius = 0`` reproduces that outline exactly;
- cracks as slits: the crack curves are embedded in the mesh and their nodes duplicated so that the two faces
  do not bond (crack tips stay joined); a piece a crack cuts off from the bore is removed; optionally
  (``crack_contact``) the faces are in frictionless contact: node pairs across a slit may not pass through
  each other along its normal (an active set of Lagrange multipliers, a pair released where it would pull);
- plane stress by default: the cantilever terms of the potential-energy model (E for bending and axial
  compression, G for shear) are the plane-stress beam, so the comparison tests the beam idealisation and not
  the constitutive assumption. Plane strain (a wide face, 1/(1 - nu^2) stiffer in bending) is available.

Load and compliance. A unit force per unit face width acts along the line of action, as an elliptical pressure
over a short patch of the flank (``load_patch``) centred on the contact point. The potential-energy model counts
all contact deformation in its constant Hertz term (eq. 2) and keeps that term unchanged by cracks, so the FEM
tooth compliance leaves the local deformation out in the same way. The beam terms of eqs. (3)-(5) are the work
of plane sections: the section through the contact point moves as a rigid body and the load does work on that
motion at the contact point. The FEM tooth compliance of the healthy tooth is therefore the rigid motion
(translation and rotation) fitted by least squares to the displacements across the section through the
contact, taken along the force at the contact point, with the section's points within one load patch of the
loaded flank left out of the fit (they carry the indentation). The local part (the load's work-conjugate
displacement less that) is defined once, on the healthy tooth, and subtracted from a faulty tooth's load
displacement (``tooth_compliance``). The FEM tooth compliance compares with the PEM's bending + shear + axial +
body terms.

Coordinates: the gear centre at the origin, the tooth centre line along +Y, the loaded flank on the +X side;
the tooth's own (x, h) of the potential-energy model map to (X, Y) = (h, x + R_r cos(alpha_3)). Metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

try:
    import gmsh
    import skfem
    from scipy.sparse.csgraph import connected_components
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import splu
    from skfem.helpers import dot
    from skfem.models.elasticity import lame_parameters, linear_elasticity, plane_stress
except ImportError as error:  # pragma: no cover - depends on the install
    raise ImportError("drivetrain_model.tooth_fem needs the 'fem' extra: pip install gmsh scikit-fem "
                      f"(missing: {error.name})") from error

from .faults import Fault, FaultType, flank_fracture_points
from .geometry import GearPairParameters, GearParameters, Material, MeshGeometry, ToothProfile
from .mesh_stiffness import ToothModel


@dataclass(frozen=True)
class FemSettings:
    """Discretisation and modelling choices of the finite-element tooth."""

    tooth_element_size: float = 0.2e-3  # [m] element size on and in the tooth (flanks, cracks, fillets)
    body_element_size: float = 4.0e-3  # [m] far from the tooth
    grading_distance: float = 20.0e-3  # [m] distance from the tooth over which the size grows to the body size
    fillet_radius: float = 0.0  # [m] root fillet; 0 is the potential-energy model's sharp corner
    load_patch: float = 0.8e-3  # [m] length of flank the load is spread over (elliptical pressure)
    plane: str = "stress"  # "stress" or "strain"
    # "bore": the tooth on its ring, the bore fixed (compare with the PEM's bending + shear + axial + body);
    # "root": the tooth alone clamped along its root chord, the PEM's cantilever without the body term
    support: str = "bore"
    flank_points: int = 80  # points of the spline through each involute flank
    # frictionless contact between the faces of a slit: a face pressed onto the other bears on it instead of
    # passing through it. Off for the comparison with the PEM, whose sections treat a crack as open whatever
    # the load does to it; the report shows what contact changes.
    crack_contact: bool = False

    def __post_init__(self):
        if self.plane not in ("stress", "strain"):
            raise ValueError(f"plane must be 'stress' or 'strain', got {self.plane!r}")
        if self.support not in ("bore", "root"):
            raise ValueError(f"support must be 'bore' or 'root', got {self.support!r}")
        if self.support == "root" and self.fillet_radius > 0:
            raise ValueError("a tooth clamped at its root chord has no fillet: set fillet_radius = 0")
        if not (0 < self.tooth_element_size <= self.body_element_size):
            raise ValueError("need 0 < tooth_element_size <= body_element_size")
        if self.load_patch < 2 * self.tooth_element_size:
            raise ValueError(f"the load patch ({self.load_patch * 1e3:.2f} mm) must span at least two tooth "
                             f"elements ({self.tooth_element_size * 1e3:.2f} mm each)")


# --- crack geometry in the tooth's (x, h) coordinates ---------------------------------------------------------

@dataclass(frozen=True)
class Crack:
    """A crack polyline in (x, h) tooth coordinates [m].

    ``extend_start`` / ``extend_end`` [m] carry an end on along its last segment: a crack that opens onto a free
    surface is drawn through it and clipped to the outline, so that it certainly cuts the surface. Zero for an
    end inside the material (a crack tip) or exactly on an outline vertex (the TRF root corners).
    """

    points: tuple[tuple[float, float], ...]
    extend_start: float = 0.0
    extend_end: float = 0.0


SECTION_PROBES = 61  # points across a section for its rigid-motion fit
THROUGH = 3.0e-3  # [m] how far a surface-breaking crack end is drawn outside the outline before clipping


def cracks_of(fault: Fault, profile: ToothProfile) -> list[Crack]:
    """The slits of ``fault`` drawn from the same dataclasses the potential-energy model reads.

    TRF: the straight crack from the loaded root at ``angle`` to the centre line, then on toward the opposite root
    (a V through the centre line); stage 4 reaches the opposite root and the tooth is gone.
    TFF: the main crack's upper branch from the centre-line point (d_2, 0) toward the loaded flank at gamma
    (ending at d_6 in stage 1, through the flank from stage 2), its lower branch toward the unloaded flank at beta
    from stage 3 (ending at the base-circle height d_1 in stage 3, through the flank in stage 4), and from stage 3
    the secondary crack from the loaded flank at d_4, parallel to the tip circle (transverse here), to the upper
    branch: the piece between them comes away.
    TIFF: stage 1 an interior straight crack at gamma to the centre line spanning x = d_7 ... d_8, centred on the
    centre line; stage 2 the fracture from the loaded flank at d_9 to the crack's loaded end, along it, and on
    at the same angle through the unloaded flank: the segment above comes away.
    """
    if fault.type is FaultType.HEALTHY:
        return []
    h_of = lambda x: float(profile.half_thickness(x))  # noqa: E731
    if fault.type is FaultType.ROOT_FRACTURE:
        geo = fault.root_crack
        h0 = h_of(0.0)
        apex = (h0 / math.tan(geo.angle), 0.0)
        fraction = 1.0 if fault.stage == 4 else geo.path_fractions[fault.stage - 1]
        start = (0.0, h0)
        # The crack starts at the loaded root corner (x = 0, h = h_0), a vertex of the outline; drawn past it
        # the line would run into the gear body, so it is not extended. Stage 4 ends on the opposite corner.
        if fraction <= 0.5:
            return [Crack((start, (2 * fraction * apex[0], h0 * (1 - 2 * fraction))))]
        return [Crack((start, apex, (apex[0] * (2 - 2 * fraction), -h0 * (2 * fraction - 1))))]
    if fault.type is FaultType.FLANK_FRACTURE:
        geo = fault.flank_fracture
        p = flank_fracture_points(geo, profile)
        tg, tb, d2 = math.tan(geo.gamma), math.tan(geo.beta), geo.d2
        upper_end = p["d6"] if fault.stage == 1 else p["d3"]
        upper = ((d2, 0.0), (upper_end, (upper_end - d2) * tg))
        if fault.stage <= 2:
            return [Crack(upper, extend_end=THROUGH if fault.stage == 2 else 0.0)]
        lower_end = p["d1"] if fault.stage == 3 else p["d5"]
        main = Crack(((lower_end, -(d2 - lower_end) * tb),) + upper,
                     extend_start=THROUGH if fault.stage == 4 else 0.0, extend_end=THROUGH)
        # The secondary crack runs into the upper branch; carried a little past it so that the two intersect.
        meet = (p["d4"] - d2) * tg
        secondary = Crack(((p["d4"], h_of(p["d4"])), (p["d4"], meet - 0.2e-3)), extend_start=THROUGH)
        return [main, secondary]
    geo = fault.interior_fatigue
    half_span = 0.5 * (geo.d8 - geo.d7) * math.tan(geo.gamma)
    loaded_end, far_end = (geo.d7, half_span), (geo.d8, -half_span)
    if fault.stage == 1:
        return [Crack((loaded_end, far_end))]
    # Nearly transverse, the crack's continuation needs a longer run to leave through the unloaded flank.
    return [Crack(((geo.d9, h_of(geo.d9)), loaded_end, far_end), extend_start=THROUGH, extend_end=4 * THROUGH)]


# --- geometry and mesh ---------------------------------------------------------------------------------------

def _to_global(profile: ToothProfile, x: float, h: float) -> tuple[float, float]:
    return h, x + profile.root_chord_height


def _extended(points: list[tuple[float, float]], at_start: float, at_end: float) -> list[tuple[float, float]]:
    pts = [np.array(p, dtype=float) for p in points]
    for end, inner, length in ((0, 1, at_start), (-1, -2, at_end)):
        direction = pts[end] - pts[inner]
        pts[end] = pts[end] + length * direction / np.linalg.norm(direction)
    return [tuple(p) for p in pts]


@dataclass
class ToothMesh:
    """The triangulation of one (possibly cracked) gear tooth on its ring, ready for scikit-fem."""

    points: np.ndarray  # (2, n) [m]
    triangles: np.ndarray  # (3, m)
    fixed_nodes: np.ndarray  # node indices on the support (the bore, or the root chord)
    opened_nodes: int  # node copies made to open the slits
    removed_triangles: int  # triangles of pieces that a crack cut off
    # (k, 2) node pairs that sit on the two faces of a slit, the first's face on the side its normal points to
    slit_pairs: np.ndarray
    slit_normals: np.ndarray  # (k, 2) unit normals


def _outline(occ, profile: ToothProfile, settings: FemSettings) -> int:
    """The ring with its tooth as one OCC surface (its tag)."""
    gear = profile.gear
    rr = gear.root_radius
    alphas = np.linspace(profile.alpha_start, profile.alpha_tip, settings.flank_points)
    flank = [(float(h), float(x) + profile.root_chord_height)
             for x, h in zip(profile.x_of_alpha(alphas), profile.h_of_alpha(alphas))]
    h0 = float(profile.half_thickness(0.0))
    base_y = flank[0][1]
    rho = settings.fillet_radius
    if rho > 0:
        centre_y = math.sqrt((rr + rho) ** 2 - (h0 + rho) ** 2)
        if centre_y >= base_y:
            raise ValueError(f"fillet radius {rho * 1e3:.2f} mm does not fit below the base circle")
        fillet_top = (h0, centre_y)
        scale = rr / (rr + rho)
        root_point = ((h0 + rho) * scale, centre_y * scale)
        fillet_centre = (h0 + rho, centre_y)
    else:
        fillet_top = root_point = (h0, profile.root_chord_height)

    def point(xy):
        return occ.addPoint(xy[0], xy[1], 0.0)

    def mirror(xy):
        return (-xy[0], xy[1])

    right_root, left_root = point(root_point), point(mirror(root_point))
    right_fillet_top, left_fillet_top = (point(fillet_top), point(mirror(fillet_top))) if rho > 0 else \
        (right_root, left_root)
    curves = []
    if rho > 0:
        c_right, c_left = point(fillet_centre), point(mirror(fillet_centre))
        curves.append(occ.addCircleArc(right_root, c_right, right_fillet_top))
    right_flank_points = [point(p) for p in flank]
    left_flank_points = [point(mirror(p)) for p in flank]
    if profile.d1 > 0:
        curves.append(occ.addLine(right_fillet_top, right_flank_points[0]))
    else:
        right_flank_points[0] = right_fillet_top
    curves.append(occ.addSpline(right_flank_points))
    origin = occ.addPoint(0.0, 0.0, 0.0)
    curves.append(occ.addCircleArc(right_flank_points[-1], origin, left_flank_points[-1]))
    curves.append(occ.addSpline(left_flank_points[::-1]))
    if profile.d1 > 0:
        curves.append(occ.addLine(left_flank_points[0], left_fillet_top))
    if rho > 0:
        curves.append(occ.addCircleArc(left_fillet_top, c_left, left_root))
    if settings.support == "root":
        curves.append(occ.addLine(left_root, right_root))
        return occ.addPlaneSurface([occ.addCurveLoop(curves)])
    bottom = occ.addPoint(0.0, -rr, 0.0)
    curves.append(occ.addCircleArc(left_root, origin, bottom))
    curves.append(occ.addCircleArc(bottom, origin, right_root))
    outer = occ.addCurveLoop(curves)
    bore = occ.addCurveLoop([occ.addCircle(0.0, 0.0, 0.0, gear.bore_radius)])
    return occ.addPlaneSurface([outer, bore])


def _curve_midpoint(tag: int) -> np.ndarray:
    lo, hi = gmsh.model.getParametrizationBounds(1, tag)
    return np.array(gmsh.model.getValue(1, tag, [0.5 * (lo[0] + hi[0])])[:2])


def build_mesh(gear: GearParameters, fault: Fault = Fault(), settings: FemSettings = FemSettings()) -> ToothMesh:
    """Mesh the tooth of ``gear`` with ``fault`` (gmsh, OpenCASCADE kernel), slits opened, loose pieces removed."""
    profile = ToothProfile(gear)
    cracks = cracks_of(fault, profile)
    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("tooth")
        occ = gmsh.model.occ
        surface = _outline(occ, profile, settings)
        crack_lines = []
        for crack in cracks:
            pts = _extended([_to_global(profile, x, h) for x, h in crack.points],
                            crack.extend_start, crack.extend_end)
            tags = [occ.addPoint(px, py, 0.0) for px, py in pts]
            crack_lines += [occ.addLine(a, b) for a, b in zip(tags, tags[1:])]
        occ.synchronize()
        crack_curves: list[int] = []
        if crack_lines:
            _, mapping = occ.fragment([(2, surface)], [(1, c) for c in crack_lines])
            occ.synchronize()
            surfaces = [t for _, t in gmsh.model.getEntities(2)]
            pieces = sorted({t for m in mapping[1:] for d, t in m if d == 1})
            outside = [t for t in pieces
                       if not any(gmsh.model.isInside(2, s, [*_curve_midpoint(t), 0.0]) for s in surfaces)]
            occ.remove([(1, t) for t in outside], recursive=True)
            occ.synchronize()
            crack_curves = [t for t in pieces if t not in outside]
        # Fine in the tooth (r above the root circle, |X| within the root half thickness plus half a module),
        # growing linearly with the distance from that region to the body size.
        field = gmsh.model.mesh.field
        size = field.add("MathEval")
        ht, hb = settings.tooth_element_size, settings.body_element_size
        growth = (hb - ht) / settings.grading_distance
        half_width = float(profile.half_thickness(0.0)) + settings.fillet_radius + 0.5 * gear.module
        field.setString(size, "F", f"Min({hb}, {ht} + {growth} * (Max(0, {gear.root_radius} - Sqrt(x*x + y*y))"
                                   f" + Max(0, Abs(x) - {half_width})))")
        field.setAsBackgroundMesh(size)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.model.mesh.generate(2)
        node_tags, coords, _ = gmsh.model.mesh.getNodes()
        index = np.zeros(int(node_tags.max()) + 1, dtype=np.int64)
        index[node_tags.astype(np.int64)] = np.arange(node_tags.shape[0])
        points = coords.reshape(-1, 3)[:, :2].T.copy()
        triangles = []
        for _, tag in gmsh.model.getEntities(2):
            types, _, elem_nodes = gmsh.model.mesh.getElements(2, tag)
            for etype, nodes in zip(types, elem_nodes):
                if etype == 2:
                    triangles.append(index[nodes.astype(np.int64)].reshape(-1, 3))
        triangles = np.vstack(triangles)
        crack_edges = []
        for tag in crack_curves:
            types, _, elem_nodes = gmsh.model.mesh.getElements(1, tag)
            for etype, nodes in zip(types, elem_nodes):
                if etype == 1:
                    crack_edges.append(index[nodes.astype(np.int64)].reshape(-1, 2))
    finally:
        gmsh.finalize()
    meshed_nodes = points.shape[1]
    copies = np.zeros(0, dtype=np.int64)
    if crack_edges:
        crack_edges = np.vstack(crack_edges)
        points, triangles, copies = _open_slits(points, triangles, crack_edges)
    if settings.support == "bore":
        fixed = np.flatnonzero(np.abs(np.hypot(points[0], points[1]) - gear.bore_radius) < 1e-6 * gear.bore_radius)
    else:
        fixed = np.flatnonzero(np.abs(points[1] - profile.root_chord_height) < 1e-9)
    triangles, removed = _keep_attached(points.shape[1], triangles, fixed)
    used = np.unique(triangles)
    renumber = np.full(points.shape[1], -1, dtype=np.int64)
    renumber[used] = np.arange(used.shape[0])
    fixed = fixed[renumber[fixed] >= 0]
    pairs, normals = _slit_pairs(points, triangles, crack_edges, copies, meshed_nodes, renumber)
    return ToothMesh(np.ascontiguousarray(points[:, used]), np.ascontiguousarray(renumber[triangles].T),
                     renumber[fixed], points.shape[1] - meshed_nodes,
                     removed, pairs, normals)


CORNER_COSINE = math.cos(math.radians(20.0))  # crack edges meeting at a node turn by more than this: a corner


def _slit_pairs(points, triangles, crack_edges, copies, meshed_nodes, renumber):
    """Each node copy a slit made, paired with the node it was copied from (both kept), and the slit's normal
    there, pointing into the original node's face. The normal is that of the crack edges at the node. A node
    copied more than once (where cracks meet) is left out: which of its faces lie across from each other is
    not one normal's business; nor is a corner, where two branches of a crack meet."""
    pairs, normals = [], []
    copied = np.bincount(copies, minlength=meshed_nodes)
    for i, original in enumerate(copies):
        copy = meshed_nodes + i
        if copied[original] > 1 or renumber[original] < 0 or renumber[copy] < 0:
            continue  # a junction, or one face belongs to a piece that was removed
        edges = crack_edges[(crack_edges == original).any(axis=1)]
        steps = [(points[:, b] - points[:, a]) / np.linalg.norm(points[:, b] - points[:, a]) for a, b in edges]
        if any(abs(u @ v) < CORNER_COSINE for u in steps for v in steps):
            continue  # a corner of the crack (where two branches meet): its faces have no one normal
        tangent = np.zeros(2)
        for step in steps:
            tangent += step if step @ tangent >= 0 else -step
        normal = np.array([-tangent[1], tangent[0]]) / np.linalg.norm(tangent)
        side = points[:, triangles[(triangles == original).any(axis=1)]].mean(axis=(1, 2)) - points[:, original]
        pairs.append((renumber[original], renumber[copy]))
        normals.append(normal if normal @ side > 0 else -normal)
    return np.array(pairs, dtype=np.int64).reshape(-1, 2), np.array(normals).reshape(-1, 2)


def _open_slits(points: np.ndarray, triangles: np.ndarray, crack_edges: np.ndarray):
    """Duplicate crack nodes so that the triangles on the two faces of a slit no longer share them; also the
    node each copy was made from (new node n_old + i copies the i-th).

    Around every crack node, the triangles that touch it are grouped by adjacency across edges that are not
    crack edges; each group after the first gets its own copy of the node. A crack tip keeps one group (the
    faces join there); a node on a slit or at its mouth gets two; a crack junction three or more.
    """
    crack_set = {tuple(sorted(e)) for e in crack_edges.tolist()}
    crack_nodes = np.unique(crack_edges)
    incident: dict[int, list[int]] = {int(v): [] for v in crack_nodes}
    for t, tri in enumerate(triangles.tolist()):
        for v in tri:
            if v in incident:
                incident[v].append(t)
    new_points = [points]
    next_node = points.shape[1]
    copied_from = []
    triangles = triangles.copy()
    for v, star in incident.items():
        parent = {t: t for t in star}

        def find(t):
            while parent[t] != t:
                parent[t] = parent[parent[t]]
                t = parent[t]
            return t

        by_edge: dict[tuple[int, int], list[int]] = {}
        for t in star:
            for w in triangles[t]:
                if w != v:
                    by_edge.setdefault(tuple(sorted((v, int(w)))), []).append(t)
        for edge, ts in by_edge.items():
            if edge not in crack_set and len(ts) == 2:
                parent[find(ts[0])] = find(ts[1])
        groups: dict[int, list[int]] = {}
        for t in star:
            groups.setdefault(find(t), []).append(t)
        for members in list(groups.values())[1:]:
            new_points.append(points[:, [v]])
            copied_from.append(v)
            for t in members:
                triangles[t][triangles[t] == v] = next_node
            next_node += 1
    return np.hstack(new_points), triangles, np.array(copied_from, dtype=np.int64)


def _keep_attached(n_nodes: int, triangles: np.ndarray, fixed: np.ndarray) -> tuple[np.ndarray, int]:
    """The triangles connected (through shared nodes) to the support; the others belong to a piece cut off."""
    m = triangles.shape[0]
    incidence = coo_matrix((np.ones(3 * m), (np.repeat(np.arange(m), 3), triangles.ravel())),
                           shape=(m, n_nodes)).tocsr()
    adjacency = incidence.T @ incidence
    _, labels = connected_components(adjacency, directed=False)
    keep_label = np.bincount(labels[fixed]).argmax()
    keep = labels[triangles[:, 0]] == keep_label
    return triangles[keep], int(m - keep.sum())


# --- solution ------------------------------------------------------------------------------------------------

class ToothFEM:
    """The factorised stiffness matrix of one meshed tooth; compliances for any number of load positions."""

    def __init__(self, gear: GearParameters, material: Material = Material(), fault: Fault = Fault(),
                 settings: FemSettings = FemSettings()):
        self.gear, self.fault, self.settings = gear, fault, settings
        self.profile = ToothProfile(gear)
        self.mesh_data = build_mesh(gear, fault, settings)
        self.mesh = skfem.MeshTri(self.mesh_data.points, self.mesh_data.triangles)
        self.element = skfem.ElementVector(skfem.ElementTriP2())
        self.basis = skfem.Basis(self.mesh, self.element, intorder=2)  # exact for P2 stiffness
        E, nu = material.youngs_modulus, material.poisson_ratio
        lam, mu = plane_stress(E, nu) if settings.plane == "stress" else lame_parameters(E, nu)
        stiffness = skfem.asm(linear_elasticity(lam, mu), self.basis)
        boundary = self.mesh.boundary_facets()
        on_support = np.isin(self.mesh.facets[:, boundary], self.mesh_data.fixed_nodes).all(axis=0)
        fixed = self.basis.get_dofs(boundary[on_support]).all()
        if fixed.size == 0:
            raise RuntimeError("no mesh facet lies on the support: the tooth would float")
        self.free = np.setdiff1d(np.arange(self.basis.N), fixed)
        self._lu = splu(stiffness[self.free][:, self.free].tocsc())
        self._contact_rows = None  # B: row r gives the penetration (u_b - u_a) . n of slit pair r
        pairs, normals = self.mesh_data.slit_pairs, self.mesh_data.slit_normals
        if settings.crack_contact and len(pairs):
            dofs = self.basis.nodal_dofs
            columns = np.column_stack([dofs[0, pairs[:, 1]], dofs[1, pairs[:, 1]],
                                       dofs[0, pairs[:, 0]], dofs[1, pairs[:, 0]]]).ravel()
            values = np.column_stack([normals, -normals]).ravel()
            rows = np.repeat(np.arange(len(pairs)), 4)
            self._contact_rows = coo_matrix((values, (rows, columns)), shape=(len(pairs), self.basis.N)
                                            ).tocsr()[:, self.free]
            self._influence: dict[int, np.ndarray] = {}  # pair -> K^-1 B_r^T, computed when a pair first closes
        ends = self.mesh.p[:, self.mesh.facets[:, boundary]]  # (2, 2, nf)
        self._boundary = boundary
        self._facet_mid = ends.mean(axis=1)
        tangent = ends[:, 1] - ends[:, 0]
        self._facet_length = np.linalg.norm(tangent, axis=0)
        self._facet_tangent = tangent / self._facet_length

    @property
    def dofs(self) -> int:
        return int(self.basis.N)

    def load_geometry(self, alpha1: float):
        """(contact point, unit force direction into the tooth) in global coordinates for load angle alpha_1."""
        x, h = float(self.profile.x_of_alpha(alpha1)), float(self.profile.h_of_alpha(alpha1))
        contact = np.array(_to_global(self.profile, x, h))
        direction = np.array([-math.cos(alpha1), -math.sin(alpha1)])  # (X, Y) = (h, x): toward centre and root
        return contact, direction

    def section_points(self, alpha1: float) -> np.ndarray:
        """(2, n) points across the section through the contact point (constant x), away from the load.

        The points span the section from the unloaded flank to one load patch short of the loaded flank, so
        that the fit sees the section's motion and not the indentation under the load.
        """
        x, h = float(self.profile.x_of_alpha(alpha1)), float(self.profile.h_of_alpha(alpha1))
        inset = 0.02 * h  # probes stay inside the mesh
        across = np.linspace(-h + inset, h - max(self.settings.load_patch, inset), SECTION_PROBES)
        return np.array([_to_global(self.profile, x, y) for y in across]).T

    def solve(self, alpha1) -> tuple[np.ndarray, np.ndarray]:
        """(patch, section) compliances [m per N/m] along the line of action for load angles ``alpha1``.

        patch: the load's work-conjugate displacement (f . u for a unit resultant), local contact deformation
        included; section: the rigid motion of the section through the contact point (plane sections), fitted
        across it and evaluated at the contact point along the force, for the healthy tooth only (a crack can
        cut that section; a faulty tooth is measured through the healthy tooth's local part, see
        ``tooth_compliance``). Both ``inf`` where the contact point is not on material attached to the support
        (spalled, broken off) and section ``inf`` on a faulty tooth.
        """
        alpha1 = np.atleast_1d(np.asarray(alpha1, dtype=float))
        patch, section = np.full(alpha1.shape, np.inf), np.full(alpha1.shape, np.inf)
        loads, probes, cols = [], [], []
        for i, a in enumerate(alpha1):
            contact, direction = self.load_geometry(a)
            facets = self._patch_facets(contact, direction)
            if facets.size == 0:
                continue
            loads.append(self._traction(facets, contact, direction))
            probes.append((a, contact, direction))
            cols.append(i)
        if not cols:
            return patch, section
        rhs = np.column_stack([f[self.free] for f in loads])
        solution = np.zeros((self.basis.N, len(cols)))
        solution[self.free] = self._lu.solve(rhs)
        if self._contact_rows is not None:
            for j in range(len(cols)):
                solution[self.free, j] = self._in_contact(solution[self.free, j])
        for j, (i, (a, contact, direction)) in enumerate(zip(cols, probes)):
            patch[i] = float(loads[j] @ solution[:, j])
            if self.fault != Fault():
                continue  # a faulty tooth is measured through the healthy tooth's local part
            points = self.section_points(a)
            values = (self.basis.probes(points) @ solution[:, j]).reshape(2, -1)
            section[i] = float(rigid_motion_at(points, values, contact) @ direction)
        return patch, section

    def _in_contact(self, free_solution: np.ndarray) -> np.ndarray:
        """The solution with the slit faces in frictionless contact (an active set of node pairs held together
        along the slit's normal by Lagrange multipliers; a pair that would pull is released)."""
        rows = self._contact_rows
        tolerance = 1e-9 * float(np.abs(free_solution).max())
        active = np.flatnonzero(rows @ free_solution > tolerance)
        for _ in range(100):
            if active.size == 0:
                return free_solution
            missing = [r for r in active if r not in self._influence]
            if missing:
                computed = self._lu.solve(rows[missing].T.toarray())
                self._influence.update(zip(missing, computed.T))
            influence = np.column_stack([self._influence[r] for r in active])
            pressure = np.linalg.solve(rows[active] @ influence, rows[active] @ free_solution)
            solution = free_solution - influence @ pressure
            pulling = pressure < 0
            entering = rows @ solution > tolerance
            entering[active] = False
            if not pulling.any() and not entering.any():
                return solution
            active = np.union1d(active[~pulling], np.flatnonzero(entering))
        raise RuntimeError("the crack faces' contact did not settle in 100 active-set steps")

    def _patch_facets(self, contact: np.ndarray, direction: np.ndarray) -> np.ndarray:
        """Boundary facets of the loaded flank that reach into the load patch around the contact point."""
        half = 0.5 * self.settings.load_patch
        along_flank = np.abs(self._facet_tangent.T @ direction) < 0.5  # the flank is normal to the force
        near = np.linalg.norm(self._facet_mid - contact[:, None], axis=0) <= half + 0.5 * self._facet_length
        # on the surface the force enters (not a crack face or the far side): the facet is at the contact
        offset = np.abs((self._facet_mid - contact[:, None]).T @ direction) < 0.25 * self.settings.load_patch
        return self._boundary[along_flank & near & offset]

    def _traction(self, facets: np.ndarray, contact: np.ndarray, direction: np.ndarray) -> np.ndarray:
        """Unit resultant along ``direction``, as a Hertz-like elliptical pressure over the load patch.

        The smooth profile (zero at the patch ends) keeps the resultant's position independent of where the
        element edges fall, which a uniform pressure on whole facets does not.
        """
        fbasis = skfem.FacetBasis(self.mesh, self.element, facets=facets, intorder=8)
        half = 0.5 * self.settings.load_patch

        def pressure(x):
            r = np.sqrt((x[0] - contact[0]) ** 2 + (x[1] - contact[1]) ** 2) / half
            return np.sqrt(np.clip(1.0 - r ** 2, 0.0, None))

        resultant = skfem.asm(skfem.Functional(lambda w: pressure(w.x)), fbasis)

        @skfem.LinearForm
        def force(v, w):
            return dot(np.asarray(direction)[:, None, None] * (pressure(w.x) / resultant), v)

        return skfem.asm(force, fbasis)


def tooth_compliance(model: ToothFEM, alpha1, healthy: ToothFEM | None = None) -> np.ndarray:
    """FEM compliance of one tooth [m per N/m] without the local contact deformation, as the PEM's tooth terms.

    The local part is defined once, on the healthy tooth: its load-patch displacement less the plane-section
    motion of the section through the contact (``ToothFEM.solve``). The same amount is removed from a faulty
    tooth's load-patch displacement, as the potential-energy model keeps its Hertz term unchanged by cracks.
    (Fitting the faulty tooth's own section would be wrong where a crack cuts that section.) A faulty ``model``
    needs the ``healthy`` model of the same gear and settings.
    """
    if model.fault == Fault():
        return model.solve(alpha1)[1]
    if healthy is None or healthy.fault != Fault() or healthy.settings != model.settings:
        raise ValueError("a faulty tooth's compliance needs the healthy model of the same gear and settings")
    patch, section = healthy.solve(alpha1)
    return model.solve(alpha1)[0] - (patch - section)


def rigid_motion_at(points: np.ndarray, displacements: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The rigid motion (u_X, u_Y, small rotation) fitted by least squares to ``displacements`` (2, n) at
    ``points`` (2, n), evaluated at the point ``at``."""
    centre = points.mean(axis=1)
    n = points.shape[1]
    design = np.zeros((2 * n, 3))
    design[:n, 0] = 1.0
    design[n:, 1] = 1.0
    design[:n, 2] = -(points[1] - centre[1])
    design[n:, 2] = points[0] - centre[0]
    (ux, uy, rotation), *_ = np.linalg.lstsq(design, displacements.reshape(-1), rcond=None)
    return np.array([ux - rotation * (at[1] - centre[1]), uy + rotation * (at[0] - centre[0])])


# --- the comparison with the potential-energy model ----------------------------------------------------------

def path_positions(pair: GearPairParameters, count: int) -> np.ndarray:
    """``count`` contact positions s [m] along the pinion's path of contact: the middles of ``count`` equal
    segments between entry and exit (the paper compares at eight; it does not say where exactly)."""
    mesh = MeshGeometry(pair)
    return mesh.s_start + (np.arange(count) + 0.5) / count * (mesh.s_end - mesh.s_start)


@dataclass(frozen=True)
class StiffnessComparison:
    """Single-tooth stiffness of the pinion tooth by both methods at contact positions ``s`` [N/m]."""

    fault: Fault
    s: np.ndarray  # [m] positions on the line of action
    fem: np.ndarray  # [N/m] 0 where the contact has no load path
    pem: np.ndarray  # [N/m] bending + shear + axial + body (no Hertz), 0 where no load path
    dofs: int  # of the faulty tooth's FEM model


def compare_with_pem(pair: GearPairParameters, fault: Fault, s: np.ndarray, settings: FemSettings = FemSettings(),
                     healthy: ToothFEM | None = None) -> StiffnessComparison:
    """The pinion tooth's stiffness at positions ``s`` by FEM and by the PEM (``mesh_stiffness.ToothModel``)."""
    alpha1 = MeshGeometry(pair).load_angle(np.asarray(s, dtype=float), on_pinion=True)
    material = pair.material
    healthy = healthy or ToothFEM(pair.pinion, material, Fault(), settings)
    model = healthy if fault == Fault() else ToothFEM(pair.pinion, material, fault, settings)
    fem_compliance = tooth_compliance(model, alpha1, healthy)
    pem = ToothModel(pair.pinion, material.youngs_modulus, material.shear_modulus, fault).compliance(alpha1)
    pem_compliance = pem.total - (pem.body if settings.support == "root" else 0.0)
    width = pair.face_width
    return StiffnessComparison(fault, np.asarray(s, dtype=float), width / fem_compliance, width / pem_compliance,
                               model.dofs)


# --- the reference itself, on a beam with a closed form ------------------------------------------------------

def cantilever_tip_deflection(length: float, depth: float, material: Material = Material(),
                              element_size: float | None = None) -> float:
    """FEM tip deflection [m per N/m] of a rectangular cantilever, plane stress, the same elements as the tooth.

    The root edge (x = 0) is clamped; a unit force per unit width acts on the free end as Timoshenko's
    parabolic shear traction; the deflection is the end section's mean transverse displacement. Compare with
    ``timoshenko_tip_deflection``.
    """
    size = element_size or depth / 16
    nx, ny = max(int(round(length / size)), 2), max(int(round(depth / size)), 2)
    mesh = skfem.MeshTri.init_tensor(np.linspace(0.0, length, nx + 1), np.linspace(-depth / 2, depth / 2, ny + 1))
    mesh = mesh.with_boundaries({"root": lambda x: np.isclose(x[0], 0.0), "end": lambda x: np.isclose(x[0], length)})
    element = skfem.ElementVector(skfem.ElementTriP2())
    basis = skfem.Basis(mesh, element, intorder=2)
    lam, mu = plane_stress(material.youngs_modulus, material.poisson_ratio)
    stiffness = skfem.asm(linear_elasticity(lam, mu), basis)
    end = skfem.FacetBasis(mesh, element, facets=mesh.boundaries["end"], intorder=6)

    @skfem.LinearForm
    def shear(v, w):  # tau(y) = 1.5 (1 - (2y/h)^2) / h: unit resultant per unit width
        return 1.5 / depth * (1.0 - (2.0 * w.x[1] / depth) ** 2) * v[1]

    load = skfem.asm(shear, end)
    u = skfem.solve(*skfem.condense(stiffness, load, D=basis.get_dofs("root").all()))
    mean = skfem.Functional(lambda w: w["u"][1])
    return float(skfem.asm(mean, end, u=end.interpolate(u))) / depth


def timoshenko_tip_deflection(length: float, depth: float, material: Material = Material()) -> float:
    """Closed-form tip deflection [m per N/m] of the same cantilever: P L^3 / (3 E I) + P L / (kappa G A), per
    unit width (I = h^3 / 12, A = h), with Cowper's plane-stress shear coefficient
    kappa = 10 (1 + nu) / (12 + 11 nu)."""
    E, nu, G = material.youngs_modulus, material.poisson_ratio, material.shear_modulus
    kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    return length ** 3 / (3.0 * E * depth ** 3 / 12.0) + length / (kappa * G * depth)
