#!/usr/bin/python3
"""reports/scaling.md: what a step of case A at r0/4 .. r0/8 would cost on 8 .. 1024 processes,
from the decomposition (`rockdem decompose`: elements, halo, pairs and neighbours per process)
and measured costs (reports/scaling/: `rockdem bench`'s ns per bond-step by sample size, the
halo_exchange benchmark's per-element and per-message costs, one contact search over processes,
and the CPU they came from), with the steps between contact searches of the convergence runs
(reports/convergence/).

    /usr/bin/python3 reports/make_scaling.py [--rockdem build/lib/rockdem] [--decompose]

--decompose runs `rockdem decompose` for every size and process count (a few minutes) and keeps
the per-process figures the model needs in reports/scaling/decompositions.json; without it that
file is read. The measured inputs, made on an otherwise idle machine:

    build/lib/rockdem bench cases/case_a.toml --scale-threads 1 --rounds 3 > reports/scaling/bench.txt
    mpirun -np 2 build/cases/halo_exchange --rounds 5 > reports/scaling/halo_exchange.txt
    mpirun -np 2 build/lib/rockdem bench runs/convergence/h4/case_a.case.toml --steps 5 > reports/scaling/search.txt
"""
import argparse
import json
import math
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "reports" / "scaling"
SIZES = (4, 5, 6, 7, 8)                      # h = r0 / k
PROCESSES = (8, 16, 32, 64, 128, 256, 512, 1024)
BASE_GRID = (15, 15, 37)                     # cases/case_a.toml
BASE_RADIUS = 0.05
# A cluster's network, assumed (not measured here): one message's latency and the bandwidth a
# process gets, of the order of InfiniBand HDR (100 Gb/s) with one process per port. On-node
# exchanges are the measured shared-memory figures.
NETWORK = {"latency_s": 2e-6, "bandwidth_Bps": 12.5e9}
EFFICIENCY_FLOOR = 0.5


def decompositions(rockdem):
    out = {}
    for k in SIZES:
        grid = [k * (n - 1) + 1 for n in BASE_GRID]
        for p in PROCESSES:
            cmd = [rockdem, "decompose", str(ROOT / "cases" / "case_a.toml"), "--processes", str(p), "--json",
                   "--set", f"sample.grid=[{grid[0]},{grid[1]},{grid[2]}]", "--set", f"sample.radius={BASE_RADIUS / k!r}"]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"make_scaling.py: {' '.join(cmd)}: {r.stderr.strip()}")
            d = json.loads(r.stdout)
            procs = d["process"]
            out[f"{k}/{p}"] = {
                "k": k, "processes": p, "grid": d["grid"], "elements": d["elements"], "bonds": d["bonds"],
                # per process: what the step's time follows
                "process": [[q["owned"], q["halo"], q["pairs"], max(q["receives_from"], q["sends_to"])] for q in procs],
            }
            print(f"make_scaling.py: r0/{k} on {p}: grid {d['grid']}", file=sys.stderr)
    return out


def scale_series(text):
    """(elements, ns per bond-step, peak resident MB) of the bench's scale series, one thread."""
    m = re.search(r"scale series: \d+ steps each, (\d+) thread", text)
    if not m or m.group(1) != "1":
        sys.exit("make_scaling.py: reports/scaling/bench.txt needs rockdem bench's scale series on 1 thread")
    rows = re.findall(r"^\s*\d+,\s*\d+,\s*\d+\s+(\d+)\s+\d+\s+[\d.]+\s+([\d.]+)\s+[\d.e+]+\s+(\d+)\s*$",
                      text, flags=re.M)
    return sorted((int(e), float(ns), float(mb)) for e, ns, mb in rows)


def bench_rates(text):
    """(elements, ns per bond-step) of the bench's scale series, one thread."""
    return [(e, ns) for e, ns, _ in scale_series(text)]


def bytes_per_element(text):
    """Memory per element held, from the largest sample of the scale series (its peak resident
    size over its elements: the state, the pairs and the step's scratch)."""
    e, _, mb = max(scale_series(text))
    return mb * 2 ** 20 / e


def rate_at(rates, elements):
    """ns per bond-step for a process holding `elements`: interpolated in log(elements), held
    constant beyond the measured sizes."""
    if elements <= rates[0][0]:
        return rates[0][1]
    for (e0, r0), (e1, r1) in zip(rates, rates[1:]):
        if elements <= e1:
            t = math.log(elements / e0) / math.log(e1 / e0)
            return r0 + t * (r1 - r0)
    return rates[-1][1]


def halo_costs(text):
    m = re.search(r"per message ([\d.]+) us \(at 1 element\), per element ([\d.]+) ns", text)
    rows = re.findall(r"^\s*(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s*$", text, flags=re.M)
    if not m or not rows:
        sys.exit("make_scaling.py: reports/scaling/halo_exchange.txt is not halo_exchange's output")
    big = max(rows, key=lambda r: int(r[0]))  # pack and unpack at the largest count
    return {"latency_s": float(m.group(1)) * 1e-6, "per_element_s": float(m.group(2)) * 1e-9,
            "pack_s": float(big[1]) * 1e-9, "unpack_s": float(big[3]) * 1e-9}


def search_cost(text):
    """(seconds, bytes) per element held of one contact search over processes, from `mpirun rockdem
    bench`'s output: the slowest process's time over the most elements one process holds (the
    table's own and halo elements), and the bytes per element of the process that moved the most."""
    m = re.search(r"^one contact search: ([\d.]+) s at most.*?; [\d.]+ MB at most to or from one process, (\d+) bytes"
                  r" per element it holds$", text, flags=re.M)
    rows = re.findall(r"^\d+\s+(\d+)\s+(\d+)\s+\d+\s+[\d.]+", text, flags=re.M)
    if not m or not rows:
        sys.exit("make_scaling.py: reports/scaling/search.txt is not the output of rockdem bench under mpirun")
    held = max(int(e) + int(h) for e, h in rows)
    return {"processes": len(rows), "held": held, "per_element_s": float(m.group(1)) / held,
            "bytes_per_element": float(m.group(2))}


def steps_per_search(runs):
    """(h as r0/k, steps between contact searches) of the case A runs of the convergence family
    that record their searches, by size."""
    out = []
    for d in runs:
        s = d["summary"]
        if d["case"] == "case_a" and s.get("contact_searches"):
            out.append((d["k"], s["steps"] / s["contact_searches"]))
    return sorted(out)


def search_time(d, search, net):
    """Seconds of one contact search over processes: the slowest process's, its part's work in
    proportion to the elements it holds (each piece of it is linear in them), its bytes over the
    network at the assumed bandwidth, and its messages: four exchanges with its neighbours (the
    migrants, their pairs, the halo, the far ends asked and sent) and five collectives of small
    counts (log2 P latencies each)."""
    worst = 0.0
    collectives = 5 * math.ceil(math.log2(d["processes"])) * net["latency_s"]
    for owned, h, pairs, msgs in d["process"]:
        held = owned + h
        t = held * search["per_element_s"] + held * search["bytes_per_element"] / net["bandwidth_Bps"]
        worst = max(worst, t + 4 * msgs * net["latency_s"] + collectives)
    return worst


def step_time(d, rates, halo, net):
    """Seconds per step: the slowest process's pairs and halo, then one reduction (the search
    test and the sums) of log2 P message latencies."""
    worst = 0.0
    for owned, h, pairs, msgs in d["process"]:
        compute = pairs * rate_at(rates, owned + h) * 1e-9
        if net is None:  # on one node: the measured shared-memory figures
            comm = msgs * halo["latency_s"] + h * halo["per_element_s"]
        else:
            comm = msgs * net["latency_s"] + h * 48 / net["bandwidth_Bps"]
        comm += h * (halo["pack_s"] + halo["unpack_s"])
        worst = max(worst, compute + comm)
    lat = halo["latency_s"] if net is None else net["latency_s"]
    return worst + math.ceil(math.log2(d["processes"])) * lat


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rockdem", default=str(ROOT / "build" / "lib" / "rockdem"))
    ap.add_argument("--decompose", action="store_true", help="run rockdem decompose again")
    ap.add_argument("--out", default=str(ROOT / "reports" / "scaling.md"))
    a = ap.parse_args()
    cache = DATA / "decompositions.json"
    if a.decompose:
        dec = decompositions(a.rockdem)
        tmp = cache.with_suffix(".tmp")
        tmp.write_text(json.dumps(dec, separators=(",", ":")) + "\n")
        tmp.replace(cache)
    for f in (cache, DATA / "bench.txt", DATA / "halo_exchange.txt", DATA / "search.txt"):
        if not f.exists():
            sys.exit(f"make_scaling.py: {f} is missing; see --help for how it is made")
    dec = json.loads(cache.read_text())
    bench_text = (DATA / "bench.txt").read_text()
    halo_text = (DATA / "halo_exchange.txt").read_text()
    rates = bench_rates(bench_text)
    per_element = bytes_per_element(bench_text)
    halo = halo_costs(halo_text)
    search = search_cost((DATA / "search.txt").read_text())
    intervals = steps_per_search(json.loads(f.read_text()) for f in sorted((ROOT / "reports" / "convergence").glob("*.json")))
    if not intervals:
        sys.exit("make_scaling.py: no case A run of reports/convergence/ records its contact searches")
    interval_at = lambda k: next((n for kk, n in reversed(intervals) if kk <= k), intervals[0][1])
    cpu = re.search(r"^cpu: (.*)$", bench_text, flags=re.M)
    kernel = re.search(r"^step kernel ([^,\s]+)", bench_text, flags=re.M)

    L = ["# Scaling out: a model of case A's step on many processes",
         "",
         "Generated by `reports/make_scaling.py` from `reports/scaling/` (do not edit). This is a",
         "model, not a measurement of distributed runs: the per-process loads are those of",
         "rockdem's decomposition of the sample (`rockdem decompose`, lib/MODEL.md \"Processes\"), the",
         "costs are measured on one machine, and the network is assumed.",
         "",
         "## Inputs",
         "",
         f"- Compute: `rockdem bench`'s scale series on one thread ({cpu.group(1) if cpu else 'cpu not named'};"
         f" step kernel {kernel.group(1) if kernel else 'not named'}), ns per bond-step by sample size,"
         " interpolated in log(elements) at each process's elements (owned + halo). A share small"
         " enough for the caches runs at fewer ns per bond-step than the whole sample, which is why"
         " efficiencies above 100% appear:",
         "",
         "| elements | ns per bond-step |", "|---|---|"]
    L += [f"| {e:,} | {ns:.1f} |" for e, ns in rates]
    L += ["",
          f"- Halo, measured (`halo_exchange`, 2 processes in shared memory on the same machine): pack"
          f" {halo['pack_s'] * 1e9:.1f} ns and unpack {halo['unpack_s'] * 1e9:.1f} ns per element (u and phi,"
          " 48 bytes; at 100,000 elements, beyond the caches), a message"
          f" {halo['latency_s'] * 1e6:.2f} us, then {halo['per_element_s'] * 1e9:.2f} ns per element.",
          f"- Network, assumed: {NETWORK['latency_s'] * 1e6:.0f} us per message and"
          f" {NETWORK['bandwidth_Bps'] / 1e9:.1f} GB/s per process (InfiniBand HDR, one process per port;"
          " processes sharing a port get a share of it).",
          f"- Memory: {per_element:.0f} bytes per element held (the largest sample's peak resident size over its"
          " elements: state, pairs, the step's scratch), times the process's owned and halo elements. Process 0"
          " holds the whole sample only at the start (made, or restored, and cut into parts) and while it"
          " writes a snapshot or a checkpoint; every process keeps a table of each element's owner, 4 bytes"
          " per element of the sample.",
          f"- Contact search, measured (`rockdem bench` over {search['processes']} processes on this machine, the"
          f" largest part {search['held']:,} elements held): {search['per_element_s'] * 1e6:.2f} us per element held,"
          f" on one thread, and {search['bytes_per_element']:.0f} bytes per element held to or from other processes."
          " Each process searches its own part (lib/MODEL.md, \"Processes\"): the migrants and their pairs to"
          " their new owners, the halo made again, the cell search over the held elements, the lists. So its"
          " time is the slowest process's, in proportion to the elements it holds, plus those bytes on the"
          " network and its messages. It falls due every "
          + ", ".join(f"{n:.0f} steps at r0/{k}" for k, n in intervals)
          + f" (case A of the convergence family); beyond r0/{intervals[-1][0]} the last is taken. A step's"
          " share is the search's time over the steps between searches. The one-process run's own search"
          " is left out of its step time, so the efficiencies with the search are lower bounds.",
          "- A step: every process evaluates its pairs (a pair across a cut on both sides) and"
          " integrates its elements, exchanges its halo with its neighbours (one message each way per"
          " neighbour), and takes part in one reduction (log2 P latencies). The step's time is the"
          " slowest process's.",
          "",
          f"Efficiency is the one-process step time over P times the step time; strong scaling is taken to stop"
          f" where it falls below {EFFICIENCY_FLOOR:.0%}.",
          ""]
    stops = []
    for k in SIZES:
        runs = [dec[f"{k}/{p}"] for p in PROCESSES if f"{k}/{p}" in dec]
        if not runs:
            continue
        n, bonds = runs[0]["elements"], runs[0]["bonds"]
        serial = bonds * rate_at(rates, n) * 1e-9
        L += [f"## r0/{k}: {n:,} elements, {bonds:,} bonds; one process {serial * 1e3:.1f} ms per step", "",
              f"Process 0 holds the whole at the start and while writing: {n * per_element / 2 ** 20:.0f} MB more"
              " than its part then.", "",
              "| processes | grid | owned (max) | halo (max) | pairs (max) | neighbours (max) | halo bytes/step (max) |"
              " memory MB (max) | compute ms | halo ms, node | halo ms, network | efficiency, node | efficiency, network |"
              " search ms per step, network | efficiency, network, with the search |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        stop_search = None
        stop = None
        for d in runs:
            p = d["processes"]
            owned, halo_n, pairs, msgs = (max(q[c] for q in d["process"]) for c in range(4))
            compute = max(q[2] * rate_at(rates, q[0] + q[1]) * 1e-9 for q in d["process"])
            t_node, t_net = step_time(d, rates, halo, None), step_time(d, rates, halo, NETWORK)
            eff_node, eff_net = serial / (p * t_node), serial / (p * t_net)
            if stop is None and eff_net < EFFICIENCY_FLOOR:
                stop = p
            search_share = search_time(d, search, NETWORK) / interval_at(k)
            eff_search = serial / (p * (t_net + search_share))
            if stop_search is None and eff_search < EFFICIENCY_FLOOR:
                stop_search = p
            g = "x".join(map(str, d["grid"]))
            memory = max(q[0] + q[1] for q in d["process"]) * per_element / 2 ** 20
            L.append(f"| {p} | {g} | {owned:,} | {halo_n:,} | {pairs:,} | {msgs} | {48 * halo_n:,} | {memory:.0f} | {compute * 1e3:.2f} |"
                     f" {(t_node - compute) * 1e3:.3f} | {(t_net - compute) * 1e3:.3f} | {eff_node:.0%} | {eff_net:.0%} |"
                     f" {search_share * 1e3:.2f} | {eff_search:.0%} |")
        stops.append((k, n, stop, stop_search))
        L.append("")
    L += ["## Where strong scaling stops", ""]
    for k, n, stop, stop_search in stops:
        where = f"at {stop} processes" if stop else f"beyond {PROCESSES[-1]} processes"
        with_search = (f"at {stop_search} processes" if stop_search and stop_search > PROCESSES[0]
                       else f"at {PROCESSES[0]} processes or fewer" if stop_search else f"beyond {PROCESSES[-1]} processes")
        L.append(f"- r0/{k} ({n:,} elements): below {EFFICIENCY_FLOOR:.0%} on the assumed network {where} for the"
                 f" step alone, {with_search} with the contact search.")
    L += ["",
          "Memory per process is the bytes per element times its owned and halo elements: it falls as N/P,"
          " while the halo's share of it grows as P^(1/3) for a sample of N elements (a brick's surface over"
          " its volume), so it stops falling in proportion once the halo is as large as the brick.",
          "",
          "The contact search is divided as the step is: each process searches the elements it holds, so its"
          " share of a step falls with P as the step's compute does, until its messages (four exchanges with"
          " the neighbours, five collectives) are what is left of it. It moves the stopping point little.",
          "",
          "Why the step alone stops: a process's compute falls as 1/P while its halo falls only as the surface of its brick,"
          " (1/P)^(2/3), and its messages and the reduction's latencies do not fall at all. The halo is"
          " the evaluation reach, 2.23 r0, about 1.6 lattice sites, deep on every face: when a brick is"
          " a few sites across its halo holds more elements than it owns, the pairs across its faces"
          " are evaluated twice, and each step's 26 or so messages cost more than its pairs.",
          ""]
    out = Path(a.out)
    tmp = out.with_suffix(".md.tmp")
    tmp.write_text("\n".join(L))
    tmp.replace(out)
    print(f"make_scaling.py: wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
