"""Convergence in element size (cases/convergence.toml, run by cases/run_convergence.py).

Each finished run leaves a small JSON file in reports/convergence/ (write_data): its headline
numbers, the localisation numbers of its fracture stages and a decimated stress-strain curve.
The report's section is made from those files alone, so it can be regenerated on a machine
without the run folders.

Per quantity and case, against the element size h (in units of the paper's r0): the change
from one size to the next, judged against the scatter of the weak-bond draws; an observed order
and an extrapolated limit only through Roache's grid convergence index on the three finest sizes
where its assumptions hold as far as the data can show (assess), otherwise the trend in words.
"""
import hashlib
import json
import math
import re
import tomllib
from pathlib import Path

import numpy as np

from . import analysis as an
from . import localisation as lo
from . import pattern as pt
from .runio import Run, absent_as_none

CURVE_POINTS = 600        # decimated curve: every n-th sample, plus the peak
MAP_BIN_M = 0.1           # damage map bins: twice the paper's r0, the same at every size
MAP_SLAB = 0.3            # the map's slab: the central 30% of the block's depth (y)


def damage_map(run, pos, bonds, upto_step):
    """The share of the t = 0 bonds broken before a step, per cell of an x-z grid of MAP_BIN_M
    over the central slab of the block (|y - y_mid| < 15% of its depth), by their bonds' t = 0
    midpoints: the fault's trace in a vertical section, comparable between element sizes (each
    cell holds about 25 k^3 bonds at r0 / k)."""
    b = run.breaks
    lo_, hi_ = pos.min(axis=0), pos.max(axis=0)
    y_mid, depth = 0.5 * (lo_[1] + hi_[1]), hi_[1] - lo_[1]
    nx = max(1, int(round((hi_[0] - lo_[0]) / MAP_BIN_M)))
    nz = max(1, int(round((hi_[2] - lo_[2]) / MAP_BIN_M)))
    rng = ((lo_[0], hi_[0] * (1 + 1e-12)), (lo_[2], hi_[2] * (1 + 1e-12)))

    def hist(pairs):
        mid = 0.5 * (pos[pairs[:, 0]] + pos[pairs[:, 1]])
        m = mid[np.abs(mid[:, 1] - y_mid) < 0.5 * MAP_SLAB * depth]
        return np.histogram2d(m[:, 0], m[:, 2], bins=(nx, nz), range=rng)[0]

    sel = b["step"] < upto_step
    broken = hist(np.c_[b["i"][sel], b["j"][sel]].astype(np.int64))
    total = hist(bonds)
    share = np.where(total > 0, broken / np.maximum(total, 1), 0.0)
    return {"x_range_m": [float(lo_[0]), float(hi_[0])], "z_range_m": [float(lo_[2]), float(hi_[2])],
            "bin_m": MAP_BIN_M, "slab_share": MAP_SLAB,
            "broken_share": [[round(float(v), 4) for v in row] for row in share.T]}


def _stages(run, pos, bonds, drop_end_step):
    b = run.breaks
    if not len(b["step"]):
        return []
    r0 = run.radius()
    which = lo.bond_indices(bonds, len(pos), b["i"].astype(np.int64), b["j"].astype(np.int64))
    dt = float(run.summary["time_step_s"])
    lo_, hi_ = pos.min(axis=0), pos.max(axis=0)
    axis = (0.5 * (lo_[0] + hi_[0]), 0.5 * (lo_[1] + hi_[1]))
    out = []
    for label, step in lo.stage_steps(b["step"], drop_end_step, int(run.summary["steps"])):
        x = lo.stage_numbers(pos, bonds, which, b["step"], step, r0)
        sel = (b["step"] < step) & (which >= 0)  # the breaks before the state at `step`
        mids = 0.5 * (pos[bonds[which[sel], 0]] + pos[bonds[which[sel], 1]])
        cls = pt.classify(mids, pos, axis, 0.5 * (lo_[2] + hi_[2]))["class"]
        band = x["band"]
        out.append({"stage": label, "strain": run.strain_rate() * dt * step, "breaks": x["breaks"],
                    "units": x["units"], "largest_share": x["largest_share"],
                    "damage_histogram": [float(v) for v in x["damage_histogram"]],
                    "surface": band["surface"] if band else None, "w50_r0": x["w50_r0"],
                    "band_element_share": band["element_share"] if band else None, "class": cls})
    return out


def case_digest(toml_text):
    """SHA-256 of a case file's text without its comment and blank lines: which case a run ran."""
    lines = [l for l in toml_text.splitlines() if l.strip() and not l.lstrip().startswith("#")]
    return hashlib.sha256("\n".join(lines).encode()).hexdigest()


def data_file(data_dir, label):
    return Path(data_dir) / (label.replace("/", "_") + ".json")


def extract(folder, label, k):
    """The small data of one finished run folder (a dict, JSON-ready)."""
    run = Run(folder)
    s = run.summary
    c = run.curve
    e, st = c["strain_wall_gap"], c["stress_top_envelope_pa"]
    pk = an.peak(e, st)
    end = an.first_below_after_peak(e, st, an.DROP_END_FRACTION)
    drop_end_step = int(c["step"][end[0]]) if end else None
    b = run.breaks
    nb = int(s["bonds_initial"])
    broken_at_drop_end = int((b["step"] < drop_end_step).sum()) if end else None
    rot = (an.max_in_window(c["step"], c["max_rotation_deg"], float(c["step"][pk[0]]), float(drop_end_step))
           if end else None)
    pos, bonds = lo.fcc_block(run.case["sample"]["grid"], run.radius())  # the t = 0 block
    keep = sorted(set(range(0, len(e), max(1, len(e) // CURVE_POINTS))) | {len(e) - 1, pk[0]})
    keys = ("name", "status", "message", "version", "elements", "bonds_initial", "steps", "time_step_s",
            "stable_time_step_bound_s", "youngs_modulus_pa", "peak_stress_pa", "strain_at_peak",
            "strain_at_drop", "first_break_strain", "bonds_broken_final", "max_rotation_deg", "wall_seconds",
            "threads", "kernel", "seed", "weak_fraction", "area_envelope_m2", "gap0_m", "contact_searches", "options")
    return {
        "label": label, "k": k, "h_over_r0": 1.0 / k, "radius_m": run.radius(),
        "case_digest": case_digest((Path(folder) / "case.toml").read_text()),
        "case": s["name"], "seed": s.get("seed"),
        "summary": {key: s.get(key) for key in keys},
        "final_strain": float(run.case["loading"]["final_strain"]),
        "drop_end_strain": end[1] if end else None,
        "broken_share_at_drop_end": broken_at_drop_end / nb if end else None,
        "broken_share_final": s["bonds_broken_final"] / nb,
        "max_rotation_drop_deg": rot,
        "stages": _stages(run, pos, bonds, drop_end_step),
        "damage_map": damage_map(run, pos, bonds, drop_end_step if end else int(s["steps"]) + 1),
        "curve": {"strain": [float(e[i]) for i in keep], "stress_pa": [float(st[i]) for i in keep]},
    }


def write_data(folder, label, k, data_dir):
    """Writes <data_dir>/<label with / as _>.json whole (a temporary file renamed)."""
    d = extract(folder, label, k)
    f = data_file(data_dir, label)
    tmp = f.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(d, indent=1) + "\n")
    tmp.replace(f)
    return f


# ---------------------------------------------------------------- the section

STAGE_KEYS = (("5% of breaks", "5%"), ("20% of breaks", "20%"), ("50% of breaks", "50%"), ("end of drop", "end of drop"))

def _stage(d, stage, field):
    s = next((x for x in d["stages"] if x["stage"] == stage), None)
    return None if s is None or s[field] is None else float(s[field])


# (key, label, the value of one run's small data or None)
QUANTITIES = [
    ("E", "Young's modulus E (Pa)", lambda d: d["summary"]["youngs_modulus_pa"]),
    ("peak", "peak stress (Pa)", lambda d: d["summary"]["peak_stress_pa"]),
    ("strain_at_peak", "strain at peak", lambda d: d["summary"]["strain_at_peak"]),
    ("drop", "strain at drop", lambda d: d["summary"]["strain_at_drop"]),
    ("first_break", "first-break strain", lambda d: d["summary"]["first_break_strain"]),
    ("broken", "bonds broken at the end of the drop", lambda d: d["broken_share_at_drop_end"]),
    ("rotation", "largest rotation, peak to end of drop (deg)", lambda d: d["max_rotation_drop_deg"]),
    ("units", "units at the end of the drop", lambda d: _stage(d, "end of drop", "units")),
    ("largest", "largest unit's share, end of drop", lambda d: _stage(d, "end of drop", "largest_share")),
] + [(f"band_{short}", f"share in the half-breaks band, {short}", (lambda st: lambda d: _stage(d, st, "band_element_share"))(stage))
     for stage, short in STAGE_KEYS] + [
    ("w50_m", "band half-width at the end of the drop (m)",
     lambda d: None if _stage(d, "end of drop", "w50_r0") is None else _stage(d, "end of drop", "w50_r0") * d["radius_m"]),
]


def load(data_dir):
    """{case: {k: [data of each seed]}} from reports/convergence/*.json."""
    out = {}
    for f in sorted(Path(data_dir).glob("*.json")):
        d = json.loads(f.read_text())
        absent_as_none(d["summary"])  # files of earlier runs hold -1.0 for "no drop"
        out.setdefault(d["case"], {}).setdefault(int(d["k"]), []).append(d)
    return out


def size_values(runs, get):
    """[(h, mean, sd of the seeds or None, n)] over the sizes whose runs give a value."""
    out = []
    for k in sorted(runs):
        v = [get(d) for d in runs[k] if d["summary"]["status"] == "completed"]
        v = [x for x in v if x is not None]
        if v:
            out.append((1.0 / k, float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else None, len(v)))
    return out


def one_run_sd(values, h):
    """The scatter of one run's value at size h: the seeds' standard deviation at the nearest size
    (in log h) that has seeds, None where no size has."""
    with_sd = [(x, sd) for x, m, sd, n in values if sd is not None]
    return min(with_sd, key=lambda x: abs(math.log(x[0] / h)))[1] if with_sd else None


def scatter(values):
    """Per size, the scatter of its value: the standard error of the mean of its seeds, or for a
    size of one run the scatter of one run (one_run_sd)."""
    return [sd / math.sqrt(n) if sd is not None else one_run_sd(values, h) for h, m, sd, n in values]


# ---------------------------------------------------------------- the grid convergence index

FS = 1.25       # Roache's safety factor for a GCI from three sizes whose order is observed
RESOLVED = 2.0  # a change from one size to the next counts when it exceeds twice its scatter
P_MAX = 20.0    # the orders searched, (0, P_MAX]
P_SPREAD = 0.5  # an order is claimed when the scatter moves it by at most half of itself (16-84%)
P_DRIFT = 0.25  # with four sizes, the coarser three's order within a quarter of the finer three's
DRAWS = 2000


def _ratio(h, p):
    """(h3^p - h2^p) / (h2^p - h1^p) for h1 < h2 < h3: eps32 / eps21 of Q0 + C h^p."""
    return (h[2] ** p - h[1] ** p) / (h[1] ** p - h[0] ** p)


def observed_order(h, q):
    """The order p > 0 of Q = Q0 + C h^p through three sizes (Celik et al. 2008, J. Fluids Eng.
    130, 078001, its form for a non-constant refinement ratio), by bisection: nan where no
    positive order passes through them, that is where the two changes differ in sign (not
    monotone) or do not shrink fast enough (the ratio of the changes at or below its p -> 0 limit
    ln r32 / ln r21). q: shape (3,) or (draws, 3); h in any order."""
    h = np.asarray(h, float)
    i = np.argsort(h)
    h = h[i]
    q = np.asarray(q, float)[..., i]
    with np.errstate(divide="ignore", invalid="ignore"):
        R = (q[..., 2] - q[..., 1]) / (q[..., 1] - q[..., 0])
    ok = np.isfinite(R) & (R > math.log(h[2] / h[1]) / math.log(h[1] / h[0])) & (R < _ratio(h, P_MAX))
    R = np.where(ok, R, _ratio(h, 1.0))  # any value inside the bracket for the rows without an order
    lo, hi = np.zeros_like(R), np.full_like(R, P_MAX)
    for _ in range(64):
        m = 0.5 * (lo + hi)
        above = _ratio(h, m) > R
        hi, lo = np.where(above, m, hi), np.where(above, lo, m)
    p = np.where(ok, 0.5 * (lo + hi), np.nan)
    return float(p) if p.ndim == 0 else p


def gci(h, q, p):
    """Roache's grid convergence index of the finest of three sizes at order p: (the extrapolated
    value (r21^p Q1 - Q2) / (r21^p - 1), U = FS |Q1 - Q2| / (r21^p - 1), the band Q1 +- U that
    holds the limit under the index's assumptions)."""
    i = np.argsort(np.asarray(h, float))
    (h1, h2), (q1, q2) = np.asarray(h, float)[i][:2], np.asarray(q, float)[i][:2]
    rp = (h2 / h1) ** p
    return float((rp * q1 - q2) / (rp - 1)), float(FS * abs(q1 - q2) / (rp - 1))


def _half_range(x):
    return 0.5 * float(np.percentile(x, 84) - np.percentile(x, 16))


def assess(values, proxy_sd=None, draws=DRAWS, seed=1):
    """What the sizes say of one quantity. values: [(h, mean, sd, n)]; proxy_sd: per-size scatter
    where the values have none (case A takes case B's). A dict: kind (few, flat, oscillates,
    settles, approaches, order, grows), words, the finest three's order p (nan where none) and,
    where an order is claimed, its spread u_p, the limit and the GCI band U.

    An order is claimed when the finest three sizes' two changes both exceed RESOLVED times
    their scatter, an order p > 0 passes through them, at least 84% of the draws of each size's
    value from its scatter give one, their 16-84% range is at most P_SPREAD p, and with a fourth
    size the coarser three's order is within P_DRIFT p of it (the asymptotic range)."""
    vals = sorted(values, key=lambda v: -v[0])  # coarse to fine
    out = {"kind": "few", "words": "fewer than three sizes", "p": math.nan, "h": [v[0] for v in vals],
           "q": [v[1] for v in vals]}
    if len(vals) < 3:
        return out
    h = np.array([v[0] for v in vals])
    q = np.array([v[1] for v in vals])
    sig = scatter(vals)
    if any(s is None for s in sig):
        sig = proxy_sd if proxy_sd is not None else [0.0] * len(vals)
    sig = np.array([0.0 if s is None else s for s in sig], float)
    d = np.diff(q)  # from each size to the next finer one
    resolved = np.abs(d) > RESOLVED * np.sqrt(sig[1:] ** 2 + sig[:-1] ** 2)
    p = observed_order(h[-3:], q[-3:])
    out.update(p=p, sigma=[float(s) for s in sig], resolved=[bool(r) for r in resolved])
    way = "rises" if (d[resolved] > 0).all() else "falls"
    if not resolved.any():
        out.update(kind="flat", words="holds within the scatter at every refinement: no order")
        return out
    if len(set(np.sign(d[resolved]))) > 1:
        out.update(kind="oscillates", words="not monotone beyond the scatter: no order")
        return out
    if not resolved[-1]:
        out.update(kind="settles", words=f"{way} on refinement, the last change within the scatter: no order")
        return out
    if not math.isfinite(p):
        words = f"{way} on refinement, the changes not shrinking against the refinement ratio: no limit at these sizes"
        if (q > 0).all():
            out["slope"] = float(np.polyfit(np.log(h), np.log(q), 1)[0])
            words += f" (~ h^{out['slope']:.2g} over the sizes run)"
        out.update(kind="grows", words=words)
        return out
    rng = np.random.default_rng(seed)
    ps = observed_order(h[-3:], q[-3:] + rng.normal(0.0, 1.0, (draws, 3)) * sig[-3:]) if sig[-3:].max() > 0 \
        else np.full(draws, p)
    share = float(np.isfinite(ps).mean())
    u_p = _half_range(ps[np.isfinite(ps)]) if share > 0 else math.inf
    p_coarse = observed_order(h[-4:-1], q[-4:-1]) if len(h) > 3 else None
    out.update(u_p=u_p, p_coarse=p_coarse)
    why = None
    if not resolved[-2]:
        why = "its coarser change is within the scatter"
    elif share < 0.84:
        why = f"the scatter leaves no order in {1 - share:.0%} of the draws"
    elif u_p > P_SPREAD * p:
        why = f"the scatter moves it by +- {u_p:.2g}"
    elif p_coarse is not None and not abs(p_coarse - p) <= P_DRIFT * p:
        why = "the coarser three give " + (f"{p_coarse:.2g}" if math.isfinite(p_coarse) else "none") + \
              ": not in the asymptotic range"
    if why:
        out.update(kind="approaches", words=f"{way} on refinement, the changes shrinking; order {p:.2g} on "
                                            f"the finest three, but {why}: no order claimed")
        return out
    limit, U = gci(h[-3:], q[-3:], p)
    out.update(kind="order", limit=limit, U=U, gci=U / abs(q[-1]) if q[-1] else math.inf,
               words=f"converges, order {p:.2g}")
    return out


def fit_curve(a, points=60):
    """The claimed power law through the finest three sizes, over their range of h only:
    (h, Q) arrays, or None where no order is claimed."""
    if a["kind"] != "order":
        return None
    h = np.sort(np.asarray(a["h"], float))[:3]
    q1 = a["q"][-1]
    c = (q1 - a["limit"]) / h[0] ** a["p"]
    hh = np.linspace(h[0], h[-1], points)
    return hh, a["limit"] + c * hh ** a["p"]


def _fmt(x, fmt):
    return "n/a" if x is None else fmt(x)


def _size(k):
    return "r0" if k == 1 else f"r0/{k}"


# what the family's rule lets a quantity do (the section's text says why)
HELD = ("E", "peak", "strain_at_peak", "drop", "first_break", "broken", "ratio")
FRAGMENTATION = ("rotation", "units", "largest", "band_5%", "band_20%", "band_50%", "band_end of drop", "w50_m")
SCALES = {"E": (1e-6, "MPa"), "peak": (1e-3, "kPa")}


def _paper_of(pv):
    """{(key, case) or key: (value or [lo, hi], words)} of the paper's values the quantities have."""
    return {"E": (pv["youngs_modulus_pa"]["value"], "paper"),
            "peak": (pv["peak_stress_pa"]["value"], "paper (order of magnitude)"),
            ("drop", "case_a"): (pv["strain_at_drop_a"]["value"], "paper A"),
            ("drop", "case_b"): (pv["strain_at_drop_b"]["value"], "paper B"),
            "ratio": (pv["strength_ratio_b_over_a"]["value"], "paper"),
            "rotation": (pv["max_rotation_during_drop_deg"]["value"], "paper, during the drop")}


def _paper_cell(pp, fmt):
    if pp is None:
        return ""
    v, words = pp
    text = f"{fmt(v[0])}-{fmt(v[1])}" if isinstance(v, list) else fmt(v)
    return ("order " + text) if "order" in words else text


def _bare(label):
    """A quantity's label without its unit in parentheses."""
    return re.sub(r" \([^)]*\)$", "", label)


def _short_answer(fits, labels, paper_of, fmt):
    """The section's first paragraph, from the assessments."""
    def name(key):
        return _bare(labels[key])

    def who(case):
        return case.replace("case_", "").upper() if case.startswith("case") else ""

    def of(keys, kinds):
        return [(k, c, a) for key in keys for (k, c), (_, a) in fits.items()
                if k == key and a["kind"] in kinds and (k, c) != ("first_break", "case_b")]  # by construction

    def listed(items, detail=lambda a: ""):
        groups = {}
        for k, c, a in items:
            groups.setdefault(k, []).append((who(c), detail(a)))
        out = []
        for k, v in groups.items():
            if any(d for _, d in v):
                out.append(name(k) + " (" + "; ".join(": ".join(x for x in (w, d) if x) for w, d in v) + ")")
            else:
                out.append(name(k) + (" (" + ", ".join(w for w, _ in v if w) + ")" if any(w for w, _ in v) else ""))
        return "; ".join(out)

    s = ["**Short answer.**"]
    order = of(HELD, ("order",))
    if order:
        s.append("Converge with an observed order and a grid convergence index: " + listed(
            order, lambda a: f"order {a['p']:.2g}, limit {fmt(a['limit'])}, GCI of the finest size "
                             f"{a['gci']:.0%}") + ".")
    settled = of(HELD, ("flat", "settles"))
    if settled:
        s.append("Settle to within the scatter of the weak-bond draws, with no order claimed: " + listed(settled) + ".")
    open_ = of(HELD, ("approaches",))
    if open_:
        s.append("Approach a limit monotonically, with no order the scatter supports: " + listed(open_) + ".")
    no = of(HELD, ("grows", "oscillates"))
    if no:
        s.append("Not settled at these sizes: " + listed(no) + ".")
    frag = of(FRAGMENTATION, ("few", "flat", "settles", "approaches", "order", "grows", "oscillates"))
    grows = [x for x in frag if x[2]["kind"] == "grows" and abs(x[2].get("slope", 0.0)) >= 1]  # steeply
    flat = [x for x in frag if x[2]["kind"] == "flat"]
    s.append("The measures of fragmentation need not converge under the family's rule, which holds the "
             "bond strength per area and so makes the fracture energy per area scale as h (below; the second rule "
             "holds it instead)"
             + ((": " + listed(grows, lambda a: f"~ h^{a['slope']:.2g}" if "slope" in a else "") + " grow on "
                 "refinement without a limit") if grows else "")
             + (f"; of the other {len(frag) - len(grows)} (measure, case) pairs, {len(flat)} stay within the scatter "
                f"of the draws at every size and {len(frag) - len(grows) - len(flat)} change without an order"
                if len(frag) > len(grows) else "")
             + ".")
    paper = []
    for key, case in (("drop", "case_a"), ("drop", "case_b"), ("ratio", "B/A")):
        if (key, case) in fits and fits[(key, case)][0]:
            vals = fits[(key, case)][0]
            pp = paper_of.get((key, case), paper_of.get(key))
            h_f = min(v[0] for v in vals)
            q = [v[1] for v in vals]
            paper.append(f"{name(key)}{' of ' + who(case) if who(case) else ''} {fmt(min(q))}-{fmt(max(q))} over the "
                         f"sizes, {fmt(next(v[1] for v in vals if v[0] == h_f))} at the finest, the paper's "
                         f"{fmt(pp[0])}")
    if paper:
        s.append("Against the paper: " + "; ".join(paper) + ".")
    return " ".join(s) + "\n"


def assess_runs(runs, quantities):
    """{(key, case): (values, assessment)} of every quantity and case of a family's runs
    ({case: {k: [data]}}), with the ratio of the peaks B / A where both cases ran."""
    fits = {}
    for key, label, get in quantities:
        b_vals = size_values(runs["case_b"], get) if "case_b" in runs else []
        for case in ("case_a", "case_b"):
            if case not in runs:
                continue
            vals = b_vals if case == "case_b" else size_values(runs[case], get)
            # case A has no draws: one run's scatter of case B at the nearest size stands for it,
            # except for the first break, which in case B is an extreme of its weak bonds
            proxy = [one_run_sd(b_vals, h) for h, *_ in vals] if case == "case_a" and key != "first_break" else None
            fits[(key, case)] = (vals, assess(vals, proxy))
    if "case_a" in runs and "case_b" in runs:
        a = {round(h, 9): m for h, m, *_ in size_values(runs["case_a"], QUANTITIES[1][2])}
        bv = {k: [d["summary"]["peak_stress_pa"] for d in runs["case_b"][k] if d["summary"]["status"] == "completed"]
              for k in runs["case_b"]}
        vals = []
        for k in sorted(bv):
            h = 1.0 / k
            if round(h, 9) in a and bv[k]:
                r = np.array(bv[k]) / a[round(h, 9)]
                vals.append((h, float(r.mean()), float(r.std(ddof=1)) if len(r) > 1 else None, len(r)))
        fits[("ratio", "B/A")] = (vals, assess(vals))
    return fits


def _labels(quantities):
    labels = dict((k, l) for k, l, *_ in quantities)
    labels["ratio"] = "peak B / peak A"
    return labels


def _table_rows(fits, quantities, ks, labels, paper_of, fmt):
    """The rows of a family's table: per quantity and case its value at each size, the paper's,
    the order, the limit and the trend."""
    trows = []
    order = [(key, case) for key, *_ in quantities for case in ("case_a", "case_b")] + [("ratio", "B/A")]
    for key, case in (x for x in order if x in fits):
        vals, a = fits[(key, case)]
        by_h = {round(h, 9): (m, sd, n) for h, m, sd, n in vals}
        cells = [labels[key], case.replace("case_", "")]
        for k in ks:
            v = by_h.get(round(1.0 / k, 9))
            cells.append("" if v is None else fmt(v[0]) + (f" +- {fmt(v[1], 2)} ({v[2]})" if v[1] is not None else ""))
        cells.append(_paper_cell(paper_of.get((key, case), paper_of.get(key)), fmt))
        if a["kind"] == "order":
            spread = f"{a['p']:.2f} +- {a['u_p']:.2g}" if max(a["sigma"]) > 0 else f"{a['p']:.2f} (no scatter)"
            cells += [spread, f"{fmt(a['limit'])} ({fmt(a['q'][-1])} +- {a['gci']:.1%})"]
        else:
            cells += [f"({a['p']:.2g})" if math.isfinite(a["p"]) else "", ""]
        cells.append(a["words"])
        trows.append(cells)
    return trows


def _case_file_seed(case):
    """The weak-bond draw of the paper case's own file (cases/<case>.toml), None where it has none."""
    f = Path(__file__).resolve().parents[2] / "cases" / f"{case}.toml"
    return tomllib.loads(f.read_text()).get("sample", {}).get("weak_seed") if f.exists() else None


# The second rule (cases/convergence.toml [[rule]]): its runs' small data in <data>/<name>/
SECOND_RULE = "fracture_energy"
# under it the strength per area c / h^2 grows as h^(-1/2): the peak with that growth taken out
SCALED_PEAK = ("peak_scaled", "peak stress x (h / r0)^(1/2) (Pa)",
               lambda d: d["summary"]["peak_stress_pa"] * math.sqrt(d["h_over_r0"]))
KIND_WORDS = {"order": "converges", "flat": "holds within the scatter", "settles": "settles, no order",
              "approaches": "approaches a limit, no order", "grows": "grows without a limit",
              "oscillates": "not monotone", "few": "fewer than three sizes"}


def rule_runs(data_dir, base, name=SECOND_RULE):
    """{case: {k: [data]}} of a second rule: its sizes' small data from <data_dir>/<name>/, and at
    k = 1 the base family's runs (the unscaled case is the same run under both rules). None where
    the rule has no data."""
    own = load(Path(data_dir) / name)
    if not own:
        return None
    return {case: {**({1: base[case][1]} if 1 in base.get(case, {}) else {}), **by_k} for case, by_k in own.items()}


def _kind(a):
    words = KIND_WORDS[a["kind"]]
    if a["kind"] == "order":
        words += f", order {a['p']:.2g}"
    elif a["kind"] == "grows" and "slope" in a:
        words += f" (~ h^{a['slope']:.2g})"
    return words


def _first_step(fit):
    """The value at r0/2 over the value at r0 of a (values, assessment) pair, or None."""
    by_h = {round(h, 9): m for h, m, *_ in fit[0]} if fit else {}
    q1, q2 = by_h.get(1.0), by_h.get(0.5)
    return q2 / q1 if q1 and q2 is not None else None


def _step_words(fit):
    x = _first_step(fit)
    return "" if x is None else f"x {x:.3g}"


def _rule_answer(fits, fe_fits):
    """The sub-section's first paragraph: what the first step of refinement does to the units and
    the strength under each rule."""
    def pair(key, case):
        a, b = _first_step(fits.get((key, case))), _first_step(fe_fits.get((key, case)))
        return None if a is None or b is None else (a, b)
    parts = []
    for key, words in (("units", "the units at the end of the drop multiply by"), ("peak", "the peak stress changes by a factor")):
        cells = [(c.replace("case_", "").upper(), pair(key, c)) for c in ("case_a", "case_b")]
        cells = [(c, x) for c, x in cells if x]
        if cells:
            parts.append(words + " " + "; ".join(f"{x[0]:.3g} and {x[1]:.3g} ({c})" for c, x in cells))
    scaled = [(c.replace("case_", "").upper(), _first_step(fe_fits.get(("peak_scaled", c)))) for c in ("case_a", "case_b")]
    scaled = [(c, x) for c, x in scaled if x is not None]
    if not parts:
        return ""
    text = ("**Answer.** From r0 to r0/2, under the strength rule and under the fracture-energy rule, " +
            ", and ".join(parts) + ".")
    if scaled:
        follows = ("the sample's strength grows as the bond's, within 5%" if all(abs(x - 1) <= 0.05 for _, x in scaled)
                   else "the sample's strength does not grow as the bond's" if all(abs(x - 1) > 0.05 for _, x in scaled)
                   else "in one case within 5% of the bond's growth, in the other not")
        text += (" With the fracture-energy rule's h^(-1/2) taken out, the peak changes by " +
                 "; ".join(f"{x:.3g} ({c})" for c, x in scaled) + f": {follows}.")
    units = [(c, x) for c in ("case_a", "case_b") for x in [pair("units", c)] if x]
    if units:
        same = all(abs(b / a - 1) <= 0.25 for _, (a, b) in units)
        text += (" Holding the fracture energy " + ("does not stop the fragmentation's growth: the units multiply "
                 "about as much under both rules (within 25%), so their number follows the elements' more than the "
                 "energy a crack costs." if same else "changes how fast the units multiply (by more than 25%): the "
                 "crack's energy sets part of the fragmentation."))
    return text + "\n"


def _second_rule(data_dir, runs, fits, paper_of, fmt, table):
    """The sub-section of the second rule: its table and, quantity by quantity, which rule lets it
    converge."""
    fe = rule_runs(data_dir, runs)
    head = "\n### Under the second rule: the fracture energy per area held\n"
    if fe is None:
        return head + ("\nNo runs of the rule yet (`reports/convergence/fracture_energy/`): `/usr/bin/python3 "
                       "cases/run_convergence.py --plan` lists them.\n"), None
    quantities = QUANTITIES + [SCALED_PEAK]
    fe_fits = assess_runs(fe, quantities)
    fe_labels = _labels(quantities)
    ks = sorted({k for c in fe.values() for k in c})
    missing = [f"{c.replace('case_', '').upper()} at {_size(k)}" for c in ("case_a", "case_b") for k in ks
               if k not in fe.get(c, {})]  # a size one case has run and the other not
    out = [head, _rule_answer(fits, fe_fits)]
    out.append(
        "The same block and readings with the cohesion scaled as c ~ h^(3/2) instead of h^2, every other value as "
        "above (`[[rule]] fracture_energy` of `cases/convergence.toml`, lib/MODEL.md \"Element size\"). A bond "
        "then stores c^2 / 2kn ~ h^2 when it breaks and a unit area of crack cuts ~ 1/h^2 of them: the fracture "
        "energy per area is held, and the measures of fragmentation may converge. The price is the strength: a "
        "bond fails at a stress c / h^2 ~ h^(-1/2), so the sample's peak is expected to grow as h^(-1/2) on "
        "refinement (the size effect of lattice models); the row *peak stress x (h / r0)^(1/2)* takes that "
        "growth out. Sizes " + ", ".join(_size(k) for k in ks) + ", run to e = " + ", ".join(
            f"{max(d['final_strain'] for c in fe.values() for d in c.get(k, [])):g}" for k in ks)
        + " (the later peaks need more); r0 is the same run under both rules; case B "
        "is weak-bond draw " + ", ".join(sorted({str(d["seed"]) for k in ks if k > 1 for d in fe.get("case_b", {}).get(k, [])}))
        + " at the finer sizes" + (" (not yet run: " + ", ".join(missing) + ")" if missing else "")
        + "." + (" With three sizes the asymptotic range cannot be checked against a fourth: an order claimed here "
                 "rests on the other tests alone." if len(ks) == 3 else "") + "\n")
    out.append(table(["quantity", "case"] + [_size(k) for k in ks] + ["paper", "order p", "limit (GCI band)", "trend"],
                     _table_rows(fe_fits, quantities, ks, fe_labels, paper_of, fmt)))
    out.append("\n**Which rule lets which quantity converge.** The change from r0 to r0/2 under each rule (the "
               "value at r0/2 over the value at r0: the same first step of refinement), then each rule's verdict "
               "on all its sizes (the strength rule's to r0/4 for A and to r0/3 for B, the fracture-energy rule's "
               "to " + _size(max(ks)) + "):\n")
    rows = []
    order = [(key, case) for key, *_ in quantities for case in ("case_a", "case_b")] + [("ratio", "B/A")]

    for key, case in order:
        if (key, case) not in fe_fits and (key, case) not in fits:
            continue
        base, rule = fits.get((key, case)), fe_fits.get((key, case))
        rows.append([fe_labels[key], case.replace("case_", ""), _step_words(base), _step_words(rule),
                     _kind(base[1]) if base else "(not a quantity of the rule)", _kind(rule[1]) if rule else ""])
    out.append(table(["quantity", "case", "r0 to r0/2, strength held (c ~ h^2)",
                      "r0 to r0/2, fracture energy held (c ~ h^1.5)", "strength held: all sizes",
                      "fracture energy held: all sizes"], rows))
    judged = [x for x in fe_fits if x in fits and "few" not in (fe_fits[x][1]["kind"], fits[x][1]["kind"])]
    held = ("order", "flat")
    both = [x for x in judged if fe_fits[x][1]["kind"] in held and fits[x][1]["kind"] not in held]
    lost = [x for x in judged if fits[x][1]["kind"] in held and fe_fits[x][1]["kind"] not in held]
    name = lambda k, c: f"{_bare(fe_labels[k])} ({c.replace('case_', '').upper()})"  # noqa: E731
    if judged:
        out.append("\nConverge or hold within the scatter under the fracture-energy rule but not under the strength "
                   "rule: " + (", ".join(name(*x) for x in both) or "none") + ". The reverse: "
                   + (", ".join(name(*x) for x in lost) or "none") + ".\n")
    else:
        out.append("\nWith two sizes of the fracture-energy rule no trend can be judged: only the first step of "
                   "refinement compares the rules.\n")
    return "\n".join(out), fe


def _run_row(d):
    """A run's row in the table of runs."""
    s = d["summary"]
    end = next((x for x in d["stages"] if x["stage"] == "end of drop"), None)
    return [d["label"], s["elements"], s["bonds_initial"], f"{s['time_step_s']:.4g}",
            f"{s['time_step_s'] / s['stable_time_step_bound_s']:.3f}", s["steps"],
            _fmt(d["drop_end_strain"], lambda x: f"{x:.5f}"), end["surface"] if end else "n/a", s["status"],
            f"{s['wall_seconds']:.0f}", s["threads"], s["kernel"], s["version"]]


def section(data_dir, figdir, rel, paper, fmt, table, fig_convergence=None, fig_maps=None):
    runs = load(data_dir)
    if not runs:
        return ("No convergence data (`reports/convergence/*.json`). Produce them with\n\n"
                "    /usr/bin/python3 cases/run_convergence.py --plan   # the runs and how long each takes\n"
                "    /usr/bin/python3 cases/run_convergence.py          # then this report\n")
    pv = paper["values"]
    paper_of = _paper_of(pv)
    ks = sorted({k for c in runs.values() for k in c})
    readings = sorted({", ".join(f"{k} = {v}" for k, v in d["summary"]["options"].items()
                                 if k in ("rotation_slip", "rotation_constraint"))
                       for c in runs.values() for v in c.values() for d in v})

    fits = assess_runs(runs, QUANTITIES)
    labels = _labels(QUANTITIES)

    out = [_short_answer(fits, labels, paper_of, fmt)]
    out.append(
        "*Why fragmentation need not converge here.* The family (`cases/convergence.toml`, lib/MODEL.md \"Element "
        "size\") refines the element radius h = r0 / k and holds the bond strength per area: the cohesion scales as "
        "c ~ h^2 and the stiffnesses as kn, ks ~ h. That holds the modulus (kn / h), the stress at which a bond "
        "fails (c / h^2), and with them the sample's elastic response and strength; it also holds the energy per "
        "volume that breaking every bond would take (1/h^3 bonds per volume, each storing c^2 / 2kn ~ h^3 when it "
        "breaks), so the share of bonds broken may settle. It does not hold the fracture energy per area: a unit "
        "area of crack cuts ~ 1/h^2 bonds, each worth c^2 / 2kn ~ h^3, so G ~ h, and at r0/4 a crack costs a quarter "
        "of what it costs at r0. The elastic energy released at the drop, which the held modulus and strength keep "
        "the same, therefore opens more crack area the finer the sample: finer samples are more brittle by "
        "construction, and the number of units, the band's widths and shares and the largest single rotation are "
        "not expected to converge under this rule. No rule with the element as the only length holds both: "
        "holding G would need c ~ h^1.5, which lets the strength per area grow as h^-0.5. The second rule below "
        "holds G and so tests this explanation.\n")
    out.append(
        "*How the sizes are judged.* For each quantity the change from one size to the next counts when it exceeds "
        f"{RESOLVED:g} times its scatter (case B: the standard error of the mean of its weak-bond draws, a size of "
        "one run the standard deviation of the nearest size with draws; case A, which has no draws, the scatter of "
        "one run of case B at the nearest size: a 1% perturbation of the bonds taken as the scale of its "
        "realisation noise). An observed order p and a limit are given only through Roache's grid convergence index "
        "(GCI) on the three finest sizes, in the form for a non-constant refinement ratio (Celik et al. 2008; the "
        "ratios here are 2, 1.5 and 4/3), and only when its assumptions hold as far as the data can show: both "
        "changes resolved, of one sign and shrinking so that an order p > 0 passes through the three (monotone "
        f"convergence), at least 84% of {DRAWS} draws of the sizes' values from their scatter giving an order, "
        f"whose 16-84% range is at most {P_SPREAD:.0%} of p, and with a fourth size the coarser three's order within "
        f"{P_DRIFT:.0%} of the finer three's (the asymptotic range). The limit is the extrapolated value "
        f"(r21^p Q1 - Q2) / (r21^p - 1), and the GCI's band Q1 +- U, U = {FS:g} |Q1 - Q2| / (r21^p - 1) (the safety "
        f"factor {FS:g} of three sizes with an observed order), holds it. Otherwise the trend is given in words, with "
        "the order of the finest three in parentheses where one exists but is not claimed.\n")
    out.append("Runs: the paper's block and material at h = r0 / k, run to e = 0.008, from the small data each run "
               "leaves in `reports/convergence/` (made by `cases/run_convergence.py`). Reading: " + "; ".join(readings) +
               " (the paper cases' defaults). Case B is the mean over its weak-bond draws at a size (+- their "
               "standard deviation, number of draws).\n")

    head = ["quantity", "case"] + [_size(k) for k in ks] + ["paper", "order p", "limit (GCI band)", "trend"]
    trows = _table_rows(fits, QUANTITIES, ks, labels, paper_of, fmt)
    out.append(table(head, trows))
    out.append("\n*strain at drop*: the first strain after the peak with the stress below half the peak; *end of the "
               f"drop*: the first below {an.DROP_END_FRACTION:.0%} of it; strains are the wall gap's, stresses over the "
               "sample's outer cross-section. "
               "*order p*: claimed, +- half its 16-84% range over the draws; in parentheses: the order through the "
               "finest three sizes where one exists but is not claimed (the trend says why). *limit (GCI band)*: the "
               "extrapolated value, and in parentheses the finest size's value +- U as a share of it. Case B's "
               "first-break strain is the extreme of its draw: the weakest of round(0.01 bonds) bonds of cohesion "
               "c U[0,1) breaks first, and there are k^3 times more of them at r0 / k, so it falls with the element "
               "size by construction and says nothing of the rock.\n")
    if fig_convergence is not None:
        for name, keys, words in (("convergence.png", HELD, "the quantities the rule holds"),
                                  ("convergence_fragmentation.png", FRAGMENTATION,
                                   "the measures of fragmentation, not expected to converge")):
            f = Path(figdir) / name
            fig_convergence(_panels(fits, labels, paper_of, keys), f)
            out.append(f"\nAgainst h, {words} (case A circles, case B squares +- the standard deviation of its "
                       "draws; dashed: the paper's value where it gives one, grey band: its range; lines: the "
                       "claimed power law over the three sizes it passes through; at h = 0 the GCI band of the "
                       f"limit where one is claimed):\n\n![]({rel(f)})\n")

    second, fe = _second_rule(data_dir, runs, fits, paper_of, fmt, table)
    out.append(second)
    fe_own = [d for case, by_k in sorted((fe or {}).items()) for k, v in sorted(by_k.items()) if k > 1 for d in v]
    rows = [_run_row(d) for case in sorted(runs) for k in sorted(runs[case]) for d in runs[case][k]]
    rows += [_run_row(d) for d in fe_own]
    out.append("\n### The runs\n")
    out.append(table(["run", "elements", "bonds", "dt (s)", "dt / bound", "steps", "end of drop",
                      "band surface at the end of the drop", "status", "wall (s)", "threads", "kernel",
                      "version"], rows))
    out.append("\nWall times: one thread per run, two runs side by side on the 2-core development VM.\n")
    if fig_maps is not None:
        f = Path(figdir) / "convergence_damage.png"
        rep = {}
        for case, by_k in runs.items():  # one draw per case: a seed run at every size, the case file's own first
            common = set.intersection(*({d["seed"] for d in v} for v in by_k.values()))
            own = _case_file_seed(case)
            rep[case] = {k: [min(v, key=lambda d: (d["seed"] not in common, d["seed"] != own, d["seed"]))]
                         for k, v in by_k.items()}
        marks = {"peak_pa": pv["peak_stress_pa"]["value"],
                 "drop": {"case_a": pv["strain_at_drop_a"]["value"], "case_b": pv["strain_at_drop_b"]["value"]}}
        fig_maps(rep, f, marks)
        seeds = ", ".join(f"case {c.replace('case_', '').upper()} seed {next(iter(v.values()))[0]['seed']}" for c, v in sorted(rep.items()))
        out.append(f"The fracture at the end of the drop at each size ({seeds}), as the share "
                   f"of the bonds broken in a vertical section through the middle 30% of the block's depth, on cells of "
                   f"{MAP_BIN_M:g} m (twice the paper's r0), by the bonds' t = 0 midpoints; right: the stress-strain "
                   f"curves, with the paper's drop strain (dashed) and the order of its peak (dotted).\n\n![]({rel(f)})\n")
    return "\n".join(out)


def _panels(fits, labels, paper_of, keys):
    """The figure's panels (figures.fig_convergence) for the quantities `keys`."""
    style = {"case_a": ("case A", "C0", "o"), "case_b": ("case B", "C1", "s"), "B/A": ("B / A of the peak", "C2", "D")}
    panels = []
    for key in keys:
        series = []
        for (k, case), (vals, a) in fits.items():
            if k != key or not vals:
                continue
            scale = SCALES.get(key, (1.0, ""))[0]
            label, color, marker = style[case]
            curve = fit_curve(a)
            series.append({"label": label, "color": color, "marker": marker,
                           "h": [v[0] for v in vals], "m": [v[1] * scale for v in vals],
                           "sd": [(v[2] or 0.0) * scale for v in vals],
                           "curve": None if curve is None else (curve[0], curve[1] * scale),
                           "limit": (a["limit"] * scale, a["U"] * scale, a["q"][-1] * scale) if a["kind"] == "order" else None})
        if not series:
            continue
        scale, unit = SCALES.get(key, (1.0, ""))
        marks = []
        for case in ("case_a", "case_b", None):
            pp = paper_of.get((key, case)) if case else paper_of.get(key)
            if pp is not None:
                v, words = pp
                marks.append({"value": [x * scale for x in v] if isinstance(v, list) else v * scale, "label": words,
                              "color": style[case][1] if case else "k"})
        title = labels[key]
        if unit:
            title = title.replace("(Pa)", f"({unit})")
        panels.append({"title": title, "series": series, "paper": marks, "log": key in ("units", "first_break")})
    return panels
