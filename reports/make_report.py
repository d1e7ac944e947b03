#!/usr/bin/python3
"""Generates reports/comparison.md (+ comparison.html and figures/): does rockdem reproduce
Matsuda & Iwase (2002), under which reading, and how sure are we.

    /usr/bin/python3 reports/make_report.py --runs runs --out reports [--verification build/verification]

--runs holds case_a/ and case_b/ (the paper cases, with their snapshots), and where they were
run readings/ (cases/readings.toml) and sweep/ (cases/sweep.toml). The small data of the runs
behind the other sections is committed: the readings' in reports/readings/ and the sweep's in
reports/sweep/ (made from runs/readings/ and runs/sweep/ with --update-readings and
--update-sweep), the element-size family's in reports/convergence/, the laboratory's in
reports/laboratory/. Every number comes from the run outputs, that small data, or
reports/paper_values.json (the paper's stated values, each with its citation).
"""
import argparse
import datetime
import json
import platform
import re
import subprocess
import sys
from pathlib import Path

import markdown
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from rockdem_report import analysis as an  # noqa: E402
from rockdem_report import convergence as cv  # noqa: E402
from rockdem_report import figures as fg  # noqa: E402
from rockdem_report import fracture_figures as ff  # noqa: E402
from rockdem_report import laboratory as lab  # noqa: E402
from rockdem_report import mechanism as mc  # noqa: E402
from rockdem_report import pattern as pt  # noqa: E402
from rockdem_report import readings as rg  # noqa: E402
from rockdem_report import rundata as rd  # noqa: E402
from rockdem_report import stages as sg  # noqa: E402
from rockdem_report import sweep as sw  # noqa: E402
from rockdem_report import verdict as vd  # noqa: E402
from rockdem_report import verification as vf  # noqa: E402
from rockdem_report import weak_bonds as wb  # noqa: E402
from rockdem_report.runio import Run  # noqa: E402

DEFINITIONS = [("wall_gap", "envelope"), ("wall_gap", "centres"), ("end_layers", "envelope"), ("end_layers", "centres")]
CENTRAL = 0.9             # cracking span: the central 90% of the breaks


def fmt(x, digits=4):
    if x is None:
        return "n/a"
    if isinstance(x, str):
        return x
    if x == 0:
        return "0"
    a = abs(x)
    if 1e-3 <= a < 1e5:
        return f"{x:.{digits}g}"
    return f"{x:.{digits - 1}e}"


def paper_text(p):
    v = p["value"]
    k = p["kind"]
    if k == "range":
        return f"{fmt(v[0])}-{fmt(v[1])}"
    if k == "order_of_magnitude":
        return f"order {fmt(v)}"
    if k == "upper_bound":
        return f"< {fmt(v)}"
    if k == "approximate":
        return f"~ {fmt(v)}"
    return fmt(v)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


# ------------------------------------------------------------------------- per-run numbers

class Analysis:
    """Everything the report derives from one run."""

    def __init__(self, run):
        self.run = run
        s = run.summary
        self.by_def = s.get("by_definition", {})
        c = run.curve
        self.defs = {}
        for sd, area in DEFINITIONS:
            e = c["strain_" + sd]
            st = c[f"stress_top_{area}_pa"]
            key = f"{sd}/{area}"
            bd = self.by_def.get(key, {})
            E_fit, _, npts = an.fit_modulus(e, st)
            pk = an.peak(e, st)
            drop = an.strain_at_drop(e, st)
            end = an.first_below_after_peak(e, st, an.DROP_END_FRACTION)
            d = {
                "E": bd.get("youngs_modulus_pa"), "E_refit": E_fit, "fit_points": npts,
                "peak": bd.get("peak_stress_pa"), "peak_refit": pk[2] if pk else None,
                "strain_at_peak": bd.get("strain_at_peak"),
                "drop": bd.get("strain_at_drop"), "drop_refit": drop,
                "drop_end": end[1] if end else None,
                "first_break": bd.get("first_break_strain"),
            }
            if d["drop"] is not None and d["drop"] < 0:
                d["drop"] = None
            b = run.breaks
            if len(b["step"]):
                d["crack_span"] = an.central_span(b["strain_" + sd], CENTRAL)
            else:
                d["crack_span"] = None
            self.defs[key] = d
        # time quantities do not depend on the definition
        b = run.breaks
        self.crack_time = an.central_span(b["time_s"], CENTRAL) if len(b["step"]) else None
        e = c["strain_wall_gap"]
        st = c["stress_top_envelope_pa"]
        pk = an.peak(e, st)
        end = an.first_below_after_peak(e, st, an.DROP_END_FRACTION)
        self.peak_step = float(c["step"][pk[0]]) if pk else None
        self.drop_end_step = float(c["step"][end[0]]) if end else None
        self.rot_drop = (an.max_in_window(c["step"], c["max_rotation_deg"], self.peak_step, self.drop_end_step)
                         if end else None)
        self.rot_runner = s.get("max_rotation_deg")


# ------------------------------------------------------------------------- the verdict

VERDICT_RULE = ("Each row's verdict comes from the default reading's value (`held_while_bonded`, the paper cases' "
                "reading) by its numbered rule below; the other readings are shown beside it for comparison. "
                "*reproduced*: the paper's statement holds within the rule's tolerance; *partly*: within the looser "
                "one, or one of two parts of the statement; *not*: neither; *not measurable*: the runs do not hold "
                "what it needs. Element size: the default reading at r0 / k (section 8).")


def _listing(names):
    return ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else "".join(names)


def verdict_section(rows, readings, tradeoff):
    names = list(readings)
    head = ["claim of the paper", "paper"] + [f"`{r}`" + (" (default)" if r == rg.DEFAULT else "") for r in names] + \
           ["with element size (default reading)", "verdict"]
    body = [[f"{c} <sup>{i + 1}</sup>", p] + [vals.get(r, "") for r in names] + [tr, f"**{v}**"]
            for i, (c, p, vals, tr, v, rule, short) in enumerate(rows)]
    n = vd.counts(rows)
    out = [table(head, body), ""]
    by = lambda *words: [r[6] for r in rows if r[4] in words]  # noqa: E731
    out.append(f"**What is reproduced.** Under the default reading, {n.get('reproduced', 0)} of the paper's {len(rows)} "
               f"claims are reproduced ({_listing(by('reproduced'))}) and {n.get('partly', 0)} partly "
               f"({_listing(by('partly'))}).")
    out.append(f"**Under which reading.** {tradeoff}")
    out.append(f"**What stays unexplained.** Not reproduced: {_listing(by('not', 'not measurable'))}; our drop comes "
               "later than the paper's, at a peak above the paper's modulus times its drop strain, and the largest "
               "rotations during the drop stay below its 20-30 degrees at the paper's element size.\n")
    out.append("Rules. " + VERDICT_RULE + "\n\n" + "\n".join(f"{i + 1}. {r[5][0].upper() + r[5][1:]}."
                                                           for i, r in enumerate(rows)) + "\n")
    return "\n\n".join(out[:1]) + "\n\n" + "\n\n".join(out[1:])


# ------------------------------------------------------------------------- headline

def headline(A, B, paper):
    """One table under the paper's definitions (wall-gap strain: the paper's e is rate x t; stress
    over the outer cross-section), the others as one sensitivity column."""
    pv = paper["values"]
    key = "wall_gap/envelope"
    others = [f"{sd}/{ar}" for sd, ar in DEFINITIONS if f"{sd}/{ar}" != key]

    def spread(X, name):
        v = [X.defs[k][name] for k in others if X and X.defs[k][name] is not None]
        return f"{fmt(min(v))} to {fmt(max(v))}" if v else "n/a"

    rows = []
    for label, name, pa, pb in (("Young's modulus (Pa)", "E", pv["youngs_modulus_pa"], pv["youngs_modulus_pa"]),
                                ("peak stress (Pa)", "peak", pv["peak_stress_pa"], pv["peak_stress_pa"]),
                                ("strain at drop", "drop", pv["strain_at_drop_a"], pv["strain_at_drop_b"])):
        va, vb = A.defs[key][name] if A else None, B.defs[key][name] if B else None
        rows.append([label, paper_text(pa) if pa is pb else f"A {paper_text(pa)}; B {paper_text(pb)}",
                     fmt(va), an.deviation(va, pa) if va is not None else "n/a",
                     fmt(vb), an.deviation(vb, pb) if vb is not None else "n/a",
                     f"A {spread(A, name)}; B {spread(B, name)}"])
    ta = A.crack_time[1] - A.crack_time[0] if A and A.crack_time else None
    tb = B.crack_time[1] - B.crack_time[0] if B and B.crack_time else None
    rows.append(["cracking time, central 90% of the breaks (s)", paper_text(pv["cracking_duration_a_s"]) + " (A)",
                 fmt(ta), an.deviation(ta, pv["cracking_duration_a_s"]), fmt(tb), "", "(time: no definition)"])
    out = [table(["quantity", "paper", "case A", "dev A", "case B", "dev B",
                  "other strain and area definitions (sensitivity)"], rows)]
    out.append("\nDeviation: (rockdem - paper) / paper; for 'order of', the ratio and its log10. Strain at drop: the "
               "first sample after the peak below half of it. The other definitions: the strain between the end "
               "layers' centres (`end_layers`, without the walls' contact compliance) and the stress over the area "
               "between the outer centres (`centres`); every run records all four (lib/MODEL.md, \"Strain\", "
               "\"Stress\"). B/A and its spread over weak-bond draws: sections 1 and 3.\n")
    E = A.defs[key]["E"] if A else None
    out.append(f"**The modulus, plainly.** The paper's 2.0e7 Pa is its input, not a measurement: Table 2's value is "
               f"ks / r0 = 1e6 / 0.05 exactly. Ours, {fmt(E)} Pa, is measured on the stress-strain curve (least squares "
               "over 10-50% of the peak) and includes the walls' contact compliance: halving the wall stiffness moves "
               "it by about -15%, doubling it by +9% (section 7, rows `wall_stiffness_*`); the strain between the end "
               "layers, which excludes the walls, gives the value in the sensitivity column. The bulk fcc lattice of "
               "isotropic springs has E = 2 sqrt(2) kn / (2 r0) = 2.83e7 Pa (lib/MODEL.md, \"Strain\"); the free "
               "lateral faces and the end layers soften the block below it.\n")
    return "\n".join(out)


# ------------------------------------------------------------------------- the fracture, stage by stage

def stage_rows(name, data):
    rows = []
    for s in data["stages"]:
        sh = s["shares"]
        rows.append([name, s["stage"], f"{s['strain']:.5f}", s["breaks"], s["units"], f"{s['largest_share']:.2f}",
                     " / ".join(f"{sh[c]:.2f}" if sh.get(c) is not None else "n/a"
                                for c in ("oblique plane", "crossing planes", "cone", "two end cones")),
                     f"{s['tilt_deg']:.0f}" if s["tilt_deg"] is not None else "n/a", f"**{s['class']}**"])
    return rows


def pattern_section(main_data):
    out = ["The class of the breaks up to each stage (`reports/rockdem_report/pattern.py`): each candidate surface "
           f"(one oblique plane; two crossing planes; one cone about the axis; two end cones, from both platens) is "
           f"fitted as the thinnest band holding {pt.BAND_SHARE:.0%} of the broken bonds' t = 0 midpoints, and scored "
           "by the share of the block's elements inside that band: small for a fault, near "
           f"{pt.BAND_SHARE:.0%} for breaks through the volume. The class is the surface with the smallest share; two "
           f"planes only when they need under {pt.TWO_PLANES_GAIN} times the best single surface's share and are at "
           f"least {pt.MIN_CROSSING_DEG:.0f} degrees apart; *diffuse* when even the best share is {pt.DIFFUSE_SHARE} "
           "or more. The thresholds' reasons are in the module; the tests give each class a synthetic break set "
           "(`reports/tests/test_pattern.py`). *Tilt*: the best plane's normal from the vertical (90: a vertical "
           "plane).\n"]
    rows = []
    for name, d in main_data.items():
        rows += stage_rows(name, d)
    out.append(table(["run", "stage", "strain", "breaks", "units > 4", "largest unit", "band share: plane / two "
                      "planes / cone / two end cones", "tilt (deg)", "class"], rows))
    out.append("\nBoth cases fracture through the volume by the end of the drop (*diffuse*), so the pattern is read "
               "while it forms, at 5-20% of the breaks: case A then has two end cones, case B an oblique plane, as the "
               "paper's Figs. 3-4 describe; the Fig. 4 analogues below show the same.\n")
    return "\n".join(out)


def stage_snapshot_list(F, name):
    st = F.stage_snapshots()
    paper = sg.PAPER_STRAINS.get(name, {})
    out = []
    for label in sg.STAGES:
        if label in st:
            k, e, step = st[label]
            after = (step - F.peak_step) * F.dt if F.peak_step is not None else None
            when = f"e = {e:.5f}" + (f"\nt - t_peak = {after:+.3f} s" if after is not None and label != "elastic" else "")
            ps = f"\n(paper: e ~ {paper[label]:.5f})" if label in paper else ""
            out.append((k, f"{label}\n{when}{ps}"))
    return out


def figures_for(name, run, F, figdir, paper, rel):
    out = []
    pv = paper["values"]
    snaps = stage_snapshot_list(F, name)
    if not snaps:
        return "No snapshots in this run.\n"
    st = F.stage_snapshots()
    if "after the drop" in st:
        k, e, step = st["after the drop"]
        f3 = figdir / f"fig3_{name}_units_cracks.png"
        ff.fig_units_and_damage(run, k, step, F.pos, F.bonds,
                                f"Fig. 3 analogue, {name}: the end of the stress drop (e = {e:.5f}, stress below 10% of "
                                f"the peak)", f3)
        out.append(f"**Fig. 3 analogue**, at the end of this run's stress drop (the paper's 'after the fracturing'): "
                   f"units of more than four connected elements coloured apart (grey: smaller), and the share of "
                   f"bonds broken per cell of a vertical section.\n\n![]({rel(f3)})\n")
    b = run.breaks
    if len(b["step"]) and F.peak_step is not None:
        order = np.sort(b["step"])
        stages = []
        for q in (0.01, 0.05, 0.2, 0.5, 0.8, 1.0):
            s = int(order[min(len(order) - 1, int(np.ceil(q * len(order))) - 1)]) + 1
            stages.append((f"{q:.0%} of breaks\nt - t_peak = {(s - F.peak_step) * F.dt:+.3f} s", s))
        f4 = figdir / f"fig4_{name}_crack_development.png"
        ff.fig_crack_development(run, stages, F.pos, F.bonds, f"Fig. 4 analogue, {name}: development of the cracks", f4)
        out.append(f"**Fig. 4 analogue**: the cracks when 1, 5, 20, 50, 80 and 100% of the run's breaks have happened, "
                   f"labelled by the time after the peak (the paper's A: all within 0.05 s).\n\n![]({rel(f4)})\n")
    stage_note = ("at the paper's stages mapped onto this run's own fracture: elastic (the last snapshot below "
                  f"{sg.ELASTIC_SHARE:.2f} of the drop strain, as the paper's e < 0.003 is of its 0.00572), before the "
                  f"peak (nearest {sg.CONCENTRATING_SHARE:.2f} of it), during the drop (the stress below half the "
                  "peak), after the drop (below 10%) and the end of the run; the paper's strain for each stage in "
                  "brackets")
    f5 = figdir / f"fig5_{name}_stress_spheres.png"
    fg.fig_stress_spheres(run, snaps, f"Fig. 5 analogue, {name}: normal force per element", f5)
    out.append(f"**Fig. 5 analogue** (sphere radius ~ the element's normal force sum, one scale), {stage_note}:"
               f"\n\n![]({rel(f5)})\n")
    f6 = figdir / f"fig6_{name}_rotation_spheres.png"
    fg.fig_rotation_spheres(run, snaps[:-1], f"Fig. 6 analogue, {name}: rotation about x", f6)
    out.append(f"**Fig. 6 analogue** (radius ~ |rotation about x|, one scale for the figure; light grey clockwise, "
               f"dark grey counterclockwise seen from +x), from the elastic stage to the end of the drop, where the "
               f"paper's 20-30 degrees are; after it the fragments spin freely to the end of the run (section 5).\n\n"
               f"![]({rel(f6)})\n")
    c = run.material("cohesion", pv["cohesion_n"]["value"])
    mu = run.material("friction", pv["friction"]["value"])
    f7 = figdir / f"fig7_{name}_fn_fs.png"
    fg.fig_fn_fs(run, snaps, c, mu, f"Fig. 7 analogue, {name}: fn-fs of every interacting pair (c = {fmt(c)} N, "
                 f"mu = {fmt(mu)})", f7)
    out.append(f"**Fig. 7 analogue** (broken line: Mohr-Coulomb fs = c + mu fn, eq. 12; dotted: friction fs = mu fn, "
               f"eq. 13):\n\n![]({rel(f7)})\n")
    return "\n".join(out)


def rotation_section(fr):
    out = [f"Over the snapshots from the peak to the end of the drop: the {sg.ROTATION_PERCENTILE}th percentile and the "
           "largest |phi| among the elements free to turn (no intact bond left; the others are held under the "
           "default reading), the largest over all, and the rotation the free elements gain after the drop (its "
           f"{sg.ROTATION_PERCENTILE}th percentile, to the end of the run). The single largest value grows with the "
           "element count (one element among more), the percentile does not.\n"]
    rows = []
    for name, F in fr.items():
        r = F.rotation()
        rows.append([name, fmt(r["p99_free"], 3), fmt(r["max_free"], 3), fmt(r["max_all"], 3),
                     f"{r['free_share']:.1%}" if r["free_share"] is not None else "n/a",
                     f"{fmt(r['spin_p99'], 3)} in {fmt(r.get('spin_seconds'), 3)} s" if r["spin_p99"] else "n/a"])
    out.append(table(["run", "p99 |phi| free (deg)", "max free", "max all", "free at the end of the drop",
                      "rotation gained after the drop, p99 (deg)"], rows))
    out.append("\nStress against rotation (the paper: negatively correlated during fracturing). Over all elements "
               "the correlation is negative by construction under held rotation (only debonded elements, which carry "
               "little force, can turn), so it is measured among the free elements alone: Spearman rho of the "
               "element's normal force sum against |phi|, at each snapshot of the drop (n: free elements).\n")
    rows = []
    for name, F in fr.items():
        for e, rho_f, n, rho_all in F.correlation():
            rows.append([name, f"{e:.5f}", fmt(rho_f, 3) if rho_f is not None else "n/a (< 20 free)", n, fmt(rho_all, 3)])
    out.append(table(["run", "strain", "rho free", "n free", "rho all elements"], rows))
    return "\n".join(out)


# ------------------------------------------------------------------------- appendix

def provenance(runs):
    out = []
    try:
        uname = subprocess.run(["uname", "-a"], capture_output=True, text=True).stdout.strip()
    except OSError:
        uname = platform.platform()
    try:
        git = subprocess.run(["git", "-C", str(HERE), "describe", "--always", "--dirty"], capture_output=True,
                             text=True).stdout.strip() or "unknown"
    except OSError:
        git = "unknown"
    out.append(f"Report generated {datetime.datetime.now().astimezone().isoformat(timespec='seconds')} on `{uname}` "
               f"by `reports/make_report.py` at repository commit `{git}`, Python {platform.python_version()}, "
               f"numpy {np.__version__}.\n")
    rows = []
    for name, r in runs.items():
        s = r.summary
        rows.append([name, str(r.folder), s.get("status"), s.get("version"), s.get("elements"), s.get("bonds_initial"),
                     s.get("steps"), s.get("seed"), s.get("threads"), fmt(s.get("wall_seconds")),
                     ", ".join(f"{k}={v}" for k, v in s.get("options", {}).items())])
    out.append(table(["run", "folder", "status", "version", "elements", "bonds", "steps", "seed", "threads",
                      "wall s", "options"], rows))
    for name, r in runs.items():
        p = r.folder / "case.toml"
        if p.exists():
            out.append(f"\n<details markdown=\"1\"><summary>{name}: case.toml as run</summary>\n\n```toml\n{p.read_text().strip()}\n```\n</details>")
    return "\n".join(out)


GLOSSARY = [
    ("e, strain", "the paper's axial strain: the wall gap's change over its initial value, equal to rate x t "
                  "(`wall_gap`)"),
    ("stress", "the top wall's force over the block's outer cross-section (`envelope`)"),
    ("peak", "the largest stress of the run"),
    ("drop, strain at drop", "the first sample after the peak whose stress is below half of it"),
    ("end of the drop", "the first sample after the peak below 10% of it: the fracture is over"),
    ("B/A", "case B's peak (or drop strain) over case A's, per weak-bond draw, under the same reading"),
    ("reading", "a value of `model.rotation_constraint`: how the paper's 'constrained rotation' is read "
                "(lib/MODEL.md)"),
    ("free element", "an element with no intact bond left: under held rotation the only ones that turn"),
    ("unit", "a connected set of more than four elements over intact bonds (the paper's Fig. 3)"),
    ("band share", "the share of the block's elements inside the thinnest band around a fitted surface that holds "
                   f"{pt.BAND_SHARE:.0%} of the breaks (section 4.1)"),
    ("draw", "one sample of case B's weak bonds (`sample.weak_seed`)"),
    ("h", "the element radius, in units of the paper's r0 = 0.05 m (section 8)"),
]


def toc(titles):
    """Links to the numbered headings "N. title", by the ids python-markdown's toc gives them."""
    return "\n".join(f"{i}. [{t}](#{i}-{re.sub(r'[^a-z0-9 -]', '', t.lower()).strip().replace(' ', '-')})"
                     for i, t in titles)


# ------------------------------------------------------------------------- html

def md_to_html(md):
    """The report as one HTML page (Debian's python3-markdown: tables, fenced code, the case files
    inside <details markdown="1">, and ids on the headings for the table of contents)."""
    body = markdown.markdown(md, extensions=["tables", "fenced_code", "md_in_html", "toc"])
    return ("<!doctype html><meta charset='utf-8'><title>rockdem vs Matsuda & Iwase (2002)</title>\n"
            "<style>body{font-family:sans-serif;max-width:1200px;margin:auto;padding:0 8px}table{border-collapse:collapse;"
            "font-size:12px}td,th{border:1px solid #ccc;padding:2px 5px;vertical-align:top}img{max-width:100%}"
            "h1{font-size:22px}h2{margin-top:28px}</style>\n" + body + "\n")


# ------------------------------------------------------------------------- main

SECTIONS = ["The verdict", "Headline numbers and the stress-strain curves", "The rotation readings side by side",
            "The fracture, stage by stage", "Rotation of the elements", "Why case B weakens only when bonded elements turn",
            "Ambiguity sweep", "Convergence in element size", "The model in the laboratory's tests",
            "Appendix A: verification", "Appendix B: provenance"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=Path, required=True, help="folder holding case_a/, case_b/, readings/, sweep/")
    ap.add_argument("--out", type=Path, required=True, help="output folder (comparison.md, figures/)")
    ap.add_argument("--verification", type=Path, default=Path("build/verification"),
                    help="folder of verification CSVs (default build/verification)")
    ap.add_argument("--paper", type=Path, default=HERE / "paper_values.json")
    ap.add_argument("--sweep", type=Path, default=HERE.parent / "cases" / "sweep.toml",
                    help="sweep file whose variants fill the ambiguity section")
    ap.add_argument("--readings", type=Path, default=HERE / "readings",
                    help="small data of the readings' runs (default: the committed reports/readings/)")
    ap.add_argument("--update-readings", action="store_true",
                    help="first make the readings' small data from the runs under --runs/readings/")
    ap.add_argument("--sweep-data", type=Path, default=HERE / "sweep",
                    help="small data of the sweep's runs (default: the committed reports/sweep/)")
    ap.add_argument("--update-sweep", action="store_true",
                    help="first make the sweep's small data from the runs under --runs/sweep/")
    ap.add_argument("--laboratory", type=Path, default=HERE / "laboratory",
                    help="small data of the laboratory's tests (cases/laboratory/run_laboratory.sh)")
    ap.add_argument("--mechanism", type=Path, default=HERE / "mechanism",
                    help="small data of the mechanism study (reports/mechanism/make_mechanism.py)")
    ap.add_argument("--convergence", type=Path, default=HERE / "convergence",
                    help="small data of the element-size family (cases/run_convergence.py)")
    ap.add_argument("--no-html", action="store_true")
    args = ap.parse_args(argv)

    paper = json.loads(args.paper.read_text())
    runs = {n: Run(args.runs / n) for n in ("case_a", "case_b") if (args.runs / n / "summary.json").exists()}
    if set(runs) != {"case_a", "case_b"}:
        print(f"make_report: case_a/ and case_b/ with summary.json are needed under {args.runs}", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    figdir = args.out / "figures"
    figdir.mkdir(exist_ok=True)
    rel = lambda p: str(Path(p).relative_to(args.out))  # noqa: E731
    an_ = {n: Analysis(r) for n, r in runs.items()}
    A, B = an_["case_a"], an_["case_b"]
    fr = {n: sg.Fracture(r) for n, r in runs.items()}
    main_data = {n: rd.extract(r.folder) for n, r in runs.items()}
    if args.update_readings:
        rd.collect(args.runs / "readings", args.readings)
    if args.update_sweep:
        sw.collect(args.runs, args.sweep_data)
    summary = rg.summarise(rd.load(args.readings))
    if not summary:  # no readings runs: the paper cases alone stand for the default reading
        summary = rg.summarise({rg.DEFAULT: {"case_a": main_data["case_a"], "case_b": main_data["case_b"]}})
    conv = cv.load(args.convergence)
    pv = paper["values"]
    tradeoff = rg.tradeoff_text(summary, fmt)
    rows = vd.build(A, B, fr["case_a"], fr["case_b"], summary, conv, paper, fmt)

    md = ["# Does rockdem reproduce Matsuda & Iwase (2002)?\n",
          "Generated by `reports/make_report.py` from the runs and small data listed in Appendix B; do not edit by "
          f"hand. Paper: {paper['source']['citation']}.\n"]
    md.append(f"## 1. {SECTIONS[0]}\n")
    md.append(verdict_section(rows, summary, tradeoff))
    md.append("### Contents\n")
    md.append(toc([(i + 1, t) for i, t in enumerate(SECTIONS)]) + "\n")
    md.append("### Glossary\n")
    md.append(table(["term", "meaning in this report"], GLOSSARY) + "\n")

    md.append(f"## 2. {SECTIONS[1]}\n")
    md.append(headline(A, B, paper))
    curves = [(f"case {n[-1].upper()}", "-" if n == "case_a" else "--", r.curve) for n, r in runs.items()]
    marks = [("paper drop A", pv["strain_at_drop_a"]["value"]), ("paper drop B", pv["strain_at_drop_b"]["value"])]
    f8 = figdir / "fig8_stress_strain.png"
    fg.fig_stress_strain(curves, paper, f8, [DEFINITIONS[0]], marks)
    md.append("Fig. 8 analogue: case A solid, case B broken; dotted: the paper's drop strains.\n\n"
              f"![]({rel(f8)})\n")

    md.append(f"## 3. {SECTIONS[2]}\n")
    md.append(rg.section(summary, paper, fmt, table))
    md.append("\n" + tradeoff + "\n")

    md.append(f"## 4. {SECTIONS[3]}\n")
    md.append("### 4.1 The pattern as numbers\n")
    md.append(pattern_section(main_data))
    md.append("### 4.2 The initial block (Fig. 2)\n")
    pos, bonds = fr["case_b"].pos, fr["case_b"].bonds
    c = runs["case_b"].material("cohesion", pv["cohesion_n"]["value"])
    seed = int(runs["case_b"].case.get("sample", {}).get("weak_seed", 0))
    frac = float(runs["case_b"].case.get("sample", {}).get("weak_fraction", 0.0))
    cohesion = wb.cohesions(len(bonds), c, frac, seed)
    f2 = figdir / "fig2_initial_configuration.png"
    ff.fig_initial(pos, bonds, cohesion, c, runs["case_b"].radius(), f2)
    md.append(f"Fig. 2 analogue: the block at t = 0 and case B's weak bonds (draw `weak_seed` = {seed}, drawn as the "
              "sample draws them: `reports/rockdem_report/weak_bonds.py`).\n\n" f"![]({rel(f2)})\n")
    for i, n in enumerate(runs):
        md.append(f"### 4.{i + 3} {n.replace('_', ' ')}\n")
        md.append(figures_for(n, runs[n], fr[n], figdir, paper, rel))

    md.append(f"## 5. {SECTIONS[4]}\n")
    md.append(rotation_section(fr))

    md.append(f"\n## 6. {SECTIONS[5]}\n")
    md.append(mc.section(args.mechanism, figdir, rel(figdir)))

    md.append(f"\n## 7. {SECTIONS[6]}\n")
    def pattern_of(d):  # d: a sweep run's small data (sweep.extract)
        s = next((x for x in d["run"]["stages"] if x["stage"] == "20% of breaks"), None)
        return s["class"] if s else None

    def localisation_of(d):
        r = d["run"]
        return [(s["stage"], s["strain"], s, s["class"]) for s in r["stages"]], r["max_rotation_drop_deg"]
    md.append(sw.section(args.sweep_data, args.sweep, figdir, rel, paper, fmt, table, fg.fig_sweep_curves,
                         pattern_of, localisation_of))

    md.append(f"\n## 8. {SECTIONS[7]}\n")
    md.append(cv.section(args.convergence, figdir, rel, paper, fmt, table, fg.fig_convergence, fg.fig_convergence_maps))

    md.append(f"\n## 9. {SECTIONS[8]}\n")
    md.append(lab.section(args.laboratory, figdir, rel(figdir)))

    md.append(f"\n## 10. {SECTIONS[9]}\n")
    md.append(vf.section(args.verification, figdir, rel, fmt, table))

    md.append(f"\n## 11. {SECTIONS[10]}\n")
    md.append(provenance(runs))
    text = "\n".join(md) + "\n"
    (args.out / "comparison.md").write_text(text)
    if not args.no_html:
        (args.out / "comparison.html").write_text(md_to_html(text))
    print(f"make_report: wrote {args.out / 'comparison.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
