#!/usr/bin/python3
"""Runs a sweep file: case A and case B under every variant, into runs/<into>/<variant>/<case>/,
then regenerates the report. `cases/sweep.toml` (the ambiguity sweep, into runs/sweep/) changes
one choice at a time; `cases/readings.toml` (into runs/readings/) runs each rotation reading
with case B over the same weak-bond draws (a file's or variant's `seeds` list: case B once per
`sample.weak_seed`, into case_b_seed<N>/). A file's own `set` list applies to every run, before
the variant's.

A variant already run (summary.json with status "completed", or "failed": stopped by the
energy watchdog or a non-finite state) is not run again, so an interrupted sweep continues
where it stopped. Usage:
    /usr/bin/python3 cases/run_sweep.py [--sweep FILE] [--into NAME] [--runs runs] [--jobs N]
                                        [--threads N] [--only NAME ...]
Runs go side by side, one per core (--jobs), one thread each (--threads); README gives the
durations.
"""
import argparse
import json
import os
import subprocess
import sys
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", type=Path, default=ROOT / "cases" / "sweep.toml")
    ap.add_argument("--runs", type=Path, default=ROOT / "runs")
    ap.add_argument("--into", help="subfolder of --runs (default: the sweep file's name, sweep.toml -> sweep)")
    ap.add_argument("--rockdem", type=Path, default=ROOT / "build" / "lib" / "rockdem")
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                    help="runs at the same time (default: one per core)")
    ap.add_argument("--only", nargs="*", help="variant names to run")
    ap.add_argument("--no-report", action="store_true")
    args = ap.parse_args()
    sweep = tomllib.loads(args.sweep.read_text())
    into = args.runs / (args.into or args.sweep.stem)
    jobs = []
    for v in sweep["variant"]:
        if v.get("recorded"):
            continue  # read from the default runs
        if args.only and v["name"] not in args.only:
            continue
        seeds = v.get("seeds", sweep.get("seeds"))
        runs = [(case, None) for case in v.get("only", sweep["cases"])]
        if seeds:  # case B once per weak-bond draw
            runs = [(c, s) for c, _ in runs for s in (seeds if c == "case_b.toml" else [None])]
        for case, seed in runs:
            out = into / v["name"] / (Path(case).stem + (f"_seed{seed}" if seed is not None else ""))
            summary = out / "summary.json"
            # done: completed, or failed (the energy watchdog or a non-finite state: rerunning
            # gives the same bits); an interrupted run is run again
            if summary.exists() and json.loads(summary.read_text()).get("status") in ("completed", "failed"):
                continue
            cmd = [str(args.rockdem), "run", str(ROOT / "cases" / case), "--out", str(out), "--force",
                   "--quiet", "--threads", str(args.threads)]
            for s in sweep.get("set", []) + v["set"]:  # the file's overrides, then the variant's
                cmd += ["--set", s]
            if seed is not None:
                cmd += ["--set", f"sample.weak_seed={seed}"]
            if v.get("allow_unstable"):  # a step above the stability bound, on purpose
                cmd.append("--allow-unstable")
            jobs.append((f"{v['name']} / {out.name}", cmd))

    def run(job):
        name, cmd = job
        t0 = time.time()
        print(f"{into.name}: {name} ...", flush=True)
        r = subprocess.run(cmd)
        print(f"{into.name}: {name}: exit {r.returncode}, {time.time() - t0:.0f} s", flush=True)

    # independent runs side by side: each run's files are its own and its bits do not depend
    # on what else runs; on a 2-core machine two 1-thread runs do ~1.7x the work of one, two
    # threads of one run ~1.1x
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        list(pool.map(run, jobs))
    if not args.no_report:
        return subprocess.run(["/usr/bin/python3", str(ROOT / "reports" / "make_report.py"), "--update-readings",
                               "--runs", str(args.runs), "--out", str(ROOT / "reports")]).returncode
    return 0


if __name__ == "__main__":
    sys.exit(main())
