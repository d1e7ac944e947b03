#!/usr/bin/env python3
"""Derive the expected values of the verification cases from their analytic solutions.

Independent of the library: only the formulas of each case's README, evaluated here with
numpy, and written to <case>/expected.json together with the case's parameters. Run it after
changing a formula or a parameter:  /usr/bin/python3 verification/derive_expected.py
"""
import json
import math
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# The paper's Table 2 element (Matsuda & Iwase 2002); kr = 2 r0 ks as the text says.
PAPER = dict(r0=0.05, m0=1.12, kn=1.0e6, ks=1.0e6, kr=1.0e5, c=127.0, mu=0.6)


def q(expected, rel_tol, abs_tol, why):
    return dict(expected=float(expected), rel_tol=rel_tol, abs_tol=abs_tol, why=why)


# The case-file key of each symbol above (`rockdem check --keys`): a check builds its
# configuration from expected.json's "case" entries, the study's own numbers stay "parameters".
CASE_KEYS = dict(r0="sample.radius", m0="sample.mass", kn="material.kn", ks="material.ks",
                 kr="material.kr", c="material.cohesion", mu="material.friction",
                 hn="material.damping_normal", hs="material.damping_shear",
                 hr="material.damping_rotation", dt="loading.time_step", mu_wall="walls.friction",
                 wall_factor="walls.stiffness_factor")


def write(case, parameters, quantities):
    path = os.path.join(HERE, case, "expected.json")
    keys = {CASE_KEYS[k]: v for k, v in parameters.items() if k in CASE_KEYS}
    study = {k: v for k, v in parameters.items() if k not in CASE_KEYS}
    with open(path, "w") as f:
        json.dump({"case": case, "case_keys": keys, "parameters": study, "quantities": quantities}, f, indent=2)
        f.write("\n")


def case01():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-5, v_rel=0.1, steps=20000)
    w = math.sqrt(2 * p["kn"] / p["m0"])          # relative coordinate, reduced mass m0/2
    wdt = w * p["dt"]
    write("01_pair_normal_oscillation", p, dict(
        period=q(2 * math.pi / w, 1e-4, 0.0,
                 f"Verlet frequency error (w dt)^2/24 = {wdt**2/24:.1e}; crossing interpolation "
                 "averages out over ~40 periods"),
        amplitude=q(p["v_rel"] / w, 1e-4, 0.0,
                    f"leapfrog amplitude excess (w dt)^2/8 = {wdt**2/8:.1e} plus peak sampling "
                    f"(w dt)^2/8"),
        energy_fluctuation=q(wdt / 2, 1e-3, 0.0,
                             "E_n = E(1 + (w dt/2) sin(2 w t_n)) exactly for leapfrog with the "
                             f"half-step KE; sampling of the extreme phase (w dt)^2/2 = {wdt**2/2:.1e}"),
        energy_drift=q(0.0, 0.0, 1e-10,
                       "shadow energy conserved exactly by the linear leapfrog; round-off ~1e-16 "
                       "per step over 2e4 steps"),
    ))


def case02():
    p = dict(PAPER, hs=0.0, hr=0.0, dt=1.0e-6, v_rel=0.1, steps_underdamped=25000,
             overdamped_n1=6000, overdamped_n2=12000)
    w = math.sqrt(2 * p["kn"] / p["m0"])
    qs = {}
    for h in [0.05, 0.2, 0.5]:
        zeta = math.sqrt(2) * h           # a_n = 2 h sqrt(m0 kn), reduced mass m0/2
        delta = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)
        qs[f"log_decrement_h{h:.2f}"] = q(delta, 2e-3, 0.0,
            f"backward-difference damping lags dt/2: discrete log decrement differs by "
            f"~zeta w dt = {zeta*w*p['dt']:.1e} (root of the discrete characteristic equation)")
    zeta = math.sqrt(2) * 1.0
    lam = w * (zeta - math.sqrt(zeta**2 - 1))
    qs["decay_rate_h1.00"] = q(lam, 2e-3, 0.0,
        "slow root of the over-damped oscillator; discrete root differs by 3.9e-4; fast mode "
        f"decayed by exp(-2 w sqrt(zeta^2-1) t1) = {math.exp(-2*w*math.sqrt(zeta**2-1)*p['overdamped_n1']*p['dt']):.0e} at t1")
    qs["sign_changes_h1.00"] = q(0, 0.0, 0.5, "over-damped from x = 0 with x' > 0: x > 0 for all t > 0 (an integer)")
    write("02_pair_normal_damped", p, qs)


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


def case03():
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


def case07():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-4, mu_wall=0.6, wall_factor=1.0,
             fn=100.0, ds_per_step=1.0e-7, travel_over_elastic=3.0)
    qs = {}
    for where in ["pair_translate", "pair_spin", "wall_translate", "wall_spin"]:
        mu = p["mu"] if where.startswith("pair") else p["mu_wall"]
        k = p["ks"] if where.startswith("pair") else p["wall_factor"] * p["ks"]
        fn, ds = p["fn"], p["ds_per_step"]
        limit = mu * fn
        s_el = limit / k                          # elastic slip before sliding
        travel = p["travel_over_elastic"] * s_el
        s_p = travel - s_el                       # plastic slip
        bias = k * ds / (2 * limit)               # trial-energy excess per sliding step
        qs[f"{where}_stick_fs_over_ks_slip"] = q(1.0, 1e-9, 0.0,
            "sticking: |fs| = ks x accumulated slip at half the elastic range (chord vs arc "
            "O(dtheta^2) ~ 1e-13)")
        qs[f"{where}_stick_friction"] = q(0.0, 0.0, 0.0,
            "no dissipation while |fs| < mu fn: exactly zero")
        qs[f"{where}_slide_fs_over_mu_fn"] = q(1.0, 1e-12, 0.0, "eq. (14): |fs| = mu fn, round-off")
        qs[f"{where}_moment_over_r0_mu_fn"] = q(1.0, 1e-12, 0.0,
            "eq. (19) while sliding: |M| = r0 |n x fs| = r0 mu fn, round-off")
        qs[f"{where}_friction_energy"] = q(limit * s_p, 2 * bias, 0.0,
            f"mu fn x plastic slip; the law dissipates the trial energy (|fs_trial|^2 - (mu fn)^2)"
            f"/(2 ks) = mu fn ds + ks ds^2/2 per sliding step: excess ks ds/(2 mu fn) = "
            f"{bias:.1e}, doubled for the first sliding step")
        qs[f"{where}_plastic_sum_energy"] = q(limit * s_p, 0.0, limit * ds,
            "independent sum of mu fn x (|ds| - d|fs|/ks) over the steps: one increment "
            "mu fn ds for the first sliding step")
    write("07_friction", p, qs)


def case08():
    p = dict(PAPER, hs=0.0, hr=0.0, dt=1.0e-6, v=0.1, gap=5.0e-4, max_steps=40000)
    qs = {}
    for where, hs, w, zeta_of in [
            ("pair", [0.05, 0.2, 0.5], math.sqrt(2 * p["kn"] / p["m0"]), lambda h: math.sqrt(2) * h),
            ("wall", [0.05, 0.2, 0.5, 0.7], math.sqrt(p["kn"] / p["m0"]), lambda h: h)]:
        for h in hs:
            zeta = zeta_of(h)
            e = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
            tc = math.pi / (w * math.sqrt(1 - zeta**2))
            dzeta = zeta * w * p["dt"]   # first-order lag of the damping: zeta errs by ~zeta w dt
            tol_e = max(1e-3, 2 * math.pi / (1 - zeta**2)**1.5 * dzeta)
            tol_t = max(1e-3, 2 * zeta / (1 - zeta**2) * dzeta)
            qs[f"{where}_restitution_h{h:.2f}"] = q(e, tol_e, 0.0,
                f"2x |d ln e/d zeta| * zeta w dt (first-order damping lag), zeta w dt = {dzeta:.1e}")
            qs[f"{where}_duration_h{h:.2f}"] = q(tc, tol_t, 0.0,
                "max(1e-3, 2x |d ln tc/d zeta| * zeta w dt); entry/exit interpolation error ~(w dt)^2")
    write("08_impact_restitution", p, qs)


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


def case04():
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


def case05():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-5, mu_wall=0.6, wall_factor=1.0,
             overlap=1.0e-4, omega0=100.0, n1=10, n2=1500, free_steps=10000,
             cluster_steps=20000, cluster_v=1.0e-3, seed=505)
    I0 = 0.4 * p["m0"] * p["r0"] ** 2              # solid sphere, derived here
    kw = p["wall_factor"] * p["kn"]
    M = 2 * p["r0"] * p["mu_wall"] * kw * p["overlap"]   # two sliding wall contacts
    alpha = M / I0
    t_stop = p["omega0"] / alpha
    assert p["n2"] * p["dt"] < t_stop, "n2 must be before the spin stops"
    stick_steps = p["mu_wall"] * kw * p["overlap"] / (p["wall_factor"] * p["ks"] * p["r0"] * p["omega0"] * p["dt"])
    assert stick_steps < p["n1"], "n1 must be after the contacts slide"
    write("05_moment_rotation", p, dict(
        angular_acceleration=q(alpha, 1e-9, 0.0,
            f"M/I0 with M = 2 r0 mu_w kw overlap = {M:.4g} N m and I0 = 2/5 m0 r0^2; constant "
            "while sliding, so leapfrog is exact: round-off"),
        net_force=q(0.0, 0.0, 1e-9, "the two walls' forces cancel by symmetry: round-off"),
        free_omega_change=q(0.0, 0.0, 0.0, "no moment on a free element: omega is not touched"),
        cluster_identity_residual=q(0.0, 0.0, 1e-12,
            "L_N - L_0 - sum dt (2 r0 - |d|) n x fs, relative to |L_0|: exact for the leapfrog "
            "(README), round-off ~1e-16 per step"),
        cluster_identity_residual_unbonded_only=q(0.0, 0.0, 1e-12,
            "the same identity holds for every rotation reading (forces -fn n + fs, moment "
            "r0 n x fs on both): round-off"),
    ))


def case06():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-4, preload_steps=200, ds_per_step=1.07e-7,
             dn_per_step=1.0e-8)
    c, mu, kn, ks, r0 = p["c"], p["mu"], p["kn"], p["ks"], p["r0"]
    fn_targets = [x * c / mu for x in [-0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0, 1.5, 2.0, 3.0]]
    p["fn_targets"] = fn_targets
    qs = {}
    for k, fn in enumerate(fn_targets):
        a = 2 * r0 - fn / kn                      # centre distance held during the shear
        dtheta = p["ds_per_step"] / a             # the pair turns by dtheta per step
        steps = (c + mu * fn) / (ks * p["ds_per_step"]) + 2
        # eq. (2) for a turn at constant |d|: dn = a (1 - cos dtheta) > 0 every step
        drift = kn * a * (1 - math.cos(dtheta)) * steps
        inc = ks * p["ds_per_step"]
        qs[f"envelope_{k:02d}_fs"] = q(c + mu * fn, 0.0, inc + mu * drift + 1e-9,
            f"fn = {fn:.4g} N: eq. (12) met within one increment ks ds = {inc:.2g} N; fn drifts "
            f"by kn a (1 - cos dtheta) per step, {drift:.1e} N in all")
        qs[f"envelope_{k:02d}_fn"] = q(fn, 0.0, drift + 1e-9,
            f"held normal force {fn:.4g} N; drift from eq. (2) under the turn, {drift:.1e} N")
        qs[f"envelope_{k:02d}_overshoot"] = q(0.5, 0.0, 0.5,
            "(|fs| - (c + mu fn)) / (ks ds) at the break: in [0, 1), the trial force of the "
            "first step beyond the envelope")
    inc = kn * p["dn_per_step"]
    qs["tension_fn"] = q(-c / mu - inc / 2, 0.0, inc / 2 + 1e-9,
        f"pure tension fails when c + mu fn <= 0: fn in (-c/mu - kn dn, -c/mu], kn dn = {inc:.2g} N")
    write("06_bond_failure_envelope", p, qs)


def fcc_sites(grid, r0):
    """The fcc block of the README: grid points (a, b, c) r0 sqrt(2), a + b + c even."""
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


def case09():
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


def case10():
    p = dict(PAPER, c=10.0, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, strain_rate=0.05, grid=[5, 5, 11],
             T=0.02, t_probe=0.013)
    r0 = p["r0"]
    # per-step turn of a pair normal ~ relative tangential displacement / 2 r0; the element
    # speeds stay below ~0.1 m/s (wall speed 0.02 m/s, fragments), so theta <= 0.1 dt / r0
    theta = 0.1 * p["dt"] / r0
    qs = {}
    for k in [1, 2, 4]:
        th = theta / k
        qs[f"closure_pre_break_dt{k}"] = q(0.0, 0.0, th / 2,
            f"dt/{k}: after the derived O(dt) terms only the incremental normal (|d| - d'.n) and "
            f"history-turn mismatch is left, fn |d| (1 - cos theta) per pair and step, at most "
            f"theta/2 = {th/2:.1e} of the work (theta <= 0.1 m/s x dt / r0)")
        qs[f"closure_through_break_dt{k}"] = q(0.0, 0.0, 1e-4,
            f"dt/{k}: as before the break, plus the unsigned shear term of bonds that fail apart "
            "(<= |fs| |ds| / 2 per event, measured 2.5e-5 W at dt) and contact separations "
            "(O(kn (v dt)^2) per event): 1e-4 of the wall work")
    for a, b in [(1, 2), (2, 4)]:
        qs[f"ledger_order_pre_break_{a}{b}"] = q(1.0, 0.0, 0.05,
            "every term by which the ledger differs from the discrete identity is O(dt) "
            "(boundary F dz/2 and F.du/2, damper lag a |dv|^2 dt/4); the same trajectory at both "
            "steps before failure: log2 of the ratio = 1 up to O(w dt) corrections")
        qs[f"ledger_order_through_break_{a}{b}"] = q(1.0, 0.0, 0.1,
            "the friction excess ks |ds|^2 / 2 per sliding step dominates, O(dt); the break "
            "sequence differs slightly between the steps (first-order coefficient varies by a "
            "few %), hence 0.1")
    for held in ["held_while_bonded", "held_until_first_break"]:
        qs[f"closure_pre_break_{held}"] = q(0.0, 0.0, theta / 2,
            f"rotation_constraint = {held}, dt: as closure_pre_break_dt1 (held elements' moments "
            "do no work, their spin energy is zero: no further term)")
        qs[f"closure_through_break_{held}"] = q(0.0, 0.0, 1e-4,
            f"rotation_constraint = {held}, dt: as closure_through_break_dt1")
    qs["closure_pre_break_bond_moment"] = q(0.0, 0.0, theta / 2,
        "rotation_constraint = bond_moment, dt: as closure_pre_break_dt1, with the bonds' moment "
        "energy in the stored term and their dampers' work in the viscous one (the leapfrog "
        "boundary term carries the moments' work)")
    qs["closure_through_break_bond_moment"] = q(0.0, 0.0, 1e-4,
        "rotation_constraint = bond_moment, dt: as closure_through_break_dt1, a broken bond's "
        "moment energy in the released term")
    write("10_energy_ledger", p, qs)


def case11():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-4, steps=1000, bisection_rel_width=5e-4,
             lanczos_iterations=300, h_damped=0.2, damped_steps=4000,
             damped_bisection_rel_width=5e-4)
    m0, ks = p["m0"], p["ks"]
    # pair: normal w^2 = 2 kn/m0; shear-rotation w^2 = ks (2/m0 + 2 r0^2/I0) = 7 ks/m0
    I0 = 0.4 * m0 * p["r0"] ** 2
    w2 = max(2 * p["kn"] / m0, ks * (2 / m0 + 2 * p["r0"] ** 2 / I0))
    pair_dt = 2 / math.sqrt(w2)
    # Gershgorin bound of the block with walls (2.16e-4 s, MODEL.md): the block's limit lies
    # between it and the pair's (K_block >= K_pair: more springs, same masses)
    gersh = 2.16e-4
    lo, hi = gersh * 0.99, pair_dt
    bisect_why = ("bisection to 5e-4 relative; an unstable run at 1e-5 beyond the limit grows "
                  "KE by >1e8 in 1000 steps, a stable one near it by < 1/(8 eps)")
    paper_bound = 2 * math.sqrt(m0 / ks)
    # damped: every damper has a/k = r = 2 h sqrt(m0/k) (kn = ks = kr / 2 r0), C = r K, so the
    # top mode meets the Jury limit w^2 dt^2 + 2 r w^2 dt = 4 first (README)
    h = p["h_damped"]
    r = 2 * h * math.sqrt(m0 / ks)

    def damped(w2):
        return -r + math.sqrt(r * r + 4 / w2)

    # 1 + eps beyond the limit the top mode's root has |z| = 1 + k eps, k = 2 + 2 dt/r; its
    # share of the random start's energy is ~1/(6 N); growth past 1e8 x the start within the
    # run needs 2 n k eps > ln(1e8 6 N). Limit of the block from the case's own eigenvalue:
    # 2/w_max = 3.367e-4 s (README) gives dt = 1.176e-4 s.
    dt_lim = damped((2 / 3.367e-4) ** 2)
    k = 2 + 2 * dt_lim / r
    eps = math.log(1e8 * 6 * 4163) / (2 * p["damped_steps"] * k) + p["damped_bisection_rel_width"]
    damped_why = (f"one-sided: no run below the limit grows (Jury); above it the growth past 1e8 "
                  f"needs eps > ln(1e8 6N)/(2 n k) = {eps - p['damped_bisection_rel_width']:.1e} "
                  f"(k = {k:.2f}, n = {p['damped_steps']}), plus the bisection width 5e-4; "
                  "below 1 only by the Lanczos tolerance (1e-5)")
    paper_lo, paper_hi = 1e-4 / damped((2 / pair_dt) ** 2), 1.0
    write("11_time_step_stability", p, dict(
        pair_dt_eigen=q(pair_dt, 1e-10, 0.0, "dense eigen-solve of the 12x12 system: round-off"),
        pair_dt_bisection=q(pair_dt, 2e-3, 0.0, bisect_why),
        chain_dt_bisection_over_eigen=q(1.0, 2e-3, 0.0, bisect_why),
        block_dt_bisection_over_eigen=q(1.0, 2e-3, 0.0, bisect_why),
        block_elements=q(4163, 0.0, 0.0, "the paper's sample: exact"),
        block_dt_eigen=q((lo + hi) / 2, 0.0, (hi - lo) / 2,
                         "bounded below by the Gershgorin bound (2.16e-4 s, MODEL.md) and above by the pair's limit"),
        paper_bound_over_block_limit=q((paper_bound / hi + paper_bound / lo) / 2, 0.0,
                                       (paper_bound / lo - paper_bound / hi) / 2,
                                       "2 sqrt(m0/ks) over a limit within [Gershgorin, pair]"),
        library_undamped_over_block_limit=q(1.0, 1e-5, 0.0,
            "the library's Lanczos (stops at 1e-7 change per 10 steps) against this case's "
            "300-step Lanczos on the same network"),
        library_damped_over_closed_form=q(1.0, 1e-5, 0.0,
            "the root -r + sqrt(r^2 + 4/w^2), r = 2 h sqrt(m0/k), with this case's w_max: the "
            "eigenvalue's tolerance"),
        block_damped_dt_bisection_over_bound=q(1.0 + (eps - 1e-5) / 2, 0.0, (eps + 1e-5) / 2, damped_why),
        paper_dt_over_damped_bound=q((paper_lo + paper_hi) / 2, 0.0, (paper_hi - paper_lo) / 2,
            "above the pair's damped root (K_block >= K_pair) and below 1: the paper's dt is "
            "stable (Table 2; the default runs of case A and B)"),
    ))


def case12():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt0=1.0e-4, T=0.0192, v_rel=0.1, halvings=5,
             hn_damped=0.2)
    write("12_convergence_order", p, dict(
        order_pair_undamped=q(2.0, 0.0, 0.1, "leapfrog is second order; the brief's 2 +- 0.1"),
        order_cluster_undamped=q(2.0, 0.0, 0.1, "leapfrog is second order; the brief's 2 +- 0.1"),
        order_pair_damped=q(1.0, 0.0, 0.1,
                            "the damping uses the backward-difference velocity, a lag of dt/2: "
                            "local error O(dt^2) in the force, global O(dt); 1 +- 0.1"),
    ))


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


def case14():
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


def case15():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-4, axis_x=1.0, axis_y=2.0, axis_z=3.0,
             shift_x=0.3, shift_y=-0.2, shift_z=0.1, theta=0.5, increments=20000)
    kn, ks, r0, th, K = p["kn"], p["ks"], p["r0"], p["theta"], p["increments"]
    alpha = th / K
    fn_bound = kn * 2 * r0 * K * (1 - math.cos(alpha))   # sin^2 beta <= 1
    fs_bound = ks * r0 * th * alpha / 2                  # sin beta |cos beta| <= 1/2
    f_bound = math.hypot(fn_bound, fs_bound)
    write("15_objectivity", p, dict(
        translation_max_force=q(0.0, 0.0, 1e-6, "d - d' = 0 up to round-off of the positions "
                                "(~1e-16 m x kn per increment, random walk over 2e4)"),
        translation_max_moment=q(0.0, 0.0, 1e-7, "as the force, times r0"),
        rotation_fn_residual=q(0.0, 0.0, 1e-6,
            "fn = -kn 2 r0 K sin^2(beta) (1 - cos alpha) per pair exactly (eq. 2 under a turn "
            "at constant |d|), round-off"),
        rotation_max_fs=q(fs_bound / 2, 0.0, fs_bound / 2,
            f"in [0, ks r0 Theta alpha / 2] = [0, {fs_bound:.3g}] N: second-order shear slip "
            "alpha^2/2 2 r0 (a.n) a_t per increment (README)"),
        rotation_fs_residual=q(0.0, 0.0, 1e-4,
            "per pair |fs| = ks r0 Theta alpha sin(beta) |cos(beta)| to leading order; "
            "relative corrections O(alpha) = 2.5e-5"),
        rotation_max_force=q(f_bound / 2, 0.0, f_bound / 2,
            f"in [0, |(fn, fs) bound|] = [0, {f_bound:.3g}] N: O(Theta alpha), first order in the "
            "increment, vanishing as the increments shrink"),
        rotation_max_force_ratio_halved_increment=q(0.5, 0.02, 0.0,
            "the artifact is Theta alpha: halving alpha halves it (to O(alpha))"),
    ))


def case16():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-5, v=1.0e-3, shear_steps=20000,
             omega0=2.0, spin_steps=1000)
    w = math.sqrt(2 * p["ks"] / p["m0"])   # relative tangential coordinate, reduced mass m0/2
    wdt = w * p["dt"]
    periods = p["shear_steps"] * wdt / (2 * math.pi)
    turn = p["v"] / w / (2 * p["r0"])       # largest tilt of the pair axis, rad
    spin = p["omega0"] * p["spin_steps"] * p["dt"]
    eps = p["spin_steps"] * 2.0 ** -52
    why_period = (f"held: the slip is the relative tangential displacement alone, a spring ks on "
                  f"the reduced mass m0/2; Verlet's frequency error (w dt)^2/24 = {wdt**2/24:.1e}, the "
                  f"axis tilt {turn:.1e} rad enters at its square, interpolated crossings over "
                  f"{periods:.0f} periods")
    write("16_held_rotation", p, dict(
        held_shear_period=q(2 * math.pi / w, 1e-4, 0.0, why_period),
        held_shear_period_until_first_break=q(2 * math.pi / w, 1e-4, 0.0,
            "no bond broken: held as in held_while_bonded; " + why_period),
        held_pair_max_rotation=q(0.0, 0.0, 0.0,
            "a held element keeps phi(t + dt) = phi(t) = 0: exactly zero"),
        while_bonded_partly_broken_rotation=q(0.0, 0.0, 0.0,
            "one intact bond left: held, phi stays exactly 0 whatever its spin at t - dt/2"),
        until_first_break_partly_broken_spin=q(spin, 1e-12, 0.0,
            f"one bond broken: free; spin about its intact bond's axis moves no contact point, no "
            f"moment: phi_x = omega0 N dt = {spin:g} rad, round-off of N additions <= N eps = {eps:.1e}"),
        while_bonded_fully_broken_spin=q(spin, 1e-12, 0.0,
            f"no intact bond and no contact: free, no moment: phi_y = omega0 N dt; round-off {eps:.1e}"),
        until_first_break_fully_broken_spin=q(spin, 1e-12, 0.0,
            f"its only bond broken: free, no moment: phi_y = omega0 N dt; round-off {eps:.1e}"),
        while_bonded_intact_rotation=q(0.0, 0.0, 0.0, "all bonds intact: held, phi exactly 0"),
        until_first_break_intact_rotation=q(0.0, 0.0, 0.0, "all bonds intact: held, phi exactly 0"),
    ))


def case17():
    p = dict(PAPER, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, theta=0.02, turn_steps=1000, beam_bonds=4,
             beam_tip_rotation=1.0e-3, beam_hr=1.0, beam_ramp_steps=20000, beam_hold_steps=40000)
    r0, kr, dt, N = p["r0"], p["kr"], p["dt"], p["beam_bonds"]
    I0 = 0.4 * p["m0"] * r0 ** 2
    k_bend, k_twist = kr * r0 / 8, kr * r0 / 4      # kr / 2 r0 over a disc of radius r0: I, J
    rate = p["theta"] / p["turn_steps"] / dt        # imposed relative spin, rad/s
    eps = p["turn_steps"] * 2.0 ** -52
    mb = k_bend * p["theta"] + 2 * p["hr"] * math.sqrt(I0 * k_bend) * rate
    mt = k_twist * p["theta"] + 2 * p["hr"] * math.sqrt(I0 * k_twist) * rate
    EI, L, Phi = 2 * r0 * k_bend, 2 * r0 * N, p["beam_tip_rotation"]
    M = EI * Phi / L
    w = Phi * L / 2
    why_turn = (f"k theta + c dtheta/dt, N = {p['turn_steps']} increments summed: round-off "
                f"<= N eps = {eps:.1e}")
    why_beam = (f"static: the residual of the settled beam (the first mode's damping ratio ~0.07 "
                f"at hr = {p['beam_hr']}: e^-30 after the hold) and the geometric terms O(Phi^2) = "
                f"{Phi**2:.0e} of the small-rotation closed form")
    write("17_bond_moment", p, dict(
        bending_moment=q(mb, 1e-9, 0.0, "imposed relative turn about y (normal to the bond): " + why_turn),
        bending_moment_off_axis=q(0.0, 0.0, 1e-12 * mb,
            "the moment stays along the turn: zero to round-off of the moment"),
        twisting_moment=q(mt, 1e-9, 0.0, "imposed relative turn about x (along the bond): " + why_turn),
        twisting_moment_off_axis=q(0.0, 0.0, 1e-12 * mt,
            "the moment stays along the bond: zero to round-off of the moment"),
        beam_moment=q(M, 1e-5, 0.0,
            f"pure bending, M = EI Phi / L with EI = 2 r0 k_bend = {EI:g} N m^2, L = 2 r0 N = "
            f"{L:g} m; " + why_beam),
        beam_moment_spread=q(0.0, 0.0, 1e-5,
            "pure bending: the moment is the same in every bond; " + why_beam),
        beam_tip_deflection=q(w, 1e-5, 0.0,
            "pure bending: w = M L^2 / 2 EI = Phi L / 2 (the discrete chain has it exactly: no "
            "shear slip, w_N = r0 Phi / N sum (2k + 1)); " + why_beam),
        beam_rotation_error=q(0.0, 0.0, 1e-5 * Phi,
            "pure bending: phi_k = k Phi / N; " + why_beam),
    ))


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


def case13():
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


def case17():
    # the paper's element, damped, walls as the cases'; three small samples (README)
    p = dict(PAPER, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, mu_wall=0.6, wall_factor=1.0,
             grid_x=9, grid_z=19, pressure=2.0e4, ramp=0.5, strain_rate=1.0e-3,
             axial_strain=1.0e-3, tension_strain=6.0e-4, disc_diameter=3.0, disc_thickness=1.0,
             disc_strain=5.0e-4, centre_radius_over_d=0.15, control_stiffness=0.03,
             control_arc=math.pi / 3)
    # the bulk lattice (README): C11 = a^2 (kn + ks) / V, C12 = a^2 (kn - ks) / (2 V), a = 2 r0,
    # V = 4 sqrt(2) r0^3: nu = C12 / (C11 + C12) = 0 for kn = ks
    quasi = ("the quasi-static requirement of case 13 (0.5%): the damped transients of the ramp and "
             "of the start have decayed (many transits, L / c ~ 0.01 s), geometric terms O(strain) ~ 1e-3")
    ctrl = f"a static model with every stiffness {p['control_stiffness']:.0%} off moves the ratio by 3%: rejected"
    write("18_laboratory", p, dict(
        confined_bonds_broken=q(0.0, 0.0, 0.0, "p and the platens' 1e-3 strain stay below the first break: none breaks"),
        confined_platen_force_during_ramp=q(0.0, 0.0, 0.0,
            "during the ramp the platens follow the end layers at touching distance: no overlap, no force"),
        confined_lateral_stress_deviation=q(0.0, 0.0, 1e-9 * p["pressure"],
            "after the ramp, while the platens load, the membrane applies p exactly (round-off of p x 1)"),
        confined_membrane_force_over_p_area=q(0.0, 0.0, 1e-12,
            "each face's membrane forces sum to p times its area now, computed here from the positions: round-off"),
        confined_static_residual=q(0.0, 0.0, 1e-12, "|K q - f| / |f| of the CG solve: its tolerance 1e-13"),
        confined_lateral_x_ratio=q(1.0, 0.005, 0.0, "dynamic over static lateral strain at the end of the ramp of p on all six faces (the platens untouched): " + quasi + "; " + ctrl),
        confined_lateral_y_ratio=q(1.0, 0.005, 0.0, "the same along y (the x-y symmetric block)"),
        confined_axial_ratio=q(1.0, 0.005, 0.0,
            "dynamic over static axial strain (the end layers' mean centres) under p on all six faces: " + quasi + "; " + ctrl),
        confined_loading_bonds_broken=q(0.0, 0.0, 0.0, "the axial loading to 1e-3 stays elastic"),
        confined_poisson_difference=q(0.0, 0.0, 0.005,
            "Poisson's ratio of the platens' loading, dynamic minus static: the lateral strains are ~1e-6 "
            "here (nu ~ 0, the bulk's C12 = 0 for kn = ks), so an absolute 0.005 (0.5% of the axial strain)"),
        tension_bonds_broken=q(0.0, 0.0, 0.0, "the pull stops well before the first break"),
        tension_modulus_ratio=q(1.0, 0.005, 0.0, "dynamic over static modulus with the end layers held: " + quasi + "; " + ctrl),
        disc_bonds_broken=q(0.0, 0.0, 0.0, "the disc stops before its first break"),
        disc_slope_ratio=q(1.0, 0.005, 0.0, "dynamic over static load-displacement slope: " + quasi + "; " + ctrl),
        disc_centre_static_over_hondros=q(1.0, 0.05, 0.0,
            "the static network's centre sigma_xx / P over Hondros' point-load field averaged over the same "
            "elements: the disc's boundary is known to within 2 r0 - r0 sqrt 2 = 0.3 r0 on each side and the load "
            "enters over a row of spheres, O(r0 / D) = 1.7% each at D = 3 m (30 elements across); 5% (at D = 1.5 m "
            "the ratio is 0.89: the discretisation's size is seen, README) Control: the field of a load spread over "
            "60 degrees of arc (Hondros: x sin(2 alpha) / (2 alpha) = 0.83) is rejected"),
        disc_centre_dynamic_over_static=q(1.0, 0.01, 0.0,
            "the dynamic run's centre stress over the static one, each per its own load: quasi-static, "
            "the dynamic state's geometry moved by O(strain) = 2e-3, damping offsets 1e-3 of the bond forces"),
    ))


if __name__ == "__main__":
    for f in [case01, case02, case03, case04, case05, case06, case07, case08, case09, case10, case11, case12,
              case13, case14, case15, case16, case17]:
        f()
