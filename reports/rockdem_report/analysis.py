"""The report's computations, each testable on synthetic input (reports/tests/)."""
import math

import numpy as np


# ---------------------------------------------------------------- stress-strain curve

DROP_END_FRACTION = 0.1   # the stress drop is over at the first sample below 10% of the peak


def peak(strain, stress):
    """(index, strain, stress) of the largest stress (first one on ties)."""
    stress = np.asarray(stress, float)
    if stress.size == 0:
        return None
    k = int(np.argmax(stress))
    return k, float(np.asarray(strain)[k]), float(stress[k])


def first_below_after_peak(strain, stress, fraction):
    """(index, strain) of the first sample after the peak whose stress is below fraction*peak,
    or None when the stress never falls that far."""
    stress = np.asarray(stress, float)
    p = peak(strain, stress)
    if p is None:
        return None
    k0, _, s_pk = p
    below = np.nonzero(stress[k0:] < fraction * s_pk)[0]
    if below.size == 0:
        return None
    k = k0 + int(below[0])
    return k, float(np.asarray(strain)[k])


def strain_at_drop(strain, stress, fraction=0.5):
    """The runner's definition: first strain after the peak with stress below half the peak."""
    r = first_below_after_peak(strain, stress, fraction)
    return None if r is None else r[1]


def fit_modulus(strain, stress, lo=0.1, hi=0.5):
    """Least-squares slope (with intercept) over the pre-peak samples whose stress lies in
    [lo, hi] x peak: the runner's definition. Returns (modulus, intercept, points)."""
    strain = np.asarray(strain, float)
    stress = np.asarray(stress, float)
    p = peak(strain, stress)
    if p is None:
        return None, None, 0
    k0, _, s_pk = p
    sel = np.zeros(stress.size, bool)
    sel[: k0 + 1] = True
    sel &= (stress >= lo * s_pk) & (stress <= hi * s_pk)
    n = int(sel.sum())
    if n < 2:
        return None, None, n
    x, y = strain[sel], stress[sel]
    A = np.vstack([x, np.ones_like(x)]).T
    (slope, icpt), *_ = np.linalg.lstsq(A, y, rcond=None)
    return float(slope), float(icpt), n


def within_rel(measured, expected, rel_tol):
    return abs(measured - expected) <= rel_tol * abs(expected)


def max_in_window(x, y, x0, x1):
    """Largest y over samples with x0 <= x <= x1 (None when no sample)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    sel = (x >= x0) & (x <= x1)
    return float(y[sel].max()) if sel.any() else None


# ---------------------------------------------------------------- cracking span

def central_span(values, central=0.9):
    """(lo, hi) holding the central fraction of the values (percentiles (1-c)/2, (1+c)/2)."""
    v = np.asarray(values, float)
    if v.size == 0:
        return None
    q = 50.0 * (1.0 - central)
    lo, hi = np.percentile(v, [q, 100.0 - q])
    return float(lo), float(hi)


# ---------------------------------------------------------------- fracture pattern

def end_fractions(points, z0, z1):
    """Fractions of the points in the bottom, middle and top thirds of [z0, z1]."""
    z = (np.asarray(points, float)[:, 2] - z0) / (z1 - z0)
    n = max(1, len(z))
    return (float((z < 1 / 3).sum() / n), float(((z >= 1 / 3) & (z < 2 / 3)).sum() / n),
            float((z >= 2 / 3).sum() / n))


# ---------------------------------------------------------------- correlation

def ranks(x):
    """Ranks 1..n with ties given their mean rank."""
    x = np.asarray(x, float)
    order = np.argsort(x, kind="mergesort")
    r = np.empty(len(x), float)
    r[order] = np.arange(1, len(x) + 1)
    xs = x[order]
    i = 0
    while i < len(xs):
        j = i
        while j + 1 < len(xs) and xs[j + 1] == xs[i]:
            j += 1
        if j > i:
            r[order[i:j + 1]] = 0.5 * (i + j) + 1
        i = j + 1
    return r


def pearson(x, y):
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(x) < 3:
        return None
    x = x - x.mean()
    y = y - y.mean()
    d = math.sqrt(float((x * x).sum() * (y * y).sum()))
    return float((x * y).sum() / d) if d > 0 else None


def spearman(x, y):
    return pearson(ranks(x), ranks(y))


# ---------------------------------------------------------------- ensemble

def mean_std(values):
    v = np.asarray([x for x in values if x is not None], float)
    if v.size == 0:
        return None, None, 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size)


# ---------------------------------------------------------------- comparison with a paper value

def deviation(measured, paper):
    """Text for the deviation of measured from a paper_values.json entry."""
    if measured is None:
        return "n/a"
    kind, v = paper["kind"], paper["value"]
    if kind in ("value", "approximate"):
        return f"{100.0 * (measured - v) / v:+.1f}%"
    if kind == "order_of_magnitude":
        return f"x{measured / v:.2f} (log10 {math.log10(measured / v):+.2f})"
    if kind == "range":
        lo, hi = v
        if lo <= measured <= hi:
            return "inside"
        ref = lo if measured < lo else hi
        return f"{100.0 * (measured - ref) / ref:+.1f}% {'below' if measured < lo else 'above'} range"
    if kind == "upper_bound":
        return f"{'within' if measured <= v else 'exceeds'} (x{measured / v:.2f})"
    return "n/a"
