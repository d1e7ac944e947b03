"""The report's first section: one row per claim of the paper, its value under each rotation
reading, the trend with element size, and a verdict word from a stated rule.

Verdict words: *reproduced*, *partly*, *not*, *not measurable*. Each claim states its rule
(RULES); the default reading's value decides, the other readings are shown beside it."""
import math

import numpy as np

from . import convergence as cv
from . import pattern as pt

CONE = pt.PAPER_CLASS["cone-shaped"]
OBLIQUE = pt.PAPER_CLASS["oblique"]


def _rel(x, ref):
    return None if x is None or not ref else (x - ref) / ref


def band(x, ref, tol_r, tol_p):
    """reproduced within tol_r (relative), partly within tol_p, else not."""
    d = _rel(x, ref)
    if d is None:
        return "not measurable"
    return "reproduced" if abs(d) <= tol_r else "partly" if abs(d) <= tol_p else "not"


def ratio_verdict(m, sd, n, target, tol=0.03):
    """reproduced when the mean over the draws is within tol of the paper's ratio; partly when
    B is weaker than A by at least half the paper's weakening, beyond two standard errors of the
    mean; else not."""
    if m is None:
        return "not measurable"
    if abs(m - target) <= tol:
        return "reproduced"
    se = sd / math.sqrt(n) if sd is not None and n > 1 else 0.0
    return "partly" if 1.0 - m >= 0.5 * (1.0 - target) and m + 2 * se < 1.0 else "not"


def trend(conv, case, get, fmt):
    """The default reading's value at each element size (reports/convergence/), in words."""
    if case not in conv:
        return "not run"
    vals = cv.size_values(conv[case], get)
    if len(vals) < 2:
        return "one size"
    cells = [f"r0/{round(1 / h)}: {fmt(m, 3)}" if round(1 / h) > 1 else f"r0: {fmt(m, 3)}" for h, m, *_ in vals]
    d = [b[1] - a[1] for a, b in zip(vals, vals[1:])]  # in order of falling h
    word = ("rises as h falls" if all(x > 0 for x in d) else "falls as h falls" if all(x < 0 for x in d)
            else "not monotone")
    return word + " (" + ", ".join(cells) + ")"


def stage_class(d, label):
    s = next((x for x in (d or {}).get("stages", []) if x["stage"] == label), None)
    return s["class"] if s else None


def build(A, B, FA, FB, readings, conv, paper, fmt):
    """[(claim, paper, {reading: text}, trend, verdict, rule)]."""
    pv = paper["values"]
    names = [r for r in readings]
    rows = []
    E_paper = pv["youngs_modulus_pa"]["value"]

    def per(fn):
        return {r: fn(x) for r, x in readings.items()}

    def a_val(key):
        return lambda x: fmt(x["a"][key]) if x["a"] and x["a"].get(key) is not None else "n/a"

    def b_mean(key):
        return lambda x: (fmt(x[key][0], 3) + (f" +- {fmt(x[key][1], 2)}" if x[key][1] else "")
                          if x[key][0] is not None else "n/a")

    dA, dB = A.defs["wall_gap/envelope"], B.defs["wall_gap/envelope"]
    # 1. modulus
    rows.append(("Young's modulus (Pa)", fmt(E_paper) + " (Table 2: its input, ks / r0)",
                 per(a_val("youngs_modulus_pa")),
                 trend(conv, "case_a", cv.QUANTITIES[0][2], fmt), band(dA["E"], E_paper, 0.10, 0.30),
                 "within 10% reproduced, 30% partly"))
    # 2. peak, order and against E x drop strain
    pk = dA["peak"]
    rows.append(("peak stress, A (Pa)", "order 1e5", per(a_val("peak_stress_pa")),
                 trend(conv, "case_a", cv.QUANTITIES[1][2], fmt),
                 ("reproduced" if pk and 0.5 <= pk / 1e5 <= 2 else "partly" if pk and 0.2 <= pk / 1e5 <= 5 else "not"),
                 "within a factor 2 of 1e5 Pa reproduced, 5 partly"))
    linear = E_paper * pv["strain_at_drop_a"]["value"]
    rows.append(("peak stress A against the paper's E x its drop strain (Pa)", f"{fmt(linear)} (elastic to the drop)",
                 per(a_val("peak_stress_pa")), "", band(pk, linear, 0.10, 0.30), "within 10% reproduced, 30% partly"))
    # 3. drop strains and the ratios over the draws
    rows.append(("strain at drop, A", f"~ {pv['strain_at_drop_a']['value']}", per(a_val("strain_at_drop")),
                 trend(conv, "case_a", cv.QUANTITIES[3][2], fmt),
                 band(dA["drop"], pv["strain_at_drop_a"]["value"], 0.05, 0.20), "within 5% reproduced, 20% partly"))
    drop_b = readings.get("held_while_bonded", {}).get("drop_b", (None,))[0] if readings else None
    drop_b = drop_b if drop_b is not None else dB["drop"]
    rows.append(("strain at drop, B (mean over draws)", f"~ {pv['strain_at_drop_b']['value']}", per(b_mean("drop_b")),
                 trend(conv, "case_b", cv.QUANTITIES[3][2], fmt),
                 band(drop_b, pv["strain_at_drop_b"]["value"], 0.05, 0.20), "within 5% reproduced, 20% partly"))
    held = readings.get("held_while_bonded")
    ratio_b = held["ratio"] if held else (B.defs["wall_gap/envelope"]["peak"] / pk, None, 1)
    rows.append(("strength B/A (mean over draws)", "~ 0.90 ('about ten percents smaller')", per(b_mean("ratio")),
                 _ratio_trend(conv, fmt), ratio_verdict(*ratio_b, 0.90),
                 "mean over the draws within 0.03 of 0.90 reproduced; B weaker than A by half the paper's 10% or more (beyond two standard errors) partly"))
    dr = held["drop_ratio"] if held else (None, None, 0)
    target = pv["strain_at_drop_b"]["value"] / pv["strain_at_drop_a"]["value"]
    rows.append(("drop strain B/A (mean over draws)", f"{target:.3f} (0.00492 / 0.00572)", per(b_mean("drop_ratio")), "",
                 ratio_verdict(*dr, target), "as strength B/A, about 0.860"))
    # 4. cracking from both corners within 0.05 s (A)
    a5 = next((s for s in (held["a"] if held and held["a"] else {"stages": []})["stages"]
               if s["stage"] == "5% of breaks"), None)

    def ends(x):
        s = next((s for s in (x["a"] or {}).get("stages", []) if s["stage"] == "5% of breaks"), None) if x["a"] else None
        dur = x["a"].get("cracking_duration_s") if x["a"] else None
        if not s or s["thirds"][0] is None:
            return "n/a"
        return f"bottom/top thirds {s['thirds'][0]:.2f}/{s['thirds'][2]:.2f} of the first 5%; 90% of breaks in {fmt(dur, 2)} s"
    both = a5 and a5["thirds"][0] is not None and min(a5["thirds"][0], a5["thirds"][2]) >= 0.3
    fast = held and held["a"] and held["a"].get("cracking_duration_s") is not None and held["a"]["cracking_duration_s"] < 0.05
    rows.append(("A: cracking starts at both the upper and lower corners, within 0.05 s", "Sec. 4.1, Fig. 4(a)",
                 per(ends), "", "reproduced" if both and fast else "partly" if both or fast else "not",
                 "both end thirds hold >= 30% of the first 5% of breaks, and the central 90% of all breaks take < 0.05 s: "
                 "both reproduced, one partly"))
    # 5. patterns
    def cls_a(x):
        return " / ".join(f"{stage_class(x['a'], s)}" for s in ("5% of breaks", "20% of breaks")) if x["a"] else "n/a"

    def cls_b(x):
        c = x["classes_b"].get("20% of breaks", {})
        return ", ".join(f"{k} {v}/{x['n_b']}" for k, v in sorted(c.items(), key=lambda kv: -kv[1])) or "n/a"
    ca = [stage_class(held["a"], s) in CONE for s in ("5% of breaks", "20% of breaks")] if held and held["a"] else []
    rows.append(("A: cone-shaped fracture zone", "Figs. 3(a), 4(a)", per(cls_a), _class_trend(conv, "case_a"),
                 "reproduced" if ca and all(ca) else "partly" if any(ca) else "not",
                 "the pattern class (section 4.1) at 5% and 20% of the breaks is a cone or two end cones: both "
                 "reproduced, one partly"))
    nb = held["n_b"] if held else 0
    ob = sum(v for k, v in held["classes_b"].get("20% of breaks", {}).items() if k in OBLIQUE) if held else 0
    rows.append(("B: oblique fault, major and sub faults", "Figs. 3(b), 4(b)", per(cls_b), _class_trend(conv, "case_b"),
                 "reproduced" if nb and ob > nb / 2 else "partly" if ob else "not",
                 "class at 20% of the breaks an oblique plane or crossing planes: in most draws reproduced, in some partly"))
    # 6. first failures at weak bonds, then a corner (B, main run)
    fb = FB.first_breaks(B.run.material("cohesion", 127.0)) if FB else None
    txt = (f"{fb['weak_share_first']:.0%} of the first {fb['first']} breaks weak; {fb['corner_share']:.0%} of the first "
           f"5% of the other breaks at corners ({fb['corner_sites']:.0%} of the sites)") if fb else "n/a"
    ok1 = fb and fb["weak_share_first"] >= 0.5
    ok2 = fb and fb["corner_share"] >= 2 * fb["corner_sites"]
    rows.append(("B: first failures at the weak bonds, then the major fracture from a corner", "Sec. 4.1",
                 {r: (txt if r == "held_while_bonded" else "not measured") for r in names}, "",
                 "reproduced" if ok1 and ok2 else "partly" if ok1 or ok2 else "not",
                 "half of the first 20 breaks weak, and the first 5% of the other breaks at corner sites at twice "
                 "their share of the sites: both reproduced, one partly"))
    # 7. stress at corners, released by the drop (A, main run)
    cs = FA.corner_stress() if FA else None
    txt = (f"corner / mean normal force {cs['corner_over_mean']:.2f} before the peak; mean after / before the drop "
           f"{cs.get('after_over_before', float('nan')):.2f}") if cs else "n/a"
    okc = cs and cs["corner_over_mean"] >= 1.2
    okr = cs and cs.get("after_over_before") is not None and cs["after_over_before"] <= 0.2
    rows.append(("A: stress concentrates at the corners before the peak and is released by the drop", "Sec. 4.2, Fig. 5(a)",
                 {r: (txt if r == "held_while_bonded" else "not measured") for r in names}, "",
                 "reproduced" if okc and okr else "partly" if okc or okr else "not",
                 "corner elements carry 1.2 times the mean normal force, and the mean falls below 0.2 of itself: "
                 "both reproduced, one partly"))
    # 8. units (Fig. 3)
    rows.append(("A: the block splits into units (Fig. 3: units of more than four elements)", "Fig. 3(a)",
                 per(lambda x: (f"{x['units_a']} unit{'s' if x['units_a'] != 1 else ''}, largest {fmt(x['largest_a'], 2)}" if x["a"] else "n/a")),
                 trend(conv, "case_a", cv.QUANTITIES[7][2], fmt),
                 "reproduced" if held and held["units_a"] and held["units_a"] >= 10 and held["largest_a"] < 0.5
                 else "partly" if held and held["units_a"] and held["units_a"] >= 3 else "not",
                 "at the end of the drop at least 10 units and none holding half of the block reproduced; 3 units partly"))
    # 9. rotation
    ra, rb = (FA.rotation() if FA else None), (FB.rotation() if FB else None)

    def rot_txt(r):
        if r is None or r["p99_free"] is None:
            return "n/a"
        return f"p99 {r['p99_free']:.1f}, max {r['max_free']:.1f}"
    p99 = max((r["p99_free"] or 0) for r in (ra, rb) if r) if (ra or rb) else None
    mx = max((r["max_all"] or 0) for r in (ra, rb) if r) if (ra or rb) else None
    rows.append(("largest rotation 20-30 degrees during the drop", "Sec. 4.2, Fig. 6",
                 {r: (f"A {rot_txt(ra)}; B {rot_txt(rb)}" if r == "held_while_bonded" else
                      f"max A {fmt(x['rot_a'], 3)}, B {fmt(x['rot_b'][0], 3)}") for r, x in readings.items()},
                 trend(conv, "case_a", cv.QUANTITIES[6][2], fmt),
                 "not measurable" if p99 is None else "reproduced" if 20 <= p99 <= 30 else
                 "partly" if mx and 20 <= mx <= 30 else "not",
                 "the 99th percentile of |phi| among the free elements, peak to end of drop, in 20-30 reproduced; "
                 "only the single largest partly"))
    on = FA.opposite_neighbours() if FA else None
    rows.append(("neighbouring elements turn in opposite senses", "Sec. 4.2, Fig. 6",
                 {r: (f"{on[0]:.0%} of {on[1]} turned neighbour pairs (A)" if on else "too few turned pairs") if
                  r == "held_while_bonded" else "not measured" for r in names}, "",
                 "not measurable" if not on else "reproduced" if on[0] > 0.5 else "not",
                 "more than half of the neighbouring free pairs turned by > 1 degree about x turn in opposite senses"))
    # 10. stress-rotation correlation among free elements
    def rho_txt(F):
        c = [x for x in (F.correlation() if F else []) if x[1] is not None]
        return (float(np.median([x[1] for x in c])), len(c)) if c else None
    ca_, cb_ = rho_txt(FA), rho_txt(FB)
    med = [x[0] for x in (ca_, cb_) if x]
    rows.append(("inner stress and rotation negatively correlated during fracturing", "Abstract, Sec. 5",
                 {r: (("A rho " + (f"{ca_[0]:+.2f}" if ca_ else "n/a") + ", B rho " + (f"{cb_[0]:+.2f}" if cb_ else "n/a")
                       + " (free elements)") if r == "held_while_bonded" else "not measured") for r in names}, "",
                 "not measurable" if not med else "reproduced" if max(med) <= -0.1 else "partly" if min(med) <= -0.1 else "not",
                 "median Spearman rho of normal force against |phi| among free elements over the drop's snapshots "
                 "<= -0.1 in A and B reproduced, in one partly"))
    # 11. friction line after cracking, more so in B
    sa, sb = (FA.sliding_share("after the drop") if FA else None), (FB.sliding_share("after the drop") if FB else None)
    rows.append(("fs on the friction line after cracking, more so in B", "Sec. 4.2, Fig. 7",
                 {r: (f"A {sa[0]:.0%}, B {sb[0]:.0%} of contacts sliding" if sa and sb else "n/a")
                  if r == "held_while_bonded" else "not measured" for r in names}, "",
                 "not measurable" if not (sa and sb) else "reproduced" if sb[0] > sa[0] and sa[0] >= 0.5
                 else "partly" if max(sa[0], sb[0]) >= 0.5 else "not",
                 "at the end of the drop, at least half of A's contacts have |fs| >= 0.9 mu fn and B more: reproduced"))
    return [r + (SHORT[r[0]],) for r in rows]


def _ratio_trend(conv, fmt):
    if "case_a" not in conv or "case_b" not in conv:
        return ""
    a = {round(h, 9): m for h, m, *_ in cv.size_values(conv["case_a"], cv.QUANTITIES[1][2])}
    cells = []
    for h, m, *_ in cv.size_values(conv["case_b"], cv.QUANTITIES[1][2]):
        if round(h, 9) in a:
            k = round(1 / h)
            cells.append(f"{'r0' if k == 1 else f'r0/{k}'}: {fmt(m / a[round(h, 9)], 3)}")
    return ", ".join(cells)


def _class_trend(conv, case):
    if case not in conv:
        return ""
    cells = []
    for k in sorted(conv[case]):
        d = conv[case][k][0]
        s = next((x for x in d["stages"] if x["stage"] == "20% of breaks"), None)
        if s and s.get("surface"):
            cells.append(f"{'r0' if k == 1 else f'r0/{k}'}: {s['surface']}")
    return "band surface at 20%: " + ", ".join(cells) if cells else ""


SHORT = {
    "Young's modulus (Pa)": "the modulus",
    "peak stress, A (Pa)": "the peak's order of magnitude",
    "peak stress A against the paper's E x its drop strain (Pa)": "the peak against the paper's elastic line",
    "strain at drop, A": "A's drop strain",
    "strain at drop, B (mean over draws)": "B's drop strain",
    "strength B/A (mean over draws)": "B's weakening",
    "drop strain B/A (mean over draws)": "B's earlier drop",
    "A: cracking starts at both the upper and lower corners, within 0.05 s": "A's cracking from both ends within 0.05 s",
    "A: cone-shaped fracture zone": "A's cones",
    "B: oblique fault, major and sub faults": "B's oblique fault",
    "B: first failures at the weak bonds, then the major fracture from a corner": "B's first breaks at weak bonds, then a corner",
    "A: stress concentrates at the corners before the peak and is released by the drop": "stress at the corners and its release",
    "A: the block splits into units (Fig. 3: units of more than four elements)": "the units of Fig. 3",
    "largest rotation 20-30 degrees during the drop": "rotations of 20-30 degrees",
    "neighbouring elements turn in opposite senses": "neighbours turning opposite ways",
    "inner stress and rotation negatively correlated during fracturing": "the stress-rotation correlation",
    "fs on the friction line after cracking, more so in B": "shear on the friction line",
}


def counts(rows):
    c = {}
    for r in rows:
        c[r[4]] = c.get(r[4], 0) + 1
    return c
