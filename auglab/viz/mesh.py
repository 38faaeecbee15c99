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
    frame, m); turning the blade by the rudder angle delta is a rotation about
    the body z axis through the hinge (right-hand rule about z down).
    """
    hull: Part
    wings: Part
    rudder: Part
    rudder_hinge: np.ndarray
    length: float
    radius: float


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
    """Surface of revolution about the body x axis; the tail end is closed by a flat cap."""
    phi = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
    ring = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    verts = [np.column_stack([np.full(m, xi), ri * ring[:, 0], ri * ring[:, 1]])
             for xi, ri in zip(x, r)]
    v = np.vstack(verts + [[[x[0], 0.0, 0.0]]])
    tris = []
    k = len(x)
    for i in range(k - 1):
        a0, b0 = i * m, (i + 1) * m
        for j in range(m):
            j1 = (j + 1) % m
            tris.append((a0 + j, b0 + j, b0 + j1))
            tris.append((a0 + j, b0 + j1, a0 + j1))
    cap = len(v) - 1
    for j in range(m):
        tris.append((cap, (j + 1) % m, j))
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
    hull = Part(hv, ht, HULL_RGBA, _vertex_normals(hv, ht))

    # Swept wings at 60 % aft of the centre: span 0.33 L per side, root chord 0.16 L.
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
        wt.append(t + sum(len(a) for a in wv))
        wv.append(v)
    wv, wt = np.vstack(wv), np.vstack(wt)
    wings = Part(wv, wt, WING_RGBA, _vertex_normals(wv, wt))

    # Rudder blade on top of the tail (top is -z): hinge line at 44 % aft.
    hinge = np.array([-0.44 * L, 0.0, -0.5 * R])
    h, c = 1.6 * R, 0.09 * L
    outline = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -h], [-0.7 * c, 0.0, -h], [-c, 0.0, 0.0]])
    rv, rt = _plate(outline, 1, 0.008 * L)
    rudder = Part(rv, rt, RUDDER_RGBA, _vertex_normals(rv, rt))
    return GliderMesh(hull, wings, rudder, hinge, L, R)
