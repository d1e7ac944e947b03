"""The run-folder reader on summary.json of this version (null for a strain the curve does not
have) and of earlier ones (-1.0 there)."""
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report.runio import absent_as_none  # noqa: E402


class AbsentStrains(unittest.TestCase):
    def test_null_and_the_earlier_minus_one_both_read_as_none(self):
        for absent in (None, -1.0):
            s = {"strain_at_drop": absent, "first_break_strain": 0.004, "peak_stress_pa": 1.0,
                 "by_definition": {"wall_gap/envelope": {"strain_at_drop": absent, "first_break_strain": absent}}}
            absent_as_none(s)
            self.assertIsNone(s["strain_at_drop"])
            self.assertEqual(s["first_break_strain"], 0.004)  # a strain the curve has stays
            self.assertEqual(s["by_definition"]["wall_gap/envelope"],
                             {"strain_at_drop": None, "first_break_strain": None})
            self.assertEqual(s["peak_stress_pa"], 1.0)


if __name__ == "__main__":
    unittest.main()
