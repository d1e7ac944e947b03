"""Case 07's expected values (its README:
"Coulomb friction: broken pair and element on a wall").
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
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


if __name__ == "__main__":
    derive()
