"""The fracture pattern's class: which fault surface the broken bonds lie on.

Input: the t = 0 midpoints of the broken bonds up to a stage, the t = 0 element positions and
the sample's vertical axis. Each candidate surface is fitted as the thinnest band around it
that holds BAND_SHARE of the breaks (localisation.py's exact slab search, in the coordinates
where the surface is a hyperplane), and scored by the share of the sample's elements inside
that band: a fault gives a small share, damage spread through the volume a share near
BAND_SHARE whatever the surface.

Candidates:
* "oblique plane": one plane;
* "cone": one cone about the vertical axis, (r, z) a line;
* "two end cones": cones from the two platens, mirrored about mid-height, (r, |z - z_mid|) a
  line (the classical hourglass or double cone of a compression test between rough platens);
* "crossing planes": two planes (conjugate faults): the thinnest plane band of half of the
  breaks, then that of half of the breaks outside it; the band is the union of the two planes'
  bands holding BAND_SHARE of the breaks.

Thresholds and why:
* BAND_SHARE = 0.75: a band of three quarters of the breaks cannot be thin around one branch
  of a two-part pattern (one of two end cones, one of two planes holds about half), so a
  one-part surface does not win on a two-part pattern, while a quarter of the breaks may lie
  off the fault (the scatter around it, early isolated breaks).
* DIFFUSE_SHARE = 0.4: breaks spread through the volume put BAND_SHARE of the elements in any
  band holding BAND_SHARE of them; below about half of that, the band is a zone, not the volume.
* TWO_PLANES_GAIN = 0.7: two planes have twice the freedom of one, so they are taken only when
  their band holds the breaks in under 0.7 times the elements of the best one-part surface,
  with their normals at least MIN_CROSSING_DEG = 30 degrees apart (else it is one plane,
  split).
The tests (reports/tests/test_pattern.py) give each class a synthetic break set and check
that each is told apart, and that swapped thresholds do not.
"""
import math

import numpy as np

from . import localisation as lo

BAND_SHARE = 0.75
DIFFUSE_SHARE = 0.4
TWO_PLANES_GAIN = 0.7
MIN_CROSSING_DEG = 30.0
CLASSES = ("oblique plane", "crossing planes", "cone", "two end cones", "diffuse")
SURFACE_OF = {"oblique plane": "plane", "cone": "cone", "two end cones": "two cones"}
PAPER_CLASS = {"cone-shaped": ("cone", "two end cones"), "oblique": ("oblique plane", "crossing planes")}


def _share_in(E, nrm, off, w):
    return float((np.abs(E @ nrm - off) <= w).mean())


def _two_planes(M, E, share):
    w1, o1, n1 = lo._half_band(M)
    rest = M[np.abs(M @ n1 - o1) > w1]
    if len(rest) < 10:
        return None
    w2, o2, n2 = lo._half_band(rest)
    d = np.minimum(np.abs(M @ n1 - o1), np.abs(M @ n2 - o2))
    w = float(np.quantile(d, share))
    de = np.minimum(np.abs(E @ n1 - o1), np.abs(E @ n2 - o2))
    angle = math.degrees(math.acos(min(1.0, abs(float(n1 @ n2)))))
    return {"element_share": float((de <= w).mean()), "w_m": w, "angle_deg": angle,
            "normals": [n1.tolist(), n2.tolist()]}


def classify(midpoints, elements, axis_xy, z_mid, band_share=BAND_SHARE, diffuse_share=DIFFUSE_SHARE,
             two_planes_gain=TWO_PLANES_GAIN, min_crossing_deg=MIN_CROSSING_DEG, max_points=20000):
    """dict: 'class' (one of CLASSES, or 'n/a' below 10 breaks), 'shares' (the element share of
    each candidate's band), 'angle_deg' (between the two planes), 'tilt_deg' (the one plane's
    normal from the vertical: 90 for a vertical plane). Deterministic."""
    M = np.asarray(midpoints, float)
    E = np.asarray(elements, float)
    if len(M) < 10:
        return {"class": "n/a", "shares": {}, "angle_deg": None, "tilt_deg": None}
    M = M[:: max(1, int(math.ceil(len(M) / max_points)))]
    shares, tilt = {}, None
    for cls, surface in SURFACE_OF.items():
        w, off, nrm = lo._half_band(lo.surface_coordinates(M, surface, axis_xy, z_mid), share=band_share)
        shares[cls] = _share_in(lo.surface_coordinates(E, surface, axis_xy, z_mid), nrm, off, w)
        if surface == "plane":
            tilt = math.degrees(math.acos(min(1.0, abs(float(nrm[2])))))
    two = _two_planes(M, E, band_share)
    shares["crossing planes"] = two["element_share"] if two else None
    best = min(SURFACE_OF, key=lambda c: shares[c])
    if two and two["angle_deg"] >= min_crossing_deg and two["element_share"] < two_planes_gain * shares[best]:
        best = "crossing planes"
    if shares[best] >= diffuse_share:
        best = "diffuse"
    return {"class": best, "shares": shares, "angle_deg": two["angle_deg"] if two else None, "tilt_deg": tilt}


def agrees_with_paper(cls, paper_pattern):
    """Whether a class is the paper's pattern ('cone-shaped' or 'oblique')."""
    return cls in PAPER_CLASS.get(paper_pattern, ())
