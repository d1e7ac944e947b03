"""The ambiguity sweep (cases/sweep.toml, run by cases/run_sweep.py): one row per variant
with the headline numbers and their change from the defaults, the stress-strain curves per
ambiguity, and a verdict derived from the numbers.

Each finished run leaves its small data in reports/sweep/<variant>/<case>.json (committed;
collect), from which the section is made, so it can be made again without the runs."""
import json
import re
import tomllib
from pathlib import Path

import numpy as np

from . import localisation as lo
from . import rundata as rd
from .runio import Run

QUANTITIES = ("E", "peak", "drop")  # modulus, peak stress, strain at drop
CURVE_POINTS = 600  # the figure's curve: every n-th row, plus the peak's and the last


def headline_of(summary, definition=None):
    """E, peak and drop strain of a run under its configured or a named definition."""
    if definition:
        d = summary["by_definition"][definition]
        E, pk, dr = d["youngs_modulus_pa"], d["peak_stress_pa"], d["strain_at_drop"]
    else:
        E, pk, dr = summary["youngs_modulus_pa"], summary["peak_stress_pa"], summary["strain_at_drop"]
    return {"E": E, "peak": pk, "drop": dr if dr is not None and dr >= 0 else None}


def rel_change(x, ref):
    if x is None or ref in (None, 0):
        return None
    return (x - ref) / ref


def paper_misfit(row, paper):
    """Mean |relative deviation| from the paper's numbers that a variant has: modulus,
    both drop strains and B/A. None when a quantity is missing."""
    pv = paper["values"]
    targets = [(row["a"]["E"] if row["a"] else None, pv["youngs_modulus_pa"]["value"]),
               (row["a"]["drop"] if row["a"] else None, pv["strain_at_drop_a"]["value"]),
               (row["b"]["drop"] if row["b"] else None, pv["strain_at_drop_b"]["value"]),
               (row["ratio"], pv["strength_ratio_b_over_a"]["value"])]
    devs = [abs(m - p) / abs(p) for m, p in targets if m is not None]
    return (float(np.mean(devs)), devs) if len(devs) == len(targets) else (None, devs)


def status_of(summary):
    """'completed', or why the run stopped: the energy watchdog or a non-finite state, with
    its strain (lib/src/driver/run.cpp writes 'energy balance violated at step N (strain X)')."""
    st, msg = summary.get("status"), summary.get("message", "")
    if st == "completed":
        return "completed"
    m = re.search(r"\(strain ([0-9.eE+-]+)\)", msg)
    where = f" at e = {float(m.group(1)):.2g}" if m else f" at step {summary.get('steps')}"
    if "energy balance" in msg:
        return "creates energy" + where
    return f"{st}{where}"


def energy_created_at(curve):
    """The first strain at which the ledger of stress_strain.csv shows the sample holding and
    having dissipated more than twice the wall work (the runner's energy watchdog,
    lib/src/driver/run.cpp creates_energy), or None. Finds runs made with --allow-unstable or before
    the watchdog existed that the watchdog would have stopped."""
    held = sum(curve[k] for k in ("kinetic_translation_j", "kinetic_rotation_j", "elastic_stored_j",
                                  "viscous_dissipated_j", "friction_dissipated_j", "break_released_j"))
    w = curve["wall_work_j"]
    bad = (w > 0) & (held - w > w)
    return float(curve["strain_wall_gap"][np.argmax(bad)]) if bad.any() else None


def extract(folder):
    """The small data of one sweep run: its summary, the first strain at which its ledger shows
    energy created (energy_created_at), its curve decimated for the figure, and the readings'
    small data of the run (rundata.extract: the stages of its fracture and their patterns)."""
    r = Run(folder)
    c = r.curve
    e, st = c["strain_wall_gap"], c["stress_top_envelope_pa"]
    keep = sorted(set(range(0, len(e), max(1, len(e) // CURVE_POINTS))) | {len(e) - 1, int(np.argmax(st))})
    return {"summary": r.summary, "energy_created_at": energy_created_at(c),
            "curve": {"strain": [float(e[k]) for k in keep], "stress_pa": [float(st[k]) for k in keep]},
            "run": rd.extract(folder)}


def collect(runs_dir, data_dir):
    """The small data (extract) of every finished run under <runs_dir>/sweep/<variant>/<case>/
    into <data_dir>/<variant>/<case>.json, made again where the run's summary is newer."""
    rd.collect(Path(runs_dir) / "sweep", data_dir, of=extract)


def load(data_dir, sweep_file):
    """The sweep file and one row per variant from the runs' small data: headline numbers, status,
    and per case its small data (runs)."""
    sweep = tomllib.loads(Path(sweep_file).read_text())
    rows = []
    for v in sweep["variant"]:
        src = "defaults" if v.get("recorded") else v["name"]
        row = {"variant": v, "a": None, "b": None, "ratio": None, "runs": {}, "status": {}}
        for case, key in (("case_a", "a"), ("case_b", "b")):
            f = Path(data_dir) / src / f"{case}.json"
            if f.exists():
                d = json.loads(f.read_text())
                s = d["summary"]
                row["status"][case] = status_of(s)
                if s.get("status") == "completed":
                    e = d["energy_created_at"]
                    if e is not None:
                        row["status"][case] = f"creates energy at e = {e:.2g} (ran on)"
                        continue
                    row[key] = headline_of(s, v.get("definition"))
                    row["runs"][case] = d
        if row["a"] and row["b"] and row["a"]["peak"]:
            row["ratio"] = row["b"]["peak"] / row["a"]["peak"]
        elif row["b"] and not row["a"] and "only" in v:
            row["ratio"] = None
        rows.append(row)
    return sweep, rows


def localisation_cells(stages):
    """One cell per stage: units of more than four elements / largest unit's share / the
    pattern class (rockdem_report/pattern.py) of the breaks up to the stage."""
    by = {label: x for label, e, x, cls in stages}
    cells = []
    for label in lo.STAGE_LABELS:
        x = by.get(label)
        cells.append("n/a" if x is None else f"{x['units']} / {x['largest_share']:.2f} / {x['class']}")
    return cells


def section(data_dir, sweep_file, figdir, rel, paper, fmt, table, fig_curves, pattern_of, localisation_of=None):
    sweep, rows = load(data_dir, sweep_file)
    done = [r for r in rows if r["a"] or r["b"] or r["status"]]
    if not done:
        return ("No sweep runs found (`reports/sweep/`). Produce them with\n\n"
                "    /usr/bin/python3 cases/run_sweep.py   # every variant of cases/sweep.toml\n"
                "    /usr/bin/python3 reports/make_report.py --runs runs --update-sweep ...\n")
    ref = next((r for r in rows if r["variant"]["name"] == "defaults"), None)
    out = [f"{len(done)} of {len(rows)} variants of `cases/sweep.toml` have runs (their small data in "
           "`reports/sweep/`). "
           "Each changes one choice from the defaults (`--set` overrides); the strain definition and stress area "
           "are read from the default runs, which record every definition. Change: relative to the defaults.\n"]
    trows = []
    for r in rows:
        v = r["variant"]
        pat = {c: pattern_of(p) for c, p in r["runs"].items()}
        cells = [v["name"], v["ambiguity"]]
        for key in ("a", "b"):
            for q in QUANTITIES:
                x = r[key][q] if r[key] else None
                d = rel_change(x, ref[key][q] if ref and ref[key] else None)
                cells.append(f"{fmt(x)} ({d:+.1%})" if d is not None and v["name"] != "defaults" else fmt(x))
        d = rel_change(r["ratio"], ref["ratio"] if ref else None)
        cells.append(f"{fmt(r['ratio'])} ({d:+.1%})" if d is not None and v["name"] != "defaults" else fmt(r["ratio"]))
        cells.append(" / ".join(pat.get(c) or "n/a" for c in ("case_a", "case_b")))
        m, _ = paper_misfit(r, paper)
        cells.append(f"{m:.1%}" if m is not None else "n/a")
        cells.append(" / ".join(r["status"].get(c, "not run") for c in ("case_a", "case_b")))
        trows.append(cells)
    out.append(table(["variant", "ambiguity", "E A (Pa)", "peak A (Pa)", "drop A", "E B (Pa)", "peak B (Pa)",
                      "drop B", "B/A", "class at 20% of breaks, A / B", "misfit to paper", "run A / B"], trows))
    failing = [r["variant"]["name"] for r in rows
               if any(x.startswith("creates energy") for x in r["status"].values())]
    if failing:
        out.append("\nCreating energy (the sample holds and has dissipated more than twice the wall work: "
                   "stopped by the runner's energy watchdog, or, for runs made with `--allow-unstable`, found "
                   "in their ledger; lib/MODEL.md, \"Energy watchdog\"): " + ", ".join(f"**{n}**" for n in failing) +
                   ". Their rows have no headline numbers: that reading or step is not a usable model.\n")
    out.append("\n*Class*: the pattern class of section 4.1 of the breaks up to 20% of them. "
               "*Misfit*: mean |relative deviation| from the paper's modulus, both drop strains and B/A.\n")
    if localisation_of:
        lrows = []
        for r in rows:
            if r["variant"].get("recorded"):
                continue
            for case, path in r["runs"].items():
                stages, rotation = localisation_of(path)
                if not stages:
                    continue
                cls = next((c for label, e, x, c in stages if label == lo.STAGE_LABELS[3]), "n/a")
                lrows.append([r["variant"]["name"], case] + localisation_cells(stages)
                             + [fmt(rotation, 3), cls])
        if lrows:
            out.append("Localisation per stage of the fracture (section 4.1): *units of more than four elements / "
                       "largest unit's share / pattern class*, after "
                       "5, 20, 50% of the breaks, at the end of the drop (n/a where the stress never falls below 10% "
                       "of the peak) and at the end of the run; *max rotation*: the largest |phi| from the peak to the end of "
                       "the drop (degrees; the paper: 20-30); *class*: the "
                       "pattern class at the end of the drop.\n")
            out.append(table(["variant", "case", "5%", "20%", "50%", "end of drop", "end", "max rotation (deg)",
                              "class at end of drop"], lrows))
            out.append("")

    # curves per ambiguity
    groups = {}
    for r in rows:
        if r["runs"] and not r["variant"].get("recorded"):
            groups.setdefault(r["variant"]["ambiguity"], []).append(r)
    if ref and ref["runs"]:
        f = Path(figdir) / "sweep_stress_strain.png"
        fig_curves(groups, ref, f)
        out.append(f"Stress-strain curves per ambiguity (case A solid, case B broken; black: defaults):\n\n![]({rel(f)})\n")

    # verdict
    out.append("### Verdict (derived from the table)\n")
    if ref and ref["a"]:
        moves = []
        for r in rows:
            if r is ref or not (r["a"] or r["b"]):
                continue
            ch = [abs(rel_change(r[k][q], ref[k][q])) for k in ("a", "b") for q in QUANTITIES
                  if r[k] and ref[k] and rel_change(r[k][q], ref[k][q]) is not None]
            if ch:
                moves.append((max(ch), r["variant"]["name"], r["variant"]["ambiguity"]))
        moves.sort(reverse=True)
        out.append("Choices that move the headline numbers most (largest relative change of E, peak or drop strain "
                   "in A or B): " + "; ".join(f"**{n}** ({a}): {m:.1%}" for m, n, a in moves[:3]) + ".\n")
    best = {}
    for r in rows:
        m, _ = paper_misfit(r, paper)
        if m is None:
            continue
        a = r["variant"]["ambiguity"] if r["variant"]["name"] != "defaults" else None
        tried = {x["variant"]["ambiguity"] for x in rows
                 if x["variant"]["name"] != "defaults" and paper_misfit(x, paper)[0] is not None}
        for amb in ([a] if a else tried):
            if amb not in best or m < best[amb][0]:
                best[amb] = (m, r["variant"]["name"])
    if best:
        out.append(table(["ambiguity", "reading closest to the paper's figures", "misfit"],
                         [[a, n, f"{m:.1%}"] for a, (m, n) in sorted(best.items())]))
    fits = [r for r in rows if paper_misfit(r, paper)[1] and len(paper_misfit(r, paper)[1]) == 4
            and max(paper_misfit(r, paper)[1]) <= 0.05]
    out.append("\n" + ("Variants within 5% of every paper number: " + ", ".join(r["variant"]["name"] for r in fits)
                       if fits else "No single variant is within 5% of all four paper numbers (modulus, both drop "
                       "strains, B/A): the paper's figures are not reproduced by any one reading tried here.") + "\n")
    return "\n".join(out)
