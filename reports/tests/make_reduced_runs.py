#!/usr/bin/python3
"""Test fixture: runs reduced variants of case A and B (grid [5,5,11], low cohesion so the
small sample fractures within e = 0.004, about a second each) into OUT/case_a and OUT/case_b;
two readings with A and two weak-bond draws of B (OUT/readings/<reading>/case_a, case_b_seed1,
case_b_seed2); and one sweep variant (OUT/sweep/wall_stiffness_x2/, with OUT/sweep/defaults/
linking the reduced A and B). Checks that they fractured."""
import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SUBS = {
    r"^grid = .*": "grid = [5, 5, 11]",
    r"^final_strain = .*": "final_strain = 0.004",
    r"^cohesion = .*": "cohesion = 40.0",
    r"^weak_fraction = 0\.01.*": "weak_fraction = 0.05",
    r"^snapshot_strains = .*": "snapshot_strains = [0.001, 0.002, 0.0026, 0.003, 0.0035, 0.004]",
}


def reduced(base, name, seed=None):
    text = base.read_text()
    for pat, rep in SUBS.items():
        text = re.sub(pat, rep, text, flags=re.M)
    text = re.sub(r'^name = .*', f'name = "{name}"', text, flags=re.M)
    if seed is not None:
        text = re.sub(r"^weak_seed = .*", f"weak_seed = {seed}", text, flags=re.M)
    return text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rockdem", required=True)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    jobs = [("case_a", ROOT / "cases/case_a.toml", None), ("case_b", ROOT / "cases/case_b.toml", None)]
    for reading in ("held_while_bonded", "none"):
        jobs += [(f"readings/{reading}/case_a", ROOT / "cases/case_a.toml", None),
                 (f"readings/{reading}/case_b_seed1", ROOT / "cases/case_b.toml", 1),
                 (f"readings/{reading}/case_b_seed2", ROOT / "cases/case_b.toml", 2)]
    sweep = args.out / "sweep"
    jobs += [("sweep/wall_stiffness_x2/case_a", ROOT / "cases/case_a.toml", None),
             ("sweep/wall_stiffness_x2/case_b", ROOT / "cases/case_b.toml", None)]
    for name, base, seed in jobs:
        toml = args.out / f"{name.replace('/', '_')}.toml"
        toml.write_text(reduced(base, Path(name).name, seed))
        extra = ["--set", "walls.stiffness_factor=2.0"] if name.startswith("sweep/") else []
        if name.startswith("readings/"):
            extra = ["--set", f'model.rotation_constraint="{Path(name).parent.name}"']
        subprocess.run([args.rockdem, "run", str(toml), "--out", str(args.out / name), "--force", "--quiet",
                        "--threads", "1", *extra], check=True)
        s = json.loads((args.out / name / "summary.json").read_text())
        if not (s["status"] == "completed" and s["strain_at_drop"] > 0 and s["bonds_broken_final"] > 0):
            print(f"{name}: the reduced sample did not fracture: {s}", file=sys.stderr)
            return 1
    (sweep / "defaults").mkdir(parents=True, exist_ok=True)
    for case in ("case_a", "case_b"):
        link = sweep / "defaults" / case
        if not link.exists():
            link.symlink_to(Path("..") / ".." / case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
