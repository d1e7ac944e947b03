"""The element-size section's judgement on sequences with known answers: Roache's grid
convergence index recovers a known order and limit, claims nothing for a sequence that is not
monotone or whose changes the scatter swamps, and the plotted fit never leaves the sizes run."""
import json
import math
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import convergence as cv  # noqa: E402

H3 = [1.0, 1 / 2, 1 / 3]          # the family's ratios 2 and 1.5: non-constant
H4 = [1.0, 1 / 2, 1 / 3, 1 / 4]
HC = [1.0, 1 / 2, 1 / 4]          # constant ratio 2


def sizes(q, h=H3, sd=None, n=1):
    return [(x, y, sd, n) for x, y in zip(h, q)]


def law(q0, c, p, h):
    return [q0 + c * x ** p for x in h]


class ObservedOrder(unittest.TestCase):
    def test_a_power_law_gives_its_order_and_limit(self):
        # exact data: the bisection ends at 2^-64 of the bracket, so 1e-9 is its rounding only
        for h in (H3, HC, H4[1:]):
            for q0, c, p in ((3.0, 2.0, 1.5), (2.1e7, -3e6, 0.8), (0.006, 4e-4, 2.5), (1.0, 0.5, 0.4)):
                q = law(q0, c, p, h)
                self.assertAlmostEqual(cv.observed_order(h, q), p, delta=1e-9 * max(1, p))
                limit, u = cv.gci(h, q, p)
                self.assertAlmostEqual(limit / q0, 1.0, delta=1e-9)
                # the GCI band is the safety factor times the distance of the finest value to the limit
                self.assertAlmostEqual(u, cv.FS * abs(q[-1] - q0), delta=1e-9 * abs(q0))

    def test_the_constant_ratio_form_is_roaches(self):
        # r = 2: p = ln(eps32 / eps21) / ln 2 and the limit Q1 + (Q1 - Q2) / (2^p - 1)
        q = [10.0, 7.0, 6.0]
        p = math.log(3.0 / 1.0) / math.log(2.0)
        self.assertAlmostEqual(cv.observed_order(HC, q), p, delta=1e-12)
        self.assertAlmostEqual(cv.gci(HC, q, p)[0], 6.0 + (6.0 - 7.0) / (2 ** p - 1), delta=1e-12)

    def test_no_order_through_an_oscillation_or_growing_changes(self):
        self.assertTrue(math.isnan(cv.observed_order(H3, [5.0, 6.0, 5.5])))   # opposite signs
        self.assertTrue(math.isnan(cv.observed_order(H3, [5.0, 6.0, 8.0])))   # the changes grow
        self.assertTrue(math.isnan(cv.observed_order(H3, [5.0, 5.0, 5.0])))   # no change at all
        # shrinking, but not faster than the step in log h (ratio 1/1 at ratios 2 and 1.5 is a
        # change per log h that grows): still no positive order
        self.assertTrue(math.isnan(cv.observed_order(H3, [5.0, 6.0, 7.0])))

    def test_draws_give_orders_row_by_row(self):
        q = np.array([law(3, 2, 1.5, H3), law(1, 1, 1.0, H3), [5.0, 6.0, 5.5]])
        p = cv.observed_order(H3, q)
        self.assertAlmostEqual(p[0], 1.5, delta=1e-9)
        self.assertAlmostEqual(p[1], 1.0, delta=1e-9)
        self.assertTrue(math.isnan(p[2]))


class Assess(unittest.TestCase):
    def test_a_converging_quantity_gets_its_order_and_limit(self):
        a = cv.assess(sizes(law(3, 2, 1.5, H4), H4), proxy_sd=[1e-4] * 4)
        self.assertEqual(a["kind"], "order", a["words"])
        self.assertAlmostEqual(a["p"], 1.5, delta=1e-9)
        self.assertAlmostEqual(a["limit"], 3.0, delta=1e-9)
        # sd 1e-4 on changes of ~0.1: the order moves by of order 1e-3, far below P_SPREAD
        self.assertLess(a["u_p"], 0.05)
        self.assertTrue(a["words"].startswith("converges, order 1.5"), a["words"])

    def test_a_non_monotone_sequence_gets_no_order(self):
        for q in ([5.0, 6.0, 5.0], [5.0, 6.0, 5.0, 6.0], [1.0, 0.5, 0.8, 0.6]):
            a = cv.assess(sizes(q, H4[:len(q)]), proxy_sd=[0.01] * len(q))
            self.assertEqual(a["kind"], "oscillates", (q, a["words"]))
            self.assertNotIn("limit", a)

    def test_changes_within_the_scatter_get_no_order(self):
        a = cv.assess(sizes(law(3, 0.01, 1.5, H3)), proxy_sd=[0.05] * 3)
        self.assertEqual(a["kind"], "flat", a["words"])
        self.assertNotIn("limit", a)
        # resolved first, swamped last: settles, no order
        a = cv.assess(sizes([5.0, 4.0, 3.99]), proxy_sd=[0.05] * 3)
        self.assertEqual(a["kind"], "settles", a["words"])
        self.assertTrue(a["words"].startswith("falls on refinement"), a["words"])

    def test_growing_changes_have_no_limit(self):
        a = cv.assess(sizes([93.0, 552.0, 1365.0, 2751.0], H4), proxy_sd=[5.0] * 4)  # units of case A
        self.assertEqual(a["kind"], "grows", a["words"])
        self.assertLess(a["slope"], -2.0)
        self.assertNotIn("limit", a)

    def test_a_scatter_that_moves_the_order_claims_none(self):
        q = law(3, 2, 1.5, H3)
        a = cv.assess(sizes(q), proxy_sd=[0.25] * 3)  # changes ~ 1, scatter 0.25: resolved only barely
        self.assertIn(a["kind"], ("approaches", "settles", "flat"), a["words"])
        self.assertNotIn("limit", a)

    def test_an_order_that_drifts_between_triples_is_not_claimed(self):
        # order 1.49 through the coarser three sizes, 1.00 through the finer three: a third apart,
        # so the finest sizes are not in the asymptotic range
        q = [10.0, 6.0, 5.0, 4.5]
        self.assertAlmostEqual(cv.observed_order(H4[:3], q[:3]), 1.4946, delta=1e-4)
        a = cv.assess(sizes(q, H4), proxy_sd=[1e-6] * 4)
        self.assertEqual(a["kind"], "approaches", a["words"])
        self.assertIn("asymptotic range", a["words"])

    def test_the_seed_scatter_is_the_standard_error_of_a_mean(self):
        vals = [(1.0, 5.0, 0.2, 4), (0.5, 4.0, 0.1, 4), (1 / 3, 3.8, None, 1)]
        s = cv.scatter(vals)
        self.assertAlmostEqual(s[0], 0.1, delta=1e-15)   # 0.2 / sqrt(4)
        self.assertAlmostEqual(s[1], 0.05, delta=1e-15)
        self.assertAlmostEqual(s[2], 0.1, delta=1e-15)   # one draw: the nearest size's sd
        self.assertEqual(cv.scatter([(1.0, 5.0, None, 1)]), [None])
        self.assertEqual(cv.one_run_sd(vals, 1.0), 0.2)
        self.assertEqual(cv.one_run_sd(vals, 0.25), 0.1)  # nearest in log h: r0/2

    def test_fewer_than_three_sizes_say_so(self):
        self.assertEqual(cv.assess(sizes([1.0, 2.0], H3[:2]))["kind"], "few")


class FitRange(unittest.TestCase):
    def test_the_plotted_fit_stays_within_the_sizes_and_values_run(self):
        for h in (H3, H4, HC):
            for q0, c, p in ((3.0, 2.0, 1.5), (2.1e7, 5e6, 0.8), (0.4, 0.2, 2.5)):
                q = law(q0, c, p, h)
                a = cv.assess(sizes(q, h), proxy_sd=[1e-9 * abs(q0)] * len(h))
                hh, qq = cv.fit_curve(a)
                self.assertGreaterEqual(hh.min(), min(h))
                self.assertLessEqual(hh.max(), max(h))
                self.assertTrue((qq >= min(q) - 1e-12 * abs(q0)).all() and (qq <= max(q) + 1e-12 * abs(q0)).all())
                self.assertAlmostEqual(qq[0], q[-1], delta=1e-9 * abs(q0))  # through the finest value

    def test_no_curve_without_a_claimed_order(self):
        self.assertIsNone(cv.fit_curve(cv.assess(sizes([5.0, 6.0, 5.0]), proxy_sd=[0.01] * 3)))

    def test_the_committed_data_are_drawn_within_their_range(self):
        # every panel of the committed family: fitted curves inside [min h, max h] of their data
        data = Path(__file__).resolve().parents[1] / "convergence"
        if not list(data.glob("*.json")):
            self.skipTest("no committed convergence data")
        captured = []
        paper = json.loads((Path(__file__).resolve().parents[1] / "paper_values.json").read_text())
        with tempfile.TemporaryDirectory() as d:
            text = cv.section(data, Path(d), str, paper, lambda x, digits=4: f"{x:.{digits}g}",
                              lambda h, r: "\n".join(" | ".join(map(str, x)) for x in [h] + r),
                              lambda panels, path: captured.extend(panels))
        self.assertTrue(text.startswith("**Short answer.**"))
        self.assertTrue(captured)
        for pan in captured:
            for s in pan["series"]:
                if s["curve"] is not None:
                    self.assertGreaterEqual(min(s["curve"][0]), min(s["h"]) - 1e-12, pan["title"])
                    self.assertLessEqual(max(s["curve"][0]), max(s["h"]) + 1e-12, pan["title"])
        # the paper's value is drawn where it has one
        titles = {p["title"]: p for p in captured}
        self.assertTrue(titles["strain at drop"]["paper"])
        self.assertTrue(any(p["paper"] for t, p in titles.items() if t.startswith("Young")))


if __name__ == "__main__":
    unittest.main()
