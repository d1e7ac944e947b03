#!/usr/bin/python3
"""Generates reports/comparison.md (+ comparison.html and figures/) from rockdem run folders.

    /usr/bin/python3 reports/make_report.py --runs runs --out reports [--verification build/verification]

--runs holds case_a/ and case_b/ (either may be missing) and optionally case_b_seed*/ (the
ensemble of cases/run_ensemble.sh). Every number in the report comes from the run outputs or
from reports/paper_values.json (the paper's stated values, each with its citation).
"""
import argparse
import csv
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
from rockdem_report import localisation as lo  # noqa: E402
from rockdem_report import sweep as sw  # noqa: E402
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


def pattern(run, a, upto_step=None):
    """Pattern metrics of the crack midpoints (breaks.csv) up to a step (all when None)."""
    b = run.breaks
    if not len(b["step"]):
        return None
    sel = np.ones(len(b["step"]), bool) if upto_step is None else b["step"] <= upto_step
    P = np.c_[b["x"], b["y"], b["z"]][sel]
    snaps = run.snapshots()
    p0 = run.elements(snaps[0][0])["points"]
    axis = (0.5 * (p0[:, 0].min() + p0[:, 0].max()), 0.5 * (p0[:, 1].min() + p0[:, 1].max()))
    m = an.pattern_metrics(P, axis, p0[:, 2].min(), p0[:, 2].max())
    return m


_LOCALISATION = {}


def localisation(run, a):
    """[(stage label, strain, numbers, pattern class)] per stage of the fracture
    (rockdem_report/localisation.py); computed once per run folder."""
    key = str(run.folder.resolve())
    if key in _LOCALISATION:
        return _LOCALISATION[key]
    b = run.breaks
    grid = run.case.get("sample", {}).get("grid")
    out = []
    if grid and len(b["step"]):
        r0 = run.radius()
        pos, bonds = lo.fcc_block(grid, r0)
        which = lo.bond_indices(bonds, len(pos), b["i"].astype(np.int64), b["j"].astype(np.int64))
        dt = float(run.summary.get("time_step_s", 1e-4))
        for label, step in lo.stage_steps(b["step"], a.drop_end_step, int(run.summary["steps"])):
            m = pattern(run, a, step - 1)  # the breaks before the state at `step`
            out.append((label, run.strain_rate() * dt * step,
                        lo.stage_numbers(pos, bonds, which, b["step"], step, r0), an.classify_pattern(m)))
    _LOCALISATION[key] = out
    return out


def localisation_rows(name, stages):
    rows = []
    for label, e, x, cls in stages:
        band = x["band"]
        h = x["damage_histogram"]
        rows.append([name, label, f"{e:.5f}", x["breaks"], x["units"], f"{x['largest_share']:.3f}",
                     " / ".join(f"{100 * v:.0f}" for v in h),
                     band["surface"] if band else "n/a", fmt(x["w50_r0"], 3),
                     f"{band['element_share']:.3f}" if band else "n/a", cls])
    return rows


def correlations(run):
    rows = []
    for k, t, e in run.snapshots():
        el = run.elements(k)
        f = el["normal_force_sum"]
        rd = el["rotation_deg"]
        rx = np.abs(el["rotation_x"])
        rows.append((k, e, an.pearson(f, rd), an.spearman(f, rd), an.pearson(f, rx), an.spearman(f, rx)))
    return rows


def phase(a, e):
    """Where a wall-gap strain lies on this run's curve."""
    d = a.defs["wall_gap/envelope"]
    pk = d["strain_at_peak"]
    end = d["drop_end"]
    if pk is None or e < pk:
        return "before peak"
    if end is None or e <= end:
        return "during drop"
    return "after drop"


# ------------------------------------------------------------------------- sections

def headline(A, B, paper, runs):
    pv = paper["values"]
    out = []
    out.append("Paper values and their citations: `reports/paper_values.json`. Deviation = (rockdem - paper) / paper; "
               "for a range, *inside* or the distance to the nearer bound; for 'order of', the ratio and its log10. "
               f"Strain at drop: first sample after the peak below 50% of the peak (the runner's definition). "
               f"Cracking span: the strain and time interval holding the central {int(CENTRAL * 100)}% of all bond breaks "
               f"(`breaks.csv`). Largest rotation: `max_rotation_deg` of `stress_strain.csv` from the peak to the first "
               f"sample below {int(an.DROP_END_FRACTION * 100)}% of the peak (the end of the drop); the runner's own value "
               "(up to the strain at drop) in the next row.\n")
    default = None
    for r in runs.values():
        o = r.run.summary.get("options", {})
        default = f"{o.get('strain_definition')}/{o.get('stress_area')}"
        break
    for sd, area in DEFINITIONS:
        key = f"{sd}/{area}"
        tag = " (the runs' configured definition)" if key == default else ""
        out.append(f"#### strain `{sd}`, stress area `{area}`{tag}\n")
        rows = []

        def val(X, name):
            return X.defs[key][name] if X else None

        def row(label, p, a_val, b_val, p_b=None):
            pa = p
            pb = p_b or p
            if p_b is not None:
                ptxt = f"A: {paper_text(pa)}; B: {paper_text(pb)}"
            else:
                ptxt = paper_text(pa)
            rows.append([label, ptxt, fmt(a_val), an.deviation(a_val, pa) if a_val is not None else "n/a",
                         fmt(b_val), an.deviation(b_val, pb) if b_val is not None else "n/a"])

        row("Young's modulus (Pa)", pv["youngs_modulus_pa"], val(A, "E"), val(B, "E"))
        row("peak stress (Pa)", pv["peak_stress_pa"], val(A, "peak"), val(B, "peak"))
        row("strain at drop", pv["strain_at_drop_a"], val(A, "drop"), val(B, "drop"), pv["strain_at_drop_b"])
        ratio = val(B, "peak") / val(A, "peak") if A and B and val(A, "peak") else None
        rows.append(["strength B/A", paper_text(pv["strength_ratio_b_over_a"]), "", "",
                     fmt(ratio), an.deviation(ratio, pv["strength_ratio_b_over_a"])])
        pr = pv["cracking_strain_range_a"]
        for X, col in ((A, 2), (B, 4)):
            pass
        def span_txt(X):
            s = val(X, "crack_span")
            return (f"{fmt(s[0])}-{fmt(s[1])}", s) if s else ("n/a", None)
        ta, sa = span_txt(A)
        tb, sb = span_txt(B)

        def span_dev(s):
            if not s:
                return "n/a"
            return (f"start {100 * (s[0] - pr['value'][0]) / pr['value'][0]:+.1f}%, "
                    f"end {100 * (s[1] - pr['value'][1]) / pr['value'][1]:+.1f}%")
        rows.append([f"cracking strain span (central {int(CENTRAL * 100)}%)", paper_text(pr) + " (A)", ta, span_dev(sa), tb, "(no paper value)"])
        wp = pr["value"][1] - pr["value"][0]
        wa = sa[1] - sa[0] if sa else None
        wb = sb[1] - sb[0] if sb else None
        rows.append(["cracking strain width", fmt(wp) + " (A)", fmt(wa),
                     f"{100 * (wa - wp) / wp:+.0f}%" if wa is not None else "n/a", fmt(wb), "(no paper value)"])
        ta_ = A.crack_time[1] - A.crack_time[0] if A and A.crack_time else None
        tb_ = B.crack_time[1] - B.crack_time[0] if B and B.crack_time else None
        rows.append([f"cracking duration, central {int(CENTRAL * 100)}% (s)", paper_text(pv["cracking_duration_a_s"]) + " (A)",
                     fmt(ta_), an.deviation(ta_, pv["cracking_duration_a_s"]), fmt(tb_), "(no paper value)"])
        pr_rot = pv["max_rotation_during_drop_deg"]
        row("largest rotation, peak to end of drop (deg)", pr_rot, A.rot_drop if A else None, B.rot_drop if B else None)
        row("largest rotation up to strain at drop, runner (deg)", pr_rot, A.rot_runner if A else None,
            B.rot_runner if B else None)
        out.append(table(["quantity", "paper", "case A", "dev A", "case B", "dev B"], rows))
        out.append("")
    # which definition fits
    rows = []
    for sd, area in DEFINITIONS:
        key = f"{sd}/{area}"
        g = lambda X, n: X.defs[key][n] if X else None  # noqa: E731
        rows.append([f"{sd}/{area}", an.deviation(g(A, "E"), pv["youngs_modulus_pa"]),
                     an.deviation(g(A, "drop"), pv["strain_at_drop_a"]),
                     an.deviation(g(B, "drop"), pv["strain_at_drop_b"]),
                     an.deviation(g(A, "peak"), pv["peak_stress_pa"])])
    out.append("#### Which definition the paper's numbers fit\n")
    out.append(table(["definition", "modulus (A)", "drop strain A", "drop strain B", "peak A vs 1e5 Pa"], rows))
    out.append("")
    # consistency of re-analysis with the runner
    rows = []
    for name, X in (("A", A), ("B", B)):
        if not X:
            continue
        for sd, area in DEFINITIONS:
            d = X.defs[f"{sd}/{area}"]
            rel = (d["E_refit"] - d["E"]) / d["E"] if d["E"] and d["E_refit"] else None
            rows.append([name, f"{sd}/{area}", fmt(d["E"]), fmt(d["E_refit"]), f"{rel:+.1e}" if rel is not None else "n/a",
                         d["fit_points"], fmt(d["drop"]), fmt(d["drop_refit"])])
    out.append("#### Cross-check: runner's `summary.json` against this script's re-analysis of `stress_strain.csv`\n")
    out.append(table(["case", "definition", "E runner", "E re-fit", "rel. diff", "fit points", "drop runner", "drop re-found"], rows))
    return "\n".join(out)


def stage_label(e):
    return f"e = {e:.5f}"


def figures_for(name, run, a, figdir, paper, rel):
    """Figures of one run; returns markdown."""
    out = []
    snaps = run.snapshots()
    if not snaps:
        return "No snapshots in this run.\n"
    pv = paper["values"]
    c = run.material("cohesion", pv["cohesion_n"]["value"])
    mu = run.material("friction", pv["friction"]["value"])
    sn = [(k, stage_label(e)) for k, t, e in snaps]
    # Fig. 3: first snapshot after the end of the drop (else the last)
    d = a.defs["wall_gap/envelope"]
    after = [k for k, t, e in snaps if d["drop_end"] is not None and e >= d["drop_end"]]
    k3 = after[0] if after else snaps[-1][0]
    e3 = [e for k, t, e in snaps if k == k3][0]
    f3 = figdir / f"fig3_{name}_units_cracks.png"
    fg.fig_units_and_cracks(run, k3, f"Fig. 3 analogue, {name}: after the fracture ({stage_label(e3)})", f3)
    out.append(f"**Fig. 3 analogue** (units of more than four connected elements coloured apart, grey: smaller "
               f"units; disconnection lines between current centres), snapshot {stage_label(e3)}, the first snapshot "
               f"after the end of this run's stress drop:\n\n![]({rel(f3)})\n")
    # Fig. 4: crack development at stages through this run's cracking
    b = run.breaks
    if len(b["step"]):
        steps = np.sort(b["step"])
        fr = [0.01, 0.05, 0.2, 0.5, 0.8, 1.0]
        st = []
        for q in fr:
            s = steps[min(len(steps) - 1, int(np.ceil(q * len(steps))) - 1)]
            e = float(b["strain_wall_gap"][np.searchsorted(np.sort(b["step"]), s)]) if False else None
            kk = np.nonzero(b["step"] == s)[0][0]
            st.append((f"e = {b['strain_wall_gap'][kk]:.5f}", float(s)))
        f4 = figdir / f"fig4_{name}_crack_development.png"
        fg.fig_crack_development(run, st, f"Fig. 4 analogue, {name}: development of disconnection lines", f4)
        out.append(f"**Fig. 4 analogue**: disconnection lines when 1, 5, 20, 50, 80 and 100% of all the run's breaks "
                   f"have happened (from `breaks.csv`, drawn between the centres of the first snapshot):\n\n![]({rel(f4)})\n")
    f5 = figdir / f"fig5_{name}_stress_spheres.png"
    fg.fig_stress_spheres(run, sn, f"Fig. 5 analogue, {name}: normal force per element", f5)
    out.append(f"**Fig. 5 analogue** (sphere radius proportional to the element's `normal_force_sum`, compression; "
               f"at the snapshot strains of the case file):\n\n![]({rel(f5)})\n")
    f6 = figdir / f"fig6_{name}_rotation_spheres.png"
    fg.fig_rotation_spheres(run, sn, f"Fig. 6 analogue, {name}: rotation about x", f6)
    out.append(f"**Fig. 6 analogue** (radius proportional to |rotation about x|, scaled per stage to its 99th percentile; light grey "
               f"clockwise, dark grey counterclockwise seen from +x):\n\n![]({rel(f6)})\n")
    f7 = figdir / f"fig7_{name}_fn_fs.png"
    fg.fig_fn_fs(run, sn, c, mu, f"Fig. 7 analogue, {name}: fn-fs of every interacting pair (c = {fmt(c)} N, mu = {fmt(mu)})", f7)
    out.append(f"**Fig. 7 analogue** (normal against shear force of every interacting pair; broken line: "
               f"Mohr-Coulomb fs = c + mu fn, eq. 12; dotted: friction fs = mu fn, eq. 13):\n\n![]({rel(f7)})\n")
    return "\n".join(out)


def ensemble_section(runs_dir, A, B, paper, figdir, rel):
    pv = paper["values"]
    dirs = sorted((p for p in runs_dir.glob("case_b_seed*") if (p / "summary.json").exists()),
                  key=lambda p: int(re.sub(r"\D", "", p.name) or 0))
    if not dirs:
        return ("No ensemble runs found (`runs/case_b_seed*/`). Produce them with\n\n"
                "    bash cases/run_ensemble.sh            # 10 seeds of case B into runs/case_b_seed<N>, then this report\n"
                "    bash cases/run_ensemble.sh --seeds 20 # more seeds\n")
    out = []
    runs = []
    for d in dirs:
        s = json.loads((d / "summary.json").read_text())
        runs.append((d.name, s))
    out.append(f"{len(runs)} runs of case B differing only in `sample.weak_seed` "
               f"(seeds {', '.join(str(s.get('seed')) for _, s in runs)}). The paper reports one draw; its values are "
               "marked. B/A uses the peak of `case_a` under the same definition.\n")
    rows = []
    fig_q = None
    for sd, area in DEFINITIONS:
        key = f"{sd}/{area}"
        peaks = [s["by_definition"][key]["peak_stress_pa"] for _, s in runs]
        drops = [s["by_definition"][key]["strain_at_drop"] for _, s in runs]
        drops = [x if x is not None and x >= 0 else None for x in drops]
        pa = A.defs[key]["peak"] if A else None
        ratios = [p / pa for p in peaks] if pa else []
        mp, sp, n = an.mean_std(peaks)
        md, sdv, nd = an.mean_std(drops)
        mr, sr, nr = an.mean_std(ratios)
        bpk = B.defs[key]["peak"] if B else None
        bdr = B.defs[key]["drop"] if B else None
        rows.append([key, f"{fmt(mp)} +- {fmt(sp, 2)}", fmt(bpk), f"{fmt(md)} +- {fmt(sdv, 2)} (n={nd})",
                     fmt(bdr), paper_text(pv["strain_at_drop_b"]),
                     f"{fmt(mr)} +- {fmt(sr, 2)}" if ratios else "n/a (no case_a)",
                     fmt(bpk / pa) if (bpk and pa) else "n/a", paper_text(pv["strength_ratio_b_over_a"])])
        if fig_q is None:
            fig_q = [("peak stress (Pa), " + key, peaks, bpk, None),
                     ("strain at drop, " + key, [x for x in drops if x is not None], bdr, pv["strain_at_drop_b"]["value"]),
                     ("strength B/A, " + key, ratios, bpk / pa if (bpk and pa) else None,
                      pv["strength_ratio_b_over_a"]["value"])]
    out.append(table(["definition", "peak mean +- std (Pa)", "peak case_b", "drop strain mean +- std",
                      "drop case_b", "drop paper", "B/A mean +- std", "B/A case_b", "B/A paper"], rows))
    f = figdir / "ensemble_case_b.png"
    fg.fig_ensemble(fig_q, f)
    out.append(f"\n![]({rel(f)})\n")
    nd = lambda x: fmt(x) if x is not None and x >= 0 else "n/a (no drop)"  # noqa: E731
    rows = [[n, s.get("seed"), fmt(s["peak_stress_pa"]), nd(s["strain_at_drop"]), s.get("bonds_broken_final"),
             fmt(s.get("wall_seconds"))] for n, s in runs]
    out.append(table(["run", "weak_seed", "peak (Pa, configured def.)", "strain at drop", "bonds broken", "wall s"], rows))
    return "\n".join(out)


def verification_section(vdir, figdir, rel):
    vdir = Path(vdir)
    files = sorted(vdir.glob("*.csv")) if vdir.is_dir() else []
    if not files:
        return f"Verification: not run (no CSV files in `{vdir}`; the verification cases write `<build>/verification/<case>.csv`).\n"
    rows = []
    for f in files:
        with f.open() as fh:
            lines = [ln for ln in fh if not ln.startswith("#")]
        for r in csv.DictReader(lines):
            rows.append(r)
    npass = sum(str(r["pass"]).strip().lower() in ("1", "true", "yes", "pass") for r in rows)
    out = [f"{len(rows)} checks from {len(files)} files in `{vdir}`: **{npass} pass, {len(rows) - npass} fail**.\n"]
    out.append(table(["case", "quantity", "measured", "expected", "rel_tol", "abs_tol", "pass"],
                     [[r["case"], r["quantity"], r["measured"], r["expected"], r["rel_tol"], r["abs_tol"], r["pass"]]
                      for r in rows]))
    f = figdir / "verification.png"
    try:
        if fg.fig_verification(rows, f):
            out.append(f"\n![]({rel(f)})\n")
    except (ValueError, KeyError) as ex:
        out.append(f"\n(plot skipped: {ex})\n")
    pngs = sorted(vdir.glob("*.png"))
    for p in pngs:
        out.append(f"![{p.stem}]({p.resolve()})")
    return "\n".join(out)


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


# ------------------------------------------------------------------------- html

def md_to_html(md):
    """The report as one HTML page (Debian's python3-markdown: tables, fenced code, and the
    case files inside <details markdown="1">)."""
    body = markdown.markdown(md, extensions=["tables", "fenced_code", "md_in_html"])
    return ("<!doctype html><meta charset='utf-8'><title>rockdem vs Matsuda & Iwase (2002)</title>\n"
            "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse;"
            "font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}img{max-width:100%}</style>\n" + body + "\n")


# ------------------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=Path, required=True, help="folder holding case_a/, case_b/, case_b_seed*/")
    ap.add_argument("--out", type=Path, required=True, help="output folder (comparison.md, figures/)")
    ap.add_argument("--verification", type=Path, default=Path("build/verification"),
                    help="folder of verification CSVs (default build/verification)")
    ap.add_argument("--paper", type=Path, default=HERE / "paper_values.json")
    ap.add_argument("--sweep", type=Path, default=HERE.parent / "cases" / "sweep.toml",
                    help="sweep file whose runs (runs/sweep/) fill the ambiguity section")
    ap.add_argument("--convergence", type=Path, default=HERE / "convergence",
                    help="small data of the element-size family (cases/run_convergence.py)")
    ap.add_argument("--no-html", action="store_true")
    ap.add_argument("--no-figures", action="store_true", help="tables only (quick)")
    args = ap.parse_args(argv)

    paper = json.loads(args.paper.read_text())
    runs = {}
    for name in ("case_a", "case_b"):
        d = args.runs / name
        if (d / "summary.json").exists():
            runs[name] = Run(d)
    if not runs:
        print(f"make_report: no case_a/ or case_b/ with summary.json under {args.runs}", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    figdir = args.out / "figures"
    figdir.mkdir(exist_ok=True)
    rel = lambda p: str(Path(p).relative_to(args.out))  # noqa: E731
    an_ = {n: Analysis(r) for n, r in runs.items()}
    A, B = an_.get("case_a"), an_.get("case_b")
    pv = paper["values"]

    md = ["# rockdem against Matsuda & Iwase (2002)\n",
          "Generated by `reports/make_report.py` from the run folders listed under Provenance; do not edit by hand. "
          f"Paper: {paper['source']['citation']}.\n"]
    md.append("## 1. Headline numbers, paper vs rockdem\n")
    md.append(headline(A, B, paper, an_))

    md.append("\n## 2. Stress-strain curves (Fig. 8)\n")
    curves = [(f"case {n[-1].upper()}", "-" if n == "case_a" else "--", r.curve) for n, r in runs.items()]
    marks = [("paper drop A", pv["strain_at_drop_a"]["value"]), ("paper drop B", pv["strain_at_drop_b"]["value"])]
    if not args.no_figures:
        f8 = figdir / "fig8_stress_strain.png"
        fg.fig_stress_strain(curves, paper, f8, [DEFINITIONS[0]], marks)
        f8b = figdir / "fig8_stress_strain_all_definitions.png"
        fg.fig_stress_strain(curves, paper, f8b, DEFINITIONS, marks)
        md.append("Case A solid, case B broken, as the paper's Fig. 8; dotted: the paper's drop strains.\n\n"
                  f"![]({rel(f8)})\n\nUnder every strain and area definition:\n\n![]({rel(f8b)})\n")

    md.append("\n## 3. Fracture pattern (Figs. 3-7)\n")
    md.append(f"Paper: case A {pv['fracture_pattern_a']['value']}; case B {pv['fracture_pattern_b']['value']} "
              f"({pv['fracture_pattern_a']['cite'].split(':')[0]}).\n")
    md.append("### Pattern as numbers\n")
    md.append("Crack midpoints (`breaks.csv` x, y, z). *Tilt*: angle between the normal of the best-fit plane (total "
              "least squares) and z, 0 horizontal, 90 vertical. *Planarity*: 1 - l3/l2 of the covariance eigenvalues, "
              "1 on a plane, ~0 for a volume or closed surface such as a cone. *Off-axis index*: the sample cut into 10 "
              "slabs in z; in each, the distance of the x-y centroid of the midpoints from the sample axis over their "
              "rms distance from it; count-weighted mean: 0 when every slab is balanced about the axis (a cone system), "
              "towards 1 when each slab's cracks sit on one side (an oblique plane). *x-y anisotropy*: min/max "
              "principal second moment of x-y about the axis. Bottom/middle/top: fractions of midpoints per third of "
              "the height (two-ended: bottom ~ top). Class: axisymmetric if off-axis < 0.2 and planarity < 0.6, "
              "oblique plane if off-axis >= 0.2 and planarity >= 0.6, else mixed.\n")
    rows = []
    for n, r in runs.items():
        X = an_[n]
        for label, upto in (("up to end of drop", X.drop_end_step), ("all breaks", None)):
            if label.startswith("up to") and upto is None:
                continue
            m = pattern(r, X, upto)
            if m is None:
                rows.append([n, label, 0] + ["n/a"] * 7)
                continue
            rows.append([n, label, m["n"], f"{m['plane_tilt_deg']:.1f}", f"{m['planarity']:.3f}",
                         f"{m['offaxis_index']:.3f}" if m["offaxis_index"] is not None else "n/a",
                         f"{m['xy_anisotropy']:.3f}" if m["xy_anisotropy"] is not None else "n/a",
                         f"{m['frac_bottom']:.2f}/{m['frac_middle']:.2f}/{m['frac_top']:.2f}",
                         an.classify_pattern(m), "paper: " + ("cone" if n == "case_a" else "oblique")])
    md.append(table(["run", "breaks", "n", "tilt (deg)", "planarity", "off-axis", "x-y anisotropy",
                     "bottom/middle/top", "class", "paper"], rows))
    md.append("")
    md.append("### Localisation per stage of the fracture\n")
    md.append("At each stage (the breaks up to the step when 5, 20 and 50% of the run's breaks have happened, "
              "at the end of the stress drop, i.e. the first sample below 10% of the peak, and at the end of the "
              "run): *units* of more than four elements connected by intact bonds (the Fig. 3 analogue's units; "
              "the paper shows the rock split into separate units) and the *largest* unit's share of the elements; "
              "*damage*: the percentage of elements with 0, (0, 1/4], (1/4, 1/2], (1/2, 3/4] and (3/4, 1] of "
              "their t = 0 bonds broken; *band*: a fault surface fitted to the t = 0 midpoints of the broken bonds "
              "(a plane, a cone about the sample's axis, or two end cones mirrored about mid-height, each placed "
              "where the band around it that holds half of the breaks is thinnest), *w50* that band's half-width in "
              "r0, and *in band* the share of the sample's elements inside it (the surface with the smallest share "
              "is shown): about 0.5 for damage spread through the volume, small for a fault (`reports/rockdem_report/localisation.py`). *Class*: the "
              "pattern class above, on the breaks up to the stage.\n")
    rows = []
    for n, r in runs.items():
        rows += localisation_rows(n, localisation(r, an_[n]))
    md.append(table(["run", "stage", "strain", "breaks", "units > 4", "largest", "damage % (0/<=1/4/<=1/2/<=3/4/<=1)",
                     "surface", "w50 (r0)", "in band", "class"], rows))
    md.append("")
    if not args.no_figures:
        for n, r in runs.items():
            md.append(f"### {n}\n")
            md.append(figures_for(n, r, an_[n], figdir, paper, rel))

    md.append("\n## 4. Inner stress against rotation (the paper's negative correlation)\n")
    md.append(f"Paper: {pv['stress_rotation_correlation']['cite']}. Per snapshot, over all elements: Pearson r and "
              "Spearman rho between `normal_force_sum` and the rotation angle |phi| (`rotation_deg`), and "
              "|rotation about x|.\n")
    rows = []
    for n, r in runs.items():
        for k, e, p1, s1, p2, s2 in correlations(r):
            rows.append([n, f"{e:.5f}", phase(an_[n], e), fmt(p1, 3), fmt(s1, 3), fmt(p2, 3), fmt(s2, 3)])
    md.append(table(["run", "strain", "stage", "r(fn, abs phi)", "rho(fn, abs phi)", "r(fn, abs phi_x)",
                     "rho(fn, abs phi_x)"], rows))
    md.append("\nThe snapshots are at the case files' strains (the paper's stages); a stage during this run's own "
              "drop exists only where a snapshot strain falls in it.")

    md.append("\n## 5. Case B as an ensemble of weak-bond draws\n")
    md.append(ensemble_section(args.runs, A, B, paper, figdir, rel) if not args.no_figures else "(skipped: --no-figures)")

    md.append("\n## 6. Ambiguity sweep: how far each unstated choice moves the results\n")
    if args.no_figures:
        md.append("(skipped: --no-figures)")
    else:
        def pattern_of(p):
            m = pattern(Run(p), None)
            return m["offaxis_index"] if m else None
        def localisation_of(p):
            r = Run(p)
            a = Analysis(r)
            return localisation(r, a), a.rot_drop
        md.append(sw.section(args.runs, args.sweep, figdir, rel, paper, fmt, table, fg.fig_sweep_curves, pattern_of,
                             localisation_of))

    md.append("\n## 7. Verification summary\n")
    md.append(verification_section(args.verification, figdir, rel))

    md.append("\n## 8. Convergence in element size\n")
    md.append(cv.section(args.convergence, figdir, rel, paper, fmt, table,
                         None if args.no_figures else fg.fig_convergence,
                         None if args.no_figures else fg.fig_convergence_maps))

    md.append("\n## 9. Provenance\n")
    md.append(provenance(runs))
    text = "\n".join(md) + "\n"
    (args.out / "comparison.md").write_text(text)
    if not args.no_html:
        (args.out / "comparison.html").write_text(md_to_html(text))
    print(f"make_report: wrote {args.out / 'comparison.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
