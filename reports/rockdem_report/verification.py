"""The verification appendix: one row per case of verification/ from the CSVs its checks write
(<build>/verification/<case>.csv, columns case, quantity, measured, expected, rel_tol, abs_tol,
pass; verification/README.md), the negative controls explained, the full table collapsed.

A row passes when |measured - expected| <= allowed = max(abs_tol, rel_tol |expected|); its
margin is |measured - expected| / allowed, so a check passes at margin <= 1. A row named
`control:<quantity>` is a negative control: the same comparison fed by a deliberately wrong run,
which must fail, so its pass = 1 means the control was rejected, its value lies outside the
tolerance and its margin is above 1.
"""
import csv
import math
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CASES_DIR = Path(__file__).resolve().parents[2] / "verification"  # the cases' own folders
COLUMNS = ("case", "quantity", "measured", "expected", "rel_tol", "abs_tol", "pass")
WORDS = 240      # the longest description a table cell takes
MAX_BARS = 16    # the chart's cases (the suite has 16)
DPI = 110


def read_rows(vdir):
    """Every row of <vdir>/*.csv as dicts with floats (measured, expected, rel_tol, abs_tol,
    allowed, margin) and pass as a bool; ValueError naming file and line on a malformed row."""
    rows = []
    for f in sorted(Path(vdir).glob("*.csv")):
        with f.open(newline="") as fh:
            reader = csv.DictReader(fh)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise ValueError(f"{f}:1: missing column(s) {', '.join(missing)}")
            for r in reader:
                line = reader.line_num
                try:
                    v = {k: float(r[k]) for k in ("measured", "expected", "rel_tol", "abs_tol")}
                    ok = int(r["pass"]) == 1
                except (TypeError, ValueError):
                    raise ValueError(f"{f}:{line}: not a number in {dict(r)}") from None
                allowed = max(v["abs_tol"], v["rel_tol"] * abs(v["expected"]))
                dev = abs(v["measured"] - v["expected"])
                margin = (dev / allowed if allowed > 0 else (0.0 if dev == 0 else math.inf)) \
                    if math.isfinite(v["measured"]) else math.inf
                rows.append({"case": r["case"], "quantity": r["quantity"], **v, "pass": ok, "allowed": allowed,
                             "margin": margin, "control": r["quantity"].startswith("control:"),
                             "file": f.name, "line": line})
    return rows


def _sentence(text):
    """The first sentence of a paragraph of markdown, on one line, at most WORDS characters."""
    text = " ".join(text.split()).lstrip("* ")
    first = re.split(r"(?<=[a-z0-9)\]`%])\.\s+(?=[A-Z])", text, maxsplit=1)[0].rstrip(".")
    if len(first) > WORDS:
        first = first[:WORDS].rsplit(" ", 1)[0] + " ..."
    return first


def _paragraph_after(lines, start):
    out = []
    for ln in lines[start:]:
        if not ln.strip():
            if out:
                break
            continue
        if ln.startswith("#"):
            break
        out.append(("; " + ln.strip()[2:]) if out and ln.lstrip().startswith("* ") else ln)
    return " ".join(out).replace(" ; ", "; ").replace(";; ", "; ")


def describe(case, cases_dir=CASES_DIR):
    """(what the case checks, what its negative control is), from the case's own README.md: its
    title and the first sentence of its requirement, and the first sentence of its section on
    negative controls; (case, "") where the folder has no README."""
    f = Path(cases_dir) / case / "README.md"
    if not f.is_file():
        return case, ""
    lines = f.read_text().splitlines()
    title = next((ln.lstrip("# ").strip() for ln in lines if ln.startswith("# ")), case)
    title = re.sub(r"^\d+\s+", "", title)
    req = next((i for i, ln in enumerate(lines) if ln.startswith("**Requirement.**")), None)
    what = title
    if req is not None:
        what += ": " + _sentence(_paragraph_after(lines, req).replace("**Requirement.**", "", 1))
    ctl = next((i for i, ln in enumerate(lines) if re.match(r"#+\s+Negative controls?\b", ln)), None)
    return what, _sentence(_paragraph_after(lines, ctl + 1)) if ctl is not None else ""


def inconsistent(rows, slack=0.01):
    """The rows whose pass flag contradicts their margin by more than the CSV's rounding of the
    tolerance (three digits: `slack`): a check passed above 1 or failed below 1, a control
    rejected inside its tolerance or accepted outside it."""
    def wrong(r):
        inside = r["margin"] <= 1 - slack
        outside = r["margin"] > 1 + slack
        if r["control"]:
            return (r["pass"] and inside) or (not r["pass"] and outside)
        return (r["pass"] and outside) or (not r["pass"] and inside)
    return [r for r in rows if wrong(r)]


def _cell(text):
    """Text for a table cell: | escaped outside code spans (the table extension leaves a | inside
    backticks alone, and would print an escape there)."""
    parts = text.split("`")
    return "`".join(p if i % 2 else p.replace("|", "\\|") for i, p in enumerate(parts))


def _margin(x, passed_check=False):
    """A margin as the tables write it; a passed check above 1 sits at the tolerance's edge, where
    the CSV's tolerance (three digits) is rounded: written 1*."""
    if not math.isfinite(x):
        return "inf"
    return "1*" if passed_check and x > 1 else f"{x:.3g}"


def _tolerance(rows):
    """A case's tolerances in words: the distinct relative ones and the distinct absolute ones."""
    def span(values, fmt):
        v = sorted({x for x in values if x > 0})
        if not v:
            return None
        return fmt(v[0]) if len(v) == 1 else (", ".join(fmt(x) for x in v) if len(v) <= 2 else
                                               f"{fmt(v[0])} to {fmt(v[-1])}")
    rel = span([r["rel_tol"] for r in rows], lambda x: f"{x:.3g}")
    ab = span([r["abs_tol"] for r in rows], lambda x: f"{x:.3g}")
    return "; ".join(x for x in (f"rel {rel}" if rel else None, f"abs {ab}" if ab else None) if x) or "exact"


def cases(rows):
    """Per case, in file order: its rows split into checks and controls, the worst margin of its
    checks, the smallest margin of its controls and whether every row passed."""
    out = {}
    for r in rows:
        out.setdefault(r["case"], []).append(r)
    summary = []
    for case, rs in out.items():
        checks = [r for r in rs if not r["control"]]
        controls = [r for r in rs if r["control"]]
        summary.append({"case": case, "checks": checks, "controls": controls,
                        "worst": max((r for r in checks), key=lambda r: r["margin"], default=None),
                        "closest_control": min((r for r in controls), key=lambda r: r["margin"], default=None),
                        "pass": all(r["pass"] for r in rs) and bool(controls)})
    return summary


def fig_margins(summary, path):
    """Per case, the worst margin of its checks (bars, log scale; 1 = the tolerance) and the
    smallest margin of its negative controls (crosses, which must lie right of 1)."""
    s = summary[:MAX_BARS]
    fig, ax = plt.subplots(figsize=(8.5, 0.34 * len(s) + 1.6))
    y = np.arange(len(s))
    raw = [c["worst"]["margin"] if c["worst"] else 0.0 for c in s]
    floor = max(1e-6, min([m for m in raw if m > 0] + [1.0]) / 5)  # where the bars start
    worst = [max(m, floor) for m in raw]
    ax.barh(y, worst, color=["tab:green" if c["pass"] else "tab:red" for c in s], height=0.6,
            label="worst check: |measured - expected| / allowed")
    ctl = [(i, c["closest_control"]["margin"]) for i, c in enumerate(s) if c["closest_control"]]
    finite = [m for _, m in ctl if math.isfinite(m)]
    top = max([1e2] + finite + worst) * 3
    ax.scatter([min(m, top / 1.5) for _, m in ctl], [i for i, _ in ctl], marker="x", color="k", s=36, zorder=3,
               label="closest negative control (must be > 1)")
    ax.axvline(1.0, color="k", ls="--", lw=0.9)
    ax.set_xscale("log")
    ax.set_xlim(floor, top)
    ax.set_yticks(y)
    ax.set_yticklabels([c["case"] for c in s], fontsize=9)
    ax.invert_yaxis()
    ax.set_xlabel("margin = |measured - expected| / allowed (1 = the tolerance)", fontsize=9)
    ax.tick_params(axis="x", labelsize=8)
    ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def section(vdir, figdir, rel, fmt, table, cases_dir=CASES_DIR):
    vdir = Path(vdir)
    files = sorted(vdir.glob("*.csv")) if vdir.is_dir() else []
    if not files:
        return (f"Verification: not run (no CSV files in `{vdir}`; the verification cases write "
                "`<build>/verification/<case>.csv`: `ctest --test-dir <build> -L verification`).\n")
    rows = read_rows(vdir)
    summary = cases(rows)
    n_checks = sum(len(c["checks"]) for c in summary)
    n_ctl = sum(len(c["controls"]) for c in summary)
    n_ok = sum(c["pass"] for c in summary)
    out = [f"{len(summary)} cases from `{vdir.name}/` ({n_checks} checks, {n_ctl} negative controls): "
           f"**{n_ok} pass, {len(summary) - n_ok} fail**. Each case is a folder of `verification/` with its "
           "requirement, analytic solution, tolerances and their reasons (`README.md`, `expected.json`). A check "
           "passes when |measured - expected| <= allowed = max(abs_tol, rel_tol |expected|); its *margin* is "
           "|measured - expected| / allowed, so 1 is the tolerance's edge. *Worst margin*: the largest over the "
           "case's checks. A case passes when every check passes and every negative control is rejected.\n"]
    bad = inconsistent(rows)
    if bad:
        out.append("**The pass flag of these rows contradicts their margin** (the CSV or its case is wrong): " +
                   ", ".join(f"`{r['file']}` line {r['line']} ({_cell(r['quantity'])}, margin {_margin(r['margin'])}, "
                             f"pass {int(r['pass'])})" for r in bad) + ".\n")
    trows = []
    for c in summary:
        what, _ = describe(c["case"], cases_dir)
        w = c["worst"]
        trows.append([c["case"], _cell(what), _tolerance(c["checks"]), len(c["checks"]),
                      f"{_margin(w['margin'], w['pass'])} ({_cell(w['quantity'])})" if w else "n/a",
                      "pass" if c["pass"] else "**FAIL**"])
    out.append(table(["case", "what it checks", "tolerance", "checks", "worst margin (its check)", "pass"], trows))
    f = Path(figdir) / "verification.png"
    fig_margins(summary, f)
    out.append(f"\n![Worst margin per case]({rel(f)})\n")

    out.append("\n**Negative controls.** Each case also runs its comparison on a deliberately wrong run (a stiffness, "
               "damping, cohesion or friction 1% off, or a wrong reading of the model) against the nominal "
               "expectation; a test that a wrong model also passes would prove nothing. These rows are named "
               "`control:<quantity>`, and for them *pass = 1 means the control was rejected*: its value lies "
               "outside the tolerance, so a control row that passes shows a measured value outside its tolerance "
               "by design. Its distance from the tolerance is its margin, which must exceed 1; the smallest per "
               "case:\n")
    crows = []
    for c in summary:
        _, ctl = describe(c["case"], cases_dir)
        k = c["closest_control"]
        rejected = sum(r["pass"] for r in c["controls"])
        crows.append([c["case"], _cell(ctl) or "(no description)", f"{rejected} of {len(c['controls'])}",
                      f"{_margin(k['margin'])} ({_cell(k['quantity'][len('control:'):])})" if k else "**none ran**"])
    out.append(table(["case", "the control", "rejected", "smallest margin (its quantity)"], crows))
    out.append('\n<details markdown="1"><summary>Every negative control and its distance from the tolerance</summary>\n')
    out.append(table(["case", "control", "measured", "expected", "allowed", "margin", "rejected"],
                     [[r["case"], _cell(r["quantity"][len("control:"):]), fmt(r["measured"]), fmt(r["expected"]),
                       fmt(r["allowed"]), _margin(r["margin"]), "yes" if r["pass"] else "**no**"]
                      for r in rows if r["control"]]))
    out.append("\n</details>\n")
    out.append('\n<details markdown="1"><summary>The full table: every row of every case</summary>\n')
    out.append(table(["case", "quantity", "measured", "expected", "rel_tol", "abs_tol", "margin", "pass"],
                     [[r["case"], _cell(r["quantity"]), f"{r['measured']:.10g}", f"{r['expected']:.10g}",
                       f"{r['rel_tol']:.3g}", f"{r['abs_tol']:.3g}",
                       _margin(r["margin"], r["pass"] and not r["control"]), int(r["pass"])]
                      for r in rows]))
    out.append("\n</details>\n")
    out.append("\nThe tolerances are as the CSV holds them (three significant digits); the pass column is the check's "
               "own verdict at full precision, so a passed check at the tolerance's edge may compute a margin a "
               "little above 1 from the CSV: it is written 1*. A check of a range [a, b] is written as its centre "
               "+- half its width, so a value at an end of the range (where a case's README may expect it) has "
               "margin 1.\n")
    return "\n".join(out)
