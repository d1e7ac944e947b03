"""The report's section "the model in the laboratory's tests", from the committed small data of
cases/laboratory/run_laboratory.sh (reports/laboratory/<run>/: summary.json, curve.csv,
breaks.csv; cases/laboratory/extract.py writes them).

    section(data_dir, figdir, rel) -> markdown; figures written into figdir, linked as rel/name.png

Run as a script it writes a preview:  /usr/bin/python3 -m rockdem_report.laboratory [DATA] [OUT]
(from reports/; defaults reports/laboratory and /tmp/laboratory_preview).
"""
import csv
import json
import math
import os
import re
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Hoek & Brown (1997), Table 3: m_i of intact rock, about sigma_c / |sigma_t| (the intact
# criterion's tensile strength is sigma_c (m_i - sqrt(m_i^2 + 4)) / 2 ~ -sigma_c / m_i)
REAL_RATIO = (8.0, 20.0)
REAL_RATIO_SOURCE = (
    "E. Hoek and E. T. Brown, \"Practical estimates of rock mass strength\", Int. J. Rock Mech. "
    "Min. Sci. 34 (1997) 1165-1186: the intact Hoek-Brown constant m_i, about sigma_c / |sigma_t|, "
    "is 4-10 for claystones, shales and marbles, 12-25 for sandstones, basalts and gneisses and "
    "about 30 for granites; most rocks lie between 8 and 20. D. O. Potyondy and P. A. Cundall, "
    "\"A bonded-particle model for rock\", Int. J. Rock Mech. Min. Sci. 41 (2004) 1329-1364, "
    "discuss why bonded-sphere models give far lower ratios")


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def load(data_dir):
    """{run name: {"summary", "curve" (dict of numpy columns), "breaks" (N x 4: step, x, y, z)}}"""
    runs = {}
    if not os.path.isdir(data_dir):
        return runs
    for name in sorted(os.listdir(data_dir)):
        d = os.path.join(data_dir, name)
        if not os.path.isfile(os.path.join(d, "summary.json")):
            continue
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        rows = _rows(os.path.join(d, "curve.csv"))
        curve = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}
        br = _rows(os.path.join(d, "breaks.csv"))
        breaks = np.array([[float(r[k]) for k in ("step", "x", "y", "z")] for r in br]).reshape(-1, 4)
        runs[name] = dict(summary=summary, curve=curve, breaks=breaks)
    return runs


def confined_pressure(name):
    m = re.fullmatch(r"confined_p(\d+)", name)
    return None if m is None else float(m.group(1))


def mohr_coulomb(sigma3, sigma1):
    """Least-squares sigma1 = sigma_c + k sigma3, and the Mohr-Coulomb friction angle (deg) and
    cohesion it means: k = (1 + sin phi) / (1 - sin phi), c = sigma_c (1 - sin phi) / (2 cos phi)."""
    k, sc = np.polyfit(np.asarray(sigma3, float), np.asarray(sigma1, float), 1)
    s = (k - 1.0) / (k + 1.0)
    phi = math.asin(s)
    c = sc * (1.0 - s) / (2.0 * math.cos(phi))
    return dict(k=float(k), sigma_c=float(sc), phi_deg=math.degrees(phi), cohesion=float(c))


def hoek_brown(sigma3, sigma1, sigma_c):
    """The intact Hoek-Brown envelope sigma1 = sigma3 + sigma_c (m sigma3 / sigma_c + 1)^(1/2)
    through the unconfined strength sigma_c, m by least squares (its one parameter: the residual
    is smooth and has one minimum on m > 0, found by golden section on log m over 0.01-1000),
    and the tensile strength it implies, sigma_t = sigma_c (m - (m^2 + 4)^(1/2)) / 2 (about
    -sigma_c / m; Hoek & Brown 1997)."""
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)

    def residual(log_m):
        inner = np.maximum(np.exp(log_m) * s3 / sigma_c + 1.0, 0.0)
        return float(np.sum((s3 + sigma_c * np.sqrt(inner) - s1) ** 2))
    lo, hi = math.log(0.01), math.log(1000.0)
    g = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(200):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        lo, hi = (lo, b) if residual(a) < residual(b) else (a, hi)
    m = math.exp(0.5 * (lo + hi))
    rms = math.sqrt(residual(math.log(m)) / len(s3))
    return dict(m=m, sigma_t=sigma_c * (m - math.sqrt(m * m + 4.0)) / 2.0, rms=rms)


def _spread(values):
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if v.size == 0:
        return None
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size)


def _fmt_spread(s, scale=1e3, unit="kPa", digits=1):
    if s is None:
        return "not run"
    m, sd, n = s
    return f"{m / scale:.{digits}f} +- {sd / scale:.{digits}f} {unit} ({n} seeds)"


def _lab(run):
    return run["summary"].get("laboratory", {})


def _seeds(runs, stem, key):
    return [_lab(r).get(key) for n, r in runs.items() if re.fullmatch(stem + r"_b_seed\d+", n)]


FAILURE_DROP = 0.1    # a failure: the stress falls by a tenth of its running maximum,
FAILURE_BURST = 0.1   # or a tenth of the bonds break (under high confinement the stress falls less)


def first_failure(q, intact=None):
    """(index, stress) of the first peak above a fifth of the largest stress after which the
    stress falls below (1 - FAILURE_DROP) of it or, with the intact bond counts given, a tenth of
    the t = 0 bonds have broken, or None. Under confinement the broken sample is pressed together
    again by the membrane and the platens and its stress can climb past this peak, and under
    high confinement the burst of breaks that ends it lowers the stress by less than a tenth:
    the strength is the first failure's."""
    q = np.asarray(q, float)
    floor = 0.2 * q.max()  # the ramp's zeros and the start's noise are no peaks
    burst = None if intact is None else (1.0 - FAILURE_BURST) * float(intact[0])
    top = 0
    for k in range(len(q)):
        if q[k] > q[top]:
            top = k
        if q[top] > floor and (q[k] < (1.0 - FAILURE_DROP) * q[top] or (burst is not None and intact[k] < burst)):
            return top, float(q[top])
    return None


def failure_of(run):
    """first_failure of a laboratory run's small data (its curve's deviator and intact bonds)."""
    c = run["curve"]
    return first_failure(c["stress_top_envelope_pa"], c.get("intact_bonds"))


def _break_fraction(run):
    s = run["summary"]
    return s["bonds_broken_final"] / s["bonds_initial"]


def _ramp_end(run):
    """The curve's row at the end of the hydrostatic ramp (summary.json's confining_ramp_s): the
    axial loading's strains count from it (the wall-gap strain counts from t = 0)."""
    ramp = _lab(run).get("confining_ramp_s") or 0.0
    steps = np.asarray(run["curve"]["step"])
    return int(np.searchsorted(steps, ramp / run["summary"]["time_step_s"] - 0.5))


def _figure_curves(runs, series, path):
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    cmap = plt.get_cmap("viridis")
    for k, (p, name) in enumerate(series):
        c = runs[name]["curve"]
        col = cmap(k / max(1, len(series) - 1))
        first = _ramp_end(runs[name])
        e = c["strain_wall_gap"][first:] - c["strain_wall_gap"][first]
        ax[0].plot(e * 1e3, c["stress_top_envelope_pa"][first:] / 1e3, color=col, label=f"p = {p / 1e3:.0f} kPa")
        f = failure_of(runs[name])
        upto = (f[0] + 1) if f else len(c["step"])  # the faces' strains mean little once it has broken
        if "strain_volumetric" in c:
            v = c["strain_volumetric"][first:upto] - c["strain_volumetric"][first]
            ax[1].plot(e[:upto - first] * 1e3, v * 1e3, color=col)
    ax[0].set_xlabel("axial strain from the end of the ramp, 1e-3")
    ax[0].set_ylabel("deviator sigma_1 - p, kPa")
    ax[0].legend(fontsize=8)
    top = ax[1].get_xlim()[1]
    ax[1].plot([0, top], [0, top], "k:", lw=1, label="nu = 0: volumetric = axial")
    ax[1].plot([0, top], [0, 0.5 * top], "k--", lw=0.8, label="nu = 0.25, a rock's")
    ax[1].legend(fontsize=8)
    ax[1].set_xlabel("axial strain from the end of the ramp, 1e-3")
    ax[1].set_ylabel("volumetric strain (compression > 0), 1e-3")
    ax[1].set_title("to the first failure", fontsize=9)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _figure_envelope(s3, s1, fit, path, bounds=(), hb=None):
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(np.array(s3) / 1e3, np.array(s1) / 1e3, "o", label="first failure, case A")
    if bounds:
        ax[0].plot([p / 1e3 for p, _ in bounds], [b / 1e3 for _, b in bounds], "^", color="0.5",
                   label="no peak yet: lower bound")
    x = np.linspace(0, max(list(s3) + [p for p, _ in bounds]) * 1.05, 50)
    ax[0].plot(x / 1e3, (fit["sigma_c"] + fit["k"] * x) / 1e3, "-",
               label=f"sigma_1 = {fit['sigma_c'] / 1e3:.0f} kPa + {fit['k']:.2f} sigma_3")
    if hb is not None:
        ax[0].plot(x / 1e3, (x + hb["sigma_c"] * np.sqrt(hb["m"] * x / hb["sigma_c"] + 1.0)) / 1e3, "--",
                   label=f"Hoek-Brown through the UCS, m = {hb['m']:.1f}")
    ax[0].set_xlabel("confining pressure sigma_3 = p, kPa")
    ax[0].set_ylabel("peak axial stress sigma_1, kPa")
    ax[0].legend(fontsize=8)
    t = np.linspace(0, math.pi, 200)
    for a, b in zip(s3, s1):
        centre, radius = 0.5 * (a + b), 0.5 * (b - a)
        ax[1].plot((centre + radius * np.cos(t)) / 1e3, radius * np.sin(t) / 1e3, color="0.4", lw=1)
    phi = math.radians(fit["phi_deg"])
    sig = np.linspace(0, max(s1) * 1.05, 50)
    ax[1].plot(sig / 1e3, (fit["cohesion"] + sig * math.tan(phi)) / 1e3, "r-",
               label=f"tau = {fit['cohesion'] / 1e3:.1f} kPa + sigma tan {fit['phi_deg']:.1f} deg")
    ax[1].set_xlabel("normal stress sigma, kPa")
    ax[1].set_ylabel("shear stress tau, kPa")
    ax[1].set_aspect("equal")
    ax[1].set_ylim(0, None)
    ax[1].legend(fontsize=8, loc="upper left")
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _drop_step(run):
    """The step of the first row after the first failure (first_failure) where the stress is
    below half that peak (or its last step)."""
    c = run["curve"]
    q = c["stress_top_envelope_pa"]
    f = failure_of(run)
    if f is None:
        return c["step"][-1]
    past = np.nonzero(q[f[0]:] < 0.5 * f[1])[0]
    if past.size:
        return c["step"][f[0] + past[0]]
    # confined: the drop ends at the lowest stress before the sample climbs back to the peak
    back = np.nonzero(q[f[0] + 1:] >= f[1])[0]
    end = f[0] + 1 + (back[0] if back.size else len(q) - f[0] - 1)
    return c["step"][f[0] + int(np.argmin(q[f[0]:end]))]


def _figure_fractures(runs, names, path):
    """The broken bonds up to the drop, in the central slab of y (a block) or the whole disc,
    projected on the x-z plane and coloured by their order."""
    shown = [n for n in names if n in runs and len(runs[n]["breaks"])]
    if not shown:
        return False
    fig, ax = plt.subplots(1, len(shown), figsize=(2.6 * len(shown) + 1, 5.2))
    ax = np.atleast_1d(ax)
    for a, n in zip(ax, shown):
        b = runs[n]["breaks"]
        b = b[np.argsort(b[:, 0], kind="stable")]
        b = b[b[:, 0] <= _drop_step(runs[n])]
        if runs[n]["summary"].get("laboratory", {}).get("shape") != "disc":
            yc = np.median(b[:, 2])
            b = b[np.abs(b[:, 2] - yc) < 0.2]
        sc = a.scatter(b[:, 1], b[:, 3], c=np.linspace(0, 1, len(b)), s=3, cmap="plasma")
        a.set_aspect("equal")
        a.set_title(n.replace("_", " "), fontsize=9)
        a.set_xlabel("x, m")
    ax[0].set_ylabel("z, m (the loading axis)")
    cb = fig.colorbar(sc, ax=list(ax), shrink=0.8)
    cb.set_label("order of the breaks up to the drop (0 first, 1 last)")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return True


LOW_P = 25e3  # Pa: the low and the high part of the series, each fitted with its own line


def _curvature(s3, s1, ucs, brazilian, direct):
    """Whether the envelope is straight: Mohr-Coulomb over the low and the high pressures apart,
    and the Hoek-Brown envelope through the UCS with the tensile strength it implies, against
    the tests'."""
    out = []
    low = [(a, b) for a, b in zip(s3, s1) if a <= LOW_P]
    high = [(a, b) for a, b in zip(s3, s1) if a >= LOW_P]
    if len(low) >= 2 and len(high) >= 2 and len(high) < len(s3):
        fl, fh = mohr_coulomb(*zip(*low)), mohr_coulomb(*zip(*high))
        out += [f"The envelope is not straight: over p <= {LOW_P / 1e3:.0f} kPa alone phi = {fl['phi_deg']:.1f} deg "
                f"and c = {fl['cohesion'] / 1e3:.1f} kPa, over p >= {LOW_P / 1e3:.0f} kPa phi = {fh['phi_deg']:.1f} "
                f"deg and c = {fh['cohesion'] / 1e3:.1f} kPa: the friction angle falls and the cohesion rises with "
                "the pressure, as the envelopes of rocks curve." if abs(fl["phi_deg"] - fh["phi_deg"]) > 1.0 else
                f"The envelope is straight to within 1 deg: phi = {fl['phi_deg']:.1f} deg over p <= "
                f"{LOW_P / 1e3:.0f} kPa, {fh['phi_deg']:.1f} deg over p >= {LOW_P / 1e3:.0f} kPa.", ""]
    if ucs and len(s3) >= 3:
        hb = hoek_brown(s3, s1, ucs)
        mc = mohr_coulomb(s3, s1)
        mc_rms = math.sqrt(sum((y - mc["sigma_c"] - mc["k"] * x) ** 2 for x, y in zip(s3, s1)) / len(s3))
        lo, hi = REAL_RATIO
        where = "inside" if lo <= hb["m"] <= hi else ("below" if hb["m"] < lo else "above")
        tests = [f"{name} {x / 1e3:.1f} kPa" for name, x in (("Brazilian", brazilian), ("direct", direct)) if x]
        head = ("The intact Hoek-Brown envelope sigma_1 = sigma_3 + sigma_c (m sigma_3 / sigma_c + 1)^(1/2) "
                f"through the UCS, m by least squares: m = {hb['m']:.1f}, rms residual {hb['rms'] / 1e3:.1f} kPa "
                f"against the straight line's {mc_rms / 1e3:.1f} kPa. ")
        low = [(a, b) for a, b in zip(s3, s1) if a <= LOW_P]
        moved = ""
        if 3 <= len(low) < len(s3):
            m_low = hoek_brown(*zip(*low), ucs)["m"]
            moved = f" (over p <= {LOW_P / 1e3:.0f} kPa alone m = {m_low:.1f})"
        if hb["rms"] > 3.0 * mc_rms:  # a fit this much worse than the line's says the shape is not Hoek-Brown's
            out += [head + "The sample's envelope is nearly straight where Hoek-Brown's curves: its m, which for "
                    "rocks is close to UCS / tensile strength, measures nothing of this sample" + moved +
                    ", and the ratio stands on the tensile tests above.", ""]
        else:
            out += [head + f"For rocks m is close to UCS / tensile strength; here it is {where} the range most rocks "
                    f"give ({lo:.0f}-{hi:.0f}), and the tensile strength it implies, {-hb['sigma_t'] / 1e3:.1f} kPa, "
                    + ("compares with the tests' " + " and ".join(tests) if tests else "has no test to compare with")
                    + ".", ""]
    return out


def section(data_dir, figdir, rel):
    """The section's markdown; its figures written into figdir, linked as rel + '/name.png'."""
    runs = load(data_dir)
    out = []
    if not runs:
        return "\n".join(out + [f"No laboratory runs in `{data_dir}` (cases/laboratory/run_laboratory.sh).", ""])
    os.makedirs(figdir, exist_ok=True)
    series = sorted((confined_pressure(n), n) for n in runs if confined_pressure(n) is not None)
    out += [
        "The paper's block (15 x 15 x 37 sites, 4163 elements) and Table 2's material in the rock "
        "laboratory's standard tests (MODEL.md, \"The laboratory's tests\"): confined compression with "
        "a membrane at p on the six faces (hydrostatic ramp over 0.2 s, then the platens at 1e-3 /s), "
        "direct tension with the end layers held by the platens, and the Brazilian disc (D = 2 m, "
        "t = 1 m, cut from the same lattice). Each test is verified first (verification/18: the "
        "membrane holds p, the strains under p, the tension modulus and the disc's slope against the "
        "static network to 0.5%, the disc's centre stress against Hondros to 5%). Case A's "
        "homogeneous cohesion unless a row says case B (1% weak bonds, several seeds: mean +- standard "
        "deviation). Runs: `bash cases/laboratory/run_laboratory.sh`; the numbers below come from its "
        "committed small data (reports/laboratory/).", ""]

    ucs = runs.get("confined_p0")
    ucs_a = _lab(ucs).get("peak_axial_stress_pa") if ucs else None
    bz = runs.get("brazilian")
    bz_a = _lab(bz).get("brazilian_tensile_strength_pa") if bz else None
    dt = runs.get("tension")
    dt_a = _lab(dt).get("tensile_strength_pa") if dt else None
    ucs_b = _spread(_seeds(runs, "confined_p0", "peak_axial_stress_pa"))
    bz_b = _spread(_seeds(runs, "brazilian", "brazilian_tensile_strength_pa"))
    dt_b = _spread(_seeds(runs, "tension", "tensile_strength_pa"))

    def kpa(x):
        return "not run" if x is None else f"{x / 1e3:.1f} kPa"

    def ratio(a, b):
        return "" if a is None or b is None else f"{a / b:.2f}"

    def ratio_b(a, b):
        if a is None or b is None:
            return "not run"
        return f"{a[0] / b[0]:.2f} (means)"
    out += ["### Strengths and the ratio UCS / tensile strength", "",
            "| | case A | case B |", "|---|---|---|",
            f"| UCS (p = 0, peak axial stress) | {kpa(ucs_a)} | {_fmt_spread(ucs_b)} |",
            f"| Brazilian tensile strength 2 P / (pi D t) | {kpa(bz_a)} | {_fmt_spread(bz_b)} |",
            f"| direct tensile strength | {kpa(dt_a)} | {_fmt_spread(dt_b)} |",
            f"| UCS / Brazilian | {ratio(ucs_a, bz_a)} | {ratio_b(ucs_b, bz_b)} |",
            f"| UCS / direct tensile | {ratio(ucs_a, dt_a)} | {ratio_b(ucs_b, dt_b)} |",
            f"| Brazilian / direct tensile | {ratio(bz_a, dt_a)} | {ratio_b(bz_b, dt_b)} |", ""]
    rs = [ucs_a / x for x in (bz_a, dt_a) if ucs_a is not None and x]
    if rs:
        lo, hi = REAL_RATIO
        verdict = ("inside" if all(lo <= r <= hi for r in rs) else
                   "below" if all(r < lo for r in rs) else "partly outside")
        out += [f"Real rocks give UCS / tensile strength between about {lo:.0f} and {hi:.0f} "
                f"({REAL_RATIO_SOURCE}). The Matsuda-Iwase sample gives "
                f"{' and '.join(f'{r:.1f}' for r in rs)} (Brazilian, direct): {verdict} that range.", ""]

    # the strength: the deviator at the first failure (first_failure) plus p; a run without one
    # gives a lower bound (its largest stress), left out of the fit
    failure = {n: failure_of(runs[n]) for p, n in series}
    peaked = [(p, n) for p, n in series if failure[n] is not None]
    bounds = [(p, _lab(runs[n])["peak_axial_stress_pa"]) for p, n in series if failure[n] is None]
    if len(peaked) >= 2:
        s3 = [p for p, n in peaked]
        s1 = [failure[n][1] + p for p, n in peaked]
        fit = mohr_coulomb(s3, s1)
        _figure_curves(runs, series, os.path.join(figdir, "laboratory_confined_curves.png"))
        hb = dict(hoek_brown(s3, s1, ucs_a), sigma_c=ucs_a) if ucs_a and len(s3) >= 3 else None
        _figure_envelope(s3, s1, fit, os.path.join(figdir, "laboratory_envelope.png"), bounds, hb)
        pred = [fit["sigma_c"] + fit["k"] * p for p in s3]
        rms = math.sqrt(sum((a - b) ** 2 for a, b in zip(s1, pred)) / len(s1))
        out += ["### The failure envelope", "",
                "The strength at p is the deviator at the first failure (the first peak after which the stress "
                f"falls by {FAILURE_DROP:.0%} or {FAILURE_BURST:.0%} of the bonds break, whichever comes first: under "
                "high confinement the burst of breaks lowers the stress by less) plus p. Under confinement the broken sample, pressed together by "
                "the membrane and the platens, carries load again and its stress climbs past that peak (the "
                "figure): the run's largest stress (summary.json's peak) is given beside it.", "",
                "| p (kPa) | first failure: deviator (kPa) | sigma_1 (kPa) | its axial strain from the end of the ramp | largest deviator of the run (kPa) | bonds broken at the end | Poisson's ratio |",
                "|---|---|---|---|---|---|---|"]
        for p, n in series:
            lab, s, c = _lab(runs[n]), runs[n]["summary"], runs[n]["curve"]
            f = failure[n]
            e0 = c["strain_wall_gap"][_ramp_end(runs[n])]
            first = (f"{f[1] / 1e3:.1f} | {(f[1] + p) / 1e3:.1f} | {c['strain_wall_gap'][f[0]] - e0:.5f}" if f else "none | | ")
            out.append(f"| {p / 1e3:.0f} | {first} | {lab['peak_deviator_pa'] / 1e3:.1f} | "
                       f"{_break_fraction(runs[n]):.1%} | {lab.get('poissons_ratio', float('nan')):.4f} |")
        if bounds:
            out += ["", f"At p = {', '.join(f'{p / 1e3:.0f}' for p, _ in bounds)} kPa no failure happened before the "
                    "run ended: the largest stress is a lower bound on the strength (triangles), left out of the fit."]
        out += ["", f"Least squares over the {len(s3)} pressures: sigma_1 = {fit['sigma_c'] / 1e3:.1f} kPa + "
                f"{fit['k']:.3f} sigma_3 (rms residual {rms / 1e3:.1f} kPa), i.e. a Mohr-Coulomb friction angle "
                f"**phi = {fit['phi_deg']:.1f} deg** and cohesion **c = {fit['cohesion'] / 1e3:.1f} kPa** "
                f"(k = (1 + sin phi) / (1 - sin phi), c = sigma_c (1 - sin phi) / (2 cos phi)). "
                "The bond's own friction coefficient is mu = 0.6 (31 deg).", ""]
        out += _curvature(s3, s1, ucs_a, bz_a, dt_a)
        out += [
                f"![deviator and volumetric strain against axial strain]({rel}/laboratory_confined_curves.png)", "",
                f"![failure envelope and Mohr circles]({rel}/laboratory_envelope.png)", ""]
        b_runs = [r for n, r in runs.items() if re.fullmatch(r"confined_p50000_b_seed\d+", n)]
        b50 = _spread([failure_of(r)[1] + 50e3 for r in b_runs if failure_of(r)])
        a50 = next((failure[n][1] + p for p, n in peaked if p == 50e3), None)
        if b50 is not None:
            out += [f"Case B at p = 50 kPa: sigma_1 at the first failure {_fmt_spread(b50)}"
                    + (f", {b50[0] / a50:.3f} of case A's {a50 / 1e3:.1f} kPa" if a50 else "")
                    + (f" (at p = 0: {ucs_b[0] / ucs_a:.3f})" if ucs_b and ucs_a else "") + ".", ""]

    nus = [(n, _lab(r).get("poissons_ratio")) for n, r in runs.items()
           if _lab(r).get("poissons_ratio") is not None and not re.search(r"_b_seed", n)]
    if nus:
        vals = [v for _, v in nus]
        nub = _spread(_seeds(runs, "confined_p0", "poissons_ratio"))
        out += ["### Poisson's ratio", "",
                f"From the elastic part of each run (minus the slope of the mean lateral strain against the axial "
                f"strain over the modulus fit's rows): {min(vals):.4f} to {max(vals):.4f}: "
                + "; ".join(f"{'p = %.0f kPa' % (confined_pressure(n) / 1e3) if confined_pressure(n) is not None else n.replace('_', ' ')} {v:.4f}" for n, v in
                            sorted(nus, key=lambda x: (confined_pressure(x[0]) is None, confined_pressure(x[0]) or 0)))
                + (f"; case B at p = 0: {nub[0]:.4f} +- {nub[1]:.4f} ({nub[2]} seeds)" if nub else "") + ". "
                "Rocks give 0.1-0.35. The lattice's bulk has Poisson's ratio exactly 0 with the paper's kn = ks "
                "(C12 = a^2 (kn - ks) / 2V = 0; MODEL.md, verification/18): what the sample shows comes from its "
                "free surfaces and the platens alone. A bonded-sphere model reaches rock-like values only with "
                "ks < kn (C12 > 0).", ""]
    moduli = [(n, _lab(r).get("modulus_pa")) for n, r in runs.items() if n in ("confined_p0", "tension")]
    if moduli:
        out += ["Moduli (10-50% of the peak): " + ", ".join(f"{n} {m / 1e6:.2f} MPa" for n, m in moduli if m) +
                " (the bulk lattice's E = C11 = 28.3 MPa; the block's surfaces soften it).", ""]

    pics = ["confined_p0", series[-1][1] if series else "", "tension", "tension_b_seed1", "brazilian"]
    if _figure_fractures(runs, pics, os.path.join(figdir, "laboratory_fractures.png")):
        out += ["### Fractures", "",
                "The broken bonds' midpoints from the start to the end of the first failure's drop (the first row below half "
                "its peak, or under confinement the lowest stress before the sample climbs back), "
                "projected on the x-z plane (the loading axis up) from the block's central slab (|y - y_c| < 0.2 m) "
                "or the whole disc, coloured by the order in which they broke (of at most 6000 kept per run, evenly "
                "taken): the unconfined block, the most confined one, direct tension (case A, whose uniform stress "
                "breaks every layer at once, and case B seed 1, whose weak bonds localise it), and the Brazilian disc "
                "(its face; the platens press at the top and bottom).", "",
                f"![broken bonds]({rel}/laboratory_fractures.png)", ""]
        if bz is not None and len(bz["breaks"]):
            b = bz["breaks"]
            s = bz["summary"]
            cx = np.median(b[:, 1])
            band = np.mean(np.abs(b[:, 1] - cx) < 0.2)
            out += [f"Brazilian disc: {len(b)} break records shown; {band:.0%} lie within 0.2 m (a tenth of D) of the "
                    f"loaded diameter; {_break_fraction(bz):.1%} of the bonds broken at the end "
                    f"(strain {s['strain_at_peak']:.4f} at the peak load {_lab(bz)['peak_load_n'] / 1e3:.2f} kN).", ""]

    out += ["### Runs", "", "| run | status | elements | steps | peak (kPa, headline) | strain at peak | bonds broken | CPU |",
            "|---|---|---|---|---|---|---|---|"]
    def order(name):  # by test, then pressure, then draw
        m = re.fullmatch(r"([a-z]+)(?:_p(\d+))?(?:_b_seed(\d+))?", name)
        return (m.group(1), int(m.group(2) or 0), int(m.group(3) or 0)) if m else (name, 0, 0)
    for n, r in sorted(runs.items(), key=lambda x: order(x[0])):
        s = r["summary"]
        out.append(f"| {n} | {s['status']} | {s['elements']} | {s['steps']} | {s['peak_stress_pa'] / 1e3:.1f} | "
                   f"{s['strain_at_peak']:.5f} | {_break_fraction(r):.1%} | {s.get('kernel', '')} |")
    out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "laboratory")
    dest = sys.argv[2] if len(sys.argv) > 2 else "/tmp/laboratory_preview"
    os.makedirs(dest, exist_ok=True)
    text = section(data, os.path.join(dest, "figures"), "figures")
    with open(os.path.join(dest, "laboratory.md"), "w") as f:
        f.write(text)
    print(os.path.join(dest, "laboratory.md"))
