#!/usr/bin/python3
"""The element-size driver (cases/run_convergence.py) on a small block: the family's cases
scale as lib/MODEL.md says, the stability bound follows h on a lattice, every run leaves its
small data, a finished family is not run again, an interrupted run continues to the bits of
an uninterrupted one, and the report's section fits the sizes.

Usage: test_convergence_family.py BUILD_DIR WORKDIR
"""
import json
import shutil
import signal
import subprocess
import sys
import tomllib
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD, WORK = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
DRIVER = [sys.executable, str(ROOT / "cases" / "run_convergence.py"), "--build", str(BUILD), "--jobs", "2"]
sys.path.insert(0, str(ROOT / "reports"))
from rockdem_report import convergence as cv  # noqa: E402

# a 3 x 3 x 7 block (weaker bonds, so that it breaks by e = 0.004) at k = 1, 2, 3
FAMILY = """
cases = ["case_a.toml", "case_b.toml"]
set = ["sample.grid=[3, 3, 7]", "material.cohesion=40.0"]
final_strain = 0.004
[[size]]
k = 1
seeds_b = [2002, 1]
[[size]]
k = 2
seeds_b = [2002, 1]
[[size]]
k = 3
seeds_b = [2002]
[scaling]
"sample.radius" = -1
"sample.mass" = -3
"material.ks" = -1
"material.kn" = -1
"material.kr" = -2
"material.cohesion" = -2
"loading.time_step" = -1
"output.sample_every" = 1
"output.checkpoint_every" = 1
"""
LABELS = ["h1/case_a", "h1/case_b_seed2002", "h1/case_b_seed1", "h2/case_a", "h2/case_b_seed2002",
          "h2/case_b_seed1", "h3/case_a", "h3/case_b_seed2002"]


def driver(config, runs, data, *extra, **kw):
    return subprocess.run(DRIVER + ["--config", str(config), "--runs", str(runs), "--data", str(data), *extra],
                          capture_output=True, text=True, **kw)


class Family(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if WORK.exists():
            shutil.rmtree(WORK)
        WORK.mkdir(parents=True)
        cls.config = WORK / "family.toml"
        cls.config.write_text(FAMILY)
        cls.runs, cls.data = WORK / "runs", WORK / "data"
        r = driver(cls.config, cls.runs, cls.data)
        assert r.returncode == 0, r.stdout + r.stderr
        cls.folder = {label: cls.runs / "family" / label for label in LABELS}

    def case(self, label):
        return tomllib.loads((self.folder[label] / "case.toml").read_text())

    def summary(self, label):
        return json.loads((self.folder[label] / "summary.json").read_text())

    def test_the_cases_scale_with_the_element_size(self):
        base = self.case("h1/case_a")
        for k in (2, 3):
            c = self.case(f"h{k}/case_a")
            self.assertEqual(c["sample"]["grid"], [k * 2 + 1, k * 2 + 1, k * 6 + 1])
            # each value as the [scaling] table says; 1e-15: the last bit of a product and its TOML text
            for (sec, key), p in {("sample", "radius"): -1, ("sample", "mass"): -3, ("material", "ks"): -1,
                                  ("material", "kn"): -1, ("material", "kr"): -2, ("material", "cohesion"): -2,
                                  ("loading", "time_step"): -1}.items():
                self.assertAlmostEqual(c[sec][key] / (base[sec][key] * k ** p), 1.0, delta=1e-15, msg=key)
            self.assertEqual(c["output"]["sample_every"], base["output"]["sample_every"] * k)
            self.assertEqual(c["loading"]["final_strain"], 0.004)
            self.assertEqual(c["material"]["damping_normal"], base["material"]["damping_normal"])
            # the outer sites stay where they are: (n - 1) spacings of r0 sqrt(2) / k
            for n0, n in zip(base["sample"]["grid"], c["sample"]["grid"]):
                self.assertAlmostEqual((n - 1) * c["sample"]["radius"], (n0 - 1) * base["sample"]["radius"], delta=1e-15)
        self.assertEqual(self.case("h2/case_b_seed1")["sample"]["weak_seed"], 1)

    def test_the_stability_bound_scales_as_h(self):
        # on the same lattice every frequency of the scaled network is k times the base one
        # (stiffness / mass and the damping rates scale as k^2), so the bound is 1/k of it; 1e-9:
        # the same Lanczos iteration on a matrix scaled by k^2, apart from rounding
        sys.path.insert(0, str(BUILD / "lib" / "python"))
        import rockdem
        b1 = self.summary("h1/case_a")["stable_time_step_bound_s"]
        for k in (2, 3):
            c = rockdem.Case.from_toml(str(self.folder[f"h{k}/case_a"] / "case.toml")).set("sample.grid", [3, 3, 7])
            self.assertAlmostEqual(c.stable_time_step * k / b1, 1.0, delta=1e-9, msg=f"k = {k}")

    def test_every_run_leaves_its_small_data(self):
        for label in LABELS:
            d = json.loads((self.data / (label.replace("/", "_") + ".json")).read_text())
            s = self.summary(label)
            self.assertEqual(d["summary"]["peak_stress_pa"], s["peak_stress_pa"])
            self.assertEqual(d["summary"]["status"], "completed")
            self.assertEqual(d["k"], int(label[1]))
            self.assertGreater(len(d["curve"]["strain"]), 10)
            self.assertEqual(d["stages"][-1]["stage"], "end of run")

    def test_a_finished_family_is_not_run_again(self):
        before = {l: (f / "summary.json").stat().st_mtime_ns for l, f in self.folder.items()}
        r = driver(self.config, self.runs, self.data)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn(": new", r.stdout)
        self.assertEqual(before, {l: (f / "summary.json").stat().st_mtime_ns for l, f in self.folder.items()})
        # a folder gone (another machine: the small data is committed, the folders are not) is done
        # by its data, and its data is not rewritten
        gone = WORK / "gone"
        shutil.move(self.folder["h2/case_a"], gone)
        try:
            data = (self.data / "h2_case_a.json").read_bytes()
            plan = driver(self.config, self.runs, self.data, "--plan")
            self.assertEqual(plan.stdout.count("  done"), len(LABELS), plan.stdout)
            self.assertEqual(driver(self.config, self.runs, self.data).returncode, 0)
            self.assertFalse(self.folder["h2/case_a"].exists())
            self.assertEqual((self.data / "h2_case_a.json").read_bytes(), data)
            # data of another case is no run of this one
            other = WORK / "other.toml"
            other.write_text(FAMILY.replace("final_strain = 0.004", "final_strain = 0.0035"))
            plan = driver(other, self.runs, self.data, "--plan", "--only", "h2/case_a")
            self.assertIn("  new", plan.stdout)
            # small data written from an earlier text of the case file (keys added since, at their
            # defaults) stand for the same run: done, not run again
            d = json.loads(data)
            d["case_digest"] = "0" * 64
            (self.data / "h2_case_a.json").write_text(json.dumps(d))
            plan = driver(self.config, self.runs, self.data, "--plan", "--only", "h2/case_a")
            self.assertIn("done (earlier text)", plan.stdout)
            plan = driver(other, self.runs, self.data, "--plan", "--only", "h2/case_a")
            self.assertIn("  new", plan.stdout)
            (self.data / "h2_case_a.json").write_bytes(data)
        finally:
            shutil.move(gone, self.folder["h2/case_a"])
        # the family file changed: a folder of the old case is refused, and nothing changes
        (WORK / "changed").mkdir(exist_ok=True)
        changed = WORK / "changed" / "family.toml"
        changed.write_text(FAMILY.replace("final_strain = 0.004", "final_strain = 0.0035"))
        files = {f: f.stat().st_mtime_ns for f in [*self.folder["h1/case_a"].iterdir(), self.data / "h1_case_a.json"]}
        r = driver(changed, self.runs, self.data, "--only", "h1/case_a")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("holds another case", r.stderr)
        self.assertEqual(files, {f: f.stat().st_mtime_ns for f in files})

    def test_an_interrupted_run_continues_to_the_same_bits(self):
        runs = WORK / "interrupted"
        with subprocess.Popen(DRIVER + ["--config", str(self.config), "--runs", str(runs), "--data",
                                        str(WORK / "d2"), "--only", "h3/case_a"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True) as p:
            for line in p.stdout:  # stop it once the run has made progress
                if "[h3/case_a] rockdem: case_a step" in line:
                    p.send_signal(signal.SIGTERM)
                    break
            p.stdout.read()
            self.assertEqual(p.wait(), 4)
        folder = runs / "family" / "h3" / "case_a"
        self.assertTrue((folder / "checkpoint.bin").exists())
        r = driver(self.config, runs, WORK / "d2", "--only", "h3/case_a")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("h3/case_a: resume", r.stdout)
        for name in ("stress_strain.csv", "breaks.csv"):
            self.assertEqual((folder / name).read_bytes(), (self.folder["h3/case_a"] / name).read_bytes(), name)

    def test_a_run_stopped_before_its_first_checkpoint_starts_again(self):
        # the folder of the planned case with its partial output and no checkpoint (a run
        # stopped early): run again from the start (--force, which replaces only files rockdem
        # wrote), to the bits of the uninterrupted run
        runs = WORK / "restarted"
        folder = runs / "family" / "h1" / "case_a"
        shutil.copytree(self.folder["h1/case_a"], folder)
        for name in ("summary.json", "checkpoint.bin"):
            (folder / name).unlink(missing_ok=True)
        (folder / "stress_strain.csv").write_text("# partial\n")
        plan = driver(self.config, runs, WORK / "d3", "--plan", "--only", "h1/case_a")
        self.assertIn("restart", plan.stdout)
        r = driver(self.config, runs, WORK / "d3", "--only", "h1/case_a")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("h1/case_a: restart", r.stdout)
        for name in ("stress_strain.csv", "breaks.csv"):
            self.assertEqual((folder / name).read_bytes(), (self.folder["h1/case_a"] / name).read_bytes(), name)

    def test_the_report_section_fits_three_sizes(self):
        paper = json.loads((ROOT / "reports" / "paper_values.json").read_text())
        table = lambda head, rows: "\n".join(" | ".join(map(str, r)) for r in [head] + rows)  # noqa: E731
        text = cv.section(self.data, WORK, str, paper, lambda x, d=4: f"{x:.{d}g}", table)
        rows = [l for l in text.splitlines() if l.startswith("Young's modulus E (Pa) | a")]
        self.assertEqual(len(rows), 1)
        self.assertNotIn("fewer than three sizes", rows[0])
        self.assertIn("h3/case_b_seed2002", text)
        self.assertIn("No runs of the rule yet", text)
        # a second rule's sizes from its own folder, r0 from the base family's run (the same run):
        # here the base runs copied in, so each of its rows repeats the base row at every size
        rule = WORK / "rule_data"
        shutil.copytree(self.data, rule, dirs_exist_ok=True)
        (rule / cv.SECOND_RULE).mkdir(exist_ok=True)
        for label in ("h2_case_a", "h3_case_a", "h2_case_b_seed2002", "h3_case_b_seed2002"):
            shutil.copy(rule / f"{label}.json", rule / cv.SECOND_RULE / f"{label}.json")
        text = cv.section(rule, WORK, str, paper, lambda x, d=4: f"{x:.{d}g}", table)
        tail = text[text.index("### Under the second rule"):]
        self.assertIn("Which rule lets which quantity converge", tail)
        base_row = next(l for l in text.splitlines() if l.startswith("Young's modulus E (Pa) | a"))
        rule_row = next(l for l in tail.splitlines() if l.startswith("Young's modulus E (Pa) | a"))
        self.assertEqual(base_row.split(" | ")[:5], rule_row.split(" | ")[:5])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
