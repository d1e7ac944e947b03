"""Unit tests of the report's computations on synthetic inputs with known answers."""
import math
import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import analysis as an  # noqa: E402


def synthetic_curve(E=2.0e7, e_peak=0.0057, e_end=0.01, n=2001, drop_width=4e-5, noise=0.0, seed=1):
    """Linear to a peak at e_peak, then a linear fall to zero over drop_width, then zero."""
    e = np.linspace(0.0, e_end, n)
    s = E * e
    s_pk = E * e_peak
    after = e > e_peak
    s[after] = np.maximum(0.0, s_pk * (1.0 - (e[after] - e_peak) / drop_width))
    if noise:
        s = s + np.random.default_rng(seed).normal(0.0, noise, n)
    return e, s


class ModulusFit(unittest.TestCase):
    def test_recovers_known_modulus_within_0p1_percent(self):
        e, s = synthetic_curve(E=2.0e7, noise=20.0)
        E, _, n = an.fit_modulus(e, s)
        self.assertGreater(n, 10)
        self.assertTrue(an.within_rel(E, 2.0e7, 1e-3), E)

    def test_negative_control_one_percent_softer_is_rejected(self):
        e, s = synthetic_curve(E=0.99 * 2.0e7, noise=20.0)
        E, _, _ = an.fit_modulus(e, s)
        self.assertFalse(an.within_rel(E, 2.0e7, 1e-3), E)
        self.assertTrue(an.within_rel(E, 0.99 * 2.0e7, 1e-3), E)

    def test_intercept_does_not_bias_slope(self):
        e, s = synthetic_curve(E=3.0e7)
        E, c, _ = an.fit_modulus(e, s + 500.0)
        self.assertAlmostEqual(E / 3.0e7, 1.0, places=9)
        self.assertAlmostEqual(c, 500.0, places=3)

    def test_uses_only_10_to_50_percent_of_peak(self):
        # a curve that stiffens above 50% of the peak must not change the fit
        e = np.linspace(0, 0.01, 1001)
        s = 2.0e7 * e
        s[e > 0.008] = 2.0e7 * 0.008 + 6.0e7 * (e[e > 0.008] - 0.008)  # above 50% of the peak
        E, _, _ = an.fit_modulus(e, s)
        self.assertTrue(an.within_rel(E, 2.0e7, 1e-9), E)


class PeakAndDrop(unittest.TestCase):
    def test_peak_and_drop(self):
        e, s = synthetic_curve(e_peak=0.0057, drop_width=4e-5, n=100001)
        k, ep, sp = an.peak(e, s)
        self.assertAlmostEqual(ep, 0.0057, delta=1e-7)
        self.assertAlmostEqual(sp, 2.0e7 * 0.0057, delta=2.0e7 * 1e-7)
        # half the peak is reached half-way down the linear fall
        self.assertAlmostEqual(an.strain_at_drop(e, s), 0.0057 + 2e-5, delta=2e-7)
        self.assertAlmostEqual(an.first_below_after_peak(e, s, 0.1)[1], 0.0057 + 0.9 * 4e-5, delta=2e-7)

    def test_no_drop(self):
        e = np.linspace(0, 0.002, 100)
        self.assertIsNone(an.strain_at_drop(e, 2e7 * e))

    def test_window_max(self):
        x = np.arange(10.0)
        self.assertEqual(an.max_in_window(x, x ** 2, 2, 4), 16.0)
        self.assertIsNone(an.max_in_window(x, x, 20, 30))

    def test_central_span(self):
        v = np.linspace(0, 1, 100001)
        lo, hi = an.central_span(v, 0.9)
        self.assertAlmostEqual(lo, 0.05, places=6)
        self.assertAlmostEqual(hi, 0.95, places=6)


class Pattern(unittest.TestCase):
    def test_end_fractions(self):
        pts = np.c_[np.zeros(6), np.zeros(6), [0.1, 0.2, 0.5, 0.8, 0.9, 0.95]]
        self.assertEqual(an.end_fractions(pts, 0, 1), (2 / 6, 1 / 6, 3 / 6))


class Correlation(unittest.TestCase):
    def test_known_values(self):
        x = np.arange(100.0)
        self.assertAlmostEqual(an.pearson(x, -3 * x + 2), -1.0, places=12)
        self.assertAlmostEqual(an.spearman(x, -np.exp(x / 10)), -1.0, places=12)
        rng = np.random.default_rng(0)
        a, b = rng.normal(size=(2, 20000))
        rho = 0.6
        y = rho * a + math.sqrt(1 - rho ** 2) * b
        self.assertAlmostEqual(an.pearson(a, y), rho, delta=0.02)
        self.assertAlmostEqual(an.pearson(a, -y), -rho, delta=0.02)

    def test_ranks_with_ties(self):
        np.testing.assert_array_equal(an.ranks([10, 20, 20, 5]), [2, 3.5, 3.5, 1])


class Deviation(unittest.TestCase):
    def test_kinds(self):
        self.assertEqual(an.deviation(2.2e7, {"kind": "value", "value": 2.0e7}), "+10.0%")
        self.assertEqual(an.deviation(25, {"kind": "range", "value": [20, 30]}), "inside")
        self.assertIn("below", an.deviation(10, {"kind": "range", "value": [20, 30]}))
        self.assertTrue(an.deviation(0.04, {"kind": "upper_bound", "value": 0.05}).startswith("within"))
        self.assertIn("log10 +0.00", an.deviation(1e5, {"kind": "order_of_magnitude", "value": 1e5}))

    def test_mean_std(self):
        m, s, n = an.mean_std([1.0, 2.0, 3.0, None])
        self.assertEqual((m, s, n), (2.0, 1.0, 3))


if __name__ == "__main__":
    unittest.main()
