"""The pattern classifier (rockdem_report/pattern.py) on synthetic break sets of known shape in
the paper's block: each of the five patterns gets its own class, and the classifier with its
thresholds swapped does not tell them apart (a negative control)."""
import math
import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import localisation as lo  # noqa: E402
from rockdem_report import pattern as pt  # noqa: E402

POS, _ = lo.fcc_block([15, 15, 37], 0.05)  # the paper's block, t = 0
LO, HI = POS.min(axis=0), POS.max(axis=0)
AXIS = (0.5 * (LO[0] + HI[0]), 0.5 * (LO[1] + HI[1]))
ZMID = 0.5 * (LO[2] + HI[2])
H = HI[2] - LO[2]
N, NOISE, BACKGROUND = 3000, 0.03, 0.1  # breaks; scatter about the surface (0.6 r0, m); share off it


def inside(P):
    return P[np.all((P >= LO) & (P <= HI), axis=1)]


def with_scatter(P, rng):
    P = P + rng.normal(0.0, NOISE, P.shape)
    bg = rng.uniform(LO, HI, (int(BACKGROUND * len(P)), 3))
    return inside(np.vstack([P, bg]))


def plane(rng, normal, n=N):
    normal = np.asarray(normal, float) / np.linalg.norm(normal)
    c = np.array([AXIS[0], AXIS[1], ZMID])
    P = rng.uniform(LO, HI, (20 * n, 3))
    P = inside(P - np.outer((P - c) @ normal, normal))
    return P[:n]


def cone_points(rng, r_of_z, z):
    a = rng.uniform(0.0, 2 * math.pi, len(z))
    r = r_of_z(z)
    return inside(np.c_[AXIS[0] + r * np.cos(a), AXIS[1] + r * np.sin(a), z])


def synthetic(kind, seed=1):
    rng = np.random.default_rng(seed)
    if kind == "oblique plane":  # a shear fault at 60 degrees from the horizontal
        P = plane(rng, (math.sin(math.radians(60)), 0.0, math.cos(math.radians(60))))
    elif kind == "crossing planes":  # conjugate faults, +-60 degrees
        s, c = math.sin(math.radians(60)), math.cos(math.radians(60))
        P = np.vstack([plane(rng, (s, 0.0, c), N // 2), plane(rng, (-s, 0.0, c), N // 2)])
    elif kind == "cone":  # one cone from the bottom platen's edge to near the top
        P = cone_points(rng, lambda z: 0.45 * (1.0 - (z - LO[2]) / H) + 0.03, rng.uniform(LO[2], HI[2], N))
    elif kind == "two end cones":  # cones from both platens' edges towards the middle
        d = rng.uniform(0.0, 0.45 * H, N)  # distance from the nearer platen
        z = np.where(rng.uniform(size=N) < 0.5, LO[2] + d, HI[2] - d)
        P = cone_points(rng, lambda zz: 0.45 * (1.0 - np.minimum(zz - LO[2], HI[2] - zz) / (0.5 * H)) + 0.03, z)
    elif kind == "diffuse":
        return rng.uniform(LO, HI, (N, 3))
    return with_scatter(P, rng)


class Classes(unittest.TestCase):
    def test_each_pattern_gets_its_own_class(self):
        for kind in ("oblique plane", "crossing planes", "cone", "two end cones", "diffuse"):
            for seed in (1, 2):
                with self.subTest(kind=kind, seed=seed):
                    got = pt.classify(synthetic(kind, seed), POS, AXIS, ZMID)
                    self.assertEqual(got["class"], kind, got["shares"])

    def test_the_oblique_plane_tilt_is_measured(self):
        # the plane's normal is 60 degrees from the vertical; the fit within 3 degrees (the
        # scatter of 0.6 r0 over a fault ~1 m across tilts a fitted plane by ~1 degree)
        got = pt.classify(synthetic("oblique plane"), POS, AXIS, ZMID)
        self.assertLess(abs(got["tilt_deg"] - 60.0), 3.0)

    def test_crossing_planes_are_measured_apart(self):
        # normals at +-60 degrees from the vertical in the x-z plane: 60 degrees apart
        got = pt.classify(synthetic("crossing planes"), POS, AXIS, ZMID)
        self.assertLess(abs(got["angle_deg"] - 60.0), 5.0)

    def test_swapped_thresholds_cannot_tell_the_patterns_apart(self):
        # negative control: the band's share and the diffuse share exchanged, and the two-plane
        # gain with the crossing angle's scale (0.7 <-> 30 deg as 30 and 0.7 deg): a
        # classifier tuned this way must misname at least one pattern
        kinds = ("oblique plane", "crossing planes", "cone", "two end cones", "diffuse")
        wrong = [k for k in kinds
                 if pt.classify(synthetic(k), POS, AXIS, ZMID, band_share=pt.DIFFUSE_SHARE,
                                diffuse_share=pt.BAND_SHARE)["class"] != k]
        self.assertTrue(wrong)
        wrong = [k for k in kinds
                 if pt.classify(synthetic(k), POS, AXIS, ZMID, two_planes_gain=pt.MIN_CROSSING_DEG,
                                min_crossing_deg=pt.TWO_PLANES_GAIN)["class"] != k]
        self.assertTrue(wrong)

    def test_too_few_breaks_have_no_class(self):
        self.assertEqual(pt.classify(synthetic("diffuse")[:5], POS, AXIS, ZMID)["class"], "n/a")


if __name__ == "__main__":
    unittest.main()
