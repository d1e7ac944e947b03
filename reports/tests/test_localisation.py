"""Unit tests of the localisation numbers (rockdem_report/localisation.py) on inputs with
known answers."""
import math
import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import localisation as lo  # noqa: E402


class Block(unittest.TestCase):
    def test_paper_block_has_the_papers_counts_and_bonds_at_2_r0(self):
        # the paper: 4163 elements; MODEL.md: 22,372 bonds, all at the fcc distance 2 r0
        pos, bonds = lo.fcc_block([15, 15, 37], 0.05)
        self.assertEqual(len(pos), 4163)
        self.assertEqual(len(bonds), 22372)
        length = np.linalg.norm(pos[bonds[:, 1]] - pos[bonds[:, 0]], axis=1)
        self.assertLess(np.abs(length - 0.1).max(), 1e-12)  # round-off of h = r0 sqrt(2)
        self.assertEqual(np.bincount(bonds.ravel()).max(), 12)  # fcc coordination
        self.assertTrue((bonds[:, 0] < bonds[:, 1]).all())
        key = bonds[:, 0] * len(pos) + bonds[:, 1]
        self.assertTrue((np.diff(key) > 0).all())  # sorted, no pair twice

    def test_bond_indices_find_each_bond_either_way_round_and_no_other_pair(self):
        pos, bonds = lo.fcc_block([3, 3, 5], 0.05)
        k = np.arange(len(bonds))
        np.testing.assert_array_equal(lo.bond_indices(bonds, len(pos), bonds[:, 1], bonds[:, 0]), k)
        far = np.array([0]), np.array([len(pos) - 1])  # opposite corners: no bond
        self.assertEqual(lo.bond_indices(bonds, len(pos), *far)[0], -1)


class UnitsAndDamage(unittest.TestCase):
    chain = np.c_[np.arange(9), np.arange(1, 10)]  # 10 elements, bonds (k, k + 1)

    def test_one_cut_makes_two_units_of_five(self):
        intact = np.ones(9, bool)
        intact[4] = False
        self.assertEqual(lo.unit_numbers(lo.units(10, self.chain, intact)), (2, 0.5))

    def test_units_of_four_or_fewer_are_not_counted(self):
        intact = np.ones(9, bool)
        intact[[2, 7]] = False  # sizes 3, 5, 2
        self.assertEqual(lo.unit_numbers(lo.units(10, self.chain, intact)), (1, 0.5))

    def test_negative_control_all_intact_is_one_unit(self):
        self.assertEqual(lo.unit_numbers(lo.units(10, self.chain, np.ones(9, bool))), (1, 1.0))

    def test_damage_is_the_share_of_each_elements_bonds_broken(self):
        broken = np.zeros(9, bool)
        broken[0] = True  # element 0 loses its only bond, element 1 one of two
        d = lo.damage(10, self.chain, broken)
        np.testing.assert_array_equal(d[:3], [1.0, 0.5, 0.0])
        # histogram: 8 undamaged, element 1 in (1/4, 1/2], element 0 in (3/4, 1]
        self.assertEqual(lo.damage_histogram(d), [0.8, 0.0, 0.1, 0.0, 0.1])


class FaultBand(unittest.TestCase):
    rng = np.random.default_rng(7)
    elements = rng.random((4000, 3))  # a unit cube of elements, axis (0.5, 0.5), mid-height 0.5

    def band(self, pts):
        return lo.fault_band(pts, self.elements, (0.5, 0.5), 0.5)

    def test_breaks_spread_through_the_volume_give_a_band_holding_half_the_elements(self):
        # uniform breaks: any band holding half of them holds about half of the volume; the
        # search picks the thinnest, so a little less; 0.5 - 0.1 allows for that and for the
        # sampling of 2000 points (1/sqrt(2000) ~ 0.02)
        b = self.band(self.rng.random((2000, 3)))
        self.assertGreater(b["element_share"], 0.4)
        self.assertLessEqual(b["element_share"], 0.55)

    def test_an_oblique_plane_in_clutter_is_found_thin_and_tilted(self):
        # 70% of the breaks within +-0.01 of z = 0.5 + 0.6 (x - 0.5), 30% anywhere: half of them
        # lie inside the plane's band, whose half-width is then below 0.01 (0.01 x 5/7 for
        # uniform scatter across it), and which holds 2 x 0.01 x sqrt(1 + 0.36) ~ 2.3% of the cube
        n = 2000
        xy = self.rng.random((n, 2))
        z = 0.5 + 0.6 * (xy[:, 0] - 0.5) + self.rng.uniform(-0.01, 0.01, n)
        P = np.c_[xy, z]
        P[: int(0.3 * n)] = self.rng.random((int(0.3 * n), 3))
        b = self.band(P)
        self.assertEqual(b["surface"], "plane")
        self.assertLess(b["w50_m"], 0.01)
        self.assertLess(b["element_share"], 0.03)
        nrm = b["per_surface"]["plane"]["normal"]
        tilt = math.degrees(math.acos(abs(nrm[2])))
        self.assertAlmostEqual(tilt, math.degrees(math.atan(0.6)), delta=1.0)  # 31.0 deg

    def test_two_end_cones_give_a_thin_band(self):
        # r = 0.1 + 0.6 |z - 0.5|: an hourglass of two cones opening towards the platens. Each
        # cone holds half of the breaks, so one cone's band is as good a "band holding half"
        # as the pair's (and thinner in volume): either surface, a band no wider than the
        # scatter (+-0.005) and a small share of the cube (a cone's band: ~2 x 0.005 x its area)
        n = 2000
        z = self.rng.random(n)
        r = 0.1 + 0.6 * np.abs(z - 0.5) + self.rng.uniform(-0.005, 0.005, n)
        t = self.rng.uniform(0, 2 * math.pi, n)
        b = self.band(np.c_[0.5 + r * np.cos(t), 0.5 + r * np.sin(t), z])
        self.assertIn(b["surface"], ("cone", "two cones"))
        self.assertLess(b["w50_m"], 0.005)
        self.assertLess(b["element_share"], 0.03)
        self.assertLess(b["per_surface"]["two cones"]["w50_m"], 0.005)
        self.assertGreater(b["per_surface"]["plane"]["w50_m"], 0.05)  # no plane fits it

    def test_negative_control_a_single_cone_is_not_taken_for_two(self):
        n = 2000
        z = self.rng.random(n)
        r = 0.05 + 0.4 * z + self.rng.uniform(-0.005, 0.005, n)
        t = self.rng.uniform(0, 2 * math.pi, n)
        b = self.band(np.c_[0.5 + r * np.cos(t), 0.5 + r * np.sin(t), z])
        self.assertEqual(b["surface"], "cone")
        self.assertLess(b["w50_m"], 0.005)

    def test_the_same_input_gives_the_same_answer(self):
        P = self.rng.random((500, 3))
        self.assertEqual(self.band(P)["w50_m"], self.band(P)["w50_m"])


class Stages(unittest.TestCase):
    def test_stage_steps_are_the_states_just_after_the_kth_break(self):
        # breaks.csv's step n is the step from n to n + 1: the k-th break is in the state n + 1
        s = lo.stage_steps(np.arange(100, 0, -1), drop_end_step=70, final_step=500)
        self.assertEqual([x[1] for x in s], [6, 21, 51, 70, 500])

    def test_stage_numbers_on_a_cut_block(self):
        # a [5, 5, 11] block with every bond between its layers 4 and 5 broken: two units, and
        # every broken bond's midpoint on one horizontal plane
        pos, bonds = lo.fcc_block([5, 5, 11], 0.05)
        zc = 0.5 * (pos[:, 2].min() + pos[:, 2].max())
        cut = np.nonzero((pos[bonds[:, 0], 2] < zc) != (pos[bonds[:, 1], 2] < zc))[0]
        steps = np.arange(len(cut))
        st = lo.stage_numbers(pos, bonds, cut, steps, step=len(cut), r0=0.05)
        below = int((pos[:, 2] < zc).sum())
        self.assertEqual(st["units"], 2)
        self.assertAlmostEqual(st["largest_share"], max(below, len(pos) - below) / len(pos))
        self.assertEqual(st["band"]["surface"], "plane")
        self.assertLess(st["w50_r0"], 1e-9)  # every midpoint on the plane z = zc
        # a stage before any break: one unit, nothing damaged
        st0 = lo.stage_numbers(pos, bonds, cut, steps, step=0, r0=0.05)
        self.assertEqual((st0["units"], st0["largest_share"], st0["damage_histogram"][0]), (1, 1.0, 1.0))


if __name__ == "__main__":
    unittest.main()
