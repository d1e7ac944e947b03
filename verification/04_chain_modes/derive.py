"""Case 04's expected values (its README:
"Three-element chain: normal and shear modes by FFT").
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def chain_modes(p):
    """Three-element chain along x: normal and shear angular frequencies (README of case 04).

    Per bond the energy is kn/2 e^2 + ks/2 s^2 with the bond matrices B (2 bonds x 3 or 6 dof):
    normal e_ij = x_j - x_i; shear s_ij = y_j - y_i - r0 (phi_z,i + phi_z,j). The non-zero
    eigenvalues of M^-1 K = M^-1 B^T k B are those of k B M^-1 B^T (2x2)."""
    m0, r0 = p["m0"], p["r0"]
    I0 = 0.4 * m0 * r0 ** 2                       # solid sphere
    Bn = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 1.0]])
    Bs = np.array([[-1.0, 1.0, 0.0, -r0, -r0, 0.0], [0.0, -1.0, 1.0, 0.0, -r0, -r0]])
    Minv_n = np.diag([1 / m0] * 3)
    Minv_s = np.diag([1 / m0] * 3 + [1 / I0] * 3)
    wn = np.sqrt(np.sort(np.linalg.eigvalsh(p["kn"] * Bn @ Minv_n @ Bn.T)))
    ws = np.sqrt(np.sort(np.linalg.eigvalsh(p["ks"] * Bs @ Minv_s @ Bs.T)))
    # the closed forms of the README: kn/m0 and 3 kn/m0; 5.5 ks/m0 and 8.5 ks/m0
    assert np.allclose(wn, np.sqrt([p["kn"] / m0, 3 * p["kn"] / m0]), rtol=1e-12)
    assert np.allclose(ws, np.sqrt([5.5 * p["ks"] / m0, 8.5 * p["ks"] / m0]), rtol=1e-12)
    # and the full generalised problem has exactly two non-zero roots each
    full = np.linalg.eigvals(Minv_s @ (p["ks"] * Bs.T @ Bs)).real
    assert np.sum(full > 1e-6 * full.max()) == 2
    return wn, ws


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-5, samples=65536, v=1.0e-3,
             peak_tol_bins=0.05)
    wn, ws = chain_modes(p)
    df = 1.0 / (p["samples"] * p["dt"])           # FFT bin, Hz
    qs = {}
    for name, w in [("normal_1", wn[0]), ("normal_2", wn[1]),
                    ("shear_y_1", ws[0]), ("shear_y_2", ws[1]),
                    ("shear_z_1", ws[0]), ("shear_z_2", ws[1])]:
        f = w / (2 * math.pi)
        lf = (w * p["dt"]) ** 2 / 24              # leapfrog frequency excess
        qs[f"freq_{name}"] = q(f, p["peak_tol_bins"] * df / f + lf, 0.0,
            f"Hann window + Gaussian peak interpolation to {p['peak_tol_bins']} bin "
            f"(bin {df:.3f} Hz, checked on a synthetic signal) plus leapfrog excess "
            f"(w dt)^2/24 = {lf:.1e}")
        qs[f"synthetic_error_bins_{name}"] = q(0.0, 0.0, p["peak_tol_bins"],
            "the estimator on exact sinusoids at the expected frequencies, same N, dt: bias in bins")
    write("04_chain_modes", p, qs)


if __name__ == "__main__":
    derive()
