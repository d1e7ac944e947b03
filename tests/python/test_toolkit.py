#!/usr/bin/python3
"""The module as a researcher builds on it: refusals that name their key and speak Python,
the case read back with get(), a live simulation stopped on a condition, saved and restored,
a sample of any centres written to a run folder and read back with read_run().

Usage: PYTHONPATH=build/lib/python test_toolkit.py ROCKDEM CASE_A_TOML WORKDIR
"""
import json
import re
import shutil
import subprocess
import threading
import tomllib
import sys
import unittest
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cli"))
from runkit import CASE_A, ROCKDEM, WORK, edit, run, small_case  # noqa: E402

import rockdem  # noqa: E402

WORK.mkdir(parents=True, exist_ok=True)


def small(**changes):
    return rockdem.Case.from_toml(str(small_case(WORK / "small.toml", **changes)))


def fcc_sites(grid, r0):
    """The fcc sites of sample.hpp: (a, b, c) r0 sqrt(2) with a + b + c even, z then y then x."""
    nx, ny, nz = grid
    c, b, a = np.meshgrid(range(nz), range(ny), range(nx), indexing="ij")
    keep = (a + b + c) % 2 == 0
    return np.stack([a[keep], b[keep], c[keep]], axis=1) * (r0 * np.sqrt(2.0))


def hull_area(p):
    """The area of the convex hull of points in the plane by gift wrapping (Jarvis's march)."""
    p = np.unique(p, axis=0)
    start = int(np.lexsort((p[:, 1], p[:, 0]))[0])
    hull, k = [], start
    while True:
        hull.append(p[k])
        cand = (k + 1) % len(p)
        for j in range(len(p)):
            u, v = p[cand] - p[k], p[j] - p[k]
            cross = u[0] * v[1] - u[1] * v[0]
            if cross < 0 or (cross == 0 and v @ v > u @ u):
                cand = j
        k = cand
        if k == start:
            break
    h = np.array(hull)
    return 0.5 * abs(np.dot(h[:, 0], np.roll(h[:, 1], -1)) - np.dot(h[:, 1], np.roll(h[:, 0], -1)))


def curve(path):
    """stress_strain.csv as a structured array (line 1 is the provenance line)."""
    return np.genfromtxt(path, delimiter=",", names=True, skip_header=1)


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


class CaseValues(unittest.TestCase):
    def test_get_reads_back_what_set_wrote(self):
        a = rockdem.Case.from_toml(str(CASE_A))
        self.assertEqual(a.get("walls.friction"), 0.6)  # Table 2
        self.assertEqual(a.get("sample.grid"), tomllib.loads(CASE_A.read_text())["sample"]["grid"])
        self.assertEqual(a.get("name"), "case_a")
        self.assertEqual(a.set("model.rotation_slip", "unbonded_only").get("model.rotation_slip"), "unbonded_only")
        self.assertEqual(a.get("material.kn"), a.get("material.ks"))  # derived: kn = ks
        with self.assertRaisesRegex(rockdem.CaseError, r"^walls\.fricton: unknown key \(did you mean 'walls\.friction'\?\)"):
            a.get("walls.fricton")
        d = a.to_dict()
        del d["sample"]["grid"]
        d["sample"].update(shape="cylinder", diameter=0.6, height=1.2)
        self.assertIsNone(rockdem.Case.from_dict(d).get("sample.grid"), "a key of another shape")

    def test_version(self):
        self.assertRegex(rockdem.__version__, r"^\d+\.\d+\.\d+$")
        cli = run("--version").stdout.split()[0]
        self.assertEqual(rockdem.__version__, cli)
        self.assertTrue(rockdem.version.startswith(rockdem.__version__ + " (git "))

    def test_a_shorter_run_drops_the_later_snapshots_with_a_warning(self):
        a = rockdem.Case.from_toml(str(CASE_A))
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            a.set("loading.final_strain", 0.004)
        self.assertEqual(len(w), 1)
        self.assertIn("dropped from output.snapshot_strains: 0.00498, 0.0054, 0.00571, 0.00575, 0.00581, "
                      "0.0059, 0.006, 0.01", str(w[0].message))
        self.assertEqual(a.get("output.snapshot_strains"), [0.003])
        self.assertEqual(a.total_steps, 40000)  # 0.004 / (1e-3 /s * 1e-4 s)
        with warnings.catch_warnings():  # negative control: a longer run drops nothing
            warnings.simplefilter("error")
            a.set("loading.final_strain", 0.02)
        # a refusal names the origin of the case, without the line of a text it never saw
        with self.assertRaises(rockdem.CaseError) as e:
            a.set("loading.final_strain", -1.0)
        self.assertRegex(str(e.exception), r"^--set loading.final_strain=-1.0: loading.final_strain: must be in")
        b = rockdem.Case.from_toml(str(CASE_A)).set("output.snapshot_strains", [0.003])
        with self.assertRaises(rockdem.CaseError) as e:
            b.set("loading.time_step", 1e-10)  # 1e8 steps per 0.01: valid; 1e-11 is not
            b.set("sample.weak_fraction", 2.0)
        self.assertNotRegex(str(e.exception), r"^case:\d")

    def test_refusals_speak_python(self):
        case = small(final_strain="0.0001", snapshot_strains="[]")
        out = WORK / "py_words"
        shutil.rmtree(out, ignore_errors=True)
        out.mkdir()
        (out / "mine.txt").write_text("keep")
        with self.assertRaises(rockdem.CaseError) as e:
            rockdem.run(case, out=str(out))
        self.assertIn("force=True", str(e.exception))
        self.assertNotIn("--force", str(e.exception))
        with self.assertRaises(rockdem.CaseError) as e:
            rockdem.run(case, out=str(out), force=True)
        self.assertIn("out=", str(e.exception))
        self.assertNotIn("--", str(e.exception))
        self.assertEqual((out / "mine.txt").read_text(), "keep")


def first_break_step(case):
    """The first step after which an initial bond is broken, one step at a time."""
    s = rockdem.Simulation(case)
    while (s.pairs()["state"][: s.bonds_initial] == rockdem.BONDED).all():
        s.advance(1)
    return s.step


class LiveSimulation(unittest.TestCase):
    def test_advance_until_stops_at_the_first_step_that_meets_the_condition(self):
        case = small()
        k = first_break_step(case)
        self.assertGreater(k, 100)
        broken = lambda s: s.observe()["intact_bonds"] < s.bonds_initial
        a = rockdem.Simulation(case)
        self.assertEqual(a.advance(8000, until=broken), k)
        self.assertEqual(a.step, k)
        b = rockdem.Simulation(case)
        b.advance(k)
        self.assertTrue(np.array_equal(a.positions, b.positions), "the same steps, the same bits")
        c = rockdem.Simulation(case)  # looked at every 50 steps: the first multiple of 50 at or after k
        self.assertEqual(c.advance(8000, until=broken, every=50), -(-k // 50) * 50)
        d = rockdem.Simulation(case)  # negative control: never true, all n steps
        self.assertEqual(d.advance(300, until=lambda s: False), 300)
        with self.assertRaisesRegex(ZeroDivisionError, "division"):
            d.advance(10, until=lambda s: 1 / 0 if s.step > 302 else False)
        self.assertEqual(d.step, 303)

    def test_two_threads_advancing_one_simulation_take_turns(self):
        case = small()
        one = rockdem.Simulation(case, threads=2)
        one.advance(6000)
        two = rockdem.Simulation(case, threads=2)
        workers = [threading.Thread(target=two.advance, args=(3000,)) for _ in range(2)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        self.assertEqual(two.step, 6000)
        self.assertTrue(np.array_equal(one.positions, two.positions))
        self.assertTrue(np.array_equal(one.pairs()["fn"], two.pairs()["fn"]))

    def test_save_and_load_continue_bit_for_bit(self):
        case = small()
        a = rockdem.Simulation(case)
        a.advance(2500)
        a.save(str(WORK / "sim.bin"))
        a.advance(2500)
        b = rockdem.Simulation.load(str(WORK / "sim.bin"), case)
        self.assertEqual(b.step, 2500)
        b.advance(2500)
        self.assertTrue(np.array_equal(a.positions, b.positions))
        self.assertTrue(np.array_equal(a.pairs()["state"], b.pairs()["state"]))
        self.assertEqual(a.observe(), b.observe())
        damaged = bytearray((WORK / "sim.bin").read_bytes())
        damaged[len(damaged) // 2] ^= 1
        (WORK / "damaged.bin").write_bytes(bytes(damaged))
        with self.assertRaisesRegex(rockdem.CaseError, "corrupt"):
            rockdem.Simulation.load(str(WORK / "damaged.bin"), case)
        with self.assertRaisesRegex(rockdem.CaseError, "another case"):
            rockdem.Simulation.load(str(WORK / "sim.bin"), small(cohesion="6.0"))

    def test_write_snapshot_of_the_state_now(self):
        s = rockdem.Simulation(small())
        s.advance(200)
        snap = WORK / "snaps"
        shutil.rmtree(snap, ignore_errors=True)
        first = s.write_snapshot(str(snap))
        second = s.write_snapshot(str(snap))
        self.assertEqual([Path(f).name for f in first], ["elements_0000.vtu", "cracks_0000.vtu", "pairs_0000.csv"])
        self.assertEqual([Path(f).name for f in second], ["elements_0001.vtu", "cracks_0001.vtu", "pairs_0001.csv"])
        self.assertEqual(Path(first[0]).read_bytes(), Path(second[0]).read_bytes())
        self.assertIn(f'NumberOfPoints="{len(s.positions)}"', Path(first[0]).read_text())


class SamplesOfCentres(unittest.TestCase):
    def test_run_folder_of_centres_is_the_lattice_runs(self):
        case_path = small_case(WORK / "centres.toml")
        cli = WORK / "centres_cli"
        self.assertEqual(run("run", case_path, "--out", cli, "--force", "--quiet").returncode, 0)
        case = rockdem.Case.from_toml(str(case_path))
        out = WORK / "centres_py"
        r0 = 0.05
        summary = rockdem.run(case, centres=fcc_sites([5, 5, 11], r0), out=str(out), force=True)
        for name in ("stress_strain.csv", "breaks.csv", "summary.json", "case.toml", "centres.csv",
                     "snapshots.pvd", "elements_0000.vtu", "pairs_0000.csv"):
            self.assertTrue((out / name).exists(), name)
        # the same elements and bonds in the same order: the same forces, bit for bit
        self.assertEqual((out / "breaks.csv").read_bytes().split(b"\n", 1)[1],
                         (cli / "breaks.csv").read_bytes().split(b"\n", 1)[1])
        a, b = curve(out / "stress_strain.csv"), curve(cli / "stress_strain.csv")
        self.assertTrue(np.array_equal(a["force_top_n"], b["force_top_n"]))
        # the areas: the hull of a block's centres is its rectangle Lx Ly; grown by r0 it is
        # Lx Ly + 2 (Lx + Ly) r0 + pi r0^2, (4 - pi) r0^2 less than the case's (Lx + 2 r0)(Ly + 2 r0)
        expected = json.loads((cli / "summary.json").read_text())
        self.assertAlmostEqual(summary["area_centres_m2"], expected["area_centres_m2"], delta=1e-14)
        self.assertAlmostEqual(summary["area_envelope_m2"], expected["area_envelope_m2"] - (4 - np.pi) * r0**2,
                               delta=1e-14)
        self.assertEqual(summary["bonds_broken_final"], expected["bonds_broken_final"])
        # the wall force in newtons and the stress it makes over each area
        self.assertTrue(np.allclose(a["stress_top_centres_pa"] * summary["area_centres_m2"], a["force_top_n"],
                                    rtol=1e-15, atol=0))

    def test_stress_of_a_cylinder_of_centres_is_over_its_hull(self):
        r0, d, h = 0.05, 0.6, 1.2
        text = re.sub(r"^grid = .*$", f'shape = "cylinder"\ndiameter = {d}\nheight = {h}', CASE_A.read_text(), flags=re.M)
        (WORK / "cyl.toml").write_text(text)
        case = rockdem.Case.from_toml(str(WORK / "cyl.toml"))
        lattice = rockdem.Simulation(case)
        x = lattice.positions.copy()
        given = rockdem.Simulation(case, centres=x)
        lattice.advance(300), given.advance(300)
        p, q = lattice.observe(), given.observe()
        self.assertEqual(p["force_top_n"], q["force_top_n"], "the same sample, the same force")
        # the case's cylinder divides by the circle of the farthest centre, pi reach^2; given
        # centres divide by their convex hull, a polygon inside that circle (here 6% smaller;
        # the bounding rectangle made the stress 0.80 times the circle's)
        hull = hull_area(x[:, :2])
        self.assertAlmostEqual(q["force_top_n"] / q["stress_top_centres_pa"], hull, delta=1e-12 * hull)
        reach = np.hypot(*(x[:, :2] - x[:, :2].mean(axis=0)).T).max()
        self.assertLess(hull, np.pi * reach**2)
        self.assertGreater(p["stress_top_centres_pa"] / q["stress_top_centres_pa"], 0.9)
        area = 0.25
        own = rockdem.Simulation(case, centres=x, area=area)
        own.advance(300)
        o = own.observe()
        self.assertEqual(o["stress_top_envelope_pa"], o["force_top_n"] / area)
        self.assertEqual(o["stress_top_centres_pa"], o["force_top_n"] / area)
        with self.assertRaisesRegex(rockdem.CaseError, "area: must be"):
            rockdem.Simulation(case, centres=x, area=-1.0)

    def test_an_interrupted_run_of_centres_continues_from_its_checkpoint(self):
        case = small()
        x = fcc_sites([5, 5, 11], 0.05)
        out = WORK / "centres_stopped"

        def stop(row):
            if row["step"] >= 3000:
                raise KeyboardInterrupt

        with self.assertRaises(KeyboardInterrupt):
            rockdem.run(case, centres=x, out=str(out), force=True, progress=stop)
        r = run("run", "--resume", out)  # case.toml alone does not make this sample
        self.assertEqual(r.returncode, 2)
        self.assertIn("centres.csv", r.stderr)
        self.assertIn("rockdem.Simulation.from_checkpoint", r.stderr)
        live = rockdem.Simulation.from_checkpoint(str(out))
        whole = rockdem.Simulation(case, centres=x)
        whole.advance(live.step)
        self.assertGreaterEqual(live.step, 3000)
        self.assertTrue(np.array_equal(live.positions, whole.positions))
        self.assertEqual(live.observe(), whole.observe())



class ReadRun(unittest.TestCase):
    def test_read_run_gives_the_files_as_numpy(self):
        case_path = small_case(WORK / "read.toml")
        out = WORK / "read_run"
        self.assertEqual(run("run", case_path, "--out", out, "--force", "--quiet").returncode, 0)
        r = rockdem.read_run(str(out))
        # the curve: what genfromtxt reads once told to skip the provenance line
        ref = np.genfromtxt(out / "stress_strain.csv", delimiter=",", names=True, skip_header=1)
        self.assertEqual(r.curve.dtype.names, ref.dtype.names)
        for k in ref.dtype.names:
            self.assertTrue(np.array_equal(r.curve[k].astype(float), ref[k]), k)
        self.assertEqual(r.curve["step"].dtype, np.int64)
        self.assertTrue(r.provenance.startswith("rockdem "))
        self.assertEqual(r.summary, json.loads((out / "summary.json").read_text()))
        self.assertEqual(r.case["sample"]["grid"], [5, 5, 11])
        self.assertEqual(len(r.breaks), r.summary["bonds_broken_final"])
        self.assertGreater(len(r.breaks), 10)
        self.assertEqual([s.strain for s in r.snapshots[:1]], [0.0002])  # output.snapshot_strains
        n, r0 = r.summary["elements"], 0.05
        initial = r.initial_bonds()
        self.assertEqual(initial.sum(), 2 * r.summary["bonds_initial"], "each bond has two elements")
        for snap in r.snapshots:
            e = snap.elements
            self.assertEqual(e["position"].shape, (n, 3))
            self.assertTrue(np.array_equal(e["element_id"], np.arange(n)))
            self.assertTrue((e["radius"] == r0).all())
            # the VTU's count from the pair states against breaks.csv's events up to its step
            self.assertTrue(np.array_equal(e["broken_bonds"], r.broken_bonds(snap.step)), snap)
            self.assertEqual(e["broken_bonds"].sum(), 2 * len(snap.cracks["break_step"]))
            self.assertTrue(np.array_equal(e["broken_bonds"] + e["intact_bonds"], initial))
            self.assertEqual(set(snap.pairs.dtype.names), {"i", "j", "bonded", "fn_n", "fs_n"})
        d = r.damage()
        self.assertTrue(np.allclose(d * initial, r.broken_bonds(), rtol=1e-15, atol=1e-12))
        self.assertTrue(((d >= 0) & (d <= 1)).all())
        self.assertEqual(r.damage(0).max(), 0.0, "nothing broken at t = 0")

    def test_absent_values_are_null(self):
        case_path = small_case(WORK / "early.toml", final_strain="0.0001", snapshot_strains="[]")
        out = WORK / "read_early"
        self.assertEqual(run("run", case_path, "--out", out, "--force", "--quiet").returncode, 0)
        text = (out / "summary.json").read_text()
        self.assertIn('"strain_at_drop": null', text)  # no drop, no break by e = 0.0001
        self.assertIn('"first_break_strain": null', text)
        self.assertNotIn("-1.0", text)
        r = rockdem.read_run(str(out))
        self.assertIsNone(r.summary["strain_at_drop"])
        self.assertEqual(len(r.breaks), 0)
        self.assertEqual(r.snapshots, [])


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
