#!/usr/bin/python3
"""Runs the element-size family of cases/convergence.toml and keeps each run's small data.

Cases A and B at h = r0 / k go into runs/convergence/h<k>/<run>/, and keeps each finished run's small data (headline numbers,
localisation, a decimated curve) in reports/convergence/ (for another family file, its
name instead of `convergence`), from which the report's section
"Convergence in element size" is made without the run folders.

    /usr/bin/python3 cases/run_convergence.py --plan     # the runs, their size and expected time
    /usr/bin/python3 cases/run_convergence.py            # every run not yet done, one per core
    /usr/bin/python3 cases/run_convergence.py --only h3/case_a h3/case_b_seed2002

Resumable: a finished run (status completed or failed) whose case is the planned one is not run
again; an interrupted run (Ctrl-C, SIGTERM, a machine shut down) continues from its last
checkpoint with `rockdem run --resume`; a run folder holding another case is run again. Runs go
side by side, one per core (--jobs), one thread each (--threads): the bits do not depend on it.
"""
import argparse
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "reports"))


def load_module(build):
    sys.path.insert(0, str(build / "lib" / "python"))
    try:
        import rockdem
    except ImportError as e:
        sys.exit(f"run_convergence.py: the rockdem Python module is not built in {build}/lib/python ({e}); "
                 "build with cmake (pybind11-dev installed)")
    return rockdem


def scaled_case(rockdem, config, base_file, k, seed):
    """The base case at h = r0 / k (cases/convergence.toml [scaling]; lib/MODEL.md, "Element size")."""
    case = rockdem.Case.from_toml(str(base_file))
    for override in config.get("set", []):  # the family's reading, before the scaling
        key, value = override.split("=", 1)
        case.set(key.strip(), tomllib.loads(f"v = {value}")["v"])
    d = case.to_dict()
    case.set("sample.grid", [k * (n - 1) + 1 for n in d["sample"]["grid"]])
    for key, power in config["scaling"].items():
        section, name = key.split(".")
        v = d[section][name] * k ** power
        case.set(key, int(round(v)) if isinstance(d[section][name], int) else float(v))
    final = float(config["final_strain"])
    case.set("output.snapshot_strains", [e for e in d["output"]["snapshot_strains"] if e < final] + [final])
    case.set("loading.final_strain", final)
    if seed is not None:
        case.set("sample.weak_seed", seed)
    return case


def planned_runs(config):
    """[(label, k, base case file, seed)] in the order of cases/convergence.toml."""
    out = []
    for size in config["size"]:
        k = int(size["k"])
        for case in size.get("only", config["cases"]):
            base = ROOT / "cases" / case
            weak = tomllib.loads(base.read_text())["sample"].get("weak_fraction", 0.0) > 0
            for seed in (size.get("seeds_b", []) if weak else [None]):
                name = Path(case).stem + (f"_seed{seed}" if seed is not None else "")
                out.append((f"h{k}/{name}", k, base, seed))
    return out


def strip_comments(text):
    return "\n".join(l for l in text.splitlines() if l.strip() and not l.lstrip().startswith("#"))


def state_of(folder, case_text):
    """'done', 'resume' (interrupted, checkpoint present), 'new', or 'other case'."""
    toml = folder / "case.toml"
    if not toml.exists():
        return "new"
    if strip_comments(toml.read_text()) != strip_comments(case_text):
        return "other case"
    summary = folder / "summary.json"
    if summary.exists() and json.loads(summary.read_text()).get("status") in ("completed", "failed"):
        return "done"
    return "resume" if (folder / "checkpoint.bin").exists() else "new"


def bonds_of(rockdem, case):
    sim = rockdem.Simulation(case, threads=1)
    return len(sim.positions), int((sim.pairs()["state"] == rockdem.BONDED).sum())


def rate_from(data_dir):
    """ns per bond-step of one run with one thread beside another, from the largest finished run
    in reports/convergence (its wall time), or None."""
    best = None
    for f in sorted(Path(data_dir).glob("*.json")):
        s = json.loads(f.read_text())["summary"]
        if s.get("threads") == 1 and s.get("wall_seconds"):
            ns = s["wall_seconds"] / (s["bonds_initial"] * s["steps"]) * 1e9
            if best is None or s["elements"] > best[1]:
                best = (ns, s["elements"], f.name)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=ROOT / "cases" / "convergence.toml")
    ap.add_argument("--runs", type=Path, default=ROOT / "runs",
                    help="runs go to <runs>/<config file's name>/ (default runs/convergence/)")
    ap.add_argument("--build", type=Path, default=ROOT / "build")
    ap.add_argument("--data", type=Path, help="where each finished run's small data goes "
                    "(default reports/<config file's name>/, committed)")
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at the same time (default: one per core)")
    ap.add_argument("--only", nargs="*", help="run labels, e.g. h2/case_a h2/case_b_seed1")
    ap.add_argument("--plan", action="store_true", help="print the runs, their size and expected duration; run nothing")
    ap.add_argument("--rate", type=float, default=40.0,
                    help="ns per bond-step for --plan when no run has finished yet (default 40: one thread "
                         "beside another on the 2-core development VM, 30k elements)")
    args = ap.parse_args()
    config = tomllib.loads(args.config.read_text())
    family = args.config.stem
    args.data = args.data or ROOT / "reports" / family
    rockdem = load_module(args.build)
    from rockdem_report import convergence as cv

    runs = [r for r in planned_runs(config) if not args.only or r[0] in args.only]
    if args.only and len(runs) != len(args.only):
        known = [r[0] for r in planned_runs(config)]
        sys.exit(f"run_convergence.py: --only names no planned run: "
                 f"{sorted(set(args.only) - {r[0] for r in runs})}; planned: {' '.join(known)}")
    base_dir = args.runs / family
    jobs = []
    for label, k, base, seed in runs:
        case = scaled_case(rockdem, config, base, k, seed)
        folder = base_dir / label
        jobs.append((label, k, case, folder, state_of(folder, case.to_toml())))

    if args.plan:
        measured = rate_from(args.data)
        ns = measured[0] if measured else args.rate
        src = (f"measured: {measured[2]}, {measured[1]} elements" if measured else "--rate")
        print(f"{'run':24} {'elements':>9} {'bonds':>9} {'steps':>8} {'dt (s)':>10} {'bound (s)':>10} "
              f"{'bond-steps':>10} {'hours':>6}  state")
        total = 0.0
        for label, k, case, folder, st in jobs:
            n, b = bonds_of(rockdem, case)
            d = case.to_dict()
            hours = b * case.total_steps * ns * 1e-9 / 3600
            total += hours if st != "done" else 0.0
            print(f"{label:24} {n:9d} {b:9d} {case.total_steps:8d} {d['loading']['time_step']:10.4g} "
                  f"{case.stable_time_step:10.4g} {b * case.total_steps:10.3g} {hours:6.2f}  {st}")
        print(f"at {ns:.1f} ns per bond-step per run ({src}); {args.jobs} at a time: about "
              f"{total / max(1, args.jobs):.1f} h for the runs not done (the largest runs bound it)")
        return 0

    args.data.mkdir(parents=True, exist_ok=True)
    todo = []
    for label, k, case, folder, st in jobs:
        if st == "done":
            cv.write_data(folder, label, k, args.data)  # small data of a run finished elsewhere
            continue
        todo.append((label, k, case, folder, st))
    for label, *_, st in todo:
        print(f"convergence: {label}: {st}", flush=True)

    stop = threading.Event()
    procs = []

    def run(job):
        label, k, case, folder, st = job
        if stop.is_set():
            return 1
        folder.parent.mkdir(parents=True, exist_ok=True)
        exe = str(args.build / "lib" / "rockdem")
        if st == "resume":
            cmd = [exe, "run", "--resume", str(folder), "--threads", str(args.threads)]
        else:
            case_file = folder.parent / f"{folder.name}.case.toml"  # the driver's own file
            case_file.write_text(case.to_toml())
            cmd = [exe, "run", str(case_file), "--out", str(folder), "--threads", str(args.threads)]
            if st == "other case":  # the driver's own run folder, of a case no longer planned
                cmd.append("--force")
                (args.data / (label.replace("/", "_") + ".json")).unlink(missing_ok=True)
        t0 = time.time()
        print(f"convergence: {label}: {' '.join(cmd[1:])}", flush=True)
        p = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
        procs.append(p)
        for line in p.stderr:  # rockdem's progress lines (every 5% of the steps), prefixed
            print(f"[{label}] {line.rstrip()}", flush=True)
        rc = p.wait()
        print(f"convergence: {label}: exit {rc}, {time.time() - t0:.0f} s", flush=True)
        if rc in (0, 3):  # completed, or failed as physics (watchdog, non-finite): both are results
            cv.write_data(folder, label, k, args.data)
        return rc

    def forward(signum, frame):  # Ctrl-C or SIGTERM: every run checkpoints and stops (exit 4)
        stop.set()
        for p in procs:
            if p.poll() is None:
                p.send_signal(signum)

    signal.signal(signal.SIGINT, forward)
    signal.signal(signal.SIGTERM, forward)
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        codes = list(pool.map(run, todo))
    bad = [(j[0], c) for j, c in zip(todo, codes) if c not in (0, 3)]
    for label, c in bad:
        print(f"convergence: {label}: not finished (exit {c}); run again to continue", file=sys.stderr)
    return 4 if stop.is_set() else (1 if bad else 0)


if __name__ == "__main__":
    sys.exit(main())
