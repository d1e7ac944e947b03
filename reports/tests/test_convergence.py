"""The element-size section's fit and verdicts on data with known answers."""
import math
import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import convergence as cv  # noqa: E402

H3 = [1.0, 1 / 2, 1 / 3]
H4 = [1.0, 1 / 2, 1 / 3, 1 / 4]


def sizes(q, h=H3, sd=None, n=1):
    return [(x, y, sd, n) for x, y in zip(h, q)]


class Fit(unittest.TestCase):
    def test_three_sizes_give_the_exact_power_law(self):
        # Q0 + C h^p through three points is unique; 1e-9: the golden-section search's end
        for q0, c, p in ((3.0, 2.0, 1.5), (2.1e7, -3e6, 1.0), (0.006, 4e-4, 2.5), (1.0, 0.5, 0.4)):
            f = cv.fit_power(H3, [q0 + c * x ** p for x in H3])
            self.assertAlmostEqual(f[2], p, delta=1e-9 * max(1, p))
            self.assertAlmostEqual(f[0] / q0, 1.0, delta=1e-9)
            self.assertLess(f[3], 1e-18 * q0 * q0)

    def test_four_sizes_by_least_squares(self):
        rng = np.random.default_rng(3)
        q = [5.0 + 1.0 * x ** 2 for x in H4]
        f = cv.fit_power(H4, q)
        self.assertAlmostEqual(f[2], 2.0, delta=1e-8)
        self.assertAlmostEqual(f[0], 5.0, delta=1e-9)
        noisy = np.array(q) + rng.normal(0, 1e-3, 4)
        self.assertGreater(cv.fit_power(H4, noisy)[3], 0.0)  # one degree of freedom left: a residual

    def test_fewer_than_three_sizes_fit_nothing(self):
        self.assertIsNone(cv.fit_power([1.0, 0.5], [1.0, 2.0]))
        self.assertIsNone(cv.richardson(sizes([1.0, 2.0], H3[:2])))

    def test_draws_fit_like_single_series(self):
        q = np.array([[3 + 2 * x ** 1.5 for x in H3], [1 + 1 * x for x in H3]])
        q0, c, p, r = cv.fit_power(H3, q)
        self.assertAlmostEqual(p[0], 1.5, delta=1e-9)
        self.assertAlmostEqual(p[1], 1.0, delta=1e-9)
        self.assertAlmostEqual(q0[1], 1.0, delta=1e-9)


class Verdict(unittest.TestCase):
    def test_a_converging_quantity(self):
        r = cv.richardson(sizes([3 + 2 * x ** 1.5 for x in H3]), proxy_sd=[0.01] * 3)
        self.assertTrue(r["verdict"].startswith("converges, order 1.5"), r["verdict"])
        # the uncertainty of Q0 follows the scatter: with sd 0.01 on each point of a fit whose
        # extrapolation weights are of order 1-3, it lies between 0.01 and 0.2
        self.assertTrue(0.01 < r["u_Q0"] < 0.2, r["u_Q0"])
        self.assertAlmostEqual(r["coarse_vs_Q0"], 2 / 3, delta=1e-9)  # Q(r0) = 5 against Q0 = 3

    def test_changes_within_the_scatter(self):
        r = cv.richardson(sizes([5.0, 5.001, 4.999]), proxy_sd=[0.01] * 3)
        self.assertTrue(r["verdict"].startswith("converges: every refinement"), r["verdict"])

    def test_growing_changes_do_not_converge(self):
        r = cv.richardson(sizes([5.0, 6.0, 8.0]), proxy_sd=[0.01] * 3)
        self.assertTrue(r["verdict"].startswith("does not converge"), r["verdict"])

    def test_a_sign_change_cannot_tell(self):
        r = cv.richardson(sizes([5.0, 6.0, 5.0]), proxy_sd=[0.01] * 3)
        self.assertTrue(r["verdict"].startswith("cannot tell"), r["verdict"])

    def test_the_seed_scatter_is_the_standard_error_of_a_mean(self):
        vals = [(1.0, 5.0, 0.2, 4), (0.5, 4.0, 0.1, 4), (1 / 3, 3.8, None, 1)]
        s = cv.scatter(vals)
        self.assertAlmostEqual(s[0], 0.1, delta=1e-15)   # 0.2 / sqrt(4)
        self.assertAlmostEqual(s[1], 0.05, delta=1e-15)
        self.assertAlmostEqual(s[2], 0.1, delta=1e-15)   # one draw: the nearest size's sd
        self.assertEqual(cv.scatter([(1.0, 5.0, None, 1)]), [None])
        # one run (case A's stand-in) scatters by the seeds' sd, not by the error of their mean
        self.assertEqual(cv.one_run_sd(vals, 1.0), 0.2)
        self.assertEqual(cv.one_run_sd(vals, 0.25), 0.1)  # nearest in log h: r0/2

    def test_a_larger_scatter_gives_a_larger_uncertainty(self):
        q = [3 + 2 * x ** 1.5 for x in H3]
        u = [cv.richardson(sizes(q), proxy_sd=[s] * 3)["u_Q0"] for s in (0.001, 0.01, 0.05)]
        self.assertLess(u[0], u[1])
        self.assertLess(u[1], u[2])
        self.assertTrue(math.isfinite(u[2]))


class OrderAtTheSearchBound(unittest.TestCase):
    def test_a_drop_then_a_rise_within_the_scatter_is_no_power_law(self):
        # case B's share of bonds broken at the end of the drop: a significant fall from r0 to
        # r0/2, then a rise within the scatter; the best order sits at the search's end (8)
        f = cv.richardson([(1.0, 0.5128, 0.029, 5), (0.5, 0.4287, 0.027, 5), (1 / 3, 0.4712, None, 1)])
        self.assertGreaterEqual(f["p"], cv.P_GRID[-2])
        self.assertTrue(f["verdict"].startswith("cannot tell"), f["verdict"])
        self.assertIn("no power law fits", f["verdict"])


if __name__ == "__main__":
    unittest.main()
