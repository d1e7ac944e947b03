"""The mechanism study's pieces: the weak-bond draw rebuilt as lib/src/model/sample.cpp draws it
(rockdem_report/weak_bonds.py, used by reports/mechanism/make_mechanism.py and the report's
Fig. 2), and the report section from the committed data (rockdem_report/mechanism.py)."""
import json
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from rockdem_report import mechanism  # noqa: E402
from rockdem_report import weak_bonds as wb  # noqa: E402


class WeakDraw(unittest.TestCase):
    def test_the_generator_is_mt19937_seeded_as_gsl_seeds_it(self):
        # MT19937's reference output: init_genrand(5489), first draw 3499211612 (Matsumoto &
        # Nishimura's mt19937ar.c); gsl_rng_set(r, s) is init_genrand(s)
        bg = np.random.MT19937()
        bg._legacy_seeding(5489)
        self.assertEqual(int(bg.random_raw()), 3499211612)

    def test_the_draw_weakens_one_percent_below_c(self):
        coh = wb.cohesions(22372, 127.0, 0.01, 2002)
        weak = coh < 127.0
        self.assertEqual(weak.sum(), 224)  # round(0.01 x 22372), MODEL.md
        self.assertTrue((coh[weak] >= 0).all() and (coh[~weak] == 127.0).all())
        other = wb.cohesions(22372, 127.0, 0.01, 7)
        self.assertFalse(np.array_equal(coh, other))  # the seed matters
        self.assertTrue((wb.cohesions(100, 5.0, 0.0, 1) == 5.0).all())


class Section(unittest.TestCase):
    def test_the_section_quotes_the_data_and_writes_its_figures(self):
        data = ROOT / "mechanism"
        runs = json.loads((data / "mechanism.json").read_text())
        with tempfile.TemporaryDirectory() as tmp:
            md = mechanism.section(data, Path(tmp) / "fig", "fig")
            for name in ("mechanism_breaks.png", "mechanism_neighbours.png"):
                f = Path(tmp) / "fig" / name
                self.assertGreater(f.stat().st_size, 10000, name)
                self.assertIn(f"(fig/{name})", md)
        for rd in ("none", "held", "bm"):
            ratio = runs[f"b_{rd}"]["peak_stress_pa"] / runs[f"a_{rd}"]["peak_stress_pa"]
            self.assertIn(f"{ratio:.3f} of A's", md)
        self.assertIn(f"| B, `none` | {runs['b_none']['peak_stress_pa'] / 1e3:.1f} |", md)


if __name__ == "__main__":
    unittest.main()
