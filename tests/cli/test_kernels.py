"""Every step kernel this CPU runs gives the same bits: a fracturing case-B block on two
threads, run with each kernel forced by ROCKDEM_KERNEL, leaves the same run folder (every
CSV, snapshot and pairs file byte for byte; summary.json but its wall time, thread count and
kernel). The expectation is the widest kernel's folder: the kernels do the same operations in
the same order, only on more or fewer pairs at once (lib/rockdem/kernel/step_kernel.hpp)."""
import json
import os
import shutil
import subprocess
import sys
import unittest

from runkit import ROCKDEM, WORK, run, same_outputs, small_case

KERNELS = ["x86-64-v4", "x86-64-v3", "x86-64", "portable", "native"]


def with_kernel(kernel, *args):
    env = dict(os.environ, ROCKDEM_KERNEL=kernel)
    return run(*args, env=env)


class EveryKernelSameBits(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        WORK.mkdir(parents=True)
        cls.case = small_case(WORK / "kernels.toml", weak_fraction="0.05", weak_seed="7")
        # and the same block with bond moments (model.rotation_constraint = "bond_moment")
        cls.moment_case = small_case(WORK / "kernels_moment.toml", weak_fraction="0.05", weak_seed="7",
                                     rotation_constraint='"bond_moment"')
        cls.ran, cls.ran_moment = {}, {}
        for k in KERNELS:
            out = WORK / k
            r = with_kernel(k, "run", cls.case, "--out", out, "--threads", "2", "--quiet")
            if r.returncode == 2 and ("not a kernel of this build" in r.stderr or "lacks the instructions" in r.stderr):
                continue  # not built, or not for this CPU
            assert r.returncode == 0, r.stderr
            cls.ran[k] = out
            out = WORK / f"{k}_moment"
            r = with_kernel(k, "run", cls.moment_case, "--out", out, "--threads", "2", "--quiet")
            assert r.returncode == 0, r.stderr
            cls.ran_moment[k] = out

    def test_at_least_two_kernels_ran(self):
        # every x86-64 build has three; a native or non-x86 build has one and this test cannot compare
        if len(self.ran) < 2:
            self.skipTest(f"one kernel runs here: {sorted(self.ran)}")

    def test_same_folder_whatever_the_kernel(self):
        ref = next(iter(self.ran.values()))
        breaks = (ref / "breaks.csv").read_text().count("\n") - 2  # provenance and header
        self.assertGreater(breaks, 100, "the block must fracture for the comparison to mean much")
        for k, out in self.ran.items():
            with self.subTest(kernel=k):
                self.assertIsNone(same_outputs(ref, out))
                self.assertEqual(json.loads((out / "summary.json").read_text())["kernel"], k)
        ref = next(iter(self.ran_moment.values()))
        for k, out in self.ran_moment.items():
            with self.subTest(kernel=k, reading="bond_moment"):
                self.assertIsNone(same_outputs(ref, out))

    def test_one_binary_runs_on_cpus_without_avx512(self):
        """The binary on emulated CPUs (qemu-user): Haswell (AVX2, no AVX-512) picks x86-64-v3,
        Nehalem (SSE4.2, no AVX) picks x86-64, and each leaves the same folder. A kernel's code
        that ran on a CPU lacking its instructions (a shared instantiation the linker kept, a
        static initialiser) would end the run with an illegal instruction."""
        qemu = shutil.which("qemu-x86_64")
        if not qemu or "x86-64-v4" not in self.ran:
            self.skipTest("needs qemu-x86_64 and an x86-64 build")
        ref = self.ran["x86-64-v4"]
        for cpu, kernel in [("Haswell", "x86-64-v3"), ("Nehalem", "x86-64")]:
            with self.subTest(cpu=cpu):
                out = WORK / f"qemu_{cpu}"
                env = {k: v for k, v in os.environ.items() if k != "ROCKDEM_KERNEL"}
                r = subprocess.run([qemu, "-cpu", cpu, ROCKDEM, "run", str(self.case), "--out", str(out),
                                    "--threads", "2", "--quiet"], capture_output=True, text=True, env=env)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertEqual(json.loads((out / "summary.json").read_text())["kernel"], kernel)
                self.assertIsNone(same_outputs(ref, out))

    def test_a_kernel_not_built_is_refused_and_changes_nothing(self):
        out = WORK / "refused"
        r = with_kernel("avx9", "run", self.case, "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("ROCKDEM_KERNEL=avx9: not a kernel of this build", r.stderr)
        self.assertFalse(out.exists())


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
