"""Case 14's expected values (its README: "Loading rate: quasi-static regime")."""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, bond_rows, fcc_sites, q, write  # noqa: E402


def axial_period(p, grid):
    """Lowest period of the block between the walls that the symmetric wall motion excites.

    Dense eigen-solve of M^-1/2 K M^-1/2 (bonds as in w_max_block, contact-point reading) with
    a normal spring kw = wall_factor kn to ground at each end-layer element (the wall
    contacts; their shear springs do not enter the axial modes). The loading shape is the
    quasi-static field u_z ~ (z - z_c); the mode with the largest mass-weighted projection on
    it is returned (its period and its share of the projection)."""
    x, bonds = fcc_sites(grid, p["r0"])
    n, r0, m0 = len(x), p["r0"], p["m0"]
    I0 = 0.4 * m0 * r0 ** 2
    K = np.zeros((6 * n, 6 * n))
    for i, j in bonds:
        bn, bs = bond_rows(x, i, j, r0)
        idx = np.r_[6 * i:6 * i + 6, 6 * j:6 * j + 6]
        K[np.ix_(idx, idx)] += p["kn"] * np.outer(bn, bn) + p["ks"] * bs.T @ bs
    z = x[:, 2]
    for e in np.nonzero((np.abs(z - z.min()) < 1e-9) | (np.abs(z - z.max()) < 1e-9))[0]:
        K[6 * e + 2, 6 * e + 2] += p["wall_factor"] * p["kn"]
    s = np.tile(np.r_[[1 / math.sqrt(m0)] * 3, [1 / math.sqrt(I0)] * 3], n)
    lam, V = np.linalg.eigh(s[:, None] * K * s[None, :])
    g = np.zeros(6 * n)
    g[2::6] = (z - 0.5 * (z.min() + z.max())) * math.sqrt(m0)
    proj = (V.T @ g) ** 2
    k = int(np.argmax(proj))
    return 2 * math.pi / math.sqrt(lam[k]), proj[k] / proj.sum(), n


def chain_axial_period(p, layers):
    """The same for the bulk as a chain of layers (one site each: mass m0, 4 bonds of axial
    stiffness (kn + ks)/2 to the next layer, kw to the wall at the ends)."""
    kl, kw = 2 * (p["kn"] + p["ks"]), p["wall_factor"] * p["kn"]
    K = np.zeros((layers, layers))
    for a in range(layers - 1):
        K[a:a + 2, a:a + 2] += kl * np.array([[1, -1], [-1, 1]])
    K[0, 0] += kw
    K[-1, -1] += kw
    lam, V = np.linalg.eigh(K / p["m0"])
    g = np.arange(layers) - (layers - 1) / 2
    k = int(np.argmax((V.T @ g) ** 2))
    return 2 * math.pi / math.sqrt(lam[k])


def derive():
    p = dict(PAPER, c=25.0, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, mu_wall=0.6, wall_factor=1.0,
             grid=[5, 5, 11], strain_rate=1.0e-3, slow_factor=0.5, fast_factor=50.0,
             drop_fraction=0.5, max_strain=0.01)
    Ta, share, n = axial_period(p, p["grid"])
    Tc_small, Tc_paper = chain_axial_period(p, p["grid"][2]), chain_axial_period(p, 37)
    w0 = math.sqrt(p["kn"] / p["m0"])
    why = (f"requirement: the quasi-static regime is a change below 2% when the rate "
           f"halves. Derived size of the rate effect (README): the wall keeps loading while the "
           f"failure's unloading wave crosses the block, delta ~ T_a / (2 t_peak) at the rate and "
           f"half that at half the rate; T_a = {Ta*1e3:.2f} ms (lowest excited period of the "
           f"{n}-element block between the walls, eigen-solve, {share:.0%} of the loading "
           f"shape), so the difference is <= T_a / (4 t_peak) = 1.3e-3 at t_peak = 1.75 s (measured); viscous "
           f"stress 2 hn / (w0 t_peak) = 2.4e-4; the start-up transient has decayed")
    # derived, for the README and the check's printout (not inputs of the run)
    p.update(axial_period=Ta, chain_axial_period=Tc_small, chain_axial_period_paper=Tc_paper)
    write("14_loading_rate", p, dict(
        peak_stress_ratio_half_over_rate=q(1.0, 0.0, 0.02, why),
        strain_at_peak_ratio_half_over_rate=q(1.0, 0.0, 0.02,
            "as the peak stress: the block is linear up to the peak, so the strain at peak "
            "moves with the stress; the viscous lag of the strain is 2 hn eps' / w0 = "
            f"{2*p['hn']*p['strain_rate']/w0:.1e}, {2*p['hn']*p['strain_rate']/w0/1.75e-3:.0e} of the strain at peak (1.75e-3)"),
    ))


if __name__ == "__main__":
    derive()
