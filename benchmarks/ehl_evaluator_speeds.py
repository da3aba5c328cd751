"""The fast evaluator's film stiffness where the speed studies use it: the simulated cycles.

Run from the repository root: ``python benchmarks/ehl_evaluator_speeds.py [speeds]`` (default
300 1300 2300 3200 4000 r/min; 6-12 s per speed on two idle cores). At each speed it runs
``vtlib.simulate`` on the default case with the oil film (cam step 0.5 deg, as notebook 07),
takes the angles of the EHL regime (``vtlib.studies.ehl_regime``), and solves the film there
directly (``solve_line_contact``, its defaults, cold) at the film's simulated state: the load
per length the film carries (the elastic contact force; the frame's contact force includes
the damping), radius of curvature, u_e and u_s, recorded from the simulation's own calls of
the evaluator. The evaluator and the direct solve see the same input, so the difference is
the evaluator's own error, not a change of the dynamics. It prints, per speed:

- K_oil per angle against the direct solve, over the angles with |n| >= 0.1 (n = -d ln h_c/
  d ln w; K_oil's relative error is that of n divided by n, unbounded where n crosses zero):
  median, worst, the share above 1 %, and where the worst is in the table's (M, U, SRR);
- h_c per angle: worst;
- the two K_oil statistics notebook 07 draws its conclusions from, over the whole EHL regime
  (``vtlib.studies.summarise_frame``): the median and the harmonic mean, from the evaluator
  and from the direct solves, with the
  load exponent n at the median angle (where n is small the median moves by much more than
  the typical angle's error).
"""

import os

# one BLAS thread per process (see benchmarks/ehl.py); must be set before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402

import vtlib  # noqa: E402
from vtlib import studies  # noqa: E402
from vtlib.ehl import solve_line_contact  # noqa: E402
from vtlib.ehl.evaluator import film_evaluator  # noqa: E402

SPEEDS_RPM = (300, 1300, 2300, 3200, 4000)
CAM_STEP_DEG = 0.5
CASE = vtlib.load_case()
GEOMETRY = CASE.train.cam_tappet
WIDTH = GEOMETRY.cam_width
E_PRIME = GEOMETRY.e_prime
LUB = CASE.lubricant


def direct(states):
    """(h_c [m], dh_c/dw [m^2/N]) of cold direct solves at (w, R, u_e, u_s) states."""
    out = []
    for w, R, ue, us in states:
        r = solve_line_contact(w, R, E_PRIME, ue, us, LUB)
        out.append((r.h_c, r.dh_c_dw))
    return out


def recording(ev):
    """The evaluator's ``evaluate`` and a dict it fills: h_c [m] -> (w, R, |u_e|, |u_s|)."""
    calls = {}

    def evaluate(w, R, ue, us):
        s = ev.evaluate(w, R, ue, us)
        calls[s.h_c] = (w, R, abs(ue), abs(us))
        return s

    return evaluate, calls


def main(speeds):
    ev = film_evaluator(LUB, E_PRIME)
    print(
        f"Evaluator against direct solves at the simulated states of the EHL regime (cam step "
        f"{CAM_STEP_DEG} deg); K_oil per angle over |n| >= 0.1"
    )
    for rpm in speeds:
        t0 = time.perf_counter()
        recorder, calls = recording(ev)
        frame = vtlib.simulate(
            CASE, cam_speed_rpm=rpm, cam_step_deg=CAM_STEP_DEG, film_evaluator=recorder, warn=False
        ).frame
        regime = studies.ehl_regime(frame) & np.isfinite(frame["K_oil [N/m]"].to_numpy())
        f = frame[regime]
        # each step's film is the evaluator's state of its last call: found by its h_c
        states = [calls[h] for h in f["h_c [m]"].to_numpy()]
        w, R, ue, us = (np.array(c) for c in zip(*states, strict=True))
        half = len(states) // 2
        with ProcessPoolExecutor(2) as pool:
            solved = sum(pool.map(direct, [states[:half], states[half:]]), [])
        hc_d = np.array([s[0] for s in solved])
        k_d = -WIDTH / np.array([s[1] for s in solved])
        hc_e = f["h_c [m]"].to_numpy()
        k_e = f["K_oil [N/m]"].to_numpy()
        n = w * WIDTH / (k_d * hc_d)
        big = np.abs(n) >= 0.1
        err = np.abs(k_e / k_d - 1.0)[big] * 100.0
        i = int(np.argmax(err))
        j = np.nonzero(big)[0][i]
        U = LUB.eta0 * ue[j] / (E_PRIME * R[j])
        M = w[j] / (E_PRIME * R[j]) / math.sqrt(2.0 * U)
        # notebook 07's statistics (vtlib.studies.summarise_frame) of the simulated frame and
        # of the same frame with the direct solves' K_oil
        direct_frame = frame.copy()
        direct_frame.loc[regime, "K_oil [N/m]"] = k_d
        stats = [studies.summarise_frame(x) for x in (frame, direct_frame)]
        med_e, med_d = (x["K_oil median (EHL regime) [N/m]"] for x in stats)
        hm_e, hm_d = (x["K_oil harmonic mean (EHL regime) [N/m]"] for x in stats)
        # the load exponent at the angle whose direct K_oil is nearest the median: a median
        # that falls where n is small moves by much more than the typical angle's error
        n_med = n[int(np.argmin(np.abs(k_d - med_d)))]
        print(
            f"  {rpm:5.0f} r/min: {regime.sum()} angles in the EHL regime, {big.sum()} with "
            f"|n| >= 0.1: K_oil median {np.median(err):.2f} %, worst {err.max():.2f} % "
            f"(at M {M:.3g}, U {U:.3g}, SRR {us[j] / ue[j]:.3g}, n {n[j]:.3f}), "
            f"{(err > 1.0).mean() * 100:.0f} % of them above 1 %; h_c worst "
            f"{np.max(np.abs(hc_e / hc_d - 1.0)) * 100:.2f} %"
        )
        print(
            f"         K_oil median over the regime: evaluator {med_e:.4g} N/m, direct "
            f"{med_d:.4g} N/m ({(med_e / med_d - 1) * 100:+.2f} %; n {n_med:.3f} there); "
            "harmonic mean "
            f"{hm_e:.4g} against {hm_d:.4g} N/m ({(hm_e / hm_d - 1) * 100:+.2f} %); "
            f"{time.perf_counter() - t0:.0f} s"
        )


if __name__ == "__main__":
    main([float(s) for s in sys.argv[1:]] or SPEEDS_RPM)
