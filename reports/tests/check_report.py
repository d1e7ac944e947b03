#!/usr/bin/python3
"""Checks a generated report folder: comparison.md leads with the verdict table, has every
section, its figures exist and are PNGs, every image it links exists, and the HTML exists. With
the runs folder as a second argument, checks the report's instruments against the runner:
the units it counts from breaks.csv are those the runner wrote into each snapshot
(lib/src/analysis/clusters.cpp, unit_id); its re-fit of the modulus and its strain at drop from
stress_strain.csv are the runner's summary.json (to 1e-9 relative: the same least squares in
another language); the weak bonds it draws are those whose cohesion breaks.csv records."""
import re
import sys
from pathlib import Path

out = Path(sys.argv[1])
md = (out / "comparison.md").read_text()
errors = []
sections = ["## 1. The verdict", "## 2. Headline numbers", "## 3. The rotation readings side by side",
            "## 4. The fracture, stage by stage", "## 5. Rotation of the elements",
            "## 6. Why case B weakens only when bonded elements turn", "## 7. Ambiguity sweep",
            "## 8. Convergence in element size", "## 9. The model in the laboratory's tests",
            "## 10. Appendix A: verification", "## 11. Appendix B: provenance"]
for section in sections:
    if section not in md:
        errors.append(f"missing section {section}")
first = md.split("## 1. The verdict")[1].lstrip()
if not first.startswith("| claim of the paper |"):
    errors.append("the report does not open with the verdict table")
verdict = first.split("\n\n")[0]
if len(verdict.splitlines()) < 12 or not all(w in verdict for w in ("**reproduced**", "**not**")):
    errors.append("the verdict table lacks its rows or verdict words")
if "`none`" not in verdict:
    errors.append("the verdict table has no column for the other reading")
for needed in ("fig8_stress_strain.png", "fig2_initial_configuration.png", "fig3_case_a_units_cracks.png",
               "fig4_case_a_crack_development.png", "fig5_case_a_stress_spheres.png",
               "fig6_case_a_rotation_spheres.png", "fig7_case_a_fn_fs.png", "fig3_case_b_units_cracks.png"):
    p = out / "figures" / needed
    if not p.exists() or p.stat().st_size < 1000 or p.read_bytes()[:8] != b"\x89PNG\r\n\x1a\n":
        errors.append(f"figure {needed} missing or not a PNG")
for link in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md):
    if not (out / link).exists() and not Path(link).exists():
        errors.append(f"linked image {link} does not exist")
readings = md.split("## 3. The rotation readings")[1].split("## 4.")[0]
if "| `held_while_bonded` (default) |" not in readings or "| `none` |" not in readings or "(n=2)" not in readings:
    errors.append("readings section did not pick up both readings with their two draws")
sweep = md.split("## 7. Ambiguity sweep")[1].split("## 8.")[0]
if "| wall_stiffness_x2 |" not in sweep or "sweep_stress_strain.png" not in sweep or "### Verdict" not in sweep:
    errors.append("sweep section did not pick up the reduced sweep variant")
if "| variant | case | 5% | 20% | 50% | end of drop | end |" not in sweep:
    errors.append("sweep section has no localisation table")
if "| case_a | 20% of breaks |" not in md.split("### 4.1")[1]:
    errors.append("section 4.1 has no pattern table")
conv = md.split("## 8. Convergence in element size")[1].split("## 9.")[0]
lab = md.split("## 9. The model in the laboratory's tests")[1].split("## 10.")[0]
if "UCS" not in lab or "laboratory_envelope.png" not in lab:
    errors.append("laboratory section has no strengths or no envelope (reports/laboratory/)")
if not conv.strip().startswith("**Short answer.**") or "| Young's modulus E (Pa) | a |" not in conv:
    errors.append("convergence section has no short answer or no table (reports/convergence/*.json)")
if len(sys.argv) > 2:
    import numpy as np
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    import make_report as mr
    from rockdem_report import localisation as lo
    from rockdem_report import weak_bonds as wb
    from rockdem_report.runio import Run
    # the sweep's small data (beside the runs' folder: reports/CMakeLists.txt), from which the
    # section was made, hold the runs' summaries as the runner wrote them
    import json
    sweep_data = Path(sys.argv[2]).parent / "sweep"
    for case in ("case_a", "case_b"):
        d = json.loads((sweep_data / "wall_stiffness_x2" / f"{case}.json").read_text())
        ran = json.loads((Path(sys.argv[2]) / "sweep" / "wall_stiffness_x2" / case / "summary.json").read_text())
        if d["summary"] != ran:
            errors.append(f"sweep small data of wall_stiffness_x2/{case} differ from its summary.json")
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
        a = mr.Analysis(run)
        for key, d in a.defs.items():
            if abs(d["E_refit"] - d["E"]) > 1e-9 * abs(d["E"]):
                errors.append(f"{case} {key}: modulus re-fit {d['E_refit']} against the runner's {d['E']}")
            if d["drop"] is not None and d["drop_refit"] != d["drop"]:
                errors.append(f"{case} {key}: strain at drop {d['drop_refit']} against the runner's {d['drop']}")
        s = run.case["sample"]
        c = run.material("cohesion", 127.0)
        drawn = wb.cohesions(len(bonds), c, float(s.get("weak_fraction", 0.0)), int(s.get("weak_seed", 0)))
        if np.abs(drawn[which] - b["cohesion_n"]).max() > 1e-12 * c:
            errors.append(f"{case}: the weak bonds drawn here are not those breaks.csv records")
if not (out / "comparison.html").exists():
    errors.append("no comparison.html")
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
