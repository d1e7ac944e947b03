#!/usr/bin/python3
"""Command line: bad input gets a clear error and exit code 2 with no run folder; a run split
by interruption and resumed is byte-identical to the unsplit run; SIGTERM ends a run cleanly;
a non-finite value stops the run with exit code 3 naming step, element and quantity; the
benchmark prints every figure it promises.

Usage: test_cli.py ROCKDEM CASE_A_TOML WORKDIR
"""
import json
import os
import pty
import re
import shutil
import signal
import subprocess
import sys
import time
import unittest
from pathlib import Path

from runkit import CASE_A, ROCKDEM, WORK, edit, run, same_outputs, small_case


class BadInput(unittest.TestCase):
    def expect_error(self, case_text, *needles, extra=()):
        case = WORK / "bad.toml"
        case.write_text(case_text)
        out = WORK / "bad_run"
        shutil.rmtree(out, ignore_errors=True)
        r = run("run", case, "--out", out, *extra)
        self.assertEqual(r.returncode, 2, r.stderr)
        for n in needles:
            self.assertIn(n, r.stderr)
        self.assertFalse(out.exists(), "no run folder may be created for bad input")
        return r.stderr

    def test_typo_names_key_line_and_suggestion(self):
        text = edit(CASE_A.read_text(), "friction = 0.6        # mu", "fricton = 0.6")
        self.expect_error(text, "bad.toml:16: material.fricton: unknown key", "did you mean 'friction'")

    def test_unphysical_values(self):
        base = CASE_A.read_text()
        for old, new, key in [("radius = 0.05", "radius = 0", "sample.radius: must be in [5e-08, 50000] m (got 0)"),
                              ("mass = 1.12", "mass = -1", "sample.mass: must be in"),
                              ("ks = 1.0e6", "ks = -1e6", "material.ks: must be in [1, 1e+12] N/m"),
                              ("friction = 0.6        # mu", "friction = -0.1", "material.friction: must be in [0, 10]"),
                              ("damping_normal = 0.2", "damping_normal = 1.01", "material.damping_normal: must be in [0, 1]"),
                              ("final_strain = 0.010", "final_strain = 0", "loading.final_strain: must be in (0, 0.5)"),
                              ("grid = [15, 15, 37]", "grid = [1, 1, 1]", "sample.grid"),
                              ("weak_fraction = 0.0", "weak_fraction = 1.5", "sample.weak_fraction: must be in [0, 1]")]:
            with self.subTest(key=key):
                self.expect_error(edit(base, old, new), key)

    def test_time_step_above_the_stability_bound(self):
        text = edit(CASE_A.read_text(), "time_step = 1.0e-4", "time_step = 1.0e-3")
        err = self.expect_error(text, "loading.time_step", "above the stability bound", "--allow-unstable")
        self.assertRegex(err, r"stability bound 0\.000\d+ s")

    def test_command_line_errors(self):
        self.assertEqual(run("run", WORK / "missing.toml").returncode, 2)
        self.assertIn("cannot open case file", run("run", WORK / "missing.toml").stderr)
        self.assertEqual(run("run", CASE_A, "--thread", "2").returncode, 2)
        self.assertEqual(run("frobnicate").returncode, 2)
        r = run("run", CASE_A, "--out", "/proc/rockdem_cannot_write_here")
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot create or write", r.stderr)
        self.assertEqual(run("--help").returncode, 0)
        v = run("--version")
        self.assertEqual(v.returncode, 0)
        self.assertRegex(v.stdout, r"\d+\.\d+\.\d+")

    def test_existing_run_folder_needs_force(self):
        out = WORK / "existing"
        out.mkdir(exist_ok=True)
        (out / "precious.txt").write_text("keep me")
        r = run("run", small_case(WORK / "s.toml"), "--out", out, "--quiet")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--force", r.stderr)
        self.assertEqual((out / "precious.txt").read_text(), "keep me")


    def test_fuzz_regressions_are_rejected_cleanly(self):
        """Inputs the fuzzer found (or that guard its limits) get exit 2 and a message."""
        regressions = Path(__file__).resolve().parent.parent / "fuzz" / "regressions"
        files = sorted(regressions.glob("*.toml"))
        self.assertGreater(len(files), 3)
        for f in files:
            with self.subTest(f=f.name):
                r = run("check", f)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertRegex(r.stderr, r"^rockdem: error: .*regressions/" + re.escape(f.name) + r"(:\d+)?: ")


    def test_several_processes_started_by_a_launcher_are_refused(self):
        """Copies started together by mpirun (or srun through PMI) where the build has no MPI
        are refused with exit 2 (each would write the same folder) and nothing is written; with
        MPI, copies of the benchmark from a checkpoint are (a run and the benchmark over
        processes: tests/mpi)."""
        out = WORK / "launched"
        shutil.rmtree(out, ignore_errors=True)
        with_mpi = os.environ.get("ROCKDEM_WITH_MPI") == "1"
        for var, n in (("OMPI_COMM_WORLD_SIZE", "2"), ("PMI_SIZE", "4"), ("PMIX_SIZE", "3")):
            with self.subTest(var=var):
                env = dict(os.environ, **{var: n})
                refused = [("bench", "--from", WORK, "--steps", "1")] if with_mpi else \
                    [("bench", "--steps", "1", "--no-scale"), ("run", CASE_A, "--out", out)]
                for args in refused:
                    r = run(*args, env=env)
                    self.assertEqual(r.returncode, 2, r.stderr)
                    self.assertIn(f"started as one of {n} processes", r.stderr)
                    self.assertFalse(out.exists())
        # a launcher's single process runs as any other (the check is enough to show it starts)
        self.assertEqual(run("check", CASE_A, env=dict(os.environ, OMPI_COMM_WORLD_SIZE="1")).returncode, 0)


class Decompose(unittest.TestCase):
    """rockdem decompose: the paper's block on a grid of processes."""

    def test_every_element_owned_once_and_every_bond_evaluated(self):
        for n in (1, 2, 8, 12):
            with self.subTest(processes=n):
                r = run("decompose", CASE_A, "--processes", n, "--json")
                self.assertEqual(r.returncode, 0, r.stderr)
                d = json.loads(r.stdout)
                procs = d["process"]
                self.assertEqual(len(procs), n)
                self.assertEqual(d["grid"][0] * d["grid"][1] * d["grid"][2], n)
                # the paper's block: 4163 elements and (sample.hpp) 22,372 bonds
                self.assertEqual(sum(p["owned"] for p in procs), 4163)
                self.assertEqual(d["bonds"], 22372)
                # a bond across a cut is evaluated on both sides, and counted crossing on both
                self.assertEqual(sum(p["pairs"] for p in procs) - sum(p["crossing_pairs"] for p in procs) // 2, 22372)
                self.assertEqual(sum(p["crossing_pairs"] for p in procs) % 2, 0)
                if n == 1:
                    self.assertEqual(procs[0]["halo"], 0)
                for p in procs:  # 48 bytes (u and phi) per halo element
                    self.assertEqual(p["halo_bytes_per_step"], 48 * p["halo"])
        table = run("decompose", CASE_A, "--processes", 2)
        self.assertEqual(table.returncode, 0, table.stderr)
        self.assertIn("4163 elements, 22372 bonds, 2 processes on a 1x1x2 grid", table.stdout)

    def test_grids_the_block_cannot_use_are_refused(self):
        # 14 sites of r0 sqrt(2) across, the halo 2.232 r0: at most 8 bricks along x and y
        for args, needle in ((("--processes", 1000), "processes do"),
                             (("--processes", 8, "--grid", "3x3x3"), "grid 3x3x3 is not 8 bricks"),
                             (("--processes", 9, "--grid", "9x1x1"), "thinner than the halo")):
            with self.subTest(args=args):
                r = run("decompose", CASE_A, *args)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(str(CASE_A) + ": ", r.stderr)
                self.assertIn(needle, r.stderr)
                self.assertEqual(r.stdout, "")


class WhatARunSays(unittest.TestCase):
    """A run's stderr: in a batch log a line every 5% of the steps and at each snapshot; on a
    terminal one line rewritten in place; always the result at the end; --quiet: nothing."""

    def test_a_batch_log_gets_a_line_every_5_percent_and_the_result(self):
        case = small_case(WORK / "log.toml")
        out = WORK / "log_run"
        r = run("run", case, "--out", out, "--force")  # stderr is a pipe, not a terminal
        self.assertEqual(r.returncode, 0, r.stderr)
        percents = [int(p) for p in re.findall(r"^rockdem: case_a step \d+ of 8000 \( *(\d+)%\)", r.stderr, re.M)]
        self.assertEqual(sorted(set(p for p in percents if p % 5 == 0)), list(range(5, 101, 5)))
        snapshots = re.findall(r"snapshot (elements_\d{4}\.vtu)$", r.stderr, re.M)
        self.assertEqual(snapshots, sorted(f.name for f in out.glob("elements_*.vtu")))
        summary = json.loads((out / "summary.json").read_text())
        m = re.search(r"case_a completed: 8000 of 8000 steps in [0-9.]+ s\n  Young's modulus ([0-9.e+]+) MPa, "
                      r"peak stress ([0-9.e+]+) kPa at strain ([0-9.]+), stress drop at strain ([0-9.]+)\n"
                      r"  bonds broken (\d+) of (\d+) ", r.stderr)
        self.assertIsNotNone(m, r.stderr)
        # four significant digits printed: 5e-4 relative
        self.assertAlmostEqual(float(m.group(1)) * 1e6 / summary["youngs_modulus_pa"], 1.0, delta=5e-4)
        self.assertAlmostEqual(float(m.group(2)) * 1e3 / summary["peak_stress_pa"], 1.0, delta=5e-4)
        self.assertAlmostEqual(float(m.group(3)), summary["strain_at_peak"], delta=1e-5)
        self.assertAlmostEqual(float(m.group(4)), summary["strain_at_drop"], delta=1e-5)
        self.assertEqual(int(m.group(5)), summary["bonds_broken_final"])
        self.assertEqual(int(m.group(6)), summary["bonds_initial"])

    def test_quiet_says_nothing(self):
        r = run("run", small_case(WORK / "quiet.toml"), "--out", WORK / "quiet_run", "--force", "--quiet")
        self.assertEqual((r.returncode, r.stderr), (0, ""))

    def test_a_terminal_gets_no_log_lines_and_the_result(self):
        master, slave = pty.openpty()
        p = subprocess.Popen([ROCKDEM, "run", str(small_case(WORK / "tty.toml")), "--out",
                              str(WORK / "tty_run"), "--force"], stderr=slave, stdout=subprocess.DEVNULL)
        os.close(slave)
        said = b""
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # the run closed its end
                break
            if not chunk:
                break
            said += chunk
        os.close(master)
        self.assertEqual(p.wait(timeout=60), 0)
        self.assertIn(b"case_a completed: 8000 of 8000 steps", said)
        self.assertNotIn(b"%)  strain", said)


class Restart(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.case = small_case(WORK / "restart.toml")
        cls.full = WORK / "full"
        r = run("run", cls.case, "--out", cls.full, "--force", "--quiet")
        assert r.returncode == 0, r.stderr
        cls.breaks = [int(l.split(",")[0]) for l in (cls.full / "breaks.csv").read_text().splitlines()[2:]]
        assert len(cls.breaks) > 100, "the small case must fracture"

    def test_split_runs_are_byte_identical(self):
        mid_fracture = self.breaks[len(self.breaks) // 2]
        for splits in ([1], [2500], [mid_fracture], [mid_fracture + 1, 7999], [1000, 4000, 6000]):
            with self.subTest(splits=splits):
                out = WORK / "split"
                r = run("run", self.case, "--out", out, "--force", "--quiet", "--stop-at-step", splits[0])
                self.assertEqual(r.returncode, 4, r.stderr)
                self.assertIn('"status": "interrupted"', (out / "summary.json").read_text())
                for s in splits[1:]:
                    self.assertEqual(run("run", "--resume", out, "--quiet", "--stop-at-step", s).returncode, 4)
                r = run("run", "--resume", out, "--quiet", "--threads", "2")
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIsNone(same_outputs(self.full, out))

    def test_sigterm_checkpoints_and_resumes(self):
        out = WORK / "term"
        case = small_case(WORK / "long.toml", final_strain="0.004")
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.Popen([ROCKDEM, "run", str(case), "--out", str(out), "--force", "--quiet"],
                             stderr=subprocess.PIPE, text=True)
        # the run has begun stepping (its handlers are in place) once its curve is being written
        for _ in range(3000):
            if (out / "stress_strain.csv.part").exists() or p.poll() is not None:
                break
            time.sleep(0.01)
        time.sleep(0.2)
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=60)
        if p.returncode == 0:
            self.skipTest("the run finished before the signal arrived")
        self.assertEqual(p.returncode, 4, err)
        self.assertIn("interrupted at step", err)
        self.assertTrue((out / "checkpoint.bin").exists())
        self.assertIn('"status": "interrupted"', (out / "summary.json").read_text())
        for f in ("stress_strain.csv", "breaks.csv"):
            self.assertTrue((out / f).exists())
            self.assertFalse((out / (f + ".part")).exists(), "no half-written file left behind")
        self.assertEqual(run("run", "--resume", out, "--quiet").returncode, 0)
        ref = WORK / "term_ref"
        self.assertEqual(run("run", case, "--out", ref, "--force", "--quiet").returncode, 0)
        self.assertIsNone(same_outputs(ref, out))

    def test_snapshots_at_the_stress_drop(self):
        # Expected from the curve alone: for each fraction f of output.snapshot_drop, the first
        # row whose stress (top wall, envelope area) is below f times the largest stress of the
        # rows up to it. The small case's curve is sampled every 10 steps, the snapshot step is
        # that row's step exactly (no tolerance: both come from the same rows).
        case = small_case(WORK / "drop.toml", snapshot_strains="[]", snapshot_broken="[]",
                          snapshot_drop="[0.9, 0.5, 0.1]")
        out = WORK / "drop"
        r = run("run", case, "--out", out, "--force", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = (out / "stress_strain.csv").read_text().splitlines()[1:]
        head = lines[0].split(",")
        rows = [dict(zip(head, map(float, l.split(",")))) for l in lines[1:]]
        expected, peak, fractions = [], 0.0, [0.9, 0.5, 0.1]
        for row in rows:
            stress = row["stress_top_envelope_pa"]
            peak = max(peak, stress)
            while fractions and stress < fractions[0] * peak:
                fractions.pop(0)
                if not expected or expected[-1] != int(row["step"]):
                    expected.append(int(row["step"]))
        self.assertGreaterEqual(len(expected), 2, "the small case's stress must drop below half its peak")
        dt = float(re.search(r"^time_step = ([0-9.e+-]+)", case.read_text(), re.M).group(1))
        pvd = (out / "snapshots.pvd").read_text()
        steps = sorted({round(float(t) / dt) for t in re.findall(r'timestep="([^"]+)"', pvd)})
        self.assertEqual(steps, expected)
        # a resume from a checkpoint taken after the peak finds the same drop snapshots
        split = WORK / "drop_split"
        self.assertEqual(run("run", case, "--out", split, "--force", "--quiet", "--stop-at-step",
                             expected[0] + 5).returncode, 4)
        self.assertEqual(run("run", "--resume", split, "--quiet").returncode, 0)
        self.assertIsNone(same_outputs(out, split))

    def test_resume_without_checkpoint_is_an_error(self):
        r = run("run", "--resume", self.full)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no checkpoint.bin", r.stderr)


class Watchdog(unittest.TestCase):
    def test_non_finite_stops_the_run_naming_step_element_quantity(self):
        # 25x the stability bound: every step multiplies the fastest mode by ~(w dt)^2 ~ 400,
        # so the walls' first push overflows to inf/NaN within a few hundred of the 800 steps
        case = small_case(WORK / "unstable.toml", time_step="5.0e-3", final_strain="0.004")
        out = WORK / "nan"
        r = run("run", case, "--out", out, "--force", "--quiet", "--allow-unstable")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertRegex(r.stderr, r"non-finite (force|moment|position) of element \d+ at step \d+")
        self.assertIn('"status": "failed"', (out / "summary.json").read_text())
        self.assertTrue((out / "snapshots.pvd").exists())

    def test_a_reading_that_creates_energy_is_stopped(self):
        # relative_rotation leaves a bond's moments r0 n x fs unresisted by any slip: where
        # bonded elements may rotate (rotation_constraint none), they spin up from nothing, and
        # within a few hundred steps the sample holds more than twice the work the walls did
        # (defaults: within ~4% of it, verification/10)
        case = small_case(WORK / "pumping.toml", final_strain="0.001")
        out = WORK / "pumping"
        r = run("run", case, "--out", out, "--force", "--quiet", "--set",
                'model.rotation_slip="relative_rotation"', "--set", 'model.rotation_constraint="none"')
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertRegex(r.stderr, r"energy balance violated at step \d+ \(strain [0-9.e-]+\)")
        self.assertIn("model.rotation_slip", r.stderr)
        self.assertIn('"status": "failed"', (out / "summary.json").read_text())
        self.assertTrue((out / "snapshots.pvd").exists())
        # the same case with the default reading closes its ledger and completes
        r = run("run", case, "--out", WORK / "balanced", "--force", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_bench_prints_every_figure(self):
        # the benchmark's report, not its speed: both thread counts, the extrapolated and the
        # measured whole run (small_case: 8000 steps), ns per bond-step and element-steps/s,
        # the number of rounds each figure is the fastest of
        case = small_case(WORK / "bench.toml")
        r = run("bench", case, "--steps", "20", "--full-run", "--no-scale", "--rounds", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("fastest of 2 round(s)", r.stdout)
        rows = [l.split() for l in r.stdout.splitlines() if re.match(r"^[12] +\d", l)]
        self.assertEqual([row[0] for row in rows], ["1", "2"])
        for row in rows:
            self.assertEqual(len(row), 7)
            self.assertGreater(float(row[4]), 0.0)  # ns per bond-step
        self.assertEqual(len(re.findall(r"full run \(8000 steps\), EXTRAPOLATED", r.stdout)), 2)
        self.assertEqual(len(re.findall(r"full run \(8000 steps\), MEASURED .*: [0-9.]+ s wall",
                                        r.stdout)), 2)
        # where the time goes, per thread: one line per thread count, a part list per thread,
        # the rest and the step. The step is timed around the whole call and the parts inside
        # the threads, on one clock: the rest (the step less the slowest thread's parts) is
        # never negative, and no thread's parts with the rest exceed the step (one-decimal
        # figures: 0.1 each, 0.3 for a sum)
        parts = re.findall(r"us per step by part \(one more window\):(.*)", r.stdout)
        self.assertEqual(len(parts), 2, r.stdout)
        for threads, line in zip((1, 2), parts):
            per_thread = re.findall(r"thread (\d+): start ([0-9.]+), first loops ([0-9.]+), "
                                    r"pairs ([0-9.]+), wait ([0-9.]+), elements ([0-9.]+)", line)
            self.assertEqual([int(t[0]) for t in per_thread], list(range(threads)), line)
            m = re.search(r"the rest (-?[0-9.]+); step ([0-9.]+)$", line)
            self.assertIsNotNone(m, line)
            rest, step = float(m.group(1)), float(m.group(2))
            self.assertGreaterEqual(rest, -0.1, line)  # one-decimal figures
            for t in per_thread:
                self.assertLessEqual(sum(float(x) for x in t[1:]) + rest, step + 0.3, line)
        # one thread pinned to each of the first two CPUs: their rates added bound the
        # 2-thread figure, which is given as a share of that bound (2-decimal figures: 2%)
        if len(os.sched_getaffinity(0)) >= 2:
            m = re.search(r"1 thread pinned to cpu \d+: ([0-9.]+) ns/bond-step, to cpu \d+: "
                          r"([0-9.]+); two threads on them at best ([0-9.]+) .*: the 2-thread "
                          r"figure is (\d+)% of it", r.stdout)
            self.assertIsNotNone(m, r.stdout)
            a, b, best, share = (float(g) for g in m.groups())
            self.assertAlmostEqual(best, 1.0 / (1.0 / a + 1.0 / b), delta=0.02 * best)
            self.assertAlmostEqual(share, 100.0 * best / float(rows[1][4]), delta=2.0)

    def test_bench_from_a_checkpoint(self):
        # the same figures from a run's checkpoint (small_case, stopped at step 6000 of 8000),
        # with the pairs evaluated and the rest of the run; a folder without a checkpoint is
        # bad input that names the folder
        case = small_case(WORK / "bench_from.toml")
        out = WORK / "bench_from"
        r = run("run", case, "--out", out, "--force", "--quiet", "--stop-at-step", "6000")
        self.assertEqual(r.returncode, 4, r.stderr)
        r = run("bench", "--from", out, "--steps", "10", "--full-run", "--no-scale")
        self.assertEqual(r.returncode, 0, r.stderr)
        m = re.search(r"from step 6000 \(.*checkpoint\.bin\): (\d+) of (\d+) pairs evaluated", r.stdout)
        self.assertIsNotNone(m, r.stdout)
        self.assertLessEqual(int(m.group(1)), int(m.group(2)))
        rows = [l.split() for l in r.stdout.splitlines() if re.match(r"^[12] +\d", l)]
        self.assertEqual([row[0] for row in rows], ["1", "2"])
        self.assertEqual(len(re.findall(r"[0-9.]+ us per step", r.stdout)), 2)
        self.assertEqual(len(re.findall(r"rest of the run \(2000 steps\), EXTRAPOLATED", r.stdout)), 2)
        self.assertEqual(len(re.findall(r"rest of the run \(2000 steps\), MEASURED .*: [0-9.]+ s wall",
                                        r.stdout)), 2)
        r = run("bench", "--from", WORK / "no_such_run", "--no-scale")
        self.assertEqual(r.returncode, 2)
        self.assertIn("no_such_run: no checkpoint.bin to time from", r.stderr)
        # a checkpoint of an earlier format (its magic's last character a 2) is named so
        old = WORK / "bench_from_old"
        shutil.copytree(out, old, dirs_exist_ok=True)
        data = bytearray((old / "checkpoint.bin").read_bytes())
        data[0] = ord("2")  # little-endian: the magic's digit is its first byte
        (old / "checkpoint.bin").write_bytes(bytes(data))
        r = run("bench", "--from", old, "--no-scale")
        self.assertEqual(r.returncode, 2)
        self.assertIn("checkpoint of another rockdem version (format 2, this one reads 6)", r.stderr)

    def test_bench_compares_kernels(self):
        # every kernel this CPU runs, from a fracturing block's checkpoint (small_case stopped
        # at step 6000, past its first breaks: chunks of broken and unbonded pairs), one row
        # each, widest first; each ratio is the row's 1-thread figure over the widest's and
        # the baseline's (2-decimal figures: 0.01, and 1% for the ns figures' rounding), and
        # the kernels and thread counts agree to the bit
        case = small_case(WORK / "bench_kernels.toml")
        out = WORK / "bench_kernels"
        r = run("run", case, "--out", out, "--force", "--quiet", "--stop-at-step", "6000")
        self.assertEqual(r.returncode, 4, r.stderr)
        r = run("bench", "--from", out, "--kernels", "--steps", "20", "--rounds", "2")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        built = re.search(r"\(built: (.*); ROCKDEM_KERNEL picks one\)", r.stdout).group(1).split(", ")
        here = [k for k in built if not k.endswith("(not on this CPU)")]
        rows = [l.split() for l in r.stdout.splitlines() if l.split() and l.split()[0] in here]
        self.assertEqual([row[0] for row in rows], here, r.stdout)
        ns = [float(row[2]) for row in rows]
        for row, t in zip(rows, ns):
            self.assertGreater(float(row[3]), 0.0)
            self.assertAlmostEqual(float(row[4]), t / ns[0], delta=0.01 + 0.01 * t / ns[0])
            self.assertAlmostEqual(float(row[5]), t / ns[-1], delta=0.01 + 0.01 * t / ns[-1])
        self.assertIn("after 41 steps from the same state: the same bits from every kernel and "
                      "thread count", r.stdout)
        self.assertNotIn("1 thread pinned", r.stdout)  # the comparison only


if __name__ == "__main__":
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=sys.argv[:1], verbosity=2)
