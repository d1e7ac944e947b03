"""Figures in the manner of the paper's Figs. 3-8 (matplotlib, Agg)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

DPI = 110
LIGHT, DARK = "#a8a8a8", "#202020"


def _box(run):
    p = run.elements(run.snapshots()[0][0])["points"] if run.snapshots() else None
    lo, hi = p.min(axis=0), p.max(axis=0)
    return lo, hi


def _frame3d(ax, lo, hi, r0):
    """Wire frame of the initial sample envelope (the paper's frame boxes)."""
    a, b = lo - r0, hi + r0
    xs = [a[0], b[0]]
    ys = [a[1], b[1]]
    zs = [a[2], b[2]]
    for x in xs:
        for y in ys:
            ax.plot([x, x], [y, y], zs, color="k", lw=0.5)
    for x in xs:
        for z in zs:
            ax.plot([x, x], ys, [z, z], color="k", lw=0.5)
    for y in ys:
        for z in zs:
            ax.plot(xs, [y, y], [z, z], color="k", lw=0.5)
    ax.set_box_aspect(tuple(b - a))
    ax.set_xlim(a[0], b[0])
    ax.set_ylim(a[1], b[1])
    ax.set_zlim(a[2], b[2])
    ax.view_init(elev=12, azim=-55)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_zticks([])
    ax.set_axis_off()


def _frame2d(ax, lo, hi, r0):
    a, b = lo - r0, hi + r0
    ax.plot([a[1], b[1], b[1], a[1], a[1]], [a[2], a[2], b[2], b[2], a[2]], color="k", lw=0.5)
    ax.set_aspect("equal")
    pad = 4 * r0
    ax.set_xlim(a[1] - pad, b[1] + pad)
    ax.set_ylim(a[2] - pad, b[2] + pad)
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")


def slab_mask_points(p, lo, hi, r0):
    xm = 0.5 * (lo[0] + hi[0])
    return np.abs(p[:, 0] - xm) <= 0.75 * r0


def _lines2d(ax, seg, color="k", lw=0.5):
    if len(seg):
        ax.add_collection(LineCollection(seg[:, :, 1:3], colors=color, linewidths=lw))


def _seg_slab(seg, lo, hi, r0):
    mid = seg.mean(axis=1)
    return seg[slab_mask_points(mid, lo, hi, r0)]


# --------------------------------------------------------------------- Fig. 8

def fig_stress_strain(runs, paper, path, definitions, marks=None):
    """runs: [(label, style, curve dict)]; one panel per (strain_def, area)."""
    n = len(definitions)
    cols = 2 if n > 1 else 1
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.8 * rows), squeeze=False)
    for ax, (sd, area) in zip(axes.flat, definitions):
        for label, style, c in runs:
            ax.plot(c["strain_" + sd], c[f"stress_top_{area}_pa"] / 1e3, style, color="k", lw=1.2, label=label)
        for m_label, m_strain in (marks or []):
            ax.axvline(m_strain, color="0.5", lw=0.8, ls=":")
            ax.text(m_strain, ax.get_ylim()[1] * 0.97, m_label, rotation=90, va="top", ha="right", fontsize=7, color="0.35")
        ax.set_xlabel(f"axial strain e ({sd.replace('_', ' ')})")
        ax.set_ylabel(f"stress on the top wall (kPa, {area} area)")
        ax.set_xlim(0, max(c["strain_wall_gap"].max() for _, _, c in runs))  # same range for every definition
        ax.set_ylim(bottom=0)
        ax.legend(frameon=False, fontsize=8)
        ax.set_title(f"{sd} / {area}", fontsize=9)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


# --------------------------------------------------------------------- Figs. 5 and 6

def _sphere_panels(run, snaps, values_fn, style_fn, title, path, scale_note):
    r0 = run.radius()
    lo, hi = _box(run)
    n = len(snaps)
    fig = plt.figure(figsize=(2.3 * n, 8.2))
    for c, (k, label) in enumerate(snaps):
        el = run.elements(k)
        p = el["points"]
        size, color, sub = style_fn(values_fn(el), k)
        ax = fig.add_subplot(2, n, c + 1, projection="3d")
        order = np.argsort(p[:, 0] - p[:, 1])  # rough painter's order for the view
        ax.scatter(p[order, 0], p[order, 1], p[order, 2], s=size[order] * 0.25, c=np.asarray(color)[order],
                   depthshade=False, linewidths=0)
        _frame3d(ax, lo, hi, r0)
        ax.set_title(f"{label}\n{sub}", fontsize=8)
        s = slab_mask_points(p, lo, hi, r0)
        ax = fig.add_subplot(2, n, n + c + 1)
        ax.scatter(p[s, 1], p[s, 2], s=size[s], c=np.asarray(color)[s], linewidths=0)
        _frame2d(ax, lo, hi, r0)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_xlabel("")
        ax.set_ylabel("")
    fig.suptitle(f"{title}\n(top: whole block; bottom: central slab seen along x)\n{scale_note}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_stress_spheres(run, snaps, title, path):
    """Fig. 5: sphere radius proportional to the element's normal force (compression), one
    scale for all stages."""
    fmax = max(max(run.elements(k)["normal_force_sum"].max() for k, _ in snaps), 1e-30)
    smax = 40.0

    def style(v, k):
        f = np.clip(v, 0, None) / fmax
        return smax * f ** 2, np.full(len(v), "#303030"), f"max fn {v.max():.0f} N"

    _sphere_panels(run, snaps, lambda el: el["normal_force_sum"], style, title, path,
                   f"radius ~ normal force, common scale, {fmax:.0f} N = largest")


def fig_rotation_spheres(run, snaps, title, path):
    """Fig. 6: sphere radius proportional to |rotation about x|, light grey clockwise (negative
    phi_x seen from +x), dark grey counterclockwise; one scale for the figure, full size at the
    99th percentile of |phi_x| over all its panels (a few spinning fragments would otherwise
    set it), the largest written on each panel."""
    smax = 40.0
    m = max(float(np.percentile(np.concatenate([np.abs(run.elements(k)["rotation_x"]) for k, _ in snaps]), 99)),
            1e-30)

    def style(v, k):
        f = np.clip(np.abs(v) / m, 0, 1)
        col = np.where(v < 0, LIGHT, DARK)
        return smax * f ** 2, col, f"max |phi_x| {np.degrees(np.abs(v).max()):.3g} deg"

    _sphere_panels(run, snaps, lambda el: el["rotation_x"], style, title, path,
                   f"radius ~ |phi_x|, one scale: full size at {np.degrees(m):.2g} deg (99th percentile of all panels); "
                   "light: clockwise, dark: counterclockwise seen from +x")


# --------------------------------------------------------------------- Fig. 7

def fig_fn_fs(run, snaps, c, mu, title, path):
    n = len(snaps)
    cols = min(n, 5)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(2.8 * cols, 2.7 * rows), squeeze=False)
    fn_all = np.concatenate([run.pairs(k)["fn_n"] for k, _ in snaps])
    fs_all = np.concatenate([run.pairs(k)["fs_n"] for k, _ in snaps])
    xl = (min(fn_all.min(), -c / mu) * 1.05, max(fn_all.max(), 1.0) * 1.05)
    yl = (0, max(fs_all.max(), c) * 1.1)
    for ax, (k, label) in zip(axes.flat, snaps):
        p = run.pairs(k)
        b = p["bonded"] > 0
        ax.scatter(p["fn_n"][b], p["fs_n"][b], s=1, c="k", linewidths=0, label="bonded")
        ax.scatter(p["fn_n"][~b], p["fs_n"][~b], s=1, c="tab:red", linewidths=0, label="contact")
        x = np.linspace(-c / mu, xl[1], 50)
        ax.plot(x, c + mu * x, "k--", lw=0.8, label="fs = c + mu fn")
        x = np.linspace(0, xl[1], 50)
        ax.plot(x, mu * x, ":", color="tab:red", lw=0.8, label="fs = mu fn")
        ax.set_xlim(*xl)
        ax.set_ylim(*yl)
        ax.set_title(f"{label}\n{int(b.sum())} bonded, {int((~b).sum())} contacts", fontsize=7)
        ax.set_xlabel("fn (N)", fontsize=8)
        ax.set_ylabel("fs (N)", fontsize=8)
        ax.tick_params(labelsize=7)
    axes.flat[0].legend(fontsize=6, frameon=False, markerscale=5, loc="upper left")
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


# --------------------------------------------------------------------- sweep and convergence

def _save_panels(fig, axes, used, path):
    """A grid of panels written out, the panels past the first `used` left blank."""
    for ax in list(axes.flat)[used:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_sweep_curves(groups, ref, path):
    """One panel per ambiguity: the defaults in black, each variant in colour; A solid, B broken.
    The stress axis stops at twice the defaults' peak (unstable readings run far above it)."""
    groups = {k: v for k, v in groups.items() if k != "defaults"}
    n = max(1, len(groups))
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.6 * rows), squeeze=False)
    def curve(d):  # a run's small data (sweep.extract)
        return np.asarray(d["curve"]["strain"]), np.asarray(d["curve"]["stress_pa"]) / 1e3

    for ax, (amb, rs) in zip(axes.flat, sorted(groups.items())):
        for case, ls in (("case_a", "-"), ("case_b", "--")):
            if case in ref["runs"]:
                e, s = curve(ref["runs"][case])
                ax.plot(e, s, "k" + ls, lw=1.2, label="defaults" if case == "case_a" else None)
        for k, r in enumerate(rs):
            for case, ls in (("case_a", "-"), ("case_b", "--")):
                if case in r["runs"]:
                    e, s = curve(r["runs"][case])
                    ax.plot(e, s, ls, color=f"C{k}", lw=1.0, label=r["variant"]["name"] if case == "case_a" or "case_a" not in r["runs"] else None)
        top = max(curve(p)[1].max() for p in ref["runs"].values())
        ax.set_ylim(-0.05 * top, 2.0 * top)
        ax.set_title(amb, fontsize=9)
        ax.set_xlabel("strain (wall gap)")
        ax.set_ylabel("stress (kPa, envelope area)")
        ax.legend(fontsize=7)
    _save_panels(fig, axes, len(groups), path)


def fig_convergence(panels, path):
    """One panel per quantity against the element size h / r0 (rockdem_report/convergence.py
    _panels): each case's values +- the standard deviation of its draws, the claimed power law
    over the sizes it passes through only, the GCI band of its limit at h = 0, and the paper's
    value (dashed) or range (grey band)."""
    cols = 3
    rows = max(1, (len(panels) + cols - 1) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.9 * cols, 3.0 * rows), squeeze=False)
    for ax, pan in zip(axes.flat, panels):
        for n, s in enumerate(pan["series"]):
            ax.errorbar(s["h"], s["m"], yerr=s["sd"], fmt=s["marker"], color=s["color"], ms=5, capsize=3,
                        label=s["label"])
            if s["curve"] is not None:
                ax.plot(s["curve"][0], s["curve"][1], "-", color=s["color"], lw=1.0)
            if s["limit"] is not None:
                limit, u, q1 = s["limit"]
                x0 = 0.025 * (n - 0.5 * (len(pan["series"]) - 1))  # the cases' bands side by side
                ax.errorbar([x0], [q1], yerr=[u], fmt="none", color=s["color"], capsize=4, lw=1.4)
                ax.plot([x0], [limit], marker=s["marker"], mfc="white", color=s["color"], ms=5)
        for m in pan["paper"]:
            v = m["value"]
            if isinstance(v, list):
                ax.axhspan(v[0], v[1], color="0.6", alpha=0.25, lw=0, label=m["label"])
            else:
                ax.axhline(v, color=m["color"], ls=":" if "order of" in m["label"] else "--", lw=1.0, label=m["label"])
        if pan["log"]:
            ax.set_yscale("log")
        ax.set_title(pan["title"], fontsize=10)
        ax.set_xlim(-0.06, 1.06)
        ax.set_xlabel("h / r0", fontsize=9)
        ax.tick_params(labelsize=8)
        ax.legend(fontsize=7, frameon=False)
    _save_panels(fig, axes, len(panels), path)


def fig_convergence_maps(runs, path, paper=None):
    """Per case (rows) and element size (columns): the damage map at the end of the drop (the
    share of bonds broken in a vertical section, rockdem_report/convergence.py damage_map), and
    in the last column the stress-strain curves of every size, with the paper's drop strain of the
    case (dashed) and the order of its peak (dotted) where `paper` gives them ({"peak_pa": x,
    "drop": {case: strain}})."""
    cases = sorted(runs)
    ks = sorted({k for c in runs.values() for k in c})
    fig, axes = plt.subplots(len(cases), len(ks) + 1, figsize=(2.1 * len(ks) + 4.5, 4.6 * len(cases)),
                             squeeze=False, gridspec_kw={"width_ratios": [1] * len(ks) + [2.2]},
                             layout="constrained")
    im = None
    for r, case in enumerate(cases):
        for c, k in enumerate(ks):
            ax = axes[r][c]
            d = next((x for x in runs[case].get(k, []) if x.get("damage_map")), None)
            ax.set_xticks([])
            if d is None:
                ax.axis("off")
                continue
            m = d["damage_map"]
            im = ax.imshow(np.array(m["broken_share"]), origin="lower", cmap="magma_r", vmin=0, vmax=1,
                           extent=m["x_range_m"] + m["z_range_m"], aspect="equal")
            ax.set_title(f"case {case.replace('case_', '').upper()}, " + (f"r0/{k}" if k > 1 else "r0"),
                         fontsize=9)
            if c:
                ax.set_yticks([])
            else:
                ax.set_ylabel("z (m)")
        ax = axes[r][-1]
        for k in ks:
            for d in runs[case].get(k, [])[:1]:
                ax.plot(d["curve"]["strain"], np.array(d["curve"]["stress_pa"]) / 1e3, lw=1.0,
                        label=f"r0/{k}" if k > 1 else "r0")
        if paper:
            if case in paper.get("drop", {}):
                ax.axvline(paper["drop"][case], color="k", ls="--", lw=0.8, label="paper's drop")
            if "peak_pa" in paper:
                ax.axhline(paper["peak_pa"] / 1e3, color="k", ls=":", lw=0.8, label="paper's peak (order)")
        ax.set_xlabel("strain (wall gap)")
        ax.set_ylabel("stress (kPa)")
        ax.legend(fontsize=8)
    if im is not None:
        fig.colorbar(im, ax=axes[-1, :len(ks)].tolist(), location="bottom", shrink=0.9,
                     label="share of bonds broken")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
