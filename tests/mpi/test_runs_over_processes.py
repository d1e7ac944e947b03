#!/usr/bin/python3
"""Runs over processes (mpirun -np N rockdem run): the run folder byte for byte the one-process
run's, through fracture and past it, for cases A and B, any process count and thread count; a
run checkpointed on N processes resumes on M and ends the same; a block the processes cannot
share, a non-finite value and a reading that creates energy stop every process alike, with one
message; a process that dies leaves the last checkpoint usable.

Usage: test_runs_over_processes.py ROCKDEM CASE_A_TOML WORKDIR MPIEXEC
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cli"))
MPIEXEC = sys.argv.pop(4)
from runkit import WORK, ROCKDEM, run, same_outputs, small_case  # noqa: E402

WORK.mkdir(parents=True, exist_ok=True)


# Open MPI: as root, more processes than cores, waiting processes yield, shared memory through
# a buffer
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1",
               OMPI_MCA_btl_vader_single_copy_mechanism="none", OMP_WAIT_POLICY="passive")


def mpirun_command(n, *args, threads=1):
    return [MPIEXEC, "-np", str(n), ROCKDEM, *map(str, args), "--threads", str(threads)]


def mpirun(n, *args, threads=1):
    """rockdem on n processes, each with `threads` threads"""
    return subprocess.run(mpirun_command(n, *args, threads=threads), capture_output=True, text=True,
                          env=MPI_ENV, timeout=600)


def process_of_rank(launcher, rank):
    """The pid of the process of `rank` that the launcher started (Open MPI on one machine starts
    them as its children)."""
    for child in subprocess.run(["pgrep", "-P", str(launcher)], capture_output=True, text=True).stdout.split():
        env = Path(f"/proc/{child}/environ").read_bytes().split(b"\0")
        if f"OMPI_COMM_WORLD_RANK={rank}".encode() in env:
            return int(child)
    return None


def breaks_in(folder):
    return sum(1 for line in (Path(folder) / "breaks.csv").read_text().splitlines()
               if line and line[0].isdigit())


class SameBytes(unittest.TestCase):
    """The small fracturing block of the command-line tests (5 x 5 x 11, cohesion 5), loaded to
    4x its peak strain so that fragments move between processes; case B with 5% weak bonds, and
    with the other reading of held rotation (held until an element's first bond breaks: its
    broken bonds count, however far their other ends have gone), and with the bond moments
    (a per-bond moment carried in the pair records and checkpoints)."""

    @classmethod
    def setUpClass(cls):
        cls.cases = {
            "a": small_case(WORK / "mpi_a.toml", final_strain="0.003"),
            "b": small_case(WORK / "mpi_b.toml", final_strain="0.003", weak_fraction="0.05"),
            "b_first_break": small_case(WORK / "mpi_b_first_break.toml", final_strain="0.003", weak_fraction="0.05",
                                        rotation_constraint='"held_until_first_break"'),
            "b_bond_moment": small_case(WORK / "mpi_b_bond_moment.toml", final_strain="0.003", weak_fraction="0.05",
                                        rotation_constraint='"bond_moment"'),
        }
        cls.serial = {}
        for name, case in cls.cases.items():
            out = WORK / f"mpi_{name}_serial"
            shutil.rmtree(out, ignore_errors=True)
            r = run("run", case, "--out", out, "--quiet")
            assert r.returncode == 0, r.stderr
            cls.serial[name] = out

    def test_any_process_and_thread_count(self):
        # the one-process run must fracture for the comparison to mean anything: hundreds of
        # breaks, and contact searches after them (the fragments' elements change process)
        for name in self.cases:
            self.assertGreater(breaks_in(self.serial[name]), 300, name)
        for name, n, threads in (("a", 2, 1), ("a", 3, 2), ("a", 4, 1), ("b", 2, 2), ("b", 4, 1), ("b", 8, 1),
                                   ("b_first_break", 3, 1), ("b_bond_moment", 3, 1), ("b_bond_moment", 4, 2)):
            with self.subTest(case=name, processes=n, threads=threads):
                out = WORK / f"mpi_{name}_{n}x{threads}"
                shutil.rmtree(out, ignore_errors=True)
                r = mpirun(n, "run", self.cases[name], "--out", out, "--quiet", threads=threads)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIsNone(same_outputs(self.serial[name], out))
                self.assertIn(f'"processes": {n}', (out / "summary.json").read_text())

    def test_restart_on_another_process_count(self):
        # checkpointed on 3 processes, resumed on 2; checkpointed on one, resumed on 4
        for name, first, then in (("b", 3, 2), ("a", 1, 4), ("b_bond_moment", 2, 3)):
            with self.subTest(case=name, first=first, then=then):
                out = WORK / f"mpi_{name}_restart_{first}_{then}"
                shutil.rmtree(out, ignore_errors=True)
                args = ("run", self.cases[name], "--out", out, "--quiet", "--stop-at-step", "3000")
                r = mpirun(first, *args) if first > 1 else run(*args)
                self.assertEqual(r.returncode, 4, r.stderr)
                self.assertTrue((out / "checkpoint.bin").exists())
                r = mpirun(then, "run", "--resume", out, "--quiet")
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIsNone(same_outputs(self.serial[name], out))


    def test_a_process_that_dies_leaves_the_checkpoint_usable(self):
        """Process 1 of 3 killed (SIGKILL) after the first checkpoint: the launcher stops the
        others, and the run resumes on 2 processes from its last checkpoint to the one-process
        run's bytes."""
        case = small_case(WORK / "mpi_a_dies.toml", final_strain="0.003", checkpoint_every="2000")
        serial, out = WORK / "mpi_a_dies_serial", WORK / "mpi_a_dies"
        for folder in (serial, out):
            shutil.rmtree(folder, ignore_errors=True)
        r = run("run", case, "--out", serial, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        launcher = subprocess.Popen(mpirun_command(3, "run", case, "--out", out, "--quiet"),
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=MPI_ENV)
        deadline = time.monotonic() + 300
        while not (out / "checkpoint.bin").exists() and launcher.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        victim = process_of_rank(launcher.pid, 1)
        self.assertIsNotNone(victim, "process 1 not found, or the run ended before a checkpoint")
        os.kill(victim, signal.SIGKILL)
        self.assertNotEqual(launcher.wait(timeout=300), 0)
        self.assertFalse((out / "summary.json").exists())  # it did not finish
        r = mpirun(2, "run", "--resume", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIsNone(same_outputs(serial, out))


class Bench(unittest.TestCase):
    def test_bench_prints_every_process(self):
        """mpirun -np 2 rockdem bench: a line per process (its elements, halo, pairs and
        seconds computing, waiting, exchanging, searching) and the whole's rate; the elements
        owned add up to the sample's, and each process's part has a halo."""
        case = small_case(WORK / "mpi_bench.toml")
        r = mpirun(2, "bench", case, "--steps", "50")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = [l.split() for l in r.stdout.splitlines() if re.match(r"^[01] +\d", l)]
        self.assertEqual([int(x[0]) for x in rows], [0, 1], r.stdout)
        layout = json.loads(run("decompose", case, "--processes", "2", "--json").stdout)
        self.assertEqual(sum(int(x[1]) for x in rows), layout["elements"], r.stdout)
        self.assertEqual([int(x[2]) for x in rows], [p["halo"] for p in layout["process"]], r.stdout)
        for x in rows:
            self.assertTrue(all(float(v) >= 0 for v in x[4:]), r.stdout)
        self.assertRegex(r.stdout, r"all: [0-9.]+ s wall, [0-9.]+ ns per bond-step")
        self.assertRegex(r.stdout, r"one contact search: [0-9.]+ s at most, [0-9.]+ s at least .*; [0-9.]+ MB at most")


class Refusals(unittest.TestCase):
    def test_a_block_too_small_for_the_processes(self):
        """Refused by every process with exit 2 before anything is written; one message."""
        out = WORK / "mpi_too_small"
        shutil.rmtree(out, ignore_errors=True)
        case = small_case(WORK / "mpi_small.toml", grid="[3, 3, 3]")
        r = mpirun(8, "run", case, "--out", out)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.count("rockdem: error:"), 1, r.stderr)
        self.assertIn("8 processes: no grid of bricks at least the halo wide fits", r.stderr)
        self.assertFalse(out.exists())

    def test_non_finite_and_energy_stop_every_process_alike(self):
        """The one-process run's exit code 3, message (step, element, quantity) and folder."""
        unstable = small_case(WORK / "mpi_unstable.toml", time_step="5.0e-3", final_strain="0.004")
        pumping = small_case(WORK / "mpi_pumping.toml", final_strain="0.001")
        relative = ("--set", 'model.rotation_slip="relative_rotation"', "--set", 'model.rotation_constraint="none"')
        for name, case, extra, needle in (("nan", unstable, ("--allow-unstable",), "non-finite"),
                                          ("energy", pumping, relative, "energy balance violated")):
            with self.subTest(name):
                one, many = WORK / f"mpi_{name}_1", WORK / f"mpi_{name}_3"
                for d in (one, many):
                    shutil.rmtree(d, ignore_errors=True)
                r1 = run("run", case, "--out", one, "--quiet", *extra)
                r3 = mpirun(3, "run", case, "--out", many, "--quiet", *extra)
                self.assertEqual(r1.returncode, 3, r1.stderr)
                self.assertEqual(r3.returncode, 3, r3.stderr)
                failed = lambda r: [l for l in r.stderr.splitlines() if l.startswith("rockdem: run failed")]
                self.assertEqual(len(failed(r3)), 1, r3.stderr)
                self.assertIn(needle, failed(r3)[0])
                self.assertEqual(failed(r1), [l.replace(str(many), str(one)) for l in failed(r3)])
                self.assertIsNone(same_outputs(one, many))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
