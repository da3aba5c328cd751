"""EHL solver over Moes's map: M 1-1000 x L 0-20 x SRR {0, 2}, Roelands, Eyring tau0 10 MPa.

Run from the repository root: ``python benchmarks/ehl_map.py [--workers 2]`` (about
2.5 minutes on two cores: 137 s measured). Each point is a cold solve of
``vtlib.ehl.solve_line_contact`` with its defaults at the speed number U = 1e-11 (the
default oil's eta0, the default case's E', R = 20 mm), the pressure-viscosity coefficient
set by L (``vtlib.ehl.reference.moes_state``);
Hertz pressures reach 6 GPa at M 1000. Prints the points that did not converge, the count
that did and the time, against the same map with the Eyring factor evaluated the way that
overflows (eta formed before the ratio eta/h), solved at the points of the top L row in the
same process: the ratio of converged points.
"""

import os

# one BLAS thread per process (see benchmarks/ehl.py); must be set before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402

from vtlib.case import load_case  # noqa: E402
from vtlib.ehl import solver as S  # noqa: E402
from vtlib.ehl.reference import hertz_line_contact, moes_state  # noqa: E402

SPEED_NUMBER = 1e-11
RADIUS = 0.02
M_VALUES = np.geomspace(1.0, 1000.0, 10)
L_VALUES = np.linspace(0.0, 20.0, 9)
SRR_VALUES = (0.0, 2.0)


def solve_point(args):
    """(M, L, SRR, converged, h_c [m], p_H [Pa], seconds) of one cold solve."""
    M, L, srr, overflowing = args
    case = load_case()
    ep = case.train.cam_tappet.e_prime
    lub = case.lubricant
    w, u, alpha = moes_state(M, L, SPEED_NUMBER, RADIUS, ep, lub.eta0)
    lub = lub.with_changes(alpha=alpha)
    p_h = hertz_line_contact(w, RADIUS, ep).max_pressure
    if overflowing:
        S._System.evaluate = _overflowing_evaluate
    t = time.perf_counter()
    try:
        with np.errstate(all="ignore"):
            r = S.solve_line_contact(w, RADIUS, ep, u, srr * u, lub)
        out = (M, L, srr, True, r.h_c, p_h)
    except S.EHLConvergenceError:
        out = (M, L, srr, False, math.nan, p_h)
    return (*out, time.perf_counter() - t)


_EVALUATE = S._System.evaluate


def _overflowing_evaluate(self, P, H0, jacobian=False, H=None):
    """The residual with the viscosity formed first (exp of ln eta, then the ratio): the
    baseline, which overflows to a NaN residual at several GPa."""
    out = _EVALUATE(self, P, H0, jacobian, H)
    if out is None or not self.prob.S:
        return out
    _, _, leta, _ = S._props(P, self.prob, False)
    eta = np.exp(leta)
    y2 = (eta * self.prob.S / out["H"]) ** 2
    if not np.all(np.isfinite(np.sqrt(1.0 + y2) / eta)):
        out["A"] = np.full_like(out["A"], np.nan)
    return out


def run(points, workers):
    t = time.perf_counter()
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(solve_point, points, chunksize=1))
    else:
        rows = list(map(solve_point, points))
    return rows, time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    grid = [(M, L, s) for s in SRR_VALUES for L in L_VALUES for M in M_VALUES]
    rows, seconds = run([(*p, False) for p in grid], a.workers)
    ok = sum(r[3] for r in rows)
    for r in rows:
        if not r[3]:
            print(
                f"  not converged: M {r[0]:.3g}, L {r[1]:.3g}, SRR {r[2]:g}, "
                f"p_H {r[5] / 1e9:.2f} GPa"
            )
    slow = max(rows, key=lambda r: r[6])
    print(
        f"map M 1-1000 x L 0-20 x SRR {{0, 2}} ({len(rows)} points, U {SPEED_NUMBER:g}): "
        f"{ok} converged ({100 * ok / len(rows):.0f} %) in {seconds:.0f} s on {a.workers} "
        f"processes; slowest point {slow[6]:.1f} s (M {slow[0]:.3g}, L {slow[1]:.3g}, "
        f"SRR {slow[2]:g})"
    )
    top = [(M, L_VALUES[-1], 2.0) for M in M_VALUES]
    base, _ = run([(*p, True) for p in top], a.workers)
    mine = [r for r in rows if r[1] == L_VALUES[-1] and r[2] == 2.0]
    n_base, n_mine = sum(r[3] for r in base), sum(r[3] for r in mine)
    print(
        f"L {L_VALUES[-1]:g}, SRR 2 row: {n_mine} of {len(top)} converge; with the viscosity "
        f"formed before the ratio (the overflowing form) {n_base} of {len(top)} "
        f"(ratio {n_mine / max(n_base, 1):.2g})"
    )


if __name__ == "__main__":
    main()
