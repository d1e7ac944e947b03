#!/usr/bin/python3
"""More processes times threads than the machine has cores, as a user starts them: mpirun -np 3
rockdem run CASE --threads 2, without OMP_WAIT_POLICY or Open MPI's mpi_yield_when_idle set.
Spinning waits would hold the cores the working threads need (the 138-element block took
over 100 s against 1 s for one process); rockdem makes the waits passive and says so. The run
must end within a generous bound (60 s: tens of times one process's second, far below the
spinning runs' minutes) with the one-process run's bytes. Negative control: a user's own
OMP_WAIT_POLICY is left alone, without the warning.

Usage: test_oversubscribed.py ROCKDEM CASE_A_TOML WORKDIR MPIEXEC
"""
import os
import subprocess
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cli"))
MPIEXEC = sys.argv.pop(4)
from runkit import ROCKDEM, WORK, run, same_outputs, small_case  # noqa: E402

WORK.mkdir(parents=True, exist_ok=True)
# as root, more processes than slots, shared memory through a buffer: what a container needs;
# nothing about waiting
BASE = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "OMPI_MCA_mpi_yield_when_idle")}
BASE.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
            OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_btl_vader_single_copy_mechanism="none")


class Oversubscribed(unittest.TestCase):
    def test_three_processes_of_two_threads_on_fewer_cores(self):
        n = 3
        threads = max(1, (os.cpu_count() or 1) // n + 1)  # n x threads beyond the cores
        case = small_case(WORK / "over.toml", final_strain="0.0004", snapshot_strains="[0.0002]")
        one, many = WORK / "over_one", WORK / "over_many"
        self.assertEqual(run("run", case, "--out", one, "--force", "--quiet").returncode, 0)
        r = subprocess.run([MPIEXEC, "-np", str(n), ROCKDEM, "run", str(case), "--out", str(many), "--force",
                            "--quiet", "--threads", str(threads)],
                           capture_output=True, text=True, env=BASE, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr.count("OMP_WAIT_POLICY=passive"), 1, r.stderr)
        self.assertIn(f"{n} processes of {threads} threads", r.stderr)
        self.assertIsNone(same_outputs(one, many))

    def test_a_wait_policy_of_the_user_is_kept(self):
        case = small_case(WORK / "over_user.toml", final_strain="0.0001", snapshot_strains="[]")
        r = subprocess.run([MPIEXEC, "-np", "3", ROCKDEM, "run", str(case), "--out", str(WORK / "over_user"),
                            "--force", "--quiet", "--threads", "2"],
                           capture_output=True, text=True, env=dict(BASE, OMP_WAIT_POLICY="PASSIVE"), timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("warning", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
