#!/usr/bin/python3
"""One parameter in a loop: the peak stress of a small block against the wall friction,
each run a live simulation stopped once its stress has dropped below half its peak.

Usage: PYTHONPATH=build/lib/python /usr/bin/python3 cases/examples/parameter_study.py \
           [--key walls.friction] [--values 0 0.3 0.6] [--grid 7 7 17] [--threads 2]
"""
import argparse
from pathlib import Path

import rockdem

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--case", default=Path(__file__).resolve().parent.parent / "case_a.toml")
ap.add_argument("--key", default="walls.friction")
ap.add_argument("--values", type=float, nargs="+", default=[0.0, 0.3, 0.6])
ap.add_argument("--grid", type=int, nargs=3, default=[7, 7, 17])
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()

print(f"{args.key:>16} {'peak kPa':>10} {'at strain':>10} {'bonds broken':>13}")
for value in args.values:
    case = rockdem.Case.from_toml(str(args.case)).set("sample.grid", args.grid).set(args.key, value)
    sim = rockdem.Simulation(case, threads=args.threads)
    peak = {"stress_top_envelope_pa": 0.0}
    while sim.step < case.total_steps:
        sim.advance(100)
        row = sim.observe()
        if row["stress_top_envelope_pa"] > peak["stress_top_envelope_pa"]:
            peak = row
        elif row["stress_top_envelope_pa"] < 0.5 * peak["stress_top_envelope_pa"]:
            break  # the stress drop: the sample has failed
    broken = (sim.pairs()["state"] == rockdem.BROKEN).sum()
    print(f"{value:16g} {peak['stress_top_envelope_pa'] / 1e3:10.1f} {peak['strain_wall_gap']:10.5f} {broken:13d}")
