"""The verification appendix on a synthetic CSV folder with known margins: one row per case,
the negative controls read as rejected when outside their tolerance, a failing case shown as
failing, the full table collapsed, and a malformed CSV refused with its file and line."""
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import verification as vf  # noqa: E402

HEAD = "case,quantity,measured,expected,rel_tol,abs_tol,pass\n"
# case 01: checks at margins 0.5 and 0.25, a control at margin 30 (rejected, pass = 1)
CASE1 = HEAD + ("01_demo,period,1.00005,1.0,0.0001,0,1\n"
                "01_demo,drift,2.5e-11,0,0,1e-10,1\n"
                "01_demo,control:period,1.003,1.0,0.0001,0,1\n")
# case 02: a failed check at margin 3, a control inside its tolerance (not rejected: pass = 0)
CASE2 = HEAD + ("02_demo,rate,1.006,1.0,0.002,0,0\n"
                "02_demo,control:rate,1.001,1.0,0.002,0,0\n")
README1 = ("# 01 A demo pair: normal oscillation\n\n**Requirement.** The pair oscillates at `w = sqrt(2 kn / m0)`.\n"
           "Further text that is not the first sentence.\n\n## Negative control\nkn raised by 1% in the run: the "
           "period moves by 0.5%. The check asserts it fails.\n")


def write(folder, files):
    for name, text in files.items():
        p = Path(folder) / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


def table(header, rows):
    return "\n".join("| " + " | ".join(map(str, r)) + " |" for r in [header] + rows)


def fmt(x, digits=4):
    return f"{x:.{digits}g}"


class Margins(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = Path(self.tmp.name)
        write(self.root / "csv", {"01_demo.csv": CASE1, "02_demo.csv": CASE2})
        write(self.root / "cases", {"01_demo/README.md": README1})

    def tearDown(self):
        self.tmp.cleanup()

    def test_margins_are_deviation_over_allowed(self):
        rows = {(r["case"], r["quantity"]): r for r in vf.read_rows(self.root / "csv")}
        # 1e-12: the rounding of 1.00005 - 1.0 in binary
        self.assertAlmostEqual(rows[("01_demo", "period")]["margin"], 0.5, delta=1e-9)
        self.assertAlmostEqual(rows[("01_demo", "drift")]["margin"], 0.25, delta=1e-12)
        self.assertAlmostEqual(rows[("01_demo", "control:period")]["margin"], 30.0, delta=1e-9)
        self.assertAlmostEqual(rows[("02_demo", "rate")]["margin"], 3.0, delta=1e-9)

    def test_one_row_per_case_with_its_worst_check_and_closest_control(self):
        s = {c["case"]: c for c in vf.cases(vf.read_rows(self.root / "csv"))}
        self.assertEqual(list(s), ["01_demo", "02_demo"])
        self.assertEqual(s["01_demo"]["worst"]["quantity"], "period")
        self.assertEqual(s["01_demo"]["closest_control"]["quantity"], "control:period")
        self.assertTrue(s["01_demo"]["pass"])
        self.assertFalse(s["02_demo"]["pass"])  # a failed check and a control not rejected

    def test_the_section(self):
        with tempfile.TemporaryDirectory() as figs:
            text = vf.section(self.root / "csv", Path(figs), lambda f: Path(f).name, fmt, table,
                              cases_dir=self.root / "cases")
            self.assertTrue((Path(figs) / "verification.png").stat().st_size > 0)
        self.assertIn("**1 pass, 1 fail**", text)
        # what the case checks, from its own README: the title and the requirement's first sentence
        self.assertIn("A demo pair: normal oscillation: The pair oscillates at `w = sqrt(2 kn / m0)`", text)
        self.assertNotIn("Further text", text)
        self.assertIn("kn raised by 1% in the run: the period moves by 0.5%", text)
        self.assertIn("| 01_demo | period | 1.003 | 1 | 0.0001 | 30 | yes |", text)   # the control's distance
        self.assertIn("| 02_demo | rate | 1.001 | 1 | 0.002 | 0.5 | **no** |", text)  # a control not rejected
        self.assertIn("0.5 (period)", text)                                        # case 01's worst margin
        self.assertIn("**FAIL**", text)
        # the per-case table comes before the collapsed full table, which holds every row
        self.assertLess(text.index("| 01_demo | A demo pair"), text.index('<details markdown="1">'))
        full = text[text.rindex('<details markdown="1">'):]
        self.assertEqual(full.count("| 01_demo |") + full.count("| 02_demo |"), 5)

    def test_a_pass_flag_that_contradicts_the_margin_is_named(self):
        # a check flagged pass at margin 5, a control flagged rejected at margin 0.5; and at the
        # tolerance's edge (margin 1.005, the CSV's rounded tolerance) nothing is flagged
        write(self.root / "odd", {"05_odd.csv": HEAD + "05_odd,x,1.005,1.0,0.001,0,1\n05_odd,control:x,1.0005,1.0,"
                                                      "0.001,0,1\n05_odd,y,1.001005,1.0,0.001,0,1\n"})
        bad = vf.inconsistent(vf.read_rows(self.root / "odd"))
        self.assertEqual([(r["quantity"], r["line"]) for r in bad], [("x", 2), ("control:x", 3)])
        text = vf.section(self.root / "odd", self.root, str, fmt, table, cases_dir=self.root / "cases")
        self.assertIn("`05_odd.csv` line 2", text)
        self.assertNotIn("`05_odd.csv` line 4", text)
        self.assertFalse(vf.inconsistent(vf.read_rows(self.root / "csv")))

    def test_no_csv_says_so(self):
        self.assertIn("not run", vf.section(self.root / "nothing", self.root, str, fmt, table))

    def test_a_malformed_row_names_its_file_and_line(self):
        write(self.root / "bad", {"03_bad.csv": HEAD + "03_bad,x,1.0,1.0,0,0,1\n03_bad,y,oops,1.0,0,0,1\n"})
        with self.assertRaisesRegex(ValueError, r"03_bad\.csv:3"):
            vf.read_rows(self.root / "bad")
        write(self.root / "bad2", {"04_bad.csv": "case,quantity,measured\n04,x,1\n"})
        with self.assertRaisesRegex(ValueError, r"04_bad\.csv:1: missing column"):
            vf.read_rows(self.root / "bad2")

    def test_every_committed_case_reads_a_description(self):
        # each folder of verification/ has the README the table quotes
        for d in sorted(p for p in vf.CASES_DIR.iterdir() if p.is_dir() and p.name[:2].isdigit()):
            what, control = vf.describe(d.name)
            self.assertNotEqual(what, d.name, d)
            self.assertIn(":", what, d)
            self.assertTrue(control, d)


if __name__ == "__main__":
    unittest.main()
