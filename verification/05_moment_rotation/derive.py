"""Case 05's expected values (its README:
"One element under a known moment; torque-free rotation").
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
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


if __name__ == "__main__":
    derive()
