"""Case 12's expected values (its README: "Convergence order")."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt0=1.0e-4, T=0.0192, v_rel=0.1, halvings=5,
             hn_damped=0.2)
    write("12_convergence_order", p, dict(
        order_pair_undamped=q(2.0, 0.0, 0.1, "leapfrog is second order; the brief's 2 +- 0.1"),
        order_cluster_undamped=q(2.0, 0.0, 0.1, "leapfrog is second order; the brief's 2 +- 0.1"),
        order_pair_damped=q(1.0, 0.0, 0.1,
                            "the damping uses the backward-difference velocity, a lag of dt/2: "
                            "local error O(dt^2) in the force, global O(dt); 1 +- 0.1"),
    ))


if __name__ == "__main__":
    derive()
