#!/usr/bin/python3
"""A cylinder under uniaxial compression: case A's material cut as a laboratory specimen
(sample.shape = "cylinder"), run into a run folder like `rockdem run`, its stress-strain
curve plotted beside it (runs/cylinder.png).

Usage: PYTHONPATH=build/lib/python /usr/bin/python3 cases/examples/uniaxial_cylinder.py \
           [--diameter 1.0] [--height 2.0] [--final-strain 0.010] [--out runs/cylinder] [--threads 2]
"""
import argparse
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import rockdem

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--case", default=Path(__file__).resolve().parent.parent / "case_a.toml")
ap.add_argument("--diameter", type=float, default=1.0, help="m")
ap.add_argument("--height", type=float, default=2.0, help="m (the laboratory's 2:1)")
ap.add_argument("--final-strain", type=float, default=0.010)
ap.add_argument("--out", default="runs/cylinder")
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()

d = rockdem.Case.from_toml(str(args.case)).to_dict()
del d["sample"]["grid"]  # a block's key
d["sample"].update(shape="cylinder", diameter=args.diameter, height=args.height)
d["name"] = "cylinder"
d["loading"]["final_strain"] = args.final_strain
d["output"]["snapshot_strains"] = [args.final_strain]
case = rockdem.Case.from_dict(d)

s = rockdem.run(case, out=args.out, threads=args.threads, force=True)
print(f"{s['elements']} elements, {s['bonds_initial']} bonds; Young's modulus "
      f"{s['youngs_modulus_pa'] / 1e6:.4g} MPa, peak stress {s['peak_stress_pa'] / 1e3:.4g} kPa "
      f"at strain {s['strain_at_peak']:.5f}, {s['bonds_broken_final']} bonds broken")

curve = np.genfromtxt(Path(args.out) / "stress_strain.csv", delimiter=",", names=True, skip_header=1)
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.plot(curve["strain_wall_gap"], curve["stress_top_envelope_pa"] / 1e3)
ax.set_xlabel("strain (wall gap)")
ax.set_ylabel("stress, top wall (kPa)")
ax.set_title(f"cylinder {args.diameter} m x {args.height} m, {s['elements']} elements")
fig.tight_layout()
plot = Path(args.out).with_suffix(".png")  # beside the folder: a run folder holds a run's files
fig.savefig(plot, dpi=100)
print("plot:", plot)
