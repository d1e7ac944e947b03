#!/usr/bin/python3
"""Runs the element-size family of cases/convergence.toml and keeps each run's small data.

Cases A and B at h = r0 / k go into runs/convergence/h<k>/<run>/, and keeps each finished run's small data (headline numbers,
localisation, a decimated curve) in reports/convergence/ (for another family file, its
name instead of `convergence`), from which the report's section
"Convergence in element size" is made without the run folders.

    /usr/bin/python3 cases/run_convergence.py --plan     # the runs, their size and expected time
    /usr/bin/python3 cases/run_convergence.py            # every run not yet done, one per core
    /usr/bin/python3 cases/run_convergence.py --only h3/case_a h3/case_b_seed2002
    /usr/bin/python3 cases/run_convergence.py --only fracture_energy/h2/case_a   # a [[rule]]'s run

Resumable: a finished run (status completed or failed) whose case is the planned one is not run
again, nor one whose folder is gone but whose small data names that case (the data is
committed, the folders are not); an interrupted run (Ctrl-C, SIGTERM, a machine shut down) continues from its last
checkpoint with `rockdem run --resume`, or starts again (--force) where it stopped before its
first checkpoint; a run folder holding another case (the family file
changed) is left as it is unless --rerun-changed asks to replace it. Runs go
side by side, one per core (--jobs), one thread each (--threads): the bits do not depend on it.
"""
import argparse
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "reports"))
from rockdem_report import convergence as cv  # noqa: E402


def load_module(build):
    sys.path.insert(0, str(build / "lib" / "python"))
    try:
        import rockdem
    except ImportError as e:
        sys.exit(f"run_convergence.py: the rockdem Python module is not built in {build}/lib/python ({e}); "
                 "build with cmake (pybind11-dev installed)")
    return rockdem


def scaled_case(rockdem, config, base_file, k, seed, scaling, final):
    """The base case at h = r0 / k under a refinement rule's `scaling` (cases/convergence.toml
    [scaling], or a [[rule]]'s changes to it; lib/MODEL.md, "Element size"), run to the strain
    `final`."""
    case = rockdem.Case.from_toml(str(base_file))
    for override in config.get("set", []):  # the family's reading, before the scaling
        key, value = override.split("=", 1)
        case.set(key.strip(), tomllib.loads(f"v = {value}")["v"])
    d = case.to_dict()
    case.set("sample.grid", [k * (n - 1) + 1 for n in d["sample"]["grid"]])
    for key, power in scaling.items():
        section, name = key.split(".")
        v = d[section][name] * k ** power
        case.set(key, int(round(v)) if isinstance(d[section][name], int) else float(v))
    case.set("output.snapshot_strains", [])  # none beyond the final strain at any moment
    case.set("loading.final_strain", final)
    case.set("output.snapshot_strains", [e for e in d["output"]["snapshot_strains"] if e < final] + [final])
    if seed is not None:
        case.set("sample.weak_seed", seed)
    return case


def planned_runs(config):
    """[(label, k, base case file, seed, scaling, final strain)] in the order of
    cases/convergence.toml: the sizes under [scaling] (labels h<k>/<run>), then each [[rule]]'s
    sizes under [scaling] with the rule's changes (labels <rule>/h<k>/<run>); a size's
    final_strain, where it gives one, replaces the family's."""
    out = []
    families = [("", config["size"], config["scaling"])]
    for rule in config.get("rule", []):
        families.append((rule["name"] + "/", rule["size"], {**config["scaling"], **rule["scaling"]}))
    for prefix, sizes, scaling in families:
        for size in sizes:
            k = int(size["k"])
            for case in size.get("only", config["cases"]):
                base = ROOT / "cases" / case
                weak = tomllib.loads(base.read_text())["sample"].get("weak_fraction", 0.0) > 0
                for seed in (size.get("seeds_b", []) if weak else [None]):
                    name = Path(case).stem + (f"_seed{seed}" if seed is not None else "")
                    out.append((f"{prefix}h{k}/{name}", k, base, seed, scaling,
                                float(size.get("final_strain", config["final_strain"]))))
    return out


def data_of(data_dir, label):
    """Where a run's small data goes: the family's folder, or for a [[rule]]'s run
    (<rule>/h<k>/<run>) its subfolder, so that the rules' data are never mixed."""
    return Path(data_dir) / label.split("/")[0] if label.count("/") == 2 else Path(data_dir)


def same_run(data, case):
    """Whether small data written from an earlier text of a case file (keys added since, with
    their defaults) hold the run this case makes: the same element size, steps, time step,
    weak-bond draw and readings. The small data do not hold the material's values: a family whose
    rule changed them alone keeps its data in a folder of its own (data_of)."""
    s, d = data["summary"], case.to_dict()
    return (s["steps"] == case.total_steps and s["time_step_s"] == d["loading"]["time_step"]
            and s["seed"] == d["sample"]["weak_seed"] and s["weak_fraction"] == d["sample"]["weak_fraction"]
            and all(s["options"].get(k) == v for k, v in d["model"].items() if k in s["options"])
            and abs(data["radius_m"] - d["sample"]["radius"]) <= 1e-12 * d["sample"]["radius"])


def state_of(folder, case, data_file):
    """'done' (a finished run of this case: its folder, or its small data where the folder is
    gone, e.g. on another machine), 'done (earlier text)' (small data of the same run from an
    earlier text of the case file, same_run), 'resume' (interrupted, checkpoint present),
    'restart' (this case interrupted before its first checkpoint: its partial output is replaced),
    'new', or 'other case' (the folder holds a case no longer planned)."""
    case_text = case.to_toml()
    digest = cv.case_digest(case_text)
    toml = folder / "case.toml"
    if not toml.exists():
        if not data_file.exists():
            return "new"
        data = json.loads(data_file.read_text())
        if data.get("case_digest") == digest:
            return "done"
        return "done (earlier text)" if same_run(data, case) else "new"
    if cv.case_digest(toml.read_text()) != digest:
        return "other case"
    summary = folder / "summary.json"
    if summary.exists() and json.loads(summary.read_text()).get("status") in ("completed", "failed"):
        return "done"
    return "resume" if (folder / "checkpoint.bin").exists() else "restart"


def bonds_of(rockdem, case):
    sim = rockdem.Simulation(case, threads=1)
    return len(sim.positions), int((sim.pairs()["state"] == rockdem.BONDED).sum())


SIDE_BY_SIDE = 1.18  # two 1-thread runs on 2 cores each run at 1/0.85 of one alone (README, sweep)


def bench_rate(exe, case, steps):
    """ns per bond-step of one thread on this machine for a case, from `rockdem bench` (the
    fastest of 2 windows of `steps` steps on the t = 0 lattice)."""
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "case.toml"
        f.write_text(case.to_toml())
        r = subprocess.run([exe, "bench", str(f), "--steps", str(steps), "--no-scale", "--rounds", "2"],
                           capture_output=True, text=True)
    m = re.search(r"^1\s+\d+\s+\d+\s+[0-9.]+\s+([0-9.]+)", r.stdout, re.M)
    if r.returncode or not m:
        sys.exit(f"run_convergence.py: rockdem bench failed ({r.returncode}): {r.stderr.strip()}")
    return float(m.group(1))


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
    ap.add_argument("--rerun-changed", action="store_true",
                    help="run again, replacing its folder and data, a run whose folder holds another case")
    ap.add_argument("--plan", action="store_true", help="print the runs, their size and expected duration; run nothing")
    args = ap.parse_args()
    config = tomllib.loads(args.config.read_text())
    family = args.config.stem
    args.data = args.data or ROOT / "reports" / family
    rockdem = load_module(args.build)

    runs = [r for r in planned_runs(config) if not args.only or r[0] in args.only]
    if args.only and len(runs) != len(args.only):
        known = [r[0] for r in planned_runs(config)]
        sys.exit(f"run_convergence.py: --only names no planned run: "
                 f"{sorted(set(args.only) - {r[0] for r in runs})}; planned: {' '.join(known)}")
    base_dir = args.runs / family
    jobs = []
    for label, k, base, seed, scaling, final in runs:
        case = scaled_case(rockdem, config, base, k, seed, scaling, final)
        folder = base_dir / label
        jobs.append((label, k, case, folder, state_of(folder, case, cv.data_file(data_of(args.data, label), label))))

    if args.plan:
        exe = str(args.build / "lib" / "rockdem")
        slow = SIDE_BY_SIDE if args.jobs > 1 else 1.0
        print(f"{'run':32} {'elements':>9} {'bonds':>9} {'steps':>7} {'dt (s)':>9} {'dt/bound':>8} "
              f"{'ns/bond-step':>12} {'hours':>6}  state")
        sizes, rates, hours = {}, {}, {}
        for label, k, case, folder, st in jobs:
            if k not in sizes:  # the same lattice for A and B: one count and one bench per size
                sizes[k] = bonds_of(rockdem, case)
                rates[k] = bench_rate(exe, case, max(10, 2000000 // sizes[k][0]))
            n, b = sizes[k]
            d = case.to_dict()
            h = b * case.total_steps * rates[k] * slow * 1e-9 / 3600
            hours[label] = 0.0 if st.startswith("done") else h
            print(f"{label:32} {n:9d} {b:9d} {case.total_steps:7d} {d['loading']['time_step']:9.4g} "
                  f"{d['loading']['time_step'] / case.stable_time_step:8.3f} {rates[k]:12.1f} {h:6.2f}  {st}")
        print(f"ns/bond-step: `rockdem bench` on this machine, one thread, the t = 0 lattice; hours: at that rate"
              + (f" x {SIDE_BY_SIDE} (two runs side by side on 2 cores)" if slow > 1 else "")
              + f"; the runs not done take about {sum(hours.values()) / max(1, args.jobs):.1f} h with "
              f"{args.jobs} at a time, at least the longest, {max(hours.values(), default=0):.1f} h")
        return 0

    for label, *_ in jobs:
        data_of(args.data, label).mkdir(parents=True, exist_ok=True)
    todo = []
    for label, k, case, folder, st in jobs:
        if st.startswith("done"):
            if (folder / "summary.json").exists():  # the small data again, from the folder
                cv.write_data(folder, label, k, data_of(args.data, label))
            continue
        todo.append((label, k, case, folder, st))
    kept = [j for j in todo if j[4] == "other case" and not args.rerun_changed]
    for label, *_ in kept:
        print(f"convergence: {label}: its folder holds another case; not run (--rerun-changed replaces it)",
              file=sys.stderr)
    todo = [j for j in todo if j not in kept]
    for label, *_, st in todo:
        print(f"convergence: {label}: {st}", flush=True)

    stop = threading.Event()
    procs = []

    def run(job):
        label, k, case, folder, st = job
        if stop.is_set():
            return None  # stopped before it started
        folder.parent.mkdir(parents=True, exist_ok=True)
        exe = str(args.build / "lib" / "rockdem")
        if st == "resume":
            cmd = [exe, "run", "--resume", str(folder), "--threads", str(args.threads)]
        else:
            case_file = folder.parent / f"{folder.name}.case.toml"  # the driver's own file, written whole
            tmp = case_file.with_suffix(".toml.tmp")
            tmp.write_text(case.to_toml())
            tmp.replace(case_file)
            cmd = [exe, "run", str(case_file), "--out", str(folder), "--threads", str(args.threads)]
            if st in ("restart", "other case"):  # this case's partial output; another case only when asked
                cmd.append("--force")
            if st == "other case":
                cv.data_file(data_of(args.data, label), label).unlink(missing_ok=True)
        t0 = time.time()
        print(f"convergence: {label}: {' '.join(cmd[1:])}", flush=True)
        p = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
        procs.append(p)
        for line in p.stderr:  # rockdem's progress lines (every 5% of the steps), prefixed
            print(f"[{label}] {line.rstrip()}", flush=True)
        rc = p.wait()
        print(f"convergence: {label}: exit {rc}, {time.time() - t0:.0f} s", flush=True)
        if rc in (0, 3):  # completed, or failed as physics (watchdog, non-finite): both are results
            cv.write_data(folder, label, k, data_of(args.data, label))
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
        state = "not started" if c is None else f"not finished (exit {c})"
        print(f"convergence: {label}: {state}; run again to continue", file=sys.stderr)
    return 4 if stop.is_set() else (1 if bad or kept else 0)


if __name__ == "__main__":
    sys.exit(main())
