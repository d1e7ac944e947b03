"""The rotation readings side by side (cases/readings.toml): case A and case B under each value
of model.rotation_constraint, case B over the same weak-bond draws, from the small data of
reports/readings/ (rundata.py)."""
import numpy as np

from . import localisation as lo

ORDER = ("held_while_bonded", "held_until_first_break", "none", "bond_moment")
DEFAULT = "held_while_bonded"
STAGES = lo.STAGE_LABELS[:4]  # 5, 20, 50% of the breaks, end of drop


def _mean_sd(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None, 0
    a = np.array(xs, float)
    return float(a.mean()), float(a.std(ddof=1)) if len(a) > 1 else None, len(a)


def _stage(d, label):
    return next((s for s in d["stages"] if s["stage"] == label), None)


def summarise(data):
    """{reading: numbers} from {reading: {run: small data}}: A's peak and drop strain, B's over
    its draws (mean, sd, n), B/A of strength and drop strain per draw, units and classes."""
    out = {}
    for reading in [r for r in ORDER if r in data] + sorted(set(data) - set(ORDER)):
        runs = data[reading]
        a = runs.get("case_a")
        bs = [d for n, d in sorted(runs.items()) if n.startswith("case_b")]
        ok = lambda d: d and d["status"] == "completed"  # noqa: E731
        bs = [d for d in bs if ok(d)]
        x = {"reading": reading, "a": a if ok(a) else None, "b": bs, "n_b": len(bs),
             "status_a": a["status"] if a else "not run"}
        pa = x["a"]["peak_stress_pa"] if x["a"] else None
        da = x["a"]["strain_at_drop"] if x["a"] else None
        x["peak_b"] = _mean_sd([d["peak_stress_pa"] for d in bs])
        x["drop_b"] = _mean_sd([d["strain_at_drop"] for d in bs])
        x["ratio"] = _mean_sd([d["peak_stress_pa"] / pa for d in bs] if pa else [])
        x["drop_ratio"] = _mean_sd([d["strain_at_drop"] / da for d in bs if d["strain_at_drop"]] if da else [])
        x["units_b"] = _mean_sd([(_stage(d, "end of drop") or {}).get("units") for d in bs])
        x["classes_b"] = {}
        for label in STAGES:
            cls = [(_stage(d, label) or {}).get("class", "n/a") for d in bs]
            x["classes_b"][label] = {c: cls.count(c) for c in sorted(set(cls))}
        x["classes_a"] = {label: (_stage(x["a"], label) or {}).get("class", "n/a") if x["a"] else "n/a"
                          for label in STAGES}
        x["units_a"] = (_stage(x["a"], "end of drop") or {}).get("units") if x["a"] else None
        x["largest_a"] = (_stage(x["a"], "end of drop") or {}).get("largest_share") if x["a"] else None
        x["largest_b"] = _mean_sd([(_stage(d, "end of drop") or {}).get("largest_share") for d in bs])
        x["rot_a"] = x["a"]["max_rotation_drop_deg"] if x["a"] else None
        x["rot_b"] = _mean_sd([d["max_rotation_drop_deg"] for d in bs])
        x["seeds"] = sorted(d["seed"] for d in bs)
        out[reading] = x
    return out


def pm(m, sd, n, fmt, digits=4):
    if m is None:
        return "n/a"
    return fmt(m, digits) + (f" +- {fmt(sd, 2)}" if sd is not None else "") + (f" (n={n})" if n > 1 else "")


def class_text(counts, n):
    if not counts:
        return "n/a"
    items = sorted(counts.items(), key=lambda kv: -kv[1])
    return ", ".join(f"{c} {k}/{n}" for c, k in items)


def section(summary, paper, fmt, table):
    if not summary:
        return ("No readings runs (`runs/readings/` or `reports/readings/`). Produce them with\n\n"
                "    /usr/bin/python3 cases/run_sweep.py --sweep cases/readings.toml\n")
    pv = paper["values"]
    seeds = sorted({s for x in summary.values() for s in x["seeds"]})
    out = [f"Each value of `model.rotation_constraint` (lib/MODEL.md, \"Constrained rotation\") runs case A and case "
           f"B with the same weak-bond draws (`sample.weak_seed` {', '.join(map(str, seeds))}; `cases/readings.toml`), "
           "to e = 0.008 without snapshots; numbers under the paper's definitions (wall-gap strain, stress over the "
           "outer cross-section). *+-*: the standard deviation over the draws. B/A per draw: that draw's peak over "
           "A's peak under the same reading.\n"]
    rows = []
    for r, x in summary.items():
        a = x["a"]
        rows.append([f"`{r}`" + (" (default)" if r == DEFAULT else ""),
                     fmt(a["peak_stress_pa"]) if a else x["status_a"],
                     pm(*x["peak_b"], fmt),
                     pm(*x["ratio"], fmt, 3),
                     fmt(a["strain_at_drop"]) if a and a["strain_at_drop"] else "n/a",
                     pm(*x["drop_b"], fmt),
                     pm(*x["drop_ratio"], fmt, 3),
                     f"{x['units_a']} / {pm(*x['units_b'], fmt, 3)}" if a else "n/a",
                     f"{fmt(x['rot_a'], 3)} / {pm(*x['rot_b'], fmt, 3)}" if a else "n/a"])
    rows.append(["paper", "order 1e5", "order 1e5", f"~ {pv['strength_ratio_b_over_a']['value']}",
                 f"~ {pv['strain_at_drop_a']['value']}", f"~ {pv['strain_at_drop_b']['value']}",
                 f"{pv['strain_at_drop_b']['value'] / pv['strain_at_drop_a']['value']:.3f}",
                 "units (Fig. 3)", "20-30"])
    out.append(table(["reading", "peak A (Pa)", "peak B (Pa)", "B/A strength", "drop A", "drop B",
                      "B/A drop strain", "units > 4 at end of drop, A / B", "largest rotation in the drop (deg), A / B"],
                     rows))
    out.append("\nThe pattern class (section 4.1) of the breaks up to each stage: A, and B as counts over its draws.\n")
    rows = []
    for r, x in summary.items():
        rows.append([f"`{r}`", "A"] + [x["classes_a"][s] for s in STAGES])
        rows.append([f"`{r}`", "B"] + [class_text(x["classes_b"][s], x["n_b"]) for s in STAGES])
    out.append(table(["reading", "case"] + list(STAGES), rows))
    return "\n".join(out)


def tradeoff_text(summary, fmt):
    """The readings' trade-off in words, from the numbers."""
    held, none = summary.get("held_while_bonded"), summary.get("none")
    if not held or not none or held["ratio"][0] is None or none["ratio"][0] is None:
        return ""
    return (f"Held rotation (`held_while_bonded`, the default) splits the block into units (A: {held['units_a']} "
            f"units of more than four elements at the end of the drop) but leaves B barely weaker than A "
            f"(B/A {fmt(held['ratio'][0], 3)} +- {fmt(held['ratio'][1], 2)}); free rotation (`none`) makes B weaker by "
            f"about the paper's ratio (B/A {fmt(none['ratio'][0], 3)} +- {fmt(none['ratio'][1], 2)}, drop strains "
            f"{fmt(none['drop_ratio'][0], 3)} against the paper's 0.860) but the block stays nearly one piece "
            f"(A: {none['units_a']} unit{'s' if none['units_a'] != 1 else ''}, the largest holding {fmt(none['largest_a'], 3)} of the elements). "
            + bond_moment_text(summary.get("bond_moment"), fmt) + "No reading tried gives both.")


def bond_moment_text(bm, fmt):
    if not bm or bm["ratio"][0] is None:
        return ""
    return (f"Bond moments (`bond_moment`: elements free, an intact bond resisting their relative rotation) split "
            f"the block too (A: {bm['units_a']} units, the largest {fmt(bm['largest_a'], 3)}) and leave B/A at "
            f"{fmt(bm['ratio'][0], 3)} +- {fmt(bm['ratio'][1], 2)}, between the two. ")
