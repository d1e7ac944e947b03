"""Localisation of the fracture, stage by stage (report section 3 and the sweep table).

From `breaks.csv` (step, i, j of every break) and the t = 0 block (its fcc sites and bonds,
rebuilt here from the case's grid and radius as lib/src/model/sample.cpp builds them), at a stage of
the fracture (the breaks up to a step):

* units: connected sets of elements over the bonds still intact; the number of units of more
  than four elements (the Fig. 3 analogue's units) and the largest unit's share of the elements;
* damage: each element's share of its t = 0 bonds broken, as a histogram;
* band: a fault surface fitted to the broken bonds' t = 0 midpoints (a plane, a cone about the
  sample's vertical axis, or two end cones mirrored about mid-height), the half-width of the
  thinnest band around it that holds half of the breaks, and the share of the sample's
  elements inside that band: near 1/2 for damage spread through the volume, small for a fault.
"""
import math

import numpy as np

DAMAGE_BINS = (0.0, 0.25, 0.5, 0.75, 1.0)  # histogram edges: 0, (0, 1/4], (1/4, 1/2], ...
MIN_UNIT = 5                               # "units of more than four elements" (Fig. 3)
SURFACES = ("plane", "cone", "two cones")


# ---------------------------------------------------------------- the t = 0 block

def fcc_block(grid, r0):
    """Sites with even index sum on a grid of spacing r0 sqrt(2), in the order of
    lib/src/model/sample.cpp (x fastest, then y, then z), and the nearest-neighbour bonds (i < j,
    sorted). Returns (positions (n, 3), bonds (m, 2))."""
    nx, ny, nz = (int(g) for g in grid)
    h = r0 * math.sqrt(2.0)
    c, b, a = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    a, b, c = a.ravel(), b.ravel(), c.ravel()
    keep = (a + b + c) % 2 == 0
    a, b, c = a[keep], b[keep], c[keep]
    index = -np.ones((nz, ny, nx), int)
    index[c, b, a] = np.arange(len(a))
    pos = np.c_[a * h, b * h, c * h].astype(float)
    bonds = []
    for o in ((1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)):
        a2, b2, c2 = a + o[0], b + o[1], c + o[2]
        ok = (a2 >= 0) & (b2 >= 0) & (c2 >= 0) & (a2 < nx) & (b2 < ny) & (c2 < nz)
        i = np.arange(len(a))[ok]
        j = index[c2[ok], b2[ok], a2[ok]]
        bonds.append(np.c_[np.minimum(i, j), np.maximum(i, j)])
    bonds = np.concatenate(bonds)
    bonds = bonds[np.lexsort((bonds[:, 1], bonds[:, 0]))]
    return pos, bonds


def bond_indices(bonds, n, i, j):
    """Index in `bonds` (sorted, i < j) of each pair (i, j); -1 where a pair is no bond."""
    key = bonds[:, 0].astype(np.int64) * n + bonds[:, 1]
    q = np.minimum(i, j).astype(np.int64) * n + np.maximum(i, j)
    k = np.clip(np.searchsorted(key, q), 0, len(key) - 1)
    return np.where(key[k] == q, k, -1)


# ---------------------------------------------------------------- units and damage

def units(n, bonds, intact):
    """Label (0 .. units - 1) of each element's connected set over the intact bonds."""
    parent = np.arange(n)

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, j in bonds[np.asarray(intact, bool)]:
        ri, rj = root(i), root(j)
        if ri != rj:
            parent[max(ri, rj)] = min(ri, rj)
    roots = np.array([root(a) for a in range(n)])
    return np.unique(roots, return_inverse=True)[1]


def unit_numbers(labels, min_size=MIN_UNIT):
    """(number of units of at least min_size elements, largest unit's share of the elements)."""
    sizes = np.bincount(labels)
    return int((sizes >= min_size).sum()), float(sizes.max() / len(labels))


def damage(n, bonds, broken):
    """Each element's share of its t = 0 bonds that are broken (0 for an element with none)."""
    broken = np.asarray(broken, bool)
    total = np.bincount(bonds.ravel(), minlength=n).astype(float)
    lost = np.bincount(bonds[broken].ravel(), minlength=n).astype(float)
    return np.divide(lost, total, out=np.zeros(n), where=total > 0)


def damage_histogram(d, edges=DAMAGE_BINS):
    """Shares of the elements with damage exactly 0, then in (edges[k], edges[k + 1]]."""
    d = np.asarray(d, float)
    out = [float((d == 0).mean())]
    for lo, hi in zip(edges[:-1], edges[1:]):
        out.append(float(((d > lo) & (d <= hi)).mean()))
    return out


# ---------------------------------------------------------------- fault surface and band

def _directions(dim, count):
    """Unit normals spread over the half circle (dim 2) or the upper half sphere (dim 3,
    a Fibonacci lattice)."""
    k = np.arange(count) + 0.5
    if dim == 2:
        a = np.pi * k / count
        return np.c_[np.cos(a), np.sin(a)]
    z = k / count
    phi = k * math.pi * (3.0 - math.sqrt(5.0))
    r = np.sqrt(1.0 - z * z)
    return np.c_[r * np.cos(phi), r * np.sin(phi), z]


def _thinnest_along(Q, normals, h):
    """For each normal, the thinnest slab across it holding h of the points, exactly (a
    sliding window over the sorted projections). Returns (half-widths, mid-offsets)."""
    proj = np.sort(Q @ normals.T, axis=0)
    widths = proj[h - 1:] - proj[: len(Q) - h + 1]
    k = np.argmin(widths, axis=0)
    m = np.arange(normals.shape[0])
    return 0.5 * widths[k, m], 0.5 * (proj[k, m] + proj[k + h - 1, m])


def _half_band(Q, directions=256, refine=3, iters=20, share=0.5):
    """The thinnest band around a hyperplane of Q's space (a line in 2-D, a plane in 3-D)
    holding a share (default half) of the points: the exact thinnest slab for each of
    `directions` normals, then, from the best `refine`, normals re-fitted (total least
    squares) to the points in the slab while that makes it thinner. Deterministic. Returns
    (half-width, offset, normal): the band is |Q . normal - offset| <= half-width."""
    n, dim = Q.shape
    h = min(n, max(2, int(math.ceil(share * n)))) if share != 0.5 else (n + 1) // 2
    N = _directions(dim, directions)
    w, off = _thinnest_along(Q, N, h)
    best = (math.inf, None, None)
    for k in np.argsort(w)[:refine]:
        cw, co, cn = float(w[k]), float(off[k]), N[k]
        for _ in range(iters):
            inside = Q[np.abs(Q @ cn - co) <= cw]
            c = inside.mean(axis=0)
            nn = np.linalg.eigh((inside - c).T @ (inside - c))[1][:, 0]
            nw, no = _thinnest_along(Q, nn[None, :], h)
            if not nw[0] < cw:
                break
            cw, co, cn = float(nw[0]), float(no[0]), nn
        if cw < best[0]:
            best = (cw, co, cn)
    return best


def surface_coordinates(P, surface, axis_xy, z_mid):
    """The points in the coordinates where the surface is a hyperplane: the points themselves
    for a plane; (r, z) about the vertical axis for a cone (its distance in that half-plane
    is the distance to the cone); (r, |z - z_mid|) for two end cones mirrored about mid-height."""
    P = np.asarray(P, float)
    if surface == "plane":
        return P
    r = np.hypot(P[:, 0] - axis_xy[0], P[:, 1] - axis_xy[1])
    z = P[:, 2] if surface == "cone" else np.abs(P[:, 2] - z_mid)
    return np.c_[r, z]


def fault_band(midpoints, elements, axis_xy, z_mid, max_points=20000):
    """The thinnest band holding half of the midpoints over the three surfaces: dict with the
    surface, its half-width w50 (m), the share of the elements (t = 0 positions) inside it,
    and the same per surface; None for fewer than 10 points. More than max_points midpoints
    are thinned to every k-th (in their order) for the fit. Deterministic."""
    M = np.asarray(midpoints, float)
    if len(M) < 10:
        return None
    M = M[:: max(1, int(math.ceil(len(M) / max_points)))]
    per = {}
    for s in SURFACES:
        w, off, nrm = _half_band(surface_coordinates(M, s, axis_xy, z_mid))
        E = surface_coordinates(elements, s, axis_xy, z_mid)
        per[s] = {"w50_m": w, "element_share": float((np.abs(E @ nrm - off) <= w).mean()),
                  "offset": off, "normal": nrm}
    best = min(SURFACES, key=lambda s: per[s]["element_share"])
    return {"surface": best, "w50_m": per[best]["w50_m"],
            "element_share": per[best]["element_share"], "per_surface": per}


# ---------------------------------------------------------------- stages

STAGE_FRACTIONS = (0.05, 0.2, 0.5)
STAGE_LABELS = tuple(f"{q:.0%} of breaks" for q in STAGE_FRACTIONS) + ("end of drop", "end of run")


def stage_steps(break_steps, drop_end_step, final_step):
    """[(label, step)] of the stages, each the step count of the state it is (as in
    stress_strain.csv; a break of breaks.csv's step n happens in the step from n to n + 1):
    after the first 5, 20 and 50% of the breaks, at the end of the drop (when known) and at
    the end of the run."""
    s = np.sort(np.asarray(break_steps))
    out = []
    if len(s):
        for label, q in zip(STAGE_LABELS, STAGE_FRACTIONS):
            out.append((label, int(s[max(0, int(math.ceil(q * len(s))) - 1)]) + 1))
    if drop_end_step is not None:
        out.append((STAGE_LABELS[3], int(drop_end_step)))
    out.append((STAGE_LABELS[4], int(final_step)))
    return out


def stage_numbers(pos, bonds, bond_of_break, break_steps, step, r0):
    """Localisation numbers of the state after `step` steps, i.e. with the breaks of
    breaks.csv's steps before it (see the module's docstring)."""
    n = len(pos)
    sel = (np.asarray(break_steps) < step) & (bond_of_break >= 0)
    broken = np.zeros(len(bonds), bool)
    broken[bond_of_break[sel]] = True
    nu, largest = unit_numbers(units(n, bonds, ~broken))
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    axis = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]))
    mids = 0.5 * (pos[bonds[broken, 0]] + pos[bonds[broken, 1]])
    band = fault_band(mids, pos, axis, 0.5 * (lo[2] + hi[2]))
    return {"step": int(step), "breaks": int(broken.sum()), "units": nu, "largest_share": largest,
            "damage_histogram": damage_histogram(damage(n, bonds, broken)),
            "band": band, "w50_r0": band["w50_m"] / r0 if band else None}
