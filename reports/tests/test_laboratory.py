"""The laboratory section's computations on synthetic input: the Mohr-Coulomb fit recovers a
known friction angle and cohesion; the section is made from a folder of small data alone."""
import json
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from rockdem_report import laboratory  # noqa: E402


class MohrCoulomb(unittest.TestCase):
    def test_known_envelope(self):
        phi, c = math.radians(35.0), 40e3
        k = (1 + math.sin(phi)) / (1 - math.sin(phi))
        sc = 2 * c * math.cos(phi) / (1 - math.sin(phi))
        s3 = [0.0, 1e4, 2e4, 4e4, 8e4]
        fit = laboratory.mohr_coulomb(s3, [sc + k * p for p in s3])
        self.assertAlmostEqual(fit["phi_deg"], 35.0, places=9)
        self.assertAlmostEqual(fit["cohesion"], c, delta=1e-6 * c)
        self.assertAlmostEqual(fit["sigma_c"], sc, delta=1e-6 * sc)

    def test_frictionless_is_tresca(self):  # k = 1: phi = 0, c = sigma_c / 2
        fit = laboratory.mohr_coulomb([0.0, 1.0, 2.0], [10.0, 11.0, 12.0])
        self.assertAlmostEqual(fit["phi_deg"], 0.0, places=9)
        self.assertAlmostEqual(fit["cohesion"], 5.0, places=9)


class HoekBrown(unittest.TestCase):
    def test_recovers_m_of_its_own_envelope(self):
        # points on the envelope of m = 10 through sigma_c = 100: the fit returns m to the golden
        # section's tolerance (200 steps of 0.618 on log m: far below 1e-9) and zero residual;
        # its sigma_t is the envelope's root at sigma_1 = 0, (m - sqrt(m^2 + 4)) / 2 sigma_c
        s3 = [0.0, 10.0, 30.0, 60.0, 100.0]
        s1 = [x + 100.0 * (10.0 * x / 100.0 + 1.0) ** 0.5 for x in s3]
        hb = laboratory.hoek_brown(s3, s1, 100.0)
        self.assertAlmostEqual(hb["m"], 10.0, places=6)
        self.assertLess(hb["rms"], 1e-6)
        t = hb["sigma_t"]
        self.assertAlmostEqual(t + 100.0 * (10.0 * t / 100.0 + 1.0) ** 0.5, 0.0, places=6)
        # a straight envelope (Mohr-Coulomb) is no Hoek-Brown one: its best m leaves a residual
        line = [100.0 + 3.5 * x for x in s3]
        self.assertGreater(laboratory.hoek_brown(s3, line, 100.0)["rms"], 1.0)


def write_run(root, name, lab, peak, rows):
    d = os.path.join(root, name)
    os.makedirs(d)
    summary = dict(status="completed", elements=100, steps=1000, time_step_s=1e-4, peak_stress_pa=peak, strain_at_peak=0.005,
                   bonds_broken_final=10, bonds_initial=100, kernel="x86-64", laboratory=lab)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(d, "curve.csv"), "w") as f:
        f.write("step,strain_wall_gap,stress_top_envelope_pa,strain_volumetric\n")
        for k, (e, s) in enumerate(rows):
            f.write(f"{k},{e},{s},{e}\n")
    with open(os.path.join(d, "breaks.csv"), "w") as f:
        f.write("step,x,y,z\n1,0.5,0.5,1.0\n2,0.6,0.5,1.2\n")


class FirstFailure(unittest.TestCase):
    def test_the_first_drop_not_the_largest_stress(self):
        q = [0, 0, -1e-9, 50, 100, 80, 60, 120, 150]  # fails at 100, then climbs past it
        self.assertEqual(laboratory.first_failure(q), (4, 100.0))
        self.assertIsNone(laboratory.first_failure([0, 10, 20, 19.5, 30]))  # no drop of a tenth
        # under high confinement: a burst of breaks (a tenth of the bonds) with a fall of 3% only
        q, intact = [0, 50, 100, 97, 110, 130], [100, 100, 99, 85, 80, 80]
        self.assertIsNone(laboratory.first_failure(q))
        self.assertEqual(laboratory.first_failure(q, intact), (2, 100.0))
        self.assertIsNone(laboratory.first_failure(q, [100, 100, 99, 95, 92, 91]))  # fewer break: none


class Section(unittest.TestCase):
    def test_section_from_small_data(self):
        with tempfile.TemporaryDirectory() as tmp:
            data, figs = os.path.join(tmp, "data"), os.path.join(tmp, "figs")
            curve = [(0.0, 0.0), (0.002, 5e4), (0.004, 1e5), (0.005, 2e4)]
            for p, q in [(0, 1e5), (10000, 1.4e5), (20000, 1.8e5)]:  # the deviator's first failure at q
                mine = [(e, x * q / 1e5) for e, x in curve]
                write_run(data, f"confined_p{p}", dict(test="confined", peak_deviator_pa=q, peak_axial_stress_pa=q + p,
                                                       poissons_ratio=0.01, modulus_pa=2e7), q, mine)
            write_run(data, "tension", dict(test="tension", tensile_strength_pa=2e4, modulus_pa=2.4e7,
                                            poissons_ratio=0.0), 2e4, curve)
            write_run(data, "brazilian", dict(test="compression", brazilian_tensile_strength_pa=1e4,
                                              peak_load_n=3e4), 1.6e4, curve)
            text = laboratory.section(data, figs, "rel")
            self.assertIn("| UCS / Brazilian | 10.00 |", text)
            self.assertIn("| UCS / direct tensile | 5.00 |", text)
            # sigma_1 = q + p = 1e5 + 5 sigma_3: k = 5, sin phi = 2/3
            self.assertIn(f"phi = {math.degrees(math.asin(2 / 3)):.1f} deg", text)
            for name in ("laboratory_envelope.png", "laboratory_confined_curves.png", "laboratory_fractures.png"):
                self.assertTrue(os.path.getsize(os.path.join(figs, name)) > 1000, name)
                self.assertIn(f"rel/{name}", text)

    def test_no_data(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.assertIn("No laboratory runs", laboratory.section(os.path.join(tmp, "none"), tmp, "rel"))


if __name__ == "__main__":
    unittest.main()
