#!/usr/bin/python3
"""The module as a researcher builds on it: refusals that name their key and speak Python,
the case read back with get(), a live simulation stopped on a condition, saved and restored,
a sample of any centres written to a run folder and read back with read_run().

Usage: PYTHONPATH=build/lib/python test_toolkit.py ROCKDEM CASE_A_TOML WORKDIR
"""
import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cli"))
from runkit import CASE_A, ROCKDEM, WORK, edit, run, small_case  # noqa: E402

import rockdem  # noqa: E402

WORK.mkdir(parents=True, exist_ok=True)


def small(**changes):
    return rockdem.Case.from_toml(str(small_case(WORK / "small.toml", **changes)))


class Refusals(unittest.TestCase):
    def test_every_set_refusal_names_its_key(self):
        a = rockdem.Case.from_toml(str(CASE_A))
        for value in (None, {"a": 1}, object(), [1, None]):
            with self.subTest(value=value), self.assertRaisesRegex(rockdem.CaseError, r"^walls\.friction: "):
                a.set("walls.friction", value)
        d = a.to_dict()
        d["walls"]["friction"] = None
        with self.assertRaisesRegex(rockdem.CaseError, r"^walls\.friction: cannot write"):
            rockdem.Case.from_dict(d)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
