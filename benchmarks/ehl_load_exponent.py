"""Accuracy audit of the load exponent n = -d ln h_c/d ln w, hence of K_oil = L w/(n h_c).

Run from the repository root: ``python benchmarks/ehl_load_exponent.py [N]`` (default N = 6;
about 15 s per angle). It solves the default cam's 2000 r/min cycle (rigid-train force) with
direct solves and with the fast evaluator, takes the N angles of the EHL regime with
|n| >= 0.1 where the two K_oil differ most, and measures both against a grid-converged
reference at each: the fixed-node fits of 1025- and 2049-node films over +-15 % of the load
(25 solves each on the physical nodes of one grid, a quintic in ln w; the fit averages out
the sawtooth of the pinned cavitation node), extrapolated as (4 n_2049 - n_1025)/3. The
printed "ref spread" is n_2049 minus that reference: an upper estimate of the reference's own
error (against 4097-node fits at two flank angles the extrapolated value was within 0.0003).
K_oil's relative error is that of n divided by n.
"""

import os

# one BLAS thread (see benchmarks/ehl.py); must be set before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from vtlib import cam  # noqa: E402
from vtlib._paths import data_path  # noqa: E402
from vtlib.ehl import load_lubricant, solve_line_contact  # noqa: E402
from vtlib.ehl.cycle import cycle  # noqa: E402
from vtlib.ehl.evaluator import film_evaluator  # noqa: E402
from vtlib.ehl.solver import _fixed_node_exponent, _moes_hc_hertzian, moes_groups  # noqa: E402

E_PRIME = 206e9 / (1 - 0.3**2)
LUB = load_lubricant()
CAM_WIDTH = 0.014  # [m]
FACTORS = np.linspace(0.85, 1.15, 25)


def reference_exponent(w, R, ue, us):
    """(n_ref, n_2049): the extrapolated fixed-node fits and the 2049-node one."""
    n = []
    for nodes in (1025, 2049):
        base = solve_line_contact(w, R, E_PRIME, ue, us, LUB, n_nodes=nodes, extrapolate=False)
        n.append(_fixed_node_exponent(base, FACTORS, 5))
    return (4.0 * n[1] - n[0]) / 3.0, n[1]


def main(n_angles=6):
    prof = cam.load_cam_profile(data_path("cam_profile.csv"))

    def force(th):
        return cam.rigid_train_contact_force(
            prof, th, 2000.0, 30e3, 250.0, 1.5, 0.25e-3 / 1.5, 0.36
        )

    t = time.perf_counter()
    direct = cycle(prof, LUB, force, 2000.0, 0.019, CAM_WIDTH, E_PRIME)
    fast = cycle(
        prof, LUB, force, 2000.0, 0.019, CAM_WIDTH, E_PRIME, evaluator=film_evaluator(LUB, E_PRIME)
    )
    w = direct["load_per_length [N/m]"].to_numpy()

    def exponent(df):
        return CAM_WIDTH * w / (df["K_oil [N/m]"].to_numpy() * df["h_c [m]"].to_numpy())

    n_direct, n_fast = exponent(direct), exponent(fast)
    sel = direct["EHL regime"].to_numpy() & (np.abs(n_direct) >= 0.1)
    gap = np.where(sel, np.abs(n_fast / n_direct - 1.0), -1.0)
    order = np.argsort(-gap)[: min(n_angles, int(sel.sum()))]
    print(
        f"2000 r/min cycle: {int(sel.sum())} EHL-regime angles with |n| >= 0.1 "
        f"({time.perf_counter() - t:.1f} s); the {order.size} where direct and evaluator K_oil "
        "differ most:"
    )
    print(
        "  angle [deg]   M [-]  H_Moes [-]   n_ref   ref spread | direct: n err  K_oil err | "
        "evaluator: n err  K_oil err"
    )
    worst = [0.0, 0.0]
    for i in order:
        row = direct.iloc[i]
        n_ref, n_2049 = reference_exponent(
            row["load_per_length [N/m]"], row["radius [m]"], row["u_e [m/s]"], row["u_s [m/s]"]
        )
        M, L = moes_groups(
            row["load_per_length [N/m]"], row["radius [m]"], E_PRIME, row["u_e [m/s]"], LUB
        )
        k_d = n_ref / n_direct[i] - 1.0  # K ~ 1/n
        k_f = n_ref / n_fast[i] - 1.0
        worst = [max(worst[0], abs(k_d)), max(worst[1], abs(k_f))]
        print(
            f"  {row['cam_angle [deg]']:10.1f} {M:7.3f} {_moes_hc_hertzian(M, L):10.2f} "
            f"{n_ref:8.4f} {n_2049 - n_ref:+10.4f} | {n_direct[i] - n_ref:+13.4f} "
            f"{100 * k_d:+9.2f} % | {n_fast[i] - n_ref:+16.4f} {100 * k_f:+9.2f} %",
            flush=True,
        )
    print(
        f"worst K_oil error against the reference at these angles: direct solve "
        f"{100 * worst[0]:.2f} %, evaluator {100 * worst[1]:.2f} % (target 1 %)"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 6)
