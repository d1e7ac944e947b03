#!/usr/bin/python3
"""The Python module: cases read, set and written as the command line reads them, with its
error messages; the state as read-only numpy views that outlive their simulation; a sample
of any centres bonded as the lattice is; a run byte-identical to the command line's; Ctrl-C
ends a run or an advance() as SIGINT ends `rockdem run`.

Usage: PYTHONPATH=build/lib/python test_module.py ROCKDEM CASE_A_TOML WORKDIR
"""
import gc
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tomllib
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cli"))
from runkit import CASE_A, ROCKDEM, WORK, edit, run, small_case  # noqa: E402

import rockdem  # noqa: E402

WORK.mkdir(parents=True, exist_ok=True)


def cli_error(case_path, *sets):
    """The message `rockdem run` prints for a bad case (exit code 2), without its prefix."""
    r = run("run", case_path, "--out", WORK / "never", *[f"--set={s}" for s in sets])
    assert r.returncode == 2, r.stderr
    return r.stderr.strip().removeprefix("rockdem: error: ")


def fcc_sites(grid, r0):
    """The fcc sites of sample.hpp: (a, b, c) r0 sqrt(2) with a + b + c even, z then y then x."""
    nx, ny, nz = grid
    c, b, a = np.meshgrid(range(nz), range(ny), range(nx), indexing="ij")
    keep = (a + b + c) % 2 == 0
    return np.stack([a[keep], b[keep], c[keep]], axis=1) * (r0 * np.sqrt(2.0))


def touching_by_brute_force(x, r0):
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    i, j = np.nonzero(np.triu(np.abs(d - 2 * r0) < 1e-9 * r0, k=1))
    return i, j


class Cases(unittest.TestCase):
    def test_toml_round_trip_and_dict_read_by_tomllib(self):
        a = rockdem.Case.from_toml(str(CASE_A))
        text = a.to_toml()
        (WORK / "round.toml").write_text(text)
        self.assertEqual(rockdem.Case.from_toml(str(WORK / "round.toml")).to_toml(), text)
        # the same file read by Python's own TOML reader, then handed over as a dict
        d = tomllib.loads(CASE_A.read_text())
        self.assertEqual(rockdem.Case.from_dict(d).to_toml(), text)
        self.assertEqual((a.name, a.total_steps), ("case_a", 100000))  # 0.010 / (1e-3 * 1e-4)

    def test_set_changes_one_value(self):
        a = rockdem.Case.from_toml(str(CASE_A))
        before = a.to_toml()
        self.assertIs(a.set("walls.friction", 0.0), a)
        after = a.to_toml()
        self.assertIn("[walls]\nfriction = 0.0\n", after)
        diff = [(x, y) for x, y in zip(before.splitlines(), after.splitlines()) if x != y]
        self.assertEqual(diff, [("friction = 0.6", "friction = 0.0")])
        a.set("model.rotation_slip", "unbonded_only").set("sample.grid", np.array([5, 5, 11]))
        self.assertIn('rotation_slip = "unbonded_only"', a.to_toml())
        self.assertIn("grid = [5, 5, 11]", a.to_toml())

    def test_errors_are_the_command_lines(self):
        bad = WORK / "typo.toml"
        bad.write_text(edit(CASE_A.read_text(), "friction = 0.6        # mu", "fricton = 0.6"))
        with self.assertRaises(rockdem.CaseError) as e:
            rockdem.Case.from_toml(str(bad))
        self.assertIsInstance(e.exception, ValueError)
        self.assertEqual(str(e.exception), cli_error(bad))
        self.assertIn("typo.toml:16: material.fricton: unknown key (did you mean 'friction'?)", str(e.exception))
        a = rockdem.Case.from_toml(str(CASE_A))
        for key, value, text in [("walls.fricton", 0.0, "walls.fricton=0.0"),
                                 ("material.ks", -1e6, "material.ks=-1000000.0"),
                                 ("model.rotation_slip", "sideways", 'model.rotation_slip="sideways"')]:
            with self.subTest(key=key), self.assertRaises(rockdem.CaseError) as e:
                a.set(key, value)
            self.assertEqual(str(e.exception), cli_error(CASE_A, text))
            self.assertIn(key, str(e.exception))
        self.assertEqual(a.to_toml(), rockdem.Case.from_toml(str(CASE_A)).to_toml(), "a refused set changes nothing")
        with self.assertRaisesRegex(rockdem.CaseError, r"^dict: sample.grid: required value is missing"):
            d = tomllib.loads(CASE_A.read_text())
            del d["sample"]["grid"]
            rockdem.Case.from_dict(d)
        with self.assertRaisesRegex(rockdem.CaseError, r"^dict: material.ks: must be in \[1, 1e\+12\] N/m \(got -1\)$"):
            d = tomllib.loads(CASE_A.read_text())
            d["material"]["ks"] = -1.0
            rockdem.Case.from_dict(d)
        a.set("loading.time_step", 1e-3)  # valid as a value, above the stability bound
        with self.assertRaisesRegex(rockdem.CaseError, r"loading.time_step: 0.001 s is above the stability bound"):
            rockdem.Simulation(a)


def small(**changes):
    return rockdem.Case.from_toml(str(small_case(WORK / "small.toml", **changes)))


class Views(unittest.TestCase):
    def test_counts_of_the_paper_block(self):
        s = rockdem.Simulation(rockdem.Case.from_toml(str(CASE_A)))
        self.assertEqual(s.positions.shape, (4163, 3))  # the paper's 4163 elements and 22,372 bonds
        self.assertEqual(s.bonds_initial, 22372)
        self.assertTrue((s.pairs()["state"][:22372] == rockdem.BONDED).all())

    def test_views_are_read_only_live_and_outlive_the_simulation(self):
        s = rockdem.Simulation(small(), threads=2)
        names = ["positions", "velocities", "rotations", "angular_velocities"]
        views = {n: getattr(s, n) for n in names}
        for n, v in views.items():
            self.assertFalse(v.flags.writeable, n)
            with self.assertRaises(ValueError):
                v[0, 0] = 1.0
            self.assertTrue(np.shares_memory(v, getattr(s, n)), f"{n}: two reads, one buffer")
        x0 = views["positions"].copy()
        s.advance(300)
        self.assertEqual(s.step, 300)
        self.assertFalse(np.array_equal(views["positions"], x0), "the view follows the state")
        x300 = views["positions"].copy()
        del s
        gc.collect()
        self.assertTrue(np.array_equal(views["positions"], x300), "the view keeps its simulation alive")

    def test_pair_views_keep_the_pairs_they_were_taken_with(self):
        s = rockdem.Simulation(small(), threads=2)
        s.advance(500)
        p = s.pairs()
        copies = {k: v.copy() for k, v in p.items()}
        self.assertFalse(p["fn"].flags.writeable)
        s.advance(7000)  # fracture: bonds break and contacts come and go
        q = s.pairs()
        self.assertGreater((q["state"] == rockdem.BROKEN).sum(), 0)
        for k in copies:
            self.assertTrue(np.array_equal(p[k], copies[k]), k)
        self.assertFalse(np.array_equal(q["fn"][: s.bonds_initial], copies["fn"][: s.bonds_initial]))
        del s, q
        gc.collect()
        self.assertTrue(np.array_equal(p["fs"], copies["fs"]))

    def test_observe_is_the_csv_row_and_threads_do_not_matter(self):
        case_path = small_case(WORK / "obs.toml", final_strain="0.0002", snapshot_strains="[0.0001]")
        out = WORK / "obs_cli"
        self.assertEqual(run("run", case_path, "--out", out, "--force", "--quiet").returncode, 0)
        lines = (out / "stress_strain.csv").read_text().splitlines()
        header = lines[1].split(",")
        rows = [dict(zip(header, line.split(","))) for line in lines[2:]]
        case = rockdem.Case.from_toml(str(case_path))
        one, two = rockdem.Simulation(case, threads=1), rockdem.Simulation(case, threads=2)
        for row in rows:
            one.advance(int(row["step"]) - one.step)
            two.advance(int(row["step"]) - two.step)
            got = one.observe()
            self.assertEqual(list(got), header)
            for k in header:  # the CSV writes the shortest text that reads back to the double
                self.assertEqual(got[k], float(row[k]) if "." in row[k] or "e" in row[k] else int(row[k]), k)
            self.assertTrue(np.array_equal(one.positions, two.positions), "same bits for 1 and 2 threads")
        self.assertEqual(one.step, case.total_steps)


class UserSamples(unittest.TestCase):
    def test_lattice_given_as_centres_is_the_block(self):
        case = small()
        x = fcc_sites([5, 5, 11], 0.05)
        a, b = rockdem.Simulation(case), rockdem.Simulation(case, centres=x)
        self.assertEqual(a.bonds_initial, b.bonds_initial)
        for k in ("i", "j"):
            self.assertTrue(np.array_equal(a.pairs()[k], b.pairs()[k]), k)
        a.advance(2000), b.advance(2000)
        self.assertTrue(np.array_equal(a.positions, b.positions), "same bonds in the same order: same bits")

    def test_cylinder_cut_from_the_lattice(self):
        r0 = 0.05
        x = fcc_sites([9, 9, 12], r0)
        centre = x[:, :2].max(axis=0) / 2
        cut = x[np.linalg.norm(x[:, :2] - centre, axis=1) <= 0.26]
        # fcc sites within the radius: per layer the (a, b) points with a + b of the layer's parity
        a, b = np.meshgrid(range(9), range(9), indexing="ij")
        inside = np.hypot(a * r0 * 2**0.5 - centre[0], b * r0 * 2**0.5 - centre[1]) <= 0.26
        expected = sum(int((inside & ((a + b + c) % 2 == 0)).sum()) for c in range(12))
        self.assertEqual(len(cut), expected)
        s = rockdem.Simulation(small(), centres=cut, tolerance=1e-6)
        i, j = touching_by_brute_force(cut, r0)  # exact lattice distances: 1e-9 r0 is rounding
        self.assertEqual(s.bonds_initial, len(i))
        self.assertTrue(np.array_equal(s.pairs()["i"][: len(i)], i))
        self.assertTrue(np.array_equal(s.pairs()["j"][: len(j)], j))
        s.advance(100)
        self.assertGreater(s.observe()["stress_top_envelope_pa"], 0.0, "the walls press on the cylinder's ends")

    def test_cylinder_of_the_case_file(self):
        r0, site, d, h = 0.05, 0.05 * np.sqrt(2.0), 0.6, 1.2
        text = re.sub(r"^grid = .*$", f'shape = "cylinder"\ndiameter = {d}\nheight = {h}',
                      CASE_A.read_text(), flags=re.M)
        (WORK / "cylinder.toml").write_text(text)
        self.assertEqual(run("check", WORK / "cylinder.toml").returncode, 0)
        s = rockdem.Simulation(rockdem.Case.from_toml(str(WORK / "cylinder.toml")))
        # the sites of the smallest block spanning d - 2 r0 across and h - 2 r0 up whose sphere
        # lies inside the cylinder about the block's centre line (1e-9: rounding of the spans)
        n_across, n_up = int((d - 2 * r0) / site + 1e-9) + 1, int((h - 2 * r0) / site + 1e-9) + 1
        x = fcc_sites([n_across, n_across, n_up], r0)
        axis = (n_across - 1) * site / 2
        rho = np.hypot(x[:, 0] - axis, x[:, 1] - axis)
        x = x[rho <= d / 2 - r0 + 1e-9 * r0]
        self.assertEqual((n_across, n_up), (8, 16))
        self.assertTrue(np.array_equal(s.positions, x))
        i, _ = touching_by_brute_force(x, r0)
        self.assertEqual(s.bonds_initial, len(i))
        s.advance(200)
        row = s.observe()
        reach = rho[rho <= d / 2 - r0 + 1e-9 * r0].max()  # the areas: circles of the centres and spheres
        self.assertAlmostEqual(row["stress_top_centres_pa"] / row["stress_top_envelope_pa"],
                               ((reach + r0) / reach) ** 2, delta=1e-12)  # one force, two areas: rounding
        with self.assertRaisesRegex(rockdem.CaseError, r'both.toml:\d+: sample.grid: only with sample.shape = "block"'):
            (WORK / "both.toml").write_text(text.replace("[sample]\n", "[sample]\ngrid = [5, 5, 5]\n"))
            rockdem.Case.from_toml(str(WORK / "both.toml"))

    def test_thinnest_cylinders_hold_elements(self):
        r0, site = 0.05, 0.05 * np.sqrt(2.0)
        d_min, h_min = 2 * (r0 + site), 2 * r0 + site  # three sites across, two layers
        base = rockdem.Case.from_toml(str(CASE_A)).to_dict()
        del base["sample"]["grid"]
        for d in np.linspace(d_min, d_min + 3 * site, 31):
            for h in (h_min, h_min + site):
                base["sample"].update(shape="cylinder", diameter=float(d), height=float(h))
                n = rockdem.Simulation(rockdem.Case.from_dict(base)).positions.shape[0]
                self.assertGreaterEqual(n, 2, (d, h))
        base["sample"]["diameter"] = d_min * (1 - 1e-9)
        with self.assertRaisesRegex(rockdem.CaseError, r"^dict: sample.diameter: must be at least"):
            rockdem.Case.from_dict(base)

    def test_bad_centres(self):
        case = small()
        x = fcc_sites([3, 3, 3], 0.05)
        with self.assertRaisesRegex(rockdem.CaseError, r"centres: elements 0 and 1 overlap"):
            rockdem.Simulation(case, centres=np.vstack([x[:1], x[:1] + 0.01, x[1:]]))
        with self.assertRaisesRegex(rockdem.CaseError, r"centres: must be an \(n, 3\) array"):
            rockdem.Simulation(case, centres=np.zeros((4, 2)))
        bad = x.copy()
        bad[2, 1] = np.nan
        with self.assertRaisesRegex(rockdem.CaseError, r"centres: element 2 is not finite"):
            rockdem.Simulation(case, centres=bad)


def csv_body(path):
    return path.read_bytes().split(b"\n", 1)[1]  # line 1 is the provenance line


class Runs(unittest.TestCase):
    def test_run_is_byte_identical_to_the_command_line(self):
        case_path = small_case(WORK / "run.toml")
        cli, py = WORK / "run_cli", WORK / "run_py"
        self.assertEqual(run("run", case_path, "--out", cli, "--force", "--quiet").returncode, 0)
        rows = []
        summary = rockdem.run(rockdem.Case.from_toml(str(case_path)), out=str(py), threads=2,
                              progress=rows.append, force=True)
        for name in ("stress_strain.csv", "breaks.csv"):
            self.assertEqual(csv_body(py / name), csv_body(cli / name), name)
        self.assertGreater(len(csv_body(cli / "breaks.csv").splitlines()), 10, "the case fractures")
        expected = json.loads((cli / "summary.json").read_text())
        for k in ("wall_seconds", "threads"):
            expected.pop(k), summary.pop(k)
        self.assertEqual(summary, expected)
        lines = (cli / "stress_strain.csv").read_text().splitlines()[2:]
        self.assertEqual(len(rows), len(lines), "progress gets every row")
        self.assertEqual(rows[-1]["step"], int(lines[-1].split(",")[0]))
        self.assertEqual(rows[-1]["stress_top_envelope_pa"], float(lines[-1].split(",")[4]))

    def test_run_folder_checks_and_a_raising_progress(self):
        case = small()
        out = WORK / "run_mine"
        shutil.rmtree(out, ignore_errors=True)
        out.mkdir()
        (out / "precious.txt").write_text("keep me")
        with self.assertRaisesRegex(rockdem.CaseError, "force=True|not a rockdem run folder|holds"):
            rockdem.run(case, out=str(out), force=True)
        self.assertEqual((out / "precious.txt").read_text(), "keep me")

        def stop(row):
            if row["step"] >= 1000:
                raise ZeroDivisionError("mine")
        out2 = WORK / "run_stopped"
        with self.assertRaisesRegex(ZeroDivisionError, "mine"):
            rockdem.run(case, out=str(out2), progress=stop, force=True)
        self.assertTrue((out2 / "checkpoint.bin").exists(), "stopped as an interrupted run")
        self.assertEqual(json.loads((out2 / "summary.json").read_text())["status"], "interrupted")

    def test_a_kernel_not_built_is_refused_and_changes_nothing(self):
        # the kernel is chosen once per process: a child with ROCKDEM_KERNEL set
        case_path, out = small_case(WORK / "kernel.toml"), WORK / "run_kernel"
        shutil.rmtree(out, ignore_errors=True)
        child = ("import sys, rockdem\n"
                 "try: rockdem.run(rockdem.Case.from_toml(sys.argv[1]), out=sys.argv[2])\n"
                 "except rockdem.CaseError as e: print(e)\n")
        r = subprocess.run([sys.executable, "-c", child, str(case_path), str(out)], capture_output=True,
                           text=True, env=dict(os.environ, ROCKDEM_KERNEL="avx9"))
        self.assertIn("ROCKDEM_KERNEL=avx9: not a kernel of this build", r.stdout, r.stderr)
        self.assertFalse(out.exists())


CHILD = r"""
import os, signal, sys, time, rockdem
case = rockdem.Case.from_toml(sys.argv[1])
def progress(row):
    if row["step"] == 1000:
        print("running", flush=True)
    time.sleep(0.0005)  # slow enough for the parent's signal to arrive mid-run
if sys.argv[3] == "run":
    rockdem.run(case, out=sys.argv[2], progress=progress, force=True)
else:
    sim = rockdem.Simulation(case)
    try:
        print("running", flush=True)
        sim.advance(10**9)
    except KeyboardInterrupt:
        print("stopped at", sim.step, flush=True)
        sim.advance(3)
        print("went on to", sim.step, flush=True)
"""


class CtrlC(unittest.TestCase):
    def child(self, mode, out):
        case_path = small_case(WORK / "sigint.toml")
        env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE")
        p = subprocess.Popen([sys.executable, "-c", CHILD, str(case_path), str(out), mode], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(p.stdout.readline().strip(), "running")
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=60)
        return case_path, p.returncode, stdout, stderr

    def test_sigint_ends_a_run_with_its_checkpoint_and_the_cli_resumes_it(self):
        out = WORK / "run_sigint"
        case_path, rc, _, stderr = self.child("run", out)
        self.assertNotEqual(rc, 0)
        self.assertIn("KeyboardInterrupt: interrupted at step", stderr)
        self.assertTrue((out / "checkpoint.bin").exists())
        self.assertEqual(json.loads((out / "summary.json").read_text())["status"], "interrupted")
        r = run("run", "--resume", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        whole = WORK / "run_sigint_whole"
        self.assertEqual(run("run", case_path, "--out", whole, "--force", "--quiet").returncode, 0)
        for name in ("stress_strain.csv", "breaks.csv"):
            self.assertEqual((out / name).read_bytes(), (whole / name).read_bytes(), name)

    def test_sigint_ends_advance_between_steps(self):
        _, rc, stdout, stderr = self.child("advance", WORK / "unused")
        self.assertEqual(rc, 0, stderr)
        m = re.search(r"stopped at (\d+)\nwent on to (\d+)", stdout)
        self.assertIsNotNone(m, stdout)
        self.assertEqual(int(m.group(2)), int(m.group(1)) + 3)
        self.assertEqual(int(m.group(1)) % 100, 0, "signals are looked at every 100 steps")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
