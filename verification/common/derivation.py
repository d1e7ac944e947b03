"""What the verification cases' derivations share (each case's derive.py, beside its
expected.json): the paper's element, a quantity's entry, the writer of expected.json, and the
fcc block with its bond rows (cases 09 and 14)."""
import json
import math
import os

import numpy as np

VERIFICATION = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's Table 2 element (Matsuda & Iwase 2002); kr = 2 r0 ks as the text says.
PAPER = dict(r0=0.05, m0=1.12, kn=1.0e6, ks=1.0e6, kr=1.0e5, c=127.0, mu=0.6)


def q(expected, rel_tol, abs_tol, why):
    return dict(expected=float(expected), rel_tol=rel_tol, abs_tol=abs_tol, why=why)


# The case-file key of each symbol above (`rockdem check --keys`): a check builds its
# configuration from expected.json's "case_keys", the study's own numbers stay "parameters".
CASE_KEYS = dict(r0="sample.radius", m0="sample.mass", kn="material.kn", ks="material.ks",
                 kr="material.kr", c="material.cohesion", mu="material.friction",
                 hn="material.damping_normal", hs="material.damping_shear",
                 hr="material.damping_rotation", dt="loading.time_step", mu_wall="walls.friction",
                 wall_factor="walls.stiffness_factor")


def write(case, parameters, quantities):
    path = os.path.join(VERIFICATION, case, "expected.json")
    keys = {CASE_KEYS[k]: v for k, v in parameters.items() if k in CASE_KEYS}
    study = {k: v for k, v in parameters.items() if k not in CASE_KEYS}
    with open(path, "w") as f:
        json.dump({"case": case, "case_keys": keys, "parameters": study, "quantities": quantities}, f, indent=2)
        f.write("\n")


def fcc_sites(grid, r0):
    """The fcc block of case 09's README: grid points (a, b, c) r0 sqrt(2), a + b + c even."""
    h = r0 * math.sqrt(2)
    pts = [(a * h, b * h, c * h) for c in range(grid[2]) for b in range(grid[1])
           for a in range(grid[0]) if (a + b + c) % 2 == 0]
    x = np.array(pts)
    dist = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    i, j = np.nonzero(np.triu(np.abs(dist - 2 * r0) < 1e-9 * r0, 1))
    return x, list(zip(i, j))


def bond_rows(x, i, j, r0):
    """The rows of bond i-j over (u_i, phi_i, u_j, phi_j): its stretch n.(u_j - u_i) and its
    contact-point slip P (u_j - u_i) + r0 n x (phi_i + phi_j) (the contact_point reading)."""
    nv = (x[j] - x[i]) / np.linalg.norm(x[j] - x[i])
    cross = np.array([[0, -nv[2], nv[1]], [nv[2], 0, -nv[0]], [-nv[1], nv[0], 0]])
    P = np.eye(3) - np.outer(nv, nv)
    bn = np.concatenate([-nv, np.zeros(3), nv, np.zeros(3)])
    bs = np.hstack([-P, r0 * cross, P, r0 * cross])
    return bn, bs
