#!/usr/bin/python3
"""The command line as a user first types it: a bad override blamed, words without quotes,
suggestions for typos, `check --set`; careless input refused (a one-element block), no
temporaries left where nothing could resume from them.

Usage: test_toolkit_cli.py ROCKDEM CASE_A_TOML WORKDIR
"""
import os
import resource
import subprocess
import sys
import unittest

from runkit import CASE_A, ROCKDEM, WORK, edit, run, small_case


class CarelessInput(unittest.TestCase):
    def test_a_one_element_block_is_refused_naming_sample_grid(self):
        # [2, 1, 1] holds two fcc cells but one site of even index sum: one element, whose
        # "Young's modulus" would be the walls' own stiffness
        one = WORK / "one.toml"
        one.write_text(edit(CASE_A.read_text(), "grid = ", "grid = [2, 1, 1]"))
        r = run("check", one)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertRegex(r.stderr, r"one\.toml:\d+: sample\.grid: the sample must hold at least two elements "
                                   r"\(got 1 in \[2, 1, 1\]\)")
        # negative control: [3, 1, 1] has sites 0 and 2, two elements, and is valid
        two = WORK / "two.toml"
        two.write_text(edit(CASE_A.read_text(), "grid = ", "grid = [3, 1, 1]"))
        self.assertEqual(run("check", two).returncode, 0)

    def test_a_write_error_before_any_checkpoint_leaves_no_temporaries(self):
        # the file size limit of test_data_safety's resumable case, with no checkpoint before
        # the limit is met (checkpoint_every beyond the 8000 steps): nothing can resume
        case = small_case(WORK / "full_early.toml", checkpoint_every="100000", sample_every="1")
        out = WORK / "full_early"
        limit = 400 * 1024

        def small_files():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        r = subprocess.run([ROCKDEM, "run", str(case), "--out", str(out), "--force", "--quiet"],
                           capture_output=True, text=True, preexec_fn=small_files)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertRegex(r.stderr, r"stress_strain\.csv\.part: write failed \(File too large\)")
        self.assertIn("no checkpoint was written yet: run the case again", r.stderr)
        left = sorted(os.listdir(out))
        self.assertEqual([n for n in left if n.endswith(".part")], [], left)
        self.assertIn("case.toml", left)  # the folder stays a run folder: --force replaces it
        self.assertEqual(run("run", case, "--out", out, "--force", "--quiet",
                             "--set", "loading.final_strain=0.0001", "--set",
                             "output.snapshot_strains=[]").returncode, 0)


class CommandLine(unittest.TestCase):
    def test_a_wrong_override_is_blamed_not_the_file(self):
        r = run("check", CASE_A, "--set", "wall.friction=0")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--set wall.friction=0: wall.friction: unknown key (did you mean 'walls.friction'?)", r.stderr)
        self.assertNotIn("case_a.toml", r.stderr)

    def test_a_word_needs_no_quotes_and_a_bad_one_lists_the_words(self):
        quoted = run("check", CASE_A, "--set", 'model.rotation_slip="unbonded_only"')
        bare = run("check", CASE_A, "--set", "model.rotation_slip=unbonded_only")
        self.assertEqual((quoted.returncode, bare.returncode), (0, 0), bare.stderr)
        self.assertEqual(bare.stdout, quoted.stdout)
        r = run("check", CASE_A, "--set", "model.rotation_slip=sideways")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--set model.rotation_slip=sideways: model.rotation_slip: unknown value 'sideways'; "
                      "one of: contact_point, unbonded_only, relative_rotation", r.stderr)
        self.assertNotIn("bad format", r.stderr)
        r = run("check", CASE_A, "--set", "model.rotation_slip=unbonded_onyl")
        self.assertIn("(did you mean 'unbonded_only'?)", r.stderr)
        # a number key does not take a word: the quotes are added for word keys only
        r = run("check", CASE_A, "--set", "walls.friction=high")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--set walls.friction=high: not a TOML value", r.stderr)
        # the override takes effect: the run folder's case.toml holds it
        out = WORK / "bare_word"
        case = small_case(WORK / "bare.toml", final_strain="0.0001", snapshot_strains="[]")
        r = run("run", case, "--out", out, "--force", "--quiet", "--set", "model.stress_area=centres")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('stress_area = "centres"', (out / "case.toml").read_text())

    def test_check_takes_set(self):
        r = run("check", CASE_A, "--set", "loading.time_step=1e-3")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--set loading.time_step=1e-3: loading.time_step: 0.001 s is above the stability bound", r.stderr)
        r = run("check", CASE_A, "--set", "loading.final_strain=0.02")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("valid; 200000 steps", r.stdout)  # 0.02 / (1e-3 /s * 1e-4 s)

    def test_typos_of_commands_and_options_get_suggestions(self):
        r = run("rn", CASE_A)
        self.assertEqual(r.returncode, 2)
        self.assertIn("rn: unknown command (did you mean 'run'?)", r.stderr)
        r = run("run", CASE_A, "--thread", "2", "--out", WORK / "never")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--thread: unknown option (did you mean '--threads'?)", r.stderr)
        self.assertFalse((WORK / "never").exists())
        r = run("check", CASE_A, "--kyes")
        self.assertIn("--kyes: unknown option (did you mean '--keys'?)", r.stderr)
        # negative control: a word far from every command gets no guess
        r = run("zzzzzz")
        self.assertEqual(r.returncode, 2)
        self.assertNotIn("did you mean", r.stderr)

    def test_help_texts(self):
        r = run("run", "--help")
        self.assertEqual(r.returncode, 0)
        text = " ".join(r.stdout.split())
        self.assertNotIn("and on when", text)
        self.assertIn("do not stop a run that creates energy", text)
        self.assertIn("--set model.rotation_slip=unbonded_only", text)
        self.assertIn("--set", " ".join(run("check", "--help").stdout.split()))
        top = run("--help").stdout
        self.assertIn("Exit codes: 0 done", top)
        self.assertIn("rockdem check --keys", top)


if __name__ == "__main__":
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=[__file__], verbosity=2)
