"""Case 09's expected values (its README:
"Energy conservation of an undamped bonded fcc block").
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, bond_rows, fcc_sites, q, write  # noqa: E402


def w_max_block(p, grid):
    """Largest angular frequency of the free bonded block: dense eigen-solve of M^-1/2 K M^-1/2
    with the per-bond energy kn/2 (n.du)^2 + ks/2 |P du + r0 n x (phi_i + phi_j)|^2."""
    x, bonds = fcc_sites(grid, p["r0"])
    n, r0 = len(x), p["r0"]
    I0 = 0.4 * p["m0"] * r0 ** 2
    K = np.zeros((6 * n, 6 * n))
    for i, j in bonds:
        bn, bs = bond_rows(x, i, j, r0)
        k = p["kn"] * np.outer(bn, bn) + p["ks"] * bs.T @ bs
        idx = np.r_[6 * i:6 * i + 6, 6 * j:6 * j + 6]
        K[np.ix_(idx, idx)] += k
    s = np.tile(np.r_[[1 / math.sqrt(p["m0"])] * 3, [1 / math.sqrt(I0)] * 3], n)
    lam = np.linalg.eigvalsh(s[:, None] * K * s[None, :])
    return math.sqrt(lam.max()), n


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=2.0e-5, grid=7, steps=100000, windows=10,
             v=1.0e-3, seed=909, control_h=1.0e-4)
    w, n = w_max_block(p, [p["grid"]] * 3)
    W = p["steps"] // p["windows"]
    k = np.arange(p["windows"]) - (p["windows"] - 1) / 2
    gain = np.sum(np.abs(k)) * (p["windows"] - 1) / np.sum(k ** 2)   # fit's response to bounded errors
    band = w * p["dt"] / 2
    write("09_energy_conservation", p, dict(
        energy_fluctuation=q(band / 2, 0.0, band / 2,
            f"in [0, w_max dt / 2] = [0, {band:.3g}]: each mode's observed energy is "
            f"E_m (1 + (w_m dt/2) sin(2 theta_m n + theta_m/2)) (case 01); w_max = {w:.1f} rad/s "
            f"from the eigen-solve of the {n}-element block"),
        energy_drift=q(0.0, 0.0, gain / (2 * W),
            f"window means (W = {W} steps) deviate by <= E/(2W) (the sum of the oscillation over a "
            f"window is <= 1/sin(theta_m)); the fitted change of 10 such means is <= {gain:.3f} x that"),
    ))


if __name__ == "__main__":
    derive()
