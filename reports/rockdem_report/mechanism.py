"""Report section: why the weak bonds of case B weaken the block under one reading of
constrained rotation and not under another (the mechanism study).

Reads reports/mechanism/mechanism.json (made from run folders by
reports/mechanism/make_mechanism.py) and writes its figures into `figdir`. `section(data_dir,
figdir, rel)` returns the section's markdown, its figures referenced as rel + '/name.png'.
Run as a script it writes a preview: python3 -m rockdem_report.mechanism [DATA_DIR] [OUT_DIR].
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

READING = {"none": "none", "held": "held_while_bonded", "bm": "bond_moment"}
ORDER = ("b_none", "b_held", "b_bm", "a_none", "a_held", "a_bm")
COLOR = {"none": "tab:red", "held": "tab:blue", "bm": "tab:green"}
DPI = 110


def load(data_dir):
    d = json.loads((Path(data_dir) / "mechanism.json").read_text())
    return {k: d[k] for k in ORDER if k in d}


def _reading(label):
    return label.split("_", 1)[1]


def _name(label):
    return f"{label[0].upper()}, `{READING[_reading(label)]}`"


def last_before_peak(run):
    snaps = [s for s in run["snapshots"] if s["before_peak"]]
    return snaps[-1] if snaps else None


def neighbour_excess(snap):
    """Utilisation of the intact normal bonds within 2 r0 of a broken weak bond over that of
    all intact normal bonds, minus 1 (None without broken weak bonds)."""
    u = snap["utilisation"]
    if not u["near_broken_weak_mean"]:
        return None
    return u["near_broken_weak_mean"] / u["normal_mean"] - 1.0


def fig_breaks(runs, path):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=False)
    for ax, case in zip(axes, "ba"):
        for label, r in runs.items():
            if label[0] != case:
                continue
            x = 1e3 * np.asarray(r["curve"]["strain"])
            c = COLOR[_reading(label)]
            ax.plot(x, r["curve"]["normal"], color=c, label=f"{READING[_reading(label)]}: normal bonds")
            if r["weak_bonds"]:
                ax.plot(x, r["curve"]["weak"], color=c, ls="--", label=f"{READING[_reading(label)]}: weak bonds")
            ax.axvline(1e3 * r["strain_at_peak"], color=c, lw=0.8, ls=":")
        ax.set_yscale("symlog", linthresh=10)
        ax.set_ylim(bottom=0)
        ax.set_xlim(0, 7)
        ax.set_xlabel("strain (1e-3); dotted: the peak")
        ax.set_ylabel("bonds broken")
        ax.set_title(f"case {case.upper()}")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_neighbours(runs, path):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for label, r in runs.items():
        if label[0] != "b":
            continue
        c = COLOR[_reading(label)]
        snaps = [s for s in r["snapshots"] if s["before_peak"]]
        x = [1e3 * s["strain"] for s in snaps]
        for get, style, what in ((neighbour_excess, "o-", "mean"), (p99_excess, "s--", "99th percentile")):
            ex = [get(s) for s in snaps]
            axes[0].plot([a for a, e in zip(x, ex) if e is not None], [100 * e for e in ex if e is not None],
                         style, color=c, label=f"{READING[_reading(label)]}: {what}")
        rb = [s["rotation_deg"]["broken_weak_elements_mean"] for s in snaps]
        ra = [s["rotation_deg"]["all_mean"] for s in snaps]
        axes[1].plot([a for a, v in zip(x, rb) if v is not None], [v for v in rb if v is not None], "o-", color=c,
                     label=f"{READING[_reading(label)]}: elements of broken weak bonds")
        axes[1].plot(x, ra, "x:", color=c, label=f"{READING[_reading(label)]}: all elements")
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].set_xlabel("strain (1e-3), snapshots up to the peak")
    axes[0].set_ylabel("excess utilisation near broken weak bonds (%)")
    axes[0].set_xlim(0, 7)
    axes[1].set_xlim(0, 7)
    axes[0].set_title("B: load on the normal bonds within 2 r0")
    axes[0].legend(fontsize=7)
    axes[1].set_yscale("log")
    axes[1].set_xlabel("strain (1e-3), snapshots up to the peak")
    axes[1].set_ylabel("mean |phi| (deg)")
    axes[1].set_title("B: rotation")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def _f(x, fmt="{:.3g}"):
    return "-" if x is None else fmt.format(x)


def table(runs):
    rows = ["| run | peak (kPa) | strain at peak | first 50 breaks: weak | breaks before the peak (weak) | "
            "weak bonds broken by the peak | breaks near a broken weak bond, 2 r0 / 4 r0 (x uniform) | "
            "excess utilisation of its neighbours, last snapshot before the peak | mean rotation at broken weak bonds (deg) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for label, r in runs.items():
        pre = r["pre_peak"]
        first_weak = sum(b["weak"] for b in r["first_breaks"])
        sp = r["spread"]["weak" if r["weak_bonds"] else "first 20"]["within"]
        s = last_before_peak(r)
        ex = neighbour_excess(s) if s else None
        rot = s["rotation_deg"]["broken_weak_elements_mean"] if s else None
        rows.append(
            f"| {_name(label)} | {r['peak_stress_pa'] / 1e3:.1f} | {r['strain_at_peak']:.5f} | "
            f"{first_weak if r['weak_bonds'] else '-'} / {len(r['first_breaks'])} | {pre['breaks']} ({pre['weak']}) | "
            f"{_f(pre['weak_broken_share_of_weak'] if r['weak_bonds'] else None, '{:.0%}')} | "
            f"{_f(sp['2']['mean'], '{:.2f}')} ({_f(sp['2']['ratio'], '{:.1f}')}) / {_f(sp['4']['mean'], '{:.2f}')} "
            f"({_f(sp['4']['ratio'], '{:.1f}')}) | {_f(None if ex is None else 100 * ex, '{:+.1f}%')} | "
            f"{_f(rot, '{:.3f}')} |")
    return "\n".join(rows)


def section(data_dir, figdir, rel):
    runs = load(data_dir)
    figdir = Path(figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    fig_breaks(runs, figdir / "mechanism_breaks.png")
    fig_neighbours(runs, figdir / "mechanism_neighbours.png")
    out = []
    out.append(
        "Case B under each reading of constrained rotation (the same weak-bond draw, seed 2002: "
        f"{next(iter(runs.values()))['weak_bonds']} weak bonds of {next(iter(runs.values()))['bonds']}), "
        "and case A for reference, from runs with snapshots before the peak "
        "(reports/mechanism/README.md; the data: reports/mechanism/mechanism.json, made by "
        "reports/mechanism/make_mechanism.py). *Breaks near a broken weak bond*: the other bonds "
        "broken before the peak whose t = 0 midpoints lie within 2 r0 or 4 r0 of the weak bond's, "
        "and in brackets that count over the one the same number of breaks spread evenly over "
        "the bonds would give (for A: around its first 20 breaks). *Utilisation* of an intact bond: "
        "(|fs| - mu fn) / c of its own cohesion (eq. 12: it fails at 1); the excess is that of "
        "the normal bonds within 2 r0 of a broken weak bond over that of all normal bonds.")
    out += ["", table(runs), ""]
    out.append(f"![breaks]({rel}/mechanism_breaks.png)")
    out.append("")
    out.append("*Bonds broken against strain, weak (dashed) and normal (solid), for each reading; the "
               "dotted lines are the peaks.*")
    out.append("")
    out.append(f"![neighbours]({rel}/mechanism_neighbours.png)")
    out.append("")
    out.append("*Case B at the snapshots before the peak: left, how much more loaded (utilisation, mean "
               "and 99th percentile) the intact normal bonds within 2 r0 of a broken weak bond are than all "
               "intact normal bonds; right, the mean rotation of the elements of the broken weak bonds and of "
               "all elements (held elements do not turn: `held_while_bonded`'s elements of broken weak bonds "
               "stay at 0 and are off the log scale).*")
    out.append("")
    out.append(findings(runs))
    return "\n".join(out) + "\n"


def findings(runs):
    """The section's reading of the numbers, each quoted from the data."""
    lines = ["### 6.1 What the numbers say", ""]
    b = {_reading(k): v for k, v in runs.items() if k[0] == "b"}
    a = {_reading(k): v for k, v in runs.items() if k[0] == "a"}
    for rd, r in b.items():
        pre, npb = r["pre_peak"], r["normal_pre_peak_breaks"]
        s = last_before_peak(r)
        ex, ex99 = neighbour_excess(s), p99_excess(s)
        ratio = f", B/A {r['peak_stress_pa'] / a[rd]['peak_stress_pa']:.3f}" if rd in a else ""
        sp = r["spread"]["weak"]["within"]
        cs = [x["cohesion_share"] for x in r["first_breaks"] if x["weak"]]
        lines.append(
            f"* **B, `{READING[rd]}`** (peak {r['peak_stress_pa'] / 1e3:.1f} kPa at e = {r['strain_at_peak']:.5f}{ratio}): "
            f"the first {len(r['first_breaks'])} breaks include {sum(x['weak'] for x in r['first_breaks'])} weak bonds "
            f"(cohesion {min(cs):.2f} to {max(cs):.2f} c), each failing in shear at its own strength, i.e. at a load "
            f"(|fs| - mu fn) / c of {min(x['utilisation'] for x in r['first_breaks']):.2f} to "
            f"{max(x['utilisation'] for x in r['first_breaks']):.2f} of a normal bond's strength; by the peak "
            f"{pre['weak']} of the {r['weak_bonds']} weak bonds ({pre['weak_broken_share_of_weak']:.0%}) and "
            f"{npb['count']} normal bonds have broken, the first normal one at e = {_f(npb['first_strain'], '{:.5f}')}. "
            f"Those normal breaks lie a median {_f(npb['corner_distance_r0_median'], '{:.1f}')} r0 from a corner of the "
            f"block and {_f(npb['z_share_from_nearer_end_median'], '{:.2f}')} of the height from the nearer end; "
            f"{_f(npb['near_earlier_weak_break']['2'], '{:.0%}')} of them within 2 r0 and "
            f"{_f(npb['near_earlier_weak_break']['4'], '{:.0%}')} within 4 r0 of a weak bond broken before them. "
            f"Around a broken weak bond {sp['2']['mean']:.2f} other bonds have broken within 2 r0 by the peak "
            f"({sp['2']['ratio']:.2f} x an even spread), {sp['4']['mean']:.2f} within 4 r0 ({sp['4']['ratio']:.2f} x). "
            f"At the last snapshot before the peak (e = {s['strain']:.5f}) the normal bonds within 2 r0 of a broken weak "
            f"bond are {_f(None if ex is None else 100 * ex, '{:+.1f}%')} more loaded than the block's on average and "
            f"{_f(None if ex99 is None else 100 * ex99, '{:+.1f}%')} at their 99th percentile, and the elements of the "
            f"broken weak bonds have turned {_f(s['rotation_deg']['broken_weak_elements_mean'], '{:.4f}')} degrees on "
            f"average (all elements {s['rotation_deg']['all_mean']:.4f}).")
    for rd, r in a.items():
        npb = r["normal_pre_peak_breaks"]
        sp = r["spread"]["first 20"]["within"]
        lines.append(
            f"* **A, `{READING[rd]}`** (peak {r['peak_stress_pa'] / 1e3:.1f} kPa at e = {r['strain_at_peak']:.5f}): "
            f"its first break at e = {r['first_break_strain']:.5f}; {npb['count']} bonds broken by the peak, a median "
            f"{_f(npb['corner_distance_r0_median'], '{:.1f}')} r0 from a corner and "
            f"{_f(npb['z_share_from_nearer_end_median'], '{:.2f}')} of the height from the nearer end; around its "
            f"first 20 breaks {sp['2']['mean']:.2f} others within 2 r0 ({sp['2']['ratio']:.2f} x an even spread), "
            f"{sp['4']['mean']:.2f} within 4 r0 ({sp['4']['ratio']:.2f} x).")
    lines.append("")
    lines.append(mechanism_text(a, b))
    return "\n".join(lines)


def p99_excess(snap):
    u = snap["utilisation"]
    if not u["near_broken_weak_p99"]:
        return None
    return u["near_broken_weak_p99"] / u["normal_p99"] - 1.0


def mechanism_text(a, b):
    """Why, in words, with the numbers of the runs (only where the runs it compares are there)."""
    if not ("none" in b and "held" in b):
        return ""
    n, h = b["none"], b["held"]
    sn, sh = last_before_peak(n), last_before_peak(h)
    nn, nh = n["normal_pre_peak_breaks"], h["normal_pre_peak_breaks"]
    rn = sn["rotation_deg"]["broken_weak_elements_mean"] / sn["rotation_deg"]["all_mean"]
    out = [
        "**Why.** In every reading the weak bonds break first and alone: the first 50 breaks are weak "
        "bonds, each at its own strength, and by the peak about half of them have broken in every reading "
        f"({n['pre_peak']['weak']} under `none`, {h['pre_peak']['weak']} under `held_while_bonded`). So the "
        "weakening is not in how many weak bonds break but in what a broken weak bond does to its neighbours, "
        "and that depends on whether its two elements may turn.",
        "",
        f"* *Free rotation (`none`).* The elements of a broken weak bond turn {rn:.1f} times as much as the "
        "block's elements on average (with one bond gone their moments no longer balance), and a turning element "
        "gives way in the contact-point slip of its other bonds: a broken weak bond is a soft spot wider than "
        "the one bond, and its neighbours carry the load it shed: "
        f"{100 * neighbour_excess(sn):+.1f}% on average, {100 * p99_excess(sn):+.1f}% at the 99th percentile. "
        f"The first normal bonds to break (from e = {nn['first_strain']:.5f}"
        + (f", before case A's first break under the same reading at e = {a['none']['first_break_strain']:.5f}"
           if "none" in a else "") + ") do so there, inside the block "
        f"({nn['corner_distance_r0_median']:.1f} r0 from a corner, "
        f"{nn['z_share_from_nearer_end_median']:.2f} of the height from the nearer end), "
        f"{100 * nn['near_earlier_weak_break']['2']:.0f}% of them within 2 r0 and "
        f"{100 * nn['near_earlier_weak_break']['4']:.0f}% within 4 r0 of a broken weak bond; the damage "
        f"clusters around the weak bonds ({n['spread']['weak']['within']['2']['ratio']:.2f} x an even spread "
        "within 2 r0), and these clusters set off the failure of the block before its ends reach the stress at "
        f"which case A fails: B's peak is {n['peak_stress_pa'] / 1e3:.1f} kPa"
        + (f", {n['peak_stress_pa'] / a['none']['peak_stress_pa']:.3f} of A's under the same reading." if "none" in a else "."),
        f"* *Held rotation (`held_while_bonded`).* The elements of a broken weak bond do not turn at all (they "
        "keep their other bonds): the defect is one spring missing from a lattice that cannot rotate, whose "
        f"load spreads over many neighbours ({100 * neighbour_excess(sh):+.1f}% on average, "
        f"{100 * p99_excess(sh):+.1f}% at the 99th percentile), and the damage does not cluster around it "
        f"({h['spread']['weak']['within']['2']['ratio']:.2f} x an even spread within 2 r0). The normal bonds "
        f"that break before the peak (from e = {nh['first_strain']:.5f}"
        + (f", the strain of case A's first break under the same reading, {a['held']['first_break_strain']:.5f}"
           if "held" in a else "") + ") lie at the block's corners "
        f"({nh['corner_distance_r0_median']:.1f} r0 from a corner, {nh['z_share_from_nearer_end_median']:.2f} "
        f"of the height from the nearer end; only {100 * nh['near_earlier_weak_break']['2']:.0f}% within 2 r0 "
        "of a broken weak bond), where case A breaks first: B fails as A does, from the corners and ends, at "
        f"{h['peak_stress_pa'] / 1e3:.1f} kPa"
        + (f", {h['peak_stress_pa'] / a['held']['peak_stress_pa']:.3f} of A's." if "held" in a else "."),
    ]
    if "bm" in b:
        m = b["bm"]
        sm, nm = last_before_peak(m), m["normal_pre_peak_breaks"]
        rm = sm["rotation_deg"]["broken_weak_elements_mean"] / sm["rotation_deg"]["all_mean"]
        out.append(
            f"* *Bond moment (`bond_moment`).* The elements turn, but every intact bond resists their relative "
            f"turn: the elements of a broken weak bond turn {rm:.1f} times the mean, their neighbours carry "
            f"{100 * neighbour_excess(sm):+.1f}% ({100 * p99_excess(sm):+.1f}% at the 99th percentile), the damage "
            f"clusters less ({m['spread']['weak']['within']['2']['ratio']:.2f} x within 2 r0), and the normal bonds "
            f"that break before the peak lie near the ends ({nm['corner_distance_r0_median']:.1f} r0 from a corner, "
            f"{nm['z_share_from_nearer_end_median']:.2f} of the height; "
            f"{100 * nm['near_earlier_weak_break']['2']:.0f}% within 2 r0 of a broken weak bond): the bond moments "
            "restore most of the stiffness against rotation that holding gave, and with it most of the "
            "distance to A: B's peak is "
            f"{m['peak_stress_pa'] / 1e3:.1f} kPa"
            + (f", {m['peak_stress_pa'] / a['bm']['peak_stress_pa']:.3f} of A's." if "bm" in a else "."))
    out += ["", "So the weak bonds weaken the block only where a broken one lets its elements turn freely: "
            "what weakens B is the loss of rotational stiffness around a broken bond, not the broken bond. "
            "A reading that holds or resists the rotation of bonded elements (the readings under which the "
            "blocks split into units) makes a broken weak bond a point defect that the lattice bridges, and B "
            "fails nearly as A does; a reading that lets bonded elements turn freely keeps the weak bonds' "
            "weakening and loses the units. No reading here has both."]
    return "\n".join(out)


def main(argv):
    root = Path(__file__).resolve().parent.parent
    data_dir = Path(argv[1]) if len(argv) > 1 else root / "mechanism"
    out = Path(argv[2]) if len(argv) > 2 else root / "mechanism" / "preview"
    out.mkdir(parents=True, exist_ok=True)
    (out / "mechanism.md").write_text(section(data_dir, out / "figures", "figures"))
    print(out / "mechanism.md")


if __name__ == "__main__":
    main(sys.argv)
