#!/usr/bin/python3
"""A user's files are never lost and a run never continues from corrupt or foreign state.

Each class below is one way a careless or hostile user can hurt a run folder or a result:
--force on what is not a run folder, a refused resume that changes the folder, a damaged or
foreign checkpoint, numbers beyond a double or beyond their documented range, input that
would exhaust memory, and messages that blame the wrong place. A refused command must exit 2
and leave every byte where it was: the tests hash the folder before and after.

Usage: test_data_safety.py ROCKDEM CASE_A_TOML WORKDIR
"""
import os
import resource
import shutil
import subprocess
import time
import unittest

from runkit import (CASE_A, ROCKDEM, WORK, edit, folder_digest, run, same_outputs,
                    small_case)


def fresh(name):
    """An empty folder under WORK."""
    d = WORK / name
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    return d


def stopped_run(name, step, **changes):
    """The folder of a small case stopped at `step` (so holding a checkpoint of that step)."""
    case = small_case(WORK / f"{name}.toml", checkpoint_every="1000", **changes)
    out = WORK / name
    r = run("run", case, "--out", out, "--force", "--quiet", "--stop-at-step", step)
    assert r.returncode == 4, r.stderr
    return out


def copy_of(folder, name, damage=lambda d: None):
    """A copy of a run folder under WORK, then damaged by `damage`."""
    d = WORK / name
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(folder, d)
    damage(d)
    return d


class Refusal(unittest.TestCase):
    def assert_refused(self, r, *needles):
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertTrue(r.stderr.startswith("rockdem: error: "), r.stderr)
        for n in needles:
            self.assertIn(n, r.stderr)


class ForceReplacesOnlyRunFolders(Refusal):
    """--force replaces a folder only when it is a run folder (its case.toml written by
    rockdem) holding nothing but a run's own files; the case name is a plain file name."""

    def setUp(self):
        self.case = small_case(WORK / "force.toml", final_strain="0.0005")

    def test_a_folder_that_holds_no_run_is_refused(self):
        d = fresh("thesis")
        (d / "thesis.tex").write_text("\\documentclass{article}")
        before = folder_digest(d)
        self.assert_refused(run("run", self.case, "--out", d, "--force", "--quiet"),
                            str(d), "not a rockdem run folder")
        self.assertEqual(folder_digest(d), before)

    def test_a_file_given_as_out_is_refused(self):
        f = fresh("file_out") / "results.txt"
        f.write_text("not a folder")
        before = folder_digest(f)
        self.assert_refused(run("run", self.case, "--out", f, "--force", "--quiet"), str(f), "is a file")
        self.assertEqual(folder_digest(f), before)

    def test_a_run_folder_with_a_users_file_is_refused(self):
        d = fresh("run_with_notes")
        self.assertEqual(run("run", self.case, "--out", d, "--force", "--quiet").returncode, 0)
        (d / "notes.txt").write_text("my analysis")
        before = folder_digest(d)
        self.assert_refused(run("run", self.case, "--out", d, "--force", "--quiet"), "notes.txt",
                            "did not write")
        self.assertEqual(folder_digest(d), before)

    def test_a_run_folder_is_replaced(self):
        d = fresh("replaced")
        self.assertEqual(run("run", self.case, "--out", d, "--force", "--quiet").returncode, 0)
        (d / "checkpoint.bin.part").write_bytes(b"left by a killed run")
        r = run("run", self.case, "--out", d, "--force", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse((d / "checkpoint.bin.part").exists())
        self.assertTrue((d / "summary.json").exists())

    def test_a_folder_in_use_is_refused(self):
        # a second command on the folder of a run still running would mix or delete its files
        d = fresh("in_use")
        case = small_case(WORK / "in_use.toml", final_strain="0.004")
        p = subprocess.Popen([ROCKDEM, "run", str(case), "--out", str(d), "--force", "--quiet"],
                             stderr=subprocess.PIPE, text=True)
        try:
            for _ in range(200):
                if (d / "case.toml").exists() or p.poll() is not None:
                    break
                time.sleep(0.01)
            r = run("run", case, "--out", d, "--force", "--quiet")
            if p.poll() is not None:
                self.skipTest("the run finished before the second command")
            self.assert_refused(r, str(d), "in use by another rockdem command")
        finally:
            _, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 0, err)
        self.assertIn('"status": "completed"', (d / "summary.json").read_text())

    def test_the_case_name_is_a_plain_file_name(self):
        # the name builds the default folder runs/<name>: ".." would make --force empty the
        # working directory, "a/b" or "../x" would write outside runs/
        cwd = fresh("name_cwd")
        (cwd / "precious.txt").write_text("keep me")
        before = folder_digest(cwd)
        for name in ["..", ".", "../escape", "a/b", "", "x" * 65, "-rf", "tab\\there", "nul\\u0001"]:
            with self.subTest(name=name):
                case = WORK / "named.toml"
                case.write_text(edit(self.case.read_text(), 'name = "case_a"', f'name = "{name}"'))
                r = run("run", case, "--force", "--quiet", cwd=cwd)
                self.assert_refused(r, "named.toml:2: name: must be a plain file name")
        self.assertEqual(folder_digest(cwd), before)


class RefusedResumeChangesNothing(Refusal):
    """Every check of a resume happens before a byte of the folder changes."""

    @classmethod
    def setUpClass(cls):
        cls.stopped = stopped_run("stopped", 3500)

    def damaged(self, name, damage):
        return copy_of(self.stopped, name, damage)

    def assert_resume_refused(self, d, *needles):
        before = folder_digest(d)
        self.assert_refused(run("run", "--resume", d, "--quiet"), *needles)
        self.assertEqual(folder_digest(d), before, "a refused resume changed the folder")

    def test_a_missing_csv(self):
        d = self.damaged("no_breaks", lambda d: (d / "breaks.csv").unlink())
        self.assert_resume_refused(d, "breaks.csv: missing")

    def test_a_csv_shorter_than_the_checkpoint_says(self):
        def cut(d):
            f = d / "stress_strain.csv"
            f.write_bytes(f.read_bytes()[:1000])
        self.assert_resume_refused(self.damaged("short_csv", cut), "stress_strain.csv: shorter than")

    def test_a_csv_changed_before_the_checkpoint(self):
        def change(d):
            f = d / "stress_strain.csv"
            data = bytearray(f.read_bytes())
            data[2000] = ord("9") if data[2000] != ord("9") else ord("8")
            f.write_bytes(bytes(data))
        self.assert_resume_refused(self.damaged("changed_csv", change), "stress_strain.csv: its first",
                                   "differ")

    def test_a_missing_snapshot(self):
        d = self.damaged("no_snapshot", lambda d: (d / "elements_0000.vtu").unlink())
        self.assert_resume_refused(d, "elements_0000.vtu: missing")

    def test_a_stop_step_not_after_the_checkpoint(self):
        # it would never stop: the run would go on to its end
        d = self.damaged("stop_before", lambda d: None)
        before = folder_digest(d)
        r = run("run", "--resume", d, "--quiet", "--stop-at-step", "2000")
        self.assert_refused(r, "--stop-at-step 2000 is not after the checkpoint's step 3500")
        self.assertEqual(folder_digest(d), before)

    def test_the_undamaged_folder_resumes(self):
        d = self.damaged("undamaged", lambda d: None)
        r = run("run", "--resume", d, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)


class CorruptOrForeignCheckpoint(Refusal):
    """A checkpoint carries a digest of its content and the fingerprint of its case."""

    @classmethod
    def setUpClass(cls):
        cls.stopped = stopped_run("ckpt_stopped", 3000)
        # the same block with another cohesion: the same sizes, another case
        cls.other = stopped_run("ckpt_other", 3000, cohesion="6.0")

    def copy(self, name):
        return copy_of(self.stopped, name)

    def test_flipped_bytes_in_the_middle_are_refused(self):
        d = self.copy("ckpt_flipped")
        f = d / "checkpoint.bin"
        data = bytearray(f.read_bytes())
        for k in (len(data) // 2, len(data) // 2 + 1):  # inside the element state
            data[k] ^= 0x5A
        f.write_bytes(bytes(data))
        before = folder_digest(d)
        self.assert_refused(run("run", "--resume", d, "--quiet"), "checkpoint.bin", "corrupt")
        self.assertEqual(folder_digest(d), before)
        self.assert_refused(run("bench", "--from", d, "--no-scale", "--steps", "1"), "corrupt")

    def test_a_checkpoint_of_another_case_is_refused(self):
        d = self.copy("ckpt_foreign")
        shutil.copy(self.other / "checkpoint.bin", d / "checkpoint.bin")
        before = folder_digest(d)
        self.assert_refused(run("run", "--resume", d, "--quiet"), "checkpoint belongs to another case")
        self.assertEqual(folder_digest(d), before)

    def test_an_edited_case_toml_is_refused(self):
        d = self.copy("ckpt_edited_case")
        t = (d / "case.toml").read_text()
        (d / "case.toml").write_text(t.replace("cohesion = 5.0", "cohesion = 7.0"))
        self.assert_refused(run("run", "--resume", d, "--quiet"), "checkpoint belongs to another case")

    def test_a_truncated_checkpoint_is_refused(self):
        d = self.copy("ckpt_truncated")
        f = d / "checkpoint.bin"
        f.write_bytes(f.read_bytes()[: os.path.getsize(f) // 3])
        self.assert_refused(run("run", "--resume", d, "--quiet"), "checkpoint.bin")


class ExtremeNumbers(Refusal):
    """Numbers beyond a double or a 64-bit integer are refused where they are written, as
    is every value outside its documented range (rockdem check --keys)."""

    def check(self, text):
        case = WORK / "extreme.toml"
        case.write_text(text)
        return run("check", case)

    def test_literals_beyond_a_double(self):
        base = CASE_A.read_text()
        for old, line, key in [("ks = 1.0e6", 12, "material.ks"), ("time_step = 1.0e-4", 28, "loading.time_step"),
                               ("radius = 0.05", 6, "sample.radius")]:
            for literal in ["1e400", "-1e400", "1e-400"]:
                with self.subTest(key=key, literal=literal):
                    r = self.check(edit(base, old, old.split(" = ")[0] + " = " + literal))
                    self.assert_refused(r, f"extreme.toml:{line}: {key}: '{literal}' is outside the range of a double")

    def test_integers_beyond_64_bits(self):
        base = CASE_A.read_text()
        for old, new, key in [("weak_seed = 0", "weak_seed = 99999999999999999999999", "sample.weak_seed"),
                              ("weak_seed = 0", "weak_seed = -99999999999999999999999", "sample.weak_seed"),
                              ("sample_every = 10", "sample_every = 18446744073709551616", "output.sample_every"),
                              ("grid = [15, 15, 37]", "grid = [15, 15, 99999999999999999999]", "sample.grid")]:
            with self.subTest(new=new):
                self.assert_refused(self.check(edit(base, old, new)), f"{key}: '", "64-bit integer")
        r = run("run", CASE_A, "--stop-at-step", "99999999999999999999999", "--out", WORK / "never")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertFalse((WORK / "never").exists())

    def test_values_outside_the_documented_range(self):
        # a stiffness more than 1e6 times Table 2's, a radius of 100 km, a time step of 1000 s
        base = CASE_A.read_text()
        for old, new, message in [("ks = 1.0e6", "ks = 1e13", "material.ks: must be in [1, 1e+12] N/m (got 1e+13)"),
                                  ("radius = 0.05", "radius = 1e5", "sample.radius: must be in [5e-08, 50000] m"),
                                  ("time_step = 1.0e-4", "time_step = 1e3", "loading.time_step: must be in [1e-10, 100] s"),
                                  ("cohesion = 127.0", "cohesion = 1e300", "material.cohesion: must be in")]:
            with self.subTest(new=new):
                self.assert_refused(self.check(edit(base, old, new)), message)

    def test_every_key_of_a_case_has_a_documented_range(self):
        r = run("check", "--keys")
        self.assertEqual(r.returncode, 0, r.stderr)
        listed = {line.split()[0] for line in r.stdout.splitlines()[1:]}
        section, keys = "", set()
        for line in CASE_A.read_text().splitlines():
            line = line.split("#")[0].strip()
            if line.startswith("["):
                section = line.strip("[]") + "."
            elif "=" in line:
                keys.add(section + line.split("=")[0].strip())
        self.assertEqual(keys - listed, set())


class MemoryBeforeValidation(Refusal):
    """What cannot fit is refused before it is read or allocated, with the figures."""

    def test_a_file_that_never_ends(self):
        for path in ["/dev/zero", "/dev/urandom"]:
            with self.subTest(path=path):
                self.assert_refused(run("check", path, timeout=20), path, "not a regular file")
        fifo = WORK / "case.fifo"
        if fifo.exists():
            fifo.unlink()
        os.mkfifo(fifo)
        self.assert_refused(run("run", fifo, "--out", WORK / "fifo_run", timeout=20), "not a regular file")

    def test_a_case_file_larger_than_1_mib(self):
        big = WORK / "big.toml"
        big.write_text(CASE_A.read_text() + "#" * (1 << 20) + "\n")
        self.assert_refused(run("check", big, timeout=20), "larger than 1 MiB")

    def test_a_grid_beyond_this_machines_memory(self):
        # below the 1e8-element cap, about 2e2 GB at 2 kB per element: beyond any test machine
        out = WORK / "huge_run"
        shutil.rmtree(out, ignore_errors=True)
        case = WORK / "huge.toml"
        case.write_text(edit(CASE_A.read_text(), "grid = [15, 15, 37]", "grid = [1000, 1000, 199]"))
        r = run("run", case, "--out", out, timeout=60)
        self.assert_refused(r, "huge.toml:5: sample.grid", "GB of memory", "available on this machine")
        self.assertNotIn("bad_alloc", r.stderr)
        self.assertFalse(out.exists())


class MessagesNameTheRealSource(Refusal):
    def test_a_time_step_above_the_bound_names_its_line_or_override(self):
        case = WORK / "msg.toml"
        case.write_text(edit(CASE_A.read_text(), "time_step = 1.0e-4", "time_step = 1.0e-3"))
        self.assert_refused(run("check", case), "msg.toml:28: loading.time_step: 0.001 s is above the stability bound")
        self.assert_refused(run("run", CASE_A, "--set", "loading.time_step=1e-3", "--out", WORK / "never"),
                            "--set loading.time_step=1e-3: loading.time_step: 0.001 s is above")

    def test_a_time_step_beyond_a_double_blames_the_time_step(self):
        case = WORK / "msg.toml"
        case.write_text(edit(CASE_A.read_text(), "time_step = 1.0e-4", "time_step = 1e400"))
        r = run("check", case)
        self.assert_refused(r, "msg.toml:28: loading.time_step:")
        self.assertNotIn("final_strain", r.stderr)

    def test_a_directory_given_as_the_case(self):
        self.assert_refused(run("check", WORK), str(WORK), "is a directory")

    def test_an_override_error_blames_the_override(self):
        for item, needle in [("material.ks=-1", "--set material.ks=-1: material.ks: must be in"),
                             ("material.fricton=1", "--set material.fricton=1: material.fricton: unknown key"),
                             ("loading.time_step=1e400", "--set loading.time_step=1e400: loading.time_step: '1e400'")]:
            with self.subTest(item=item):
                r = run("run", CASE_A, "--set", item, "--out", WORK / "never")
                self.assert_refused(r, needle)
                self.assertNotIn(str(CASE_A), r.stderr)


class ThreadsAndWriteErrors(Refusal):
    def test_more_threads_than_the_machine_has_warns_once(self):
        case = small_case(WORK / "threads.toml", final_strain="0.0005")
        ref, many = WORK / "threads_1", WORK / "threads_many"
        self.assertEqual(run("run", case, "--out", ref, "--force", "--quiet").returncode, 0)
        n = os.cpu_count() + 2
        r = run("run", case, "--out", many, "--force", "--quiet", "--threads", n)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr.count("warning"), 1, r.stderr)
        self.assertIn(f"--threads {n} is more than the", r.stderr)
        self.assertIsNone(same_outputs(ref, many))

    def test_a_write_error_stops_the_run_and_leaves_it_resumable(self):
        # a file size limit (as a full disk or a quota would) stops the writes of
        # stress_strain.csv (about 275 bytes a row, a row every step) near step 1450 of 8000,
        # after the checkpoint of step 1000 (about 190 kB; the next, at 2000, is never reached)
        case = small_case(WORK / "full.toml", checkpoint_every="1000", sample_every="1")
        ref, out = WORK / "full_ref", WORK / "full_disk"
        self.assertEqual(run("run", case, "--out", ref, "--force", "--quiet").returncode, 0)
        limit = 400 * 1024

        def small_files():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        r = subprocess.run([ROCKDEM, "run", str(case), "--out", str(out), "--force", "--quiet"],
                           capture_output=True, text=True, preexec_fn=small_files)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertRegex(r.stderr, r"stress_strain\.csv\.part: write failed \(File too large\)")
        self.assertIn("continue from its checkpoint at step 1000: rockdem run --resume", r.stderr)
        r = run("run", "--resume", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIsNone(same_outputs(ref, out))


if __name__ == "__main__":
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=[__file__], verbosity=2)
