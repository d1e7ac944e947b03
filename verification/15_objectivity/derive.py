"""Case 15's expected values (its README:
"Objectivity: rigid translation and finite rotation of a bonded cluster").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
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


if __name__ == "__main__":
    derive()
