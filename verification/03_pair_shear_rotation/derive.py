"""Case 03's expected values (its README:
"Two bonded elements: shear coupled with rotation").
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def pair_shear_system(p, reading):
    """Two bonded elements along x, shear in y with rotation about z (README of case 03).

    dof q = (y0, y1, phi0_z, phi1_z). The bond's shear force on 0 is f = k . q with the slip
    row of the reading (ks_rot = kr / (2 r0)); 0 gets +f, 1 gets -f, both the moment r0 f
    (eq. 19, n = e_x, e_x x e_y = e_z): M q'' = c f with c = (1, -1, r0, r0), so
    M q'' = -K q with K = -c k^T (symmetric only when k is parallel to c)."""
    m0, r0, ks = p["m0"], p["r0"], p["ks"]
    I0 = 0.4 * m0 * r0 ** 2
    ks_rot = p["kr"] / (2 * r0)
    c = np.array([1.0, -1.0, r0, r0])
    if reading == "contact_point":        # slip y1 - y0 - r0 (phi0 + phi1)
        k = np.array([-ks, ks, -ks_rot * r0, -ks_rot * r0])
        srow = np.array([-1.0, 1.0, -r0, -r0])
    else:                                 # bonds ignore rotations: slip y1 - y0
        k = np.array([-ks, ks, 0.0, 0.0])
        srow = np.array([-1.0, 1.0, 0.0, 0.0])
    M = np.diag([m0, m0, I0, I0])
    K = -np.outer(c, k)
    A = np.linalg.solve(M, K)
    lam, V = np.linalg.eig(A)
    lam, V = lam.real, V.real
    kk = int(np.argmax(lam))
    assert np.all(np.abs(np.delete(lam, kk)) < 1e-9 * lam[kk]), "three zero modes"
    # eig returns a degenerate basis for the triple zero root: take the null space of K (SVD)
    _, sv, Vt = np.linalg.svd(K)
    assert np.sum(sv > 1e-9 * sv.max()) == 1
    basis = np.column_stack([V[:, kk], Vt[1:].T])     # mode, then the three zero modes
    return dict(M=M, K=K, lam=lam[kk], mode=V[:, kk], V=basis, kk=0, srow=srow, I0=I0)


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-5, steps=10000, v=1.0e-4, gear=2.0e-3,
             zero_spin=2.0e-3)
    m0, r0, ks, kn, dt = p["m0"], p["r0"], p["ks"], p["kn"], p["dt"]
    q0 = np.array([0.0, p["v"], p["gear"], -p["gear"]])   # the generic start (velocities)
    T = p["steps"] * dt
    qs = {}
    for reading, closed in [("contact_point", 7.0), ("unbonded_only", 2.0), ("relative_rotation", 2.0)]:
        s = pair_shear_system(p, reading)
        w = math.sqrt(s["lam"])
        # closed forms of the README: ks (2/m0 + 2 r0^2/I0) = 7 ks/m0, and 2 ks/m0
        assert abs(s["lam"] / (closed * ks / m0) - 1) < 1e-12
        alpha = np.linalg.solve(s["V"], q0)              # modal coordinates of the start
        osc = alpha[s["kk"]] * s["mode"]
        nul = q0 - osc                                   # velocity of the zero modes
        mode = s["mode"]
        wdt = w * dt
        vs = s["srow"] @ q0                              # slip rate of the start
        qs[f"{reading}_omega"] = q(w, 1e-4, 0.0,
            f"w^2 = {closed:g} ks/m0 (numpy eigenvalue of M^-1 K); Verlet excess (w dt)^2/24 = "
            f"{wdt**2/24:.1e}, crossing interpolation averages out over {T*w/(2*math.pi):.0f} periods")
        qs[f"{reading}_slip_amplitude"] = q(abs(vs) / w, 2e-4, 0.0,
            f"|slip rate| / w; leapfrog amplitude excess (w dt)^2/8 = {wdt**2/8:.1e} plus peak "
            f"sampling (w dt)^2/8")
        qs[f"{reading}_ratio_phi0_over_dy"] = q(mode[2] / (mode[1] - mode[0]), 1e-6, 0.0,
            "eigenvector of M^-1 K (leapfrog keeps the eigenvectors); fit of the exact discrete "
            "solution a + b t + C sin(theta n + psi) with w from the crossings: round-off and the "
            "~1e-6 error of w")
        qs[f"{reading}_ratio_phi1_over_phi0"] = q(mode[3] / mode[2], 1e-6, 0.0,
            "eigenvector: both elements turn alike in the vibration mode; fit as above")
        qs[f"{reading}_spin_rate"] = q((nul[2] + nul[3]) / 2, 1e-5, 0.0,
            "mean spin of the zero-mode part of the start (modal decomposition in the eigenbasis "
            "of M^-1 K); fitted slope, the oscillation's leakage into it O(1/(w T)) x the w error")
        qs[f"{reading}_gear_rate"] = q((nul[2] - nul[3]) / 2, 1e-5, 0.0,
            "the gear (rolling) mode carries the start's phi0 - phi1 unchanged: fitted slope")
        qs[f"{reading}_centre_velocity"] = q((nul[0] + nul[1]) / 2, 1e-5, 0.0,
            "momentum: the centre moves at v/2; fitted slope")
        if reading == "contact_point":
            M = s["M"]
            e_osc = 0.5 * osc @ M @ osc
            e_tot = 0.5 * q0 @ M @ q0                    # zero modes M-orthogonal to the mode
            qs["contact_point_energy_fluctuation"] = q(e_osc / e_tot * wdt / 2, 1e-3, 0.0,
                "only the vibration mode's energy oscillates, by (w dt/2) as in case 01 (half-step "
                f"KE); its share of the energy {e_osc/e_tot:.4f}; sampling (w dt)^2/2")
            Th = (nul[2] + nul[3]) / 2 * T               # the rigid-rotation part turns the pair
            qs["contact_point_energy_drift"] = q(0.0, 0.0, 20 * Th ** 2,
                "the leapfrog invariant KE + ks s s'/2 + kn x x'/2 of the linear system is exact; "
                f"the start's rigid-rotation part turns the pair by Theta = {Th:.1e} rad, and the "
                "geometric terms of the turned pair (force direction, normal stretch r0 Theta^2) "
                "are relative O(Theta^2): 20 Theta^2 (measured 8 Theta^2 of the mode energy, "
                "scaling as v^4 over v = 1e-4, 5e-5, 2.5e-5)")
    # zero modes alone (contact_point)
    Om = p["zero_spin"]
    Th = Om * T
    bound = kn * r0 * Th ** 2 + ks * r0 * Th ** 3 / 3
    qs["zero_translation_max_force"] = q(0.0, 0.0, 1e-9,
        "rigid translation: d - d' = 0 up to round-off of the positions (~1e-17 m x kn per step)")
    qs["zero_gear_max_force"] = q(0.0, 0.0, 1e-12,
        "gear mode phi0 = -phi1: dphi0 + dphi1 = 0 exactly, no slip, no force")
    qs["zero_rotation_max_force"] = q(2 * m0 * r0 * Om ** 2, 1e-3, 0.0,
        f"rigid rotation at {Om:g} rad/s: the linear force is zero; what is left is the "
        f"centripetal tension m0 Om^2 r0 of each element, applied at once to the normal "
        f"oscillator (w_n = sqrt(2 kn/m0) >> Om), so it overshoots to twice that; the shear is "
        f"O(ks r0 Theta^3) (Theta = {Th:.0e} rad) and free flight would bound the tension by "
        f"kn r0 Theta^2 = {bound:.1e} N. For scale, the vibration mode at the same speed: "
        f"ks r0 Om / w = {ks*r0*Om/math.sqrt(7*ks/m0):.1e} N")
    write("03_pair_shear_rotation", p, qs)


if __name__ == "__main__":
    derive()
