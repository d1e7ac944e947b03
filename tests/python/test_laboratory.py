#!/usr/bin/python3
"""The laboratory's tests (loading.test, sample.shape = "disc") from Python: a small confined
block run by rockdem.run is byte for byte the command line's run, holds p after the ramp with
no bond broken, and reports its laboratory numbers; direct tension and the disc run and give
theirs; the keys are refused where they do not apply, naming the key.

Usage: PYTHONPATH=build/lib/python test_laboratory.py ROCKDEM CASE_A_TOML WORKDIR
"""
import csv
import json
import math
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cli"))
from runkit import CASE_A, WORK, run  # noqa: E402

import rockdem  # noqa: E402

WORK.mkdir(parents=True, exist_ok=True)
P = 3.0e4  # Pa: well below the small block's strength, so nothing breaks in 0.1 s at p


def small(test, **loading):
    d = rockdem.Case.from_toml(str(CASE_A)).to_dict()
    d["name"] = "lab_" + test
    d["sample"]["grid"] = [5, 5, 11]
    d["loading"].update(dict(test=test, final_strain=0.0002, **loading))
    d["output"] = dict(sample_every=10)
    return d


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


class Laboratory(unittest.TestCase):
    def test_confined_python_equals_command_line_and_holds_p(self):
        d = small("confined", confining_pressure=P, confining_ramp=0.1)
        case = rockdem.Case.from_dict(d)
        self.assertEqual(case.total_steps, 1000 + 2000)  # the ramp's steps, then the platens'
        toml = WORK / "confined.toml"
        toml.write_text(case.to_toml())
        cli, py = WORK / "confined_cli", WORK / "confined_py"
        r = run("run", toml, "--out", cli, "--force", "--quiet", "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        summary = rockdem.run(case, out=str(py), threads=1, force=True)
        for name in ("stress_strain.csv", "breaks.csv"):
            self.assertEqual((py / name).read_bytes().split(b"\n", 1)[1],
                             (cli / name).read_bytes().split(b"\n", 1)[1], name)
        curve = rows(py / "stress_strain.csv")
        # the ramp: p rises linearly (exact to round-off) on all six faces, the platens follow the
        # end layers without force; then p held while the platens load
        for r_ in curve:
            step = int(r_["step"])
            expected = P * min(1.0, max(0, step - 1) / 1000)
            self.assertAlmostEqual(float(r_["stress_lateral_pa"]), expected, delta=1e-9 * P)
            if step <= 1000:
                self.assertEqual(float(r_["stress_top_envelope_pa"]), 0.0)
        self.assertEqual(int(curve[-1]["intact_bonds"]), summary["bonds_initial"], "no bond breaks")
        last = curve[-1]
        at_ramp_end = next(r_ for r_ in curve if int(r_["step"]) == 1000)
        self.assertGreater(float(at_ramp_end["strain_wall_gap"]), 0.0, "p shortens the sample too")
        # the lateral faces move in under p: the lateral strains are compressive (> 0), near
        # p / C11 (the bulk's, MODEL.md) within the free surfaces' softening (a factor < 2)
        c11 = 2 * 1e6 / (math.sqrt(2) * 0.05)
        for k in ("strain_lateral_x", "strain_lateral_y"):
            self.assertGreater(float(last[k]), P / c11)
            self.assertLess(float(last[k]), 2 * P / c11)
        vol = float(last["strain_wall_gap"]) + float(last["strain_lateral_x"]) + float(last["strain_lateral_y"])
        self.assertAlmostEqual(float(last["strain_volumetric"]), vol, delta=1e-15)
        lab = summary["laboratory"]
        self.assertEqual(lab["test"], "confined")
        self.assertEqual(lab["confining_pressure_pa"], P)
        self.assertAlmostEqual(lab["peak_axial_stress_pa"], lab["peak_deviator_pa"] + P, delta=1e-6)
        self.assertLess(abs(lab["poissons_ratio"]), 0.05)  # the lattice's bulk: 0 (MODEL.md)
        self.assertEqual(json.loads((cli / "summary.json").read_text())["laboratory"]["test"], "confined")

    def test_tension_and_disc(self):
        t = rockdem.run(rockdem.Case.from_dict(small("tension")), out=str(WORK / "tension"), threads=1, force=True)
        self.assertGreater(t["laboratory"]["tensile_strength_pa"], 0.0)
        self.assertGreater(t["laboratory"]["modulus_pa"], 1e7)
        curve = rows(WORK / "tension" / "stress_strain.csv")
        self.assertLess(float(curve[-1]["strain_wall_gap"]), 0.0, "the platens move apart")
        d = rockdem.Case.from_toml(str(CASE_A)).to_dict()
        d["name"] = "lab_disc"
        del d["sample"]["grid"]
        d["sample"].update(shape="disc", diameter=0.8, thickness=0.3)
        d["loading"]["final_strain"] = 0.0005
        d["output"] = dict(sample_every=10)
        s = rockdem.run(rockdem.Case.from_dict(d), out=str(WORK / "disc"), threads=1, force=True)
        lab = s["laboratory"]
        self.assertAlmostEqual(lab["brazilian_tensile_strength_pa"],
                               2 * lab["peak_load_n"] / (math.pi * s["area_envelope_m2"]), delta=1e-9 * lab["peak_load_n"])

    def test_restart_in_the_ramp_and_after_gives_the_same_bits(self):
        for test, extra, stops in (("confined", dict(confining_pressure=P, confining_ramp=0.1), (500, 1500)),
                                   ("tension", {}, (700,))):
            toml = WORK / f"restart_{test}.toml"
            d = small(test, **extra)
            d["output"]["checkpoint_every"] = 100
            toml.write_text(rockdem.Case.from_dict(d).to_toml())
            whole = WORK / f"restart_{test}_whole"
            self.assertEqual(run("run", toml, "--out", whole, "--force", "--quiet").returncode, 0)
            for stop in stops:
                part = WORK / f"restart_{test}_{stop}"
                r = run("run", toml, "--out", part, "--force", "--quiet", "--stop-at-step", stop)
                self.assertNotEqual(r.returncode, 0)
                r = run("run", "--resume", part, "--quiet")
                self.assertEqual(r.returncode, 0, r.stderr)
                for name in ("stress_strain.csv", "breaks.csv"):
                    self.assertEqual((part / name).read_bytes(), (whole / name).read_bytes(), f"{test} {stop} {name}")

    def test_keys_refused_where_they_do_not_apply(self):
        d = small("tension")
        d["loading"]["confining_pressure"] = 1.0
        with self.assertRaisesRegex(rockdem.CaseError, "loading.confining_pressure"):
            rockdem.Case.from_dict(d)
        d = small("confined")  # p is required
        with self.assertRaisesRegex(rockdem.CaseError, "loading.confining_pressure"):
            rockdem.Case.from_dict(d)
        d = small("confined", confining_pressure=1.0)
        del d["sample"]["grid"]
        d["sample"].update(shape="cylinder", diameter=0.5, height=1.0)
        with self.assertRaisesRegex(rockdem.CaseError, "loading.test"):
            rockdem.Case.from_dict(d)
        d = small("sideways")
        with self.assertRaisesRegex(rockdem.CaseError, "loading.test"):
            rockdem.Case.from_dict(d)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
