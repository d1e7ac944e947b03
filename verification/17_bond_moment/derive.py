"""Case 17's expected values (its README:
"Bond moment: a bonded pair under an imposed turn, a beam in pure bending").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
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


if __name__ == "__main__":
    derive()
