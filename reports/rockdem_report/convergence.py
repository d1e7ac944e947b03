"""Convergence in element size (cases/convergence.toml, run by cases/run_convergence.py).

Each finished run leaves a small JSON file in reports/convergence/ (write_data): its headline
numbers, the localisation numbers of its fracture stages and a decimated stress-strain curve.
The report's section is made from those files alone, so it can be regenerated on a machine
without the run folders.

Per quantity Q and case, against the element size h (in units of the paper's r0):
Q(h) = Q0 + C h^p (Richardson), fitted to the sizes run. With three sizes the fit is exact; with
four it is least squares. The uncertainty of Q0 and p comes from the scatter of Q over the
weak-bond draws (case B's seeds at a size), propagated through the fit by Monte Carlo, and, with
four sizes, from the fit's residual.
"""
import hashlib
import json
import math
from pathlib import Path

import numpy as np

from . import analysis as an
from . import localisation as lo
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
    P = np.c_[b["x"], b["y"], b["z"]]
    out = []
    for label, step in lo.stage_steps(b["step"], drop_end_step, int(run.summary["steps"])):
        x = lo.stage_numbers(pos, bonds, which, b["step"], step, r0)
        sel = b["step"] <= step - 1  # the breaks before the state at `step`
        cls = an.classify_pattern(an.pattern_metrics(P[sel], axis, lo_[2], hi_[2])) if sel.any() else "n/a"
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

# (key, label, value of one run's data or None, paper value key)
def _stage(d, stage, field):
    s = next((x for x in d["stages"] if x["stage"] == stage), None)
    return None if s is None or s[field] is None else float(s[field])


QUANTITIES = [
    ("E", "Young's modulus E (Pa)", lambda d: d["summary"]["youngs_modulus_pa"], "youngs_modulus_pa"),
    ("peak", "peak stress (Pa)", lambda d: d["summary"]["peak_stress_pa"], "peak_stress_pa"),
    ("strain_at_peak", "strain at peak", lambda d: d["summary"]["strain_at_peak"], None),
    ("drop", "strain at drop", lambda d: d["summary"]["strain_at_drop"], "strain_at_drop"),
    ("first_break", "first-break strain", lambda d: d["summary"]["first_break_strain"], None),
    ("broken", "bonds broken at the end of the drop", lambda d: d["broken_share_at_drop_end"], None),
    ("rotation", "largest rotation, peak to end of drop (deg)", lambda d: d["max_rotation_drop_deg"], None),
    ("units", "units at the end of the drop", lambda d: _stage(d, "end of drop", "units"), None),
    ("largest", "largest unit's share, end of drop", lambda d: _stage(d, "end of drop", "largest_share"), None),
] + [(f"band_{short}", f"share in the half-breaks band, {short}", (lambda st: lambda d: _stage(d, st, "band_element_share"))(stage), None)
     for stage, short in STAGE_KEYS] + [
    ("w50_m", "band half-width at the end of the drop (m)",
     lambda d: None if _stage(d, "end of drop", "w50_r0") is None else _stage(d, "end of drop", "w50_r0") * d["radius_m"], None),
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


P_GRID = np.r_[np.linspace(-2.0, -0.05, 40), np.linspace(0.05, 8.0, 160)]


def _solve(h, q, p):
    """Least squares of Q0 + C h^p for each order p (shape (..., 1)) and data q (shape (..., n)):
    (Q0, C, residual sum of squares), in closed form."""
    x = h ** p
    n = h.shape[-1]
    sx, sxx = x.sum(-1), (x * x).sum(-1)
    sy, sxy = q.sum(-1), (x * q).sum(-1)
    c = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    q0 = (sy - c * sx) / n
    r = q0[..., None] + c[..., None] * x - q
    return q0, c, (r * r).sum(-1)


def fit_power(h, q):
    """Q(h) = Q0 + C h^p by least squares: (Q0, C, p, residual sum of squares) for data q of shape
    (n,) or (draws, n); the order p searched over [-2, 8], then refined by golden section around
    the best grid point. None with fewer than three sizes."""
    h = np.asarray(h, float)
    q = np.asarray(q, float)
    if h.size < 3:
        return None
    single = q.ndim == 1
    Q = q[None, :] if single else q
    rss = _solve(h, Q[:, None, :], P_GRID[None, :, None])[2]
    i = np.argmin(rss, axis=1)
    a = P_GRID[np.maximum(i - 1, 0)]
    b = P_GRID[np.minimum(i + 1, len(P_GRID) - 1)]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c1, c2 = b - g * (b - a), a + g * (b - a)
        left = _solve(h, Q, c1[:, None])[2] < _solve(h, Q, c2[:, None])[2]
        b = np.where(left, c2, b)
        a = np.where(left, a, c1)
    p = 0.5 * (a + b)
    q0, c, r = _solve(h, Q, p[:, None])
    if single:
        return float(q0[0]), float(c[0]), float(p[0]), float(r[0])
    return q0, c, p, r


def one_run_sd(values, h):
    """The scatter of one run's value at size h: the seeds' standard deviation at the nearest size
    (in log h) that has seeds, None where no size has."""
    with_sd = [(x, sd) for x, m, sd, n in values if sd is not None]
    return min(with_sd, key=lambda x: abs(math.log(x[0] / h)))[1] if with_sd else None


def scatter(values):
    """Per size, the scatter of its value: the standard error of the mean of its seeds, or for a
    size of one run the scatter of one run (one_run_sd)."""
    return [sd / math.sqrt(n) if sd is not None else one_run_sd(values, h) for h, m, sd, n in values]


def richardson(values, proxy_sd=None, draws=2000, seed=1):
    """The fit and its uncertainty. values: [(h, mean, sd, n)]; proxy_sd: per-size scatter to use
    where values have none (case A takes case B's). Returns a dict or None (< 3 sizes)."""
    if len(values) < 3:
        return None
    h = np.array([v[0] for v in values])
    q = np.array([v[1] for v in values])
    sig = scatter(values)
    if any(s is None for s in sig):
        sig = proxy_sd if proxy_sd is not None else [0.0] * len(values)
    sig = np.array([0.0 if s is None else s for s in sig], float)
    best = fit_power(h, q)
    q0, c, p, rss = best
    resid_sd = math.sqrt(rss / (len(h) - 3)) if len(h) > 3 else 0.0
    tot = np.sqrt(sig ** 2 + resid_sd ** 2)
    rng = np.random.default_rng(seed)
    Q0s, ps = [], []
    if tot.max() > 0:
        Q0s, _, ps, _ = fit_power(h, q + rng.normal(0.0, 1.0, (draws, len(q))) * tot)
    half = lambda x: 0.5 * float(np.percentile(x, 84) - np.percentile(x, 16)) if len(x) else 0.0  # noqa: E731
    d = np.diff(q)  # from each size to the next finer one
    sd_d = np.sqrt(tot[1:] ** 2 + tot[:-1] ** 2)
    significant = np.abs(d) > 2 * sd_d
    if not significant.any():
        verdict = "converges: every refinement changes it by less than twice the scatter"
    elif len(set(np.sign(d[significant]))) > 1:
        verdict = "cannot tell: not monotone in h beyond the scatter"
    elif p > 0 and abs(d[-1]) < abs(d[0]):
        if p >= P_GRID[-2]:  # at the end of the orders searched
            verdict = f"cannot tell: the changes shrink, but faster than any order up to {P_GRID[-1]:.0f}: no power law fits them"
        elif len(ps) == 0 or np.percentile(ps, 16) > 0:
            verdict = f"converges, order {p:.2g}"
        else:
            verdict = "cannot tell: the changes shrink, but the scatter leaves the order open"
    else:
        verdict = "does not converge at these sizes: the changes do not shrink"
    return {"Q0": q0, "C": c, "p": p, "u_Q0": half(Q0s), "u_p": half(ps), "resid_sd": resid_sd,
            "verdict": verdict, "coarse_vs_Q0": (q[0] - q0) / q0 if q0 else None,
            "sigma": [float(s) for s in sig]}


def _fmt(x, fmt):
    return "n/a" if x is None else fmt(x)


def section(data_dir, figdir, rel, paper, fmt, table, fig_convergence=None, fig_maps=None):
    runs = load(data_dir)
    if not runs:
        return ("No convergence data (`reports/convergence/*.json`). Produce them with\n\n"
                "    /usr/bin/python3 cases/run_convergence.py --plan   # the runs and how long each takes\n"
                "    /usr/bin/python3 cases/run_convergence.py          # then this report\n")
    pv = paper["values"]
    ks = sorted({k for c in runs.values() for k in c})
    readings = sorted({", ".join(f"{k} = {v}" for k, v in d["summary"]["options"].items()
                                 if k in ("rotation_slip", "rotation_constraint"))
                       for c in runs.values() for v in c.values() for d in v})
    out = ["The family of `cases/convergence.toml` (lib/MODEL.md, \"Element size\"): the paper's block and material "
           "at element radius h = r0 / k, run to e = 0.008, from the small data each run leaves in "
           "`reports/convergence/` (made by `cases/run_convergence.py`). Reading: " + "; ".join(readings) +
           " (the paper cases' defaults; held rotation is also the reading whose fracture looks like the paper's, "
           "lib/MODEL.md \"Constrained rotation\"). Case B is the mean over its weak-bond draws at a size "
           "(+- their standard deviation, n draws).\n"]
    rows = []
    for case in sorted(runs):
        for k in sorted(runs[case]):
            for d in runs[case][k]:
                s = d["summary"]
                end = next((x for x in d["stages"] if x["stage"] == "end of drop"), None)
                rows.append([d["label"], s["elements"], s["bonds_initial"], f"{s['time_step_s']:.4g}",
                             f"{s['time_step_s'] / s['stable_time_step_bound_s']:.3f}", s["steps"],
                             _fmt(d["drop_end_strain"], lambda x: f"{x:.5f}"),
                             f"{end['surface']} / {end['class']}" if end else "n/a", s["status"],
                             f"{s['wall_seconds']:.0f}", s["threads"], s["kernel"], s["version"]])
    out.append(table(["run", "elements", "bonds", "dt (s)", "dt / bound", "steps", "end of drop",
                      "band surface / class at the end of the drop", "status", "wall (s)", "threads", "kernel",
                      "version"], rows))
    out.append("\nWall times: one thread per run, two runs side by side on the 2-core development VM.\n")
    if fig_maps is not None:
        f = Path(figdir) / "convergence_damage.png"
        rep = {}
        for case, by_k in runs.items():  # one draw per case: the seed run at every size
            common = set.intersection(*({d["seed"] for d in v} for v in by_k.values()))
            rep[case] = {k: [min(v, key=lambda d: (d["seed"] not in common, d["seed"]))] for k, v in by_k.items()}
        fig_maps(rep, f)
        seeds = ", ".join(f"{c.replace('case_', 'case ')} seed {next(iter(v.values()))[0]['seed']}" for c, v in sorted(rep.items()))
        out.append(f"The fracture at the end of the drop at each size ({seeds}), as the share "
                   f"of the bonds broken in a vertical section through the middle 30% of the block's depth, on cells of "
                   f"{MAP_BIN_M:g} m (twice the paper's r0), by the bonds' t = 0 midpoints; right: the stress-strain "
                   f"curves.\n\n![]({rel(f)})\n")

    # the fit per quantity and case
    fits = {}
    for key, label, get, paper_key in QUANTITIES:
        b_vals = size_values(runs["case_b"], get) if "case_b" in runs else []
        for case in ("case_a", "case_b"):
            if case not in runs:
                continue
            vals = b_vals if case == "case_b" else size_values(runs[case], get)
            # case A has no draws: one run's scatter of case B at the nearest size stands for it
            proxy = [one_run_sd(b_vals, h) for h, *_ in vals] if case == "case_a" else None
            fits[(key, case)] = (vals, richardson(vals, proxy))
    if "case_a" in runs and "case_b" in runs:
        a = {round(h, 9): m for h, m, *_ in size_values(runs["case_a"], QUANTITIES[1][2])}
        bv = {k: [d["summary"]["peak_stress_pa"] for d in runs["case_b"][k]] for k in runs["case_b"]}
        vals = []
        for k in sorted(bv):
            h = 1.0 / k
            if round(h, 9) in a and bv[k]:
                r = np.array(bv[k]) / a[round(h, 9)]
                vals.append((h, float(r.mean()), float(r.std(ddof=1)) if len(r) > 1 else None, len(r)))
        fits[("ratio", "B/A")] = (vals, richardson(vals))
    head = ["quantity", "case"] + [f"r0/{k}" if k > 1 else "r0" for k in ks] + \
           ["order p", "extrapolated Q0", "r0 vs Q0", "paper", "verdict"]
    trows = []
    labels = dict((k, l) for k, l, *_ in QUANTITIES)
    labels["ratio"] = "peak B / peak A"
    paper_of = {"E": pv["youngs_modulus_pa"]["value"], "peak": pv["peak_stress_pa"]["value"],
                ("drop", "case_a"): pv["strain_at_drop_a"]["value"], ("drop", "case_b"): pv["strain_at_drop_b"]["value"],
                "ratio": pv["strength_ratio_b_over_a"]["value"]}
    order = [(key, case) for key, *_ in QUANTITIES for case in ("case_a", "case_b")] + [("ratio", "B/A")]
    for key, case in (x for x in order if x in fits):
        vals, f = fits[(key, case)]
        by_h = {round(h, 9): (m, sd, n) for h, m, sd, n in vals}
        cells = [labels[key], case.replace("case_", "")]
        for k in ks:
            v = by_h.get(round(1.0 / k, 9))
            cells.append("" if v is None else fmt(v[0]) + (f" +- {fmt(v[1], 2)} ({v[2]})" if v[1] is not None else ""))
        if f:
            cells += [f"{f['p']:.2f} +- {f['u_p']:.2f}", f"{fmt(f['Q0'])} +- {fmt(f['u_Q0'], 2)}",
                      _fmt(f["coarse_vs_Q0"], lambda x: f"{x:+.1%}")]
        else:
            cells += ["", "", ""]
        pp = paper_of.get((key, case), paper_of.get(key))
        cells.append(fmt(pp) if pp is not None else "")
        cells.append(f["verdict"] if f else "cannot tell: fewer than three sizes")
        trows.append(cells)
    out.append("\n### Richardson fit per quantity\n")
    out.append("Q(h) = Q0 + C h^p (h in units of r0) fitted to every size with a value: exact with three sizes, least "
               "squares with four. *+-*: half the 16-84% range of Q0 and p when each size's value is drawn from its "
               "scatter (2000 draws): case B's seed scatter (the standard error of a size's mean; one run: the "
               "standard deviation of the nearest size with seeds), for case A the scatter of one run of case B at "
               "the nearest size with seeds (a homogeneous sample has no draws; a 1% perturbation of its bonds is "
               "taken as the scale of its realisation noise), and with four sizes the fit's residual. *r0 vs Q0*: how far the paper's "
               "resolution is from the extrapolated value. *Verdict*: *converges* when the changes from one size to "
               "the next are all below twice their scatter, or of one sign, shrinking, with an order p above zero in "
               "84% of the draws; *does not* when they do not shrink; *cannot tell* when they change sign beyond the "
               "scatter, when they shrink with an order the scatter leaves open or faster than the orders searched (up to 8), "
               "or when fewer than three sizes have run.\n")
    out.append(table(head, trows))
    out.append("\nCase B's first-break strain is the extreme of its draw: the weakest of round(0.01 bonds) bonds of "
               "cohesion c U[0,1) breaks first, and there are k^3 times more of them at r0 / k, so it falls with the "
               "element size by construction and says nothing of the rock.\n")
    if fig_convergence is not None:
        f = Path(figdir) / "convergence.png"
        fig_convergence(fits, labels, f)
        out.append(f"\nEach quantity against h (case A circles, case B squares with the seed scatter; lines: the fits, "
                   f"band: Q0 +- its uncertainty):\n\n![]({rel(f)})\n")
    return "\n".join(out)
