#!/usr/bin/python3
"""Runs the ambiguity sweep of cases/sweep.toml: case A and case B under every variant, into
runs/sweep/<variant>/<case>/, then regenerates the report (which gains its sweep section).

A variant already run (summary.json with status "completed", or "failed": stopped by the
energy watchdog or a non-finite state) is not run again, so an interrupted sweep continues
where it stopped. Usage:
    /usr/bin/python3 cases/run_sweep.py [--runs runs] [--threads N] [--skip-expensive] [--only NAME ...]
Time on this 2-core machine, 2 threads: ~1-2 min per case and variant at the paper's
resolution (dt 5e-5 and rate 5e-4 take twice as long), the finer sample ~8x more; the
whole sweep ~50 min without the finer sample.
"""
import argparse
import json
import os
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", type=Path, default=ROOT / "cases" / "sweep.toml")
    ap.add_argument("--runs", type=Path, default=ROOT / "runs")
    ap.add_argument("--rockdem", type=Path, default=ROOT / "build" / "lib" / "rockdem")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--skip-expensive", action="store_true")
    ap.add_argument("--only", nargs="*", help="variant names to run")
    ap.add_argument("--no-report", action="store_true")
    args = ap.parse_args()
    sweep = tomllib.loads(args.sweep.read_text())
    for v in sweep["variant"]:
        if v.get("recorded"):
            continue  # read from the default runs
        if args.only and v["name"] not in args.only:
            continue
        if v.get("expensive") and args.skip_expensive:
            print(f"sweep: skipping expensive variant {v['name']}")
            continue
        for case in v.get("only", sweep["cases"]):
            out = args.runs / "sweep" / v["name"] / Path(case).stem
            summary = out / "summary.json"
            # done: completed, or failed (the energy watchdog or a non-finite state: rerunning
            # gives the same bits); an interrupted run is run again
            if summary.exists() and json.loads(summary.read_text()).get("status") in ("completed", "failed"):
                continue
            cmd = [str(args.rockdem), "run", str(ROOT / "cases" / case), "--out", str(out), "--force",
                   "--quiet", "--threads", str(args.threads)]
            for s in v["set"]:
                cmd += ["--set", s]
            if v.get("allow_unstable"):  # a step above the stability bound, on purpose
                cmd.append("--allow-unstable")
            t0 = time.time()
            print(f"sweep: {v['name']} / {case} ...", flush=True)
            r = subprocess.run(cmd)
            print(f"sweep: {v['name']} / {case}: exit {r.returncode}, {time.time() - t0:.0f} s", flush=True)
    if not args.no_report:
        return subprocess.run(["/usr/bin/python3", str(ROOT / "reports" / "make_report.py"),
                               "--runs", str(args.runs), "--out", str(ROOT / "reports")]).returncode
    return 0


if __name__ == "__main__":
    sys.exit(main())
