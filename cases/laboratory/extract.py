#!/usr/bin/env python3
"""The small data of a laboratory run (cases/laboratory/run_laboratory.sh) for the report:
summary.json as it is, the curve decimated to at most 600 rows (the peak's row kept) and the
positions of the broken bonds (at most 6000, evenly taken in break order), with the columns
the report uses.

    /usr/bin/python3 cases/laboratory/extract.py RUN_FOLDER OUT_FOLDER
"""
import csv
import json
import os
import shutil
import sys

CURVE = ["step", "strain_wall_gap", "strain_end_layers", "stress_top_envelope_pa", "intact_bonds",
         "strain_lateral_x", "strain_lateral_y", "strain_volumetric", "stress_lateral_pa"]


def rows_of(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def main(run, out):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    os.makedirs(out, exist_ok=True)
    tmp = out + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    shutil.copyfile(os.path.join(run, "summary.json"), os.path.join(tmp, "summary.json"))
    rows = rows_of(os.path.join(run, "stress_strain.csv"))
    stress = [abs(float(r["stress_top_envelope_pa"])) for r in rows]
    peak = max(range(len(rows)), key=lambda k: stress[k])
    every = max(1, len(rows) // 600)
    keep = sorted(set(range(0, len(rows), every)) | {peak, len(rows) - 1})
    cols = [c for c in CURVE if c in rows[0]]
    with open(os.path.join(tmp, "curve.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for k in keep:
            w.writerow([rows[k][c] for c in cols])
    breaks = rows_of(os.path.join(run, "breaks.csv"))
    every = max(1, -(-len(breaks) // 6000))
    with open(os.path.join(tmp, "breaks.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "x", "y", "z"])
        for b in breaks[::every]:
            w.writerow([b["step"]] + ["%.3f" % float(b[c]) for c in ("x", "y", "z")])
    for name in os.listdir(tmp):
        os.replace(os.path.join(tmp, name), os.path.join(out, name))
    os.rmdir(tmp)
    print(f"{out}: {summary['status']}, {len(keep)} curve rows, {len(breaks[::every])} of {len(breaks)} breaks")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
