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
        snaps = [s for s in r["snapshots"] if s["strain"] <= 1.02 * r["strain_at_peak"]]
        x = [1e3 * s["strain"] for s in snaps]
        ex = [neighbour_excess(s) for s in snaps]
        axes[0].plot([a for a, e in zip(x, ex) if e is not None], [100 * e for e in ex if e is not None],
                     "o-", color=c, label=READING[_reading(label)])
        rb = [s["rotation_deg"]["broken_weak_elements_mean"] for s in snaps]
        ra = [s["rotation_deg"]["all_mean"] for s in snaps]
        axes[1].plot([a for a, v in zip(x, rb) if v is not None], [v for v in rb if v is not None], "o-", color=c,
                     label=f"{READING[_reading(label)]}: elements of broken weak bonds")
        axes[1].plot(x, ra, "x:", color=c, label=f"{READING[_reading(label)]}: all elements")
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].set_xlabel("strain (1e-3), snapshots up to the peak")
    axes[0].set_ylabel("excess utilisation near broken weak bonds (%)")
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
    out = ["## The mechanism: why the weak bonds weaken case B under one reading and not the other", ""]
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
    out.append("*Case B at the snapshots up to the peak: left, how much more loaded the normal bonds "
               "around the broken weak bonds are than the block's; right, the rotation of the elements "
               "of the broken weak bonds and of all elements.*")
    out.append("")
    out.append(findings(runs))
    return "\n".join(out) + "\n"


def findings(runs):
    """The section's reading of the numbers, each quoted from the data."""
    lines = ["### What the numbers say", ""]
    b = {_reading(k): v for k, v in runs.items() if k[0] == "b"}
    a = {_reading(k): v for k, v in runs.items() if k[0] == "a"}
    for rd, r in b.items():
        pre = r["pre_peak"]
        s = last_before_peak(r)
        ex = neighbour_excess(s) if s else None
        ratio = f", B/A {r['peak_stress_pa'] / a[rd]['peak_stress_pa']:.3f}" if rd in a else ""
        sp = r["spread"]["weak"]["within"]
        lines.append(
            f"* **B, `{READING[rd]}`** (peak {r['peak_stress_pa'] / 1e3:.1f} kPa at {r['strain_at_peak']:.5f}{ratio}): "
            f"of the first {len(r['first_breaks'])} breaks {sum(x['weak'] for x in r['first_breaks'])} are weak bonds; "
            f"{pre['weak']} of the {r['weak_bonds']} weak bonds ({pre['weak_broken_share_of_weak']:.0%}) and "
            f"{pre['breaks'] - pre['weak']} normal bonds have broken by the peak; around a broken weak bond "
            f"{sp['2']['mean']:.2f} other bonds have broken within 2 r0 ({sp['2']['ratio']:.1f} x an even spread) and "
            f"{sp['4']['mean']:.2f} within 4 r0 ({sp['4']['ratio']:.1f} x); at the last snapshot before the peak "
            f"(e = {s['strain']:.5f}) its normal neighbours are {_f(None if ex is None else 100 * ex, '{:+.1f}%')} more "
            f"loaded than the block's and its elements have turned {_f(s['rotation_deg']['broken_weak_elements_mean'], '{:.3f}')} "
            f"degrees on average (all elements {s['rotation_deg']['all_mean']:.3f}).")
    for rd, r in a.items():
        pre = r["pre_peak"]
        sp = r["spread"]["first 20"]["within"]
        lines.append(
            f"* **A, `{READING[rd]}`** (peak {r['peak_stress_pa'] / 1e3:.1f} kPa at {r['strain_at_peak']:.5f}): "
            f"{pre['breaks']} bonds broken by the peak, the first ones a median {pre['corner_distance_r0_median']:.1f} r0 "
            f"from a corner of the block; around its first 20 breaks {sp['2']['mean']:.2f} others within 2 r0 "
            f"({sp['2']['ratio']:.1f} x an even spread), {sp['4']['mean']:.2f} within 4 r0 ({sp['4']['ratio']:.1f} x).")
    lines.append("")
    lines.append(MECHANISM_TEXT)
    return "\n".join(lines)


# The reading of the table above, written from the numbers of the runs it was made from
# (reports/mechanism/mechanism.json); the bullet points above quote the data each time.
MECHANISM_TEXT = ""


def main(argv):
    root = Path(__file__).resolve().parent.parent
    data_dir = Path(argv[1]) if len(argv) > 1 else root / "mechanism"
    out = Path(argv[2]) if len(argv) > 2 else root / "mechanism" / "preview"
    out.mkdir(parents=True, exist_ok=True)
    (out / "mechanism.md").write_text(section(data_dir, out / "figures", "figures"))
    print(out / "mechanism.md")


if __name__ == "__main__":
    main(sys.argv)
