"""Case 13's expected values (its README:
"Static agreement: the compressed block against the static spring network").
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def fcc_bonds(grid, r0):
    """The fcc block of sample.hpp by index offsets (no n^2 distance matrix): sites (a, b, c)
    r0 sqrt(2) with a + b + c even, numbered z, then y, then x; bonds i < j sorted."""
    h = r0 * math.sqrt(2)
    idx = -np.ones(grid[::-1], dtype=np.int64)            # [c, b, a]
    sites = [(a, b, c) for c in range(grid[2]) for b in range(grid[1]) for a in range(grid[0])
             if (a + b + c) % 2 == 0]
    for k, (a, b, c) in enumerate(sites):
        idx[c, b, a] = k
    bonds = set()
    for k, (a, b, c) in enumerate(sites):
        for o in [(1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)]:
            for sg in (1, -1):
                aa, bb, cc = a + sg * o[0], b + sg * o[1], c + sg * o[2]
                if 0 <= aa < grid[0] and 0 <= bb < grid[1] and 0 <= cc < grid[2]:
                    j = idx[cc, bb, aa]
                    if j > k:
                        bonds.add((k, int(j)))
    return h * np.array(sites, dtype=float), np.array(sorted(bonds))


def static_block(p, grid):
    """Linear static equilibrium of the bonded block between the walls (README of case 13),
    per unit wall-gap strain: numpy assembly in COO form and Jacobi-preconditioned conjugate
    gradients (numpy only). Energies: bond kn/2 (n.du)^2 + ks/2 |P du + r0 n x (phi_i + phi_j)|^2;
    wall contact kw/2 (u_z - w)^2 + ksw/2 |P_z (u + r0 phi x o)|^2, w = -+gap0/2."""
    r0, kn, ks = p["r0"], p["kn"], p["ks"]
    kw, ksw = p["wall_factor"] * kn, p["wall_factor"] * ks
    x, bonds = fcc_bonds(grid, r0)
    ne, nb = len(x), len(bonds)
    lo, hi = x.min(axis=0), x.max(axis=0)
    gap0 = hi[2] - lo[2] + 2 * r0
    area = (hi[0] - lo[0] + 2 * r0) * (hi[1] - lo[1] + 2 * r0)
    i, j = bonds[:, 0], bonds[:, 1]
    n = x[j] - x[i]
    n /= np.linalg.norm(n, axis=1)[:, None]
    cr = np.zeros((nb, 3, 3))                              # cr @ v = n x v
    cr[:, 0, 1], cr[:, 0, 2], cr[:, 1, 2] = -n[:, 2], n[:, 1], -n[:, 0]
    cr -= cr.transpose(0, 2, 1)
    P = np.eye(3)[None] - n[:, :, None] * n[:, None, :]
    bn = np.concatenate([-n, np.zeros((nb, 3)), n, np.zeros((nb, 3))], axis=1)      # (nb, 12)
    bs = np.concatenate([-P, r0 * cr, P, r0 * cr], axis=2)                          # (nb, 3, 12)
    kb = kn * bn[:, :, None] * bn[:, None, :] + ks * np.einsum("bki,bkj->bij", bs, bs)
    dof = np.concatenate([6 * i[:, None] + np.arange(6), 6 * j[:, None] + np.arange(6)], axis=1)
    rows = [np.repeat(dof, 12, axis=1).ravel()]
    cols = [np.tile(dof, (1, 12)).ravel()]
    vals = [kb.reshape(nb, 144).ravel()]
    f = np.zeros(6 * ne)
    top = np.nonzero(x[:, 2] > hi[2] - 1e-9 * r0)[0]
    bot = np.nonzero(x[:, 2] < lo[2] + 1e-9 * r0)[0]
    walls = [(top, +1.0, -0.5 * gap0), (bot, -1.0, +0.5 * gap0)]
    for layer, o, w in walls:
        bt = np.zeros((3, 6))                              # t = P_z (u + r0 phi x o)
        bt[0, 0] = bt[1, 1] = 1.0
        bt[0, 4], bt[1, 3] = r0 * o, -r0 * o               # (phi x o)_x = o phi_y, _y = -o phi_x
        k6 = ksw * bt.T @ bt
        k6[2, 2] += kw
        for e in layer:
            d6 = 6 * e + np.arange(6)
            rows.append(np.repeat(d6, 6))
            cols.append(np.tile(d6, 6))
            vals.append(k6.ravel())
            f[6 * e + 2] += kw * w
    rows, cols, vals = map(np.concatenate, (rows, cols, vals))
    N = 6 * ne

    def K(v):
        return np.bincount(rows, weights=vals * v[cols], minlength=N)

    diag = np.bincount(rows[rows == cols], weights=vals[rows == cols], minlength=N)
    q, r = np.zeros(N), f.copy()
    z = r / diag
    d, rz = z.copy(), r @ z
    for it in range(20000):
        Kd = K(d)
        alpha = rz / (d @ Kd)
        q += alpha * d
        r -= alpha * Kd
        if np.linalg.norm(r) < 1e-13 * np.linalg.norm(f):
            break
        z = r / diag
        rz, rz_old = r @ z, rz
        d = z + (rz / rz_old) * d
    u, phi = q.reshape(ne, 6)[:, :3], q.reshape(ne, 6)[:, 3:]
    force_top = np.sum(kw * (u[top, 2] + 0.5 * gap0))
    force_bot = np.sum(kw * (0.5 * gap0 - u[bot, 2]))
    du = u[j] - u[i]
    en = np.einsum("bk,bk->b", n, du)
    Pdu = du - en[:, None] * n
    fn = -kn * en
    fs = ks * np.linalg.norm(Pdu + r0 * np.cross(n, phi[i] + phi[j]), axis=1)
    excess = fs - p["mu"] * fn
    m = int(np.argmax(excess))
    eps_b = p["c"] / excess[m]
    # first-order bound of the linearisation on each bond's excess at the break strain:
    # A_b (turn_b + stretch_b) eps_b, A_b = (|fs| + mu |fn|) / excess (README)
    with np.errstate(divide="ignore", invalid="ignore"):
        amp = (fs + p["mu"] * np.abs(fn)) / excess
    beta = amp * (np.linalg.norm(Pdu, axis=1) + np.abs(en)) / (2 * r0) * eps_b
    return dict(elements=ne, bonds=nb, iterations=it + 1, slope=force_top / area,
                bottom_slope=force_bot / area, excess=excess, most=m, eps_b=eps_b,
                amp=amp[m], beta=beta, fn=fn, fs=fs)


def derive():
    p = dict(PAPER, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, strain_rate=1.0e-3, mu_wall=0.6,
             wall_factor=1.0, grid_full=[15, 15, 37], grid_small=[7, 7, 15], sample_every=50,
             fit_lo=0.1, fit_hi=0.5, max_strain_full=0.0065, max_strain_small=0.0085,
             control_all=0.01, control_ks=0.03, control_kw=0.03, case_a_modulus=2.147e7)
    assert abs(p["kr"] / (2 * p["r0"]) - p["ks"]) < 1e-9 * p["ks"], "energy form needs kr = 2 r0 ks"
    st = {tag: static_block(p, p["grid_" + tag]) for tag in ["full", "small"]}
    # tie set, bond by bond: b can break before the top bond m only if
    # S_b (1 + beta_b) >= S_m (1 - beta_m), beta the first-order linearisation bound (README)
    for s in st.values():
        m = s["most"]
        s["ties"] = (s["excess"] > 0) & (s["excess"] * (1 + s["beta"]) >= s["excess"][m] * (1 - s["beta"][m]))
        s["beta_set"] = float(np.max(s["beta"][s["ties"]]))
        s["tau"] = 1 - (1 - s["beta"][m]) / (1 + s["beta_set"])   # widest relative gap in the set
    qs = {}
    for tag, s in st.items():
        m, b, tau = s["most"], s["beta_set"], s["tau"]
        ties = int(np.sum(s["ties"]))
        qs[f"static_slope_{tag}"] = q(s["slope"], 1e-8, 0.0,
            f"the check's Eigen CG solve against this numpy CG solve ({s['iterations']} iterations), "
            "both to a relative residual 1e-13: solver round-off")
        qs[f"static_break_strain_{tag}"] = q(s["eps_b"], 1e-8, 0.0,
            f"c / max(|fs1| - mu fn1) of the numpy solve (bond {s['most']}: fn1 = {s['fn'][s['most']]:.5g}, "
            f"|fs1| = {s['fs'][s['most']]:.5g} N per unit strain): solver round-off")
        qs[f"tie_set_size_{tag}"] = q(ties, 0.0, 0.0,
            f"bonds with S_b (1 + beta_b) >= S_m (1 - beta_m) in the numpy solve (beta_m = "
            f"{s['beta'][m]:.4f}, largest beta in the set {b:.4f}; levels down to {1 - tau:.4f} of "
            "the max qualify): an integer")
        qs[f"slope_ratio_{tag}"] = q(1.0, 0.005, 0.0,
            "requirement: 0.5%; expected deviations are far smaller (damping offsets "
            "are constant in the fit window, wave transients decay in ~0.05 s, geometric "
            "terms O(strain) mostly cancel in the wall force)")
        qs[f"bottom_over_top_static_{tag}"] = q(1.0, 1e-9, 0.0,
            "equilibrium of the linear solve: both walls carry the same force, round-off")
        qs[f"static_residual_{tag}"] = q(0.0, 0.0, 1e-12, "|K q - f| / |f| of the CG solve: its tolerance 1e-13")
        qs[f"broke_before_max_strain_{tag}"] = q(1.0, 0.0, 0.0, "the dynamic run reaches a break")
        qs[f"first_break_in_tie_set_{tag}"] = q(1.0, 0.0, 0.0,
            "the first bond broken is in the tie set: S_b (1 + beta_b) >= S_m (1 - beta_m), beta "
            "the first-order linearisation bound A (turn + stretch) eps_b of a bond's excess (README)")
        qs[f"first_break_static_level_{tag}"] = q(1.0 - tau / 2, 0.0, tau / 2,
            f"static excess of the first broken bond over the max: in [1 - tau, 1], tau = 1 - "
            f"(1 - beta_m) / (1 + beta_max) = {tau:.4f}, the widest gap the tie set admits")
        qs[f"all_first_step_breaks_in_tie_set_{tag}"] = q(1.0, 0.0, 0.0,
            "every bond broken in the first breaking step is in the tie set (fraction)")
        qs[f"break_strain_ratio_{tag}"] = q(1.0, b, 0.0,
            f"dynamic over static first-break strain: 1 +- beta = A (turn + stretch) eps_b, the "
            f"first-order linearisation bound on a bond's excess, largest near the top: {b:.2e} "
            f"(top bond: A = {s['amp']:.2f}, beta = {s['beta'][m]:.2e}, eps_b = {s['eps_b']:.3e})")
        qs[f"excess_deviation_over_bound_{tag}"] = q(0.5, 0.0, 0.5,
            "max over bonds with >= half the top excess of |dynamic/static - 1| / beta_b at the "
            "break: in [0, 1], the bound holds bond by bond")
        qs[f"static_wall_stick_{tag}"] = q(0.5, 0.0, 0.5,
            "max |fs_w| / (mu_w fn_w) in [0, 1]: the stick solution is consistent (strain-independent)")
        qs[f"dynamic_wall_stick_{tag}"] = q(0.5, 0.0, 0.5,
            "max |fs_w| / (mu_w fn_w) of the dynamic run in [0, 1]: no wall contact slides")
        qs[f"static_wall_pressed_{tag}"] = q(1.0, 0.0, 0.0,
            "1: every end-layer wall spring of the solve is in compression (fn_w > 0)")
        qs[f"dynamic_wall_pressed_{tag}"] = q(1.0, 0.0, 0.0,
            "1: every end-layer element stays pressed on its wall (the linear model's wall is bilateral)")
        qs[f"contacts_before_break_{tag}"] = q(0.0, 0.0, 0.0,
            "no new contacts: next neighbours are 2 sqrt(2) r0 apart, far beyond the strain")
    qs["cg_vs_ldlt_small"] = q(0.0, 0.0, 1e-9, "CG to 1e-13 against the direct solve: round-off")
    qs["ldlt_min_pivot_positive_small"] = q(1.0, 0.0, 0.0, "K positive definite: the walls hold every rigid mode")
    write("13_static_agreement", p, qs)


if __name__ == "__main__":
    derive()
