#!/usr/bin/python3
"""Checks a generated report folder: comparison.md with every section, its figures exist and
are non-empty PNGs, and every image the report links exists. With the runs folder as a second
argument, also that the report's units (rockdem_report/localisation.py, from breaks.csv) are
those the runner wrote into each snapshot of case A and B (lib/src/clusters.cpp, unit_id)."""
import re
import sys
from pathlib import Path

out = Path(sys.argv[1])
md = (out / "comparison.md").read_text()
errors = []
for section in ("## 1. Headline", "## 2. Stress-strain", "## 3. Fracture pattern", "## 4. Inner stress",
                "## 5. Case B as an ensemble", "## 6. Ambiguity sweep", "## 7. Verification", "## 8. Convergence in element size", "## 9. Provenance"):
    if section not in md:
        errors.append(f"missing section {section}")
for needed in ("fig8_stress_strain.png", "fig3_case_a_units_cracks.png", "fig4_case_a_crack_development.png",
               "fig5_case_a_stress_spheres.png", "fig6_case_a_rotation_spheres.png", "fig7_case_a_fn_fs.png",
               "fig3_case_b_units_cracks.png", "ensemble_case_b.png"):
    p = out / "figures" / needed
    if not p.exists() or p.stat().st_size < 1000 or p.read_bytes()[:8] != b"\x89PNG\r\n\x1a\n":
        errors.append(f"figure {needed} missing or not a PNG")
for link in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md):
    if not (out / link).exists() and not Path(link).exists():
        errors.append(f"linked image {link} does not exist")
sweep = md.split("## 6. Ambiguity sweep")[1].split("## 7.")[0]
if "| wall_stiffness_x2 |" not in sweep or "sweep_stress_strain.png" not in sweep or "### Verdict" not in sweep:
    errors.append("sweep section did not pick up the reduced sweep variant")
if "n/a" in md.split("## 1. Headline")[1].split("#### Which")[0].split("\n| Young")[1].split("\n")[0]:
    errors.append("headline modulus is n/a")
if "2 runs of case B" not in md:
    errors.append("ensemble section did not pick up the two seed runs")
if "### Localisation per stage" not in md or "| case_a | 50% of breaks |" not in md:
    errors.append("section 3 has no localisation table")
conv = md.split("## 8. Convergence in element size")[1].split("## 9.")[0]
if not conv.strip().startswith("**Short answer.**") or "| Young's modulus E (Pa) | a |" not in conv:
    errors.append("convergence section has no short answer or no table (reports/convergence/*.json)")
if "| variant | case | 5% | 20% | 50% | end of drop | end |" not in sweep:
    errors.append("sweep section has no localisation table")
if len(sys.argv) > 2:
    import numpy as np
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from rockdem_report import localisation as lo
    from rockdem_report.runio import Run
    for case in ("case_a", "case_b"):
        run = Run(Path(sys.argv[2]) / case)
        pos, bonds = lo.fcc_block(run.case["sample"]["grid"], run.radius())
        b = run.breaks
        which = lo.bond_indices(bonds, len(pos), b["i"].astype(np.int64), b["j"].astype(np.int64))
        dt = run.summary["time_step_s"]
        for k, t, e in run.snapshots():
            broken = np.zeros(len(bonds), bool)
            broken[which[b["step"] < round(t / dt)]] = True  # break step n: from n to n + 1
            py = lo.unit_numbers(lo.units(len(pos), bonds, ~broken))[0]
            cpp = len(set(run.elements(k)["unit_id"].tolist()) - {-1})
            if py != cpp:
                errors.append(f"{case} snapshot {k}: {py} units from breaks.csv, {cpp} in the snapshot")
if not (out / "comparison.html").exists():
    errors.append("no comparison.html")
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
