"""Case 16's expected values (its README:
"Held rotation: a bonded element does not turn, a broken one spins freely").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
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


if __name__ == "__main__":
    derive()
