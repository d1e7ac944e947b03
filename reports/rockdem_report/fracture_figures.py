"""The fracture's figures in the manner of the paper's Figs. 2-4, made readable: the initial
block with its weak bonds (Fig. 2), the units and the crack density at the end of the drop
(Fig. 3), the development of the cracks by time after the peak (Fig. 4). Cracks are drawn as
the share of bonds broken per cell of a vertical section (convergence.damage_map) and as the
disconnection lines of a thin central slab, not as thousands of lines in 3-D."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import convergence as cv  # noqa: E402
from .figures import DPI, _frame2d, _frame3d, _lines2d, _seg_slab, slab_mask_points  # noqa: E402


def _damage(ax, run, pos, bonds, step, title):
    m = cv.damage_map(run, pos, bonds, step)
    im = ax.imshow(np.array(m["broken_share"]), origin="lower", cmap="magma_r", vmin=0, vmax=1,
                   extent=m["x_range_m"] + m["z_range_m"], aspect="equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("z (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    return im


def fig_initial(pos, bonds, cohesion, c, r0, path):
    """Fig. 2 analogue: the fcc block at t = 0 (case A) and case B's weak bonds, their t = 0
    midpoints coloured by the cohesion factor."""
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    weak = cohesion < c * (1 - 1e-12)
    mids = 0.5 * (pos[bonds[weak, 0]] + pos[bonds[weak, 1]])
    fig = plt.figure(figsize=(10, 6.2))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    surf = (np.isclose(pos, lo) | np.isclose(pos, hi)).any(axis=1)
    ax.scatter(pos[surf, 0], pos[surf, 1], pos[surf, 2], s=3, c="0.55", depthshade=False, linewidths=0)
    _frame3d(ax, lo, hi, r0)
    ax.set_title(f"{len(pos)} elements, {len(bonds)} bonds (fcc)\n1 : 1 : 2.5, the surface layer shown", fontsize=9)
    ax = fig.add_subplot(1, 3, 2, projection="3d")
    sc = ax.scatter(mids[:, 0], mids[:, 1], mids[:, 2], s=9, c=cohesion[weak] / c, cmap="viridis", vmin=0, vmax=1,
                    depthshade=False, linewidths=0)
    _frame3d(ax, lo, hi, r0)
    ax.set_title(f"case B: the {int(weak.sum())} weak bonds (1%)", fontsize=9)
    ax = fig.add_subplot(1, 3, 3)
    ax.scatter(mids[:, 1], mids[:, 2], s=8, c=cohesion[weak] / c, cmap="viridis", vmin=0, vmax=1, linewidths=0)
    _frame2d(ax, lo, hi, r0)
    ax.set_title("weak bonds seen along x", fontsize=9)
    fig.colorbar(sc, ax=fig.axes, location="bottom", shrink=0.5, label="cohesion / c (U[0, 1))")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_units_and_damage(run, k, step, pos, bonds, title, path):
    """Fig. 3 analogue: units of more than four elements coloured apart (whole block, and the
    central slab seen along x), and the share of bonds broken in a vertical section."""
    r0 = run.radius()
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    el = run.elements(k)
    p = el["points"]
    unit = el["unit_id"]
    cmap = plt.get_cmap("tab20")
    colors = np.where(unit[:, None] >= 0, cmap(np.mod(unit, 20)), (0.85, 0.85, 0.85, 1.0))
    fig = plt.figure(figsize=(11, 5.6), layout="constrained")
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    ax.scatter(p[:, 0], p[:, 1], p[:, 2], c=colors, s=4, depthshade=False, linewidths=0)
    _frame3d(ax, lo, hi, r0)
    ax.set_title(f"units of > 4 elements ({int(unit.max()) + 1})", fontsize=9)
    s = slab_mask_points(p, lo, hi, r0)
    ax = fig.add_subplot(1, 3, 2)
    ax.scatter(p[s, 1], p[s, 2], c=colors[s], s=14, linewidths=0)
    _frame2d(ax, lo, hi, r0)
    ax.set_title("units, central slab seen along x", fontsize=9)
    ax = fig.add_subplot(1, 3, 3)
    im = _damage(ax, run, pos, bonds, step, "share of bonds broken,\ncentral 30% of y, x-z section")
    fig.colorbar(im, ax=ax, shrink=0.6, label="share of bonds broken")
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_crack_development(run, stages, pos, bonds, title, path):
    """Fig. 4 analogue: per stage [(label, step)], the share of bonds broken in a vertical
    section (top) and the disconnection lines of the central slab, between t = 0 centres
    (bottom); at most six stages."""
    r0 = run.radius()
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    b = run.breaks
    n = len(stages)
    fig, axes = plt.subplots(2, n, figsize=(1.9 * n + 0.8, 8.0), squeeze=False, layout="constrained")
    im = None
    for c, (label, step) in enumerate(stages):
        im = _damage(axes[0][c], run, pos, bonds, step, label)
        sel = b["step"] < step
        seg = np.stack([pos[b["i"][sel].astype(int)], pos[b["j"][sel].astype(int)]], axis=1)
        ax = axes[1][c]
        _lines2d(ax, _seg_slab(seg, lo, hi, r0), lw=0.6)
        _frame2d(ax, lo, hi, r0)
        ax.set_title(f"{int(sel.sum())} broken", fontsize=8)
        for a in (axes[0][c], ax):
            a.set_xticks([])
            a.set_yticks([])
            a.set_xlabel("")
            a.set_ylabel("")
    fig.colorbar(im, ax=axes[0, :].tolist(), shrink=0.6, label="share of bonds broken")
    fig.suptitle(title + "\n(top: share of bonds broken, x-z section of the central 30% of y; bottom: disconnection "
                 "lines of the central slab |x - x_mid| < 0.75 r0 seen along x)", fontsize=9)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
