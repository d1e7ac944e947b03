#!/usr/bin/python3
"""Checks a case A or B run folder against the paper's coarse statements.

Bounds (generous on purpose; the report compares in detail):
  * Young's modulus within 15% of the paper's 2.0e7 Pa (Table 2);
  * peak stress between 50 and 250 kPa ("an order of 100 kPa", section 4.3);
  * an abrupt drop: from the peak to below 20% of it within a strain step of 5e-4
    ("abrupt transitions from the elastic regime to the brittle regime", section 4.3);
  * with --weaker-than A_DIR: the peak of this run is below that of A_DIR (section 4.3:
    "The strength in case B is about ten percents smaller").
Exit status 1 and a line per failed check when any fails.
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

PAPER_E = 2.0e7            # Pa, Table 2
E_REL_TOL = 0.15           # the case's requirement: E within 15% of Table 2's
PEAK_RANGE = (5.0e4, 2.5e5)  # Pa, "an order of 100 kPa"
DROP_TO = 0.20             # fraction of the peak
DROP_WITHIN = 5.0e-4       # strain


def load(run):
    summary = json.loads((run / "summary.json").read_text())
    lines = [l for l in (run / "stress_strain.csv").read_text().splitlines() if not l.startswith("#")]
    data = np.genfromtxt(lines, delimiter=",", names=True)
    return summary, data


def curve(summary, data):
    sd, area = summary["options"]["strain_definition"], summary["options"]["stress_area"]
    return data["strain_" + sd], data["stress_top_" + area + "_pa"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--weaker-than", type=Path, help="run folder whose peak must be higher")
    args = ap.parse_args()
    summary, data = load(args.run)
    failures = []
    if summary["status"] != "completed":
        failures.append(f"run status is {summary['status']}: {summary['message']}")
    E = summary["youngs_modulus_pa"]
    if not abs(E - PAPER_E) <= E_REL_TOL * PAPER_E:
        failures.append(f"Young's modulus {E:.4g} Pa is not within 15% of {PAPER_E:.3g} Pa")
    peak = summary["peak_stress_pa"]
    if not PEAK_RANGE[0] <= peak <= PEAK_RANGE[1]:
        failures.append(f"peak stress {peak:.4g} Pa is outside {PEAK_RANGE}")
    strain, stress = curve(summary, data)
    ipk = int(np.argmax(stress))
    below = np.nonzero(stress[ipk:] < DROP_TO * stress[ipk])[0]
    if below.size == 0:
        failures.append("the stress never falls below 20% of the peak")
    else:
        width = strain[ipk + below[0]] - strain[ipk]
        if not width <= DROP_WITHIN:
            failures.append(f"drop to 20% of the peak takes a strain of {width:.3g} > {DROP_WITHIN}")
        print(f"{args.run}: drop to 20% of the peak within a strain of {width:.3g}")
    if args.weaker_than:
        other, _ = load(args.weaker_than)
        if not peak < other["peak_stress_pa"]:
            failures.append(f"peak {peak:.4g} Pa is not below {other['peak_stress_pa']:.4g} Pa "
                            f"of {args.weaker_than}")
        print(f"{args.run}: peak ratio to {args.weaker_than}: {peak / other['peak_stress_pa']:.4f}")
    print(f"{args.run}: E = {E:.4g} Pa, peak = {peak:.4g} Pa at strain {summary['strain_at_peak']:.5f}, "
          f"drop at {summary['strain_at_drop']:.5f}, broken bonds {summary['bonds_broken_final']}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
