"""A simple triangle mesh of a glider (hull, wings, rudder) in the body frame.

Body frame as in the model (Graver 2005): x forward (nose at +x), y to
starboard, z down, origin at the centre of buoyancy (mid-hull). Only the
hull length and radius come from the glider; the wing span, chord and the
rudder size are drawn in proportion to them (they are pictures, not model
inputs). Plain numpy; no rerun or matplotlib here.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

HULL_RGBA = (250, 200, 20, 255)
WING_RGBA = (60, 60, 70, 255)
RUDDER_RGBA = (220, 40, 40, 255)


@dataclass(frozen=True)
class Part:
    """One rigid piece: vertices (n,3) [m], triangles (m,3) int, colour RGBA, normals (n,3)."""
    vertices: np.ndarray
    triangles: np.ndarray
    rgba: tuple
    normals: np.ndarray = field(repr=False, default=None)


@dataclass(frozen=True)
class GliderMesh:
    """Hull and wings fixed to the body; the rudder blade turns about ``rudder_hinge``.

    ``rudder`` vertices are relative to the hinge point ``rudder_hinge`` (body
    frame, m); the blade at rudder angle delta is the blade rotated by
    ``blade_rotation(delta)`` = -delta about the body z axis through the hinge:
    for delta > 0 the trailing edge swings to starboard (+y), the deflection
    that yaws the nose to starboard (Omega_3 > 0), which is what the model's
    rudder terms do for delta > 0 (K_MY_delta > 0 in M_DL3, seed section 4.4.1).
    """
    hull: Part
    wings: Part
    rudder: Part
    rudder_hinge: np.ndarray
    length: float
    radius: float


def signed_volume(v: np.ndarray, tri: np.ndarray) -> float:
    """Enclosed volume of a closed triangle mesh [m^3]; positive when the faces point outward."""
    return float(np.einsum("ij,ij->i", v[tri[:, 0]], np.cross(v[tri[:, 1]], v[tri[:, 2]])).sum() / 6)


def _outward(v: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """The triangles of a consistently oriented closed mesh, flipped if they face inward."""
    return tri if signed_volume(v, tri) >= 0 else tri[:, ::-1].copy()


def _vertex_normals(v: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals of a triangle mesh (unit vectors)."""
    fn = np.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
    n = np.zeros_like(v)
    for k in range(3):
        np.add.at(n, tri[:, k], fn)
    norm = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(norm > 0, norm, 1.0)


def hull_profile(length: float, radius: float, n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """Axial stations x and radii r of the hull: elliptic nose, cylinder, tapered tail.

    Nose: the first 20 % of the length (half-ellipse); tail: the last 25 %,
    tapering to 30 % of the radius. Returns (x, r), x from tail to nose.
    """
    L, R = float(length), float(radius)
    x_tail, x_nose = -L / 2, L / 2
    x_nose0 = x_nose - 0.2 * L
    x_tail0 = x_tail + 0.25 * L
    s = np.linspace(0.0, 1.0, n)
    xt = x_tail + s * (x_tail0 - x_tail)
    rt = R * (0.3 + 0.7 * np.sin(0.5 * np.pi * s))
    xc = np.array([x_tail0, x_nose0])
    rc = np.array([R, R])
    a = np.linspace(0.0, 0.5 * np.pi, n)
    xn = x_nose0 + (x_nose - x_nose0) * np.sin(a)
    rn = R * np.cos(a)
    x = np.concatenate([xt, xc[1:], xn[1:]])
    r = np.concatenate([rt, rc[1:], rn[1:]])
    return x, r


def _revolve(x: np.ndarray, r: np.ndarray, m: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """Closed surface of revolution about the body x axis (outward normals).

    Stations run from the tail (x[0], closed by a flat cap) to the nose; a last
    station of zero radius becomes a single apex vertex.
    """
    apex = r[-1] <= 1e-9 * max(r.max(), 1e-300)
    xs, rs = (x[:-1], r[:-1]) if apex else (x, r)
    phi = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
    ring = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    verts = [np.column_stack([np.full(m, xi), ri * ring[:, 0], ri * ring[:, 1]])
             for xi, ri in zip(xs, rs)]
    k = len(xs)
    cap = k * m
    verts.append([[x[0], 0.0, 0.0]])
    if apex:
        verts.append([[x[-1], 0.0, 0.0]])
    v = np.vstack(verts)
    tris = []
    for i in range(k - 1):
        a0, b0 = i * m, (i + 1) * m
        for j in range(m):
            j1 = (j + 1) % m
            tris.append((a0 + j, b0 + j1, b0 + j))
            tris.append((a0 + j, a0 + j1, b0 + j1))
    for j in range(m):
        tris.append((cap, (j + 1) % m, j))
    if apex:
        a0 = (k - 1) * m
        for j in range(m):
            tris.append((a0 + j, a0 + (j + 1) % m, cap + 1))
    return v, np.asarray(tris, dtype=np.uint32)


def _plate(outline: np.ndarray, thickness_axis: int, thickness: float) -> tuple[np.ndarray, np.ndarray]:
    """A thin prism from a convex planar outline (k,3): two faces and the rim."""
    k = len(outline)
    off = np.zeros(3)
    off[thickness_axis] = thickness / 2
    v = np.vstack([outline + off, outline - off])
    tris = []
    for i in range(1, k - 1):
        tris.append((0, i, i + 1))
        tris.append((k, k + i + 1, k + i))
    for i in range(k):
        i1 = (i + 1) % k
        tris.append((i, k + i, k + i1))
        tris.append((i, k + i1, i1))
    return v, np.asarray(tris, dtype=np.uint32)


def glider_mesh(length: float, radius: float) -> GliderMesh:
    """The glider drawing for hull ``length`` and ``radius`` [m] (body frame, m)."""
    L, R = float(length), float(radius)
    if not (L > 0 and R > 0 and R < L):
        from auglab.errors import ConfigError
        raise ConfigError("glider.geometry", (L, R), "length > radius > 0 [m]")
    hv, ht = _revolve(*hull_profile(L, R))
    ht = _outward(hv, ht)
    hull = Part(hv, ht, HULL_RGBA, _vertex_normals(hv, ht))

    # Swept wings, root leading edge 5 % of L aft of the centre: span 0.33 L per side,
    # root chord 0.16 L.
    x_root = -0.05 * L
    chord, span, sweep = 0.16 * L, 0.33 * L, 0.18 * L
    wv, wt = [], []
    for side in (1.0, -1.0):
        outline = np.array([[x_root, side * R * 0.9, 0.0],
                            [x_root - sweep, side * (R + span), 0.0],
                            [x_root - sweep - 0.35 * chord, side * (R + span), 0.0],
                            [x_root - chord, side * R * 0.9, 0.0]])
        if side < 0:
            outline = outline[::-1]
        v, t = _plate(outline, 2, 0.01 * L)
        wt.append(_outward(v, t) + sum(len(a) for a in wv))
        wv.append(v)
    wv, wt = np.vstack(wv), np.vstack(wt)
    wings = Part(wv, wt, WING_RGBA, _vertex_normals(wv, wt))

    # Rudder blade on top of the tail (top is -z): hinge line at 44 % aft.
    hinge = np.array([-0.44 * L, 0.0, -0.5 * R])
    h, c = 1.6 * R, 0.09 * L
    outline = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -h], [-0.7 * c, 0.0, -h], [-c, 0.0, 0.0]])
    rv, rt = _plate(outline, 1, 0.008 * L)
    rt = _outward(rv, rt)
    rudder = Part(rv, rt, RUDDER_RGBA, _vertex_normals(rv, rt))
    return GliderMesh(hull, wings, rudder, hinge, L, R)


def blade_rotation(delta):
    """Rotation angle [rad] of the rudder blade about the body z axis for rudder angle delta [rad]."""
    return -np.asarray(delta, dtype=float)


def rotation_matrix(q) -> np.ndarray:
    """Rotation matrix (body -> inertial) of a scalar-first quaternion (q0, q1, q2, q3), normalised."""
    from auglab.model.frames import rotation_matrices
    return rotation_matrices(np.asarray(q, dtype=float)[None, :])[0]


def posed_parts(mesh: GliderMesh, position, quaternion, delta: float = 0.0, scale: float = 1.0):
    """The parts' vertices in the inertial frame: [(vertices (n,3), triangles, rgba), ...].

    ``position`` (x, y, z) [m], ``quaternion`` body -> inertial scalar first,
    ``delta`` rudder angle [rad] (blade turned about the body z axis through
    the hinge), ``scale`` drawing enlargement.
    """
    R = rotation_matrix(quaternion)
    b = np.asarray(position, dtype=float)
    a = blade_rotation(delta)
    c, s = np.cos(a), np.sin(a)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    out = []
    for part, body in ((mesh.hull, mesh.hull.vertices), (mesh.wings, mesh.wings.vertices),
                       (mesh.rudder, mesh.rudder.vertices @ Rz.T + mesh.rudder_hinge)):
        out.append((b + scale * body @ R.T, part.triangles, part.rgba))
    return out
