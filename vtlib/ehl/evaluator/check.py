"""The evaluator against direct solves: ``python -m vtlib.ehl.evaluator check``.

Three sets of points, each compared with cold direct solves (``solve_line_contact`` with its
defaults, the table's own cells) at the same state:

- ``random``: uniform in the table's coordinates inside its domain (:func:`random_errors`,
  :func:`measure_error`, whose summary the table's header records);
- ``midcells``: between the nodes of one axis, the other two on nodes, where the
  interpolation is least accurate along that axis (:func:`midcell_points`);
- ``cycles``: the film states of the default case's cam cycles, simulated or with the
  rigid-train force (:func:`cycle_states`).

The direct solves are the solver's defaults (``"auto"``: the grid the table's cells were solved
on) or, with ``reference_nodes`` (``--reference-nodes``), a fixed finer grid: the solver's own
grid error in the load exponents, a few tenths of a percent at most points and up to 2-3 % in
thin elastic films on 513 nodes, then no longer counts against the evaluator.

Each is stated for the default film definition, the film's share of the approach h_s and
K_oil = -L/(dh_s/dw) = L w/(n_s h_s) (docs/model.md section 5.1), and for the central film h_c
and its K_oil = L w/(n h_c), a named alternative whose relative error is unbounded where
n = -d ln h_c/d ln w crosses zero (the piezoviscous-rigid transition): it is stated over
the points with |n| >= 0.1. The current figures are in docs/numerics.md.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd

from vtlib.ehl.evaluator.build import TABLE_NODES, _hertz_pressure, _solve_point
from vtlib.ehl.evaluator.lookup import P_CAP, axis_nodes, srr_nodes
from vtlib.ehl.solver import (
    MAX_NODES,
    MIN_AUTO_NODES,
    EHLConvergenceError,
    nodes_needed,
    solve_line_contact,
)

N_FLOOR = 0.1  # |n| below which K_oil's relative error is not stated
SIMULATED_SPEEDS_RPM = (300.0, 1300.0, 2300.0, 3200.0, 4000.0)
RIGID_TRAIN_SPEEDS_RPM = (2000.0,)
CYCLE_STEP_DEG = 0.5


def _row(ev, M, U, srr, w, R, r, s):
    """One compared point: the groups, p_H and both answers (``r``: the direct solve's
    h_c, dh_c/dw, h_s, dh_s/dw; ``s``: the evaluator's FilmState)."""
    return {
        "M [-]": M,
        "U [-]": U,
        "SRR [-]": srr,
        "p_H [Pa]": _hertz_pressure(M, U, ev.e_prime),
        "h_c direct [m]": r[0],
        "h_c evaluator [m]": s.h_c,
        "n direct [-]": -r[1] * w / r[0],
        "n evaluator [-]": -s.dh_c_dw * w / s.h_c,
        "h_c error [-]": abs(s.h_c / r[0] - 1.0),
        "K_oil error [-]": abs(r[1] / s.dh_c_dw - 1.0),
        "h_s direct [m]": r[2],
        "h_s evaluator [m]": s.h_s,
        "n_s direct [-]": -r[3] * w / r[2],
        "n_s evaluator [-]": -s.dh_s_dw * w / s.h_s,
        "h_s error [-]": abs(s.h_s / r[2] - 1.0),
        "K_oil(h_s) error [-]": abs(r[3] / s.dh_s_dw - 1.0),
        "radius [m]": R,
    }


def _films(r):
    """(h_c, dh_c/dw, h_s, dh_s/dw) of a direct solve."""
    return (r.h_c, r.dh_c_dw, r.h_s, r.dh_s_dw)


def random_errors(ev, n_points=30, seed=1, n_nodes=TABLE_NODES):
    """The evaluator against direct solves at random points, one row each (DataFrame).

    Uniform in the table coordinates, SRR up to the axis top at each U, Hertz pressure below
    P_CAP, |u_e| above the entrainment floor; points whose direct solve does not converge
    are skipped (counted in ``frame.attrs["skipped"]``). Sampling goes on past ``n_points``
    until at least one point has |n| >= 0.1 (at 40 points about nine in ten have). The column
    ``own difference [-]`` is |dh_c_dw - (central difference of the evaluator's own h_c,
    relative step 1e-4)| w/h_c.
    """
    if isinstance(n_points, bool) or not isinstance(n_points, int) or n_points < 1:
        raise ValueError(f"n_points = {n_points!r} (-): a whole number of points, at least 1")
    n_nodes = reference_grid(n_nodes)
    rng = np.random.default_rng(seed)
    ax = ev.header["axes"]
    lub, ep = ev.lubricant, ev.e_prime
    rows, skipped = [], 0
    while len(rows) < n_points or not any(abs(d["n direct [-]"]) >= N_FLOOR for d in rows):
        M = math.exp(rng.uniform(math.log(ax["M"][0]), math.log(ax["M"][1])))
        U = math.exp(rng.uniform(math.log(ax["U"][0]), math.log(ax["U"][1])))
        if _hertz_pressure(M, U, ep) > P_CAP:
            continue
        k = ax["SRR cluster"]
        srr = math.expm1(rng.uniform(0.0, math.log1p(k))) * ev.srr_top(U) / k
        # a radius that keeps |u_e| above the entrainment floor (the answer in these groups
        # does not depend on R): floor points are a rule, not an interpolation error
        r_floor = 1.01 * ev.entrainment_floor * lub.eta0 / (U * ep)
        R = max(rng.uniform(0.005, 0.07), r_floor)
        try:
            r, (w, R, u, us) = _solve_point(M, U, srr, lub, ep, R=R, n_nodes=n_nodes)
        except EHLConvergenceError:
            skipped += 1  # no direct answer to compare with
            continue
        s = ev.evaluate(w, R, u, us)
        row = _row(ev, M, U, srr, w, R, _films(r), s)
        d = 1e-4 * w
        fd = (ev.evaluate(w + d, R, u, us).h_c - ev.evaluate(w - d, R, u, us).h_c) / (2 * d)
        row["own difference [-]"] = abs(fd - s.dh_c_dw) / abs(s.h_c / w)
        rows.append(row)
    frame = pd.DataFrame(rows)
    frame.attrs.update(seed=seed, skipped=skipped, nodes=n_nodes)
    return frame


def measure_error(ev, n_points=30, seed=1, n_nodes=TABLE_NODES):
    """Relative errors of h_s, K_oil(h_s), h_c and K_oil(h_c) against direct solves at random
    points (:func:`random_errors`) as a dict, and the consistency of dh_c_dw with a central
    difference of the evaluator's own h_c (in n)."""
    f = random_errors(ev, n_points, seed, n_nodes)
    e_hs = f["h_s error [-]"].to_numpy()
    e_ks = f["K_oil(h_s) error [-]"].to_numpy()
    wk = f.iloc[int(np.argmax(e_ks))]
    e_hc = f["h_c error [-]"].to_numpy()
    wa = f.iloc[int(np.argmax(e_hc))]
    low = f["p_H [Pa]"].to_numpy() <= 1e9
    big = f[np.abs(f["n direct [-]"].to_numpy()) >= N_FLOOR]
    e_k = big["K_oil error [-]"].to_numpy()
    worst_k = big.sort_values("K_oil error [-]", ascending=False, kind="stable").head(3)
    e_n = np.abs(f["n evaluator [-]"] - f["n direct [-]"]).to_numpy()
    return {
        "points": len(f),
        "seed": seed,
        "h_s max": float(np.max(e_hs)),
        "h_s median": float(np.median(e_hs)),
        "K_oil(h_s) max": float(np.max(e_ks)),
        "K_oil(h_s) median": float(np.median(e_ks)),
        "K_oil(h_s) worst at": dict(
            _where(wk),
            **{
                "n_s direct": float(wk["n_s direct [-]"]),
                "n_s evaluator": float(wk["n_s evaluator [-]"]),
            },
        ),
        "h_c max": float(np.max(e_hc)),
        "h_c median": float(np.median(e_hc)),
        "h_c worst at": _where(wa),
        "h_c max where p_H <= 1 GPa (the default case's reach)": float(np.max(e_hc[low])),
        "points with p_H <= 1 GPa": int(low.sum()),
        "K_oil max (|n| >= 0.1)": float(np.max(e_k)),
        "K_oil median (|n| >= 0.1)": float(np.median(e_k)),
        "points with |n| >= 0.1": len(e_k),
        "K_oil worst points (|n| >= 0.1)": [
            dict(
                _where(d),
                **{
                    "n direct": float(d["n direct [-]"]),
                    "n evaluator": float(d["n evaluator [-]"]),
                    "K_oil error": float(d["K_oil error [-]"]),
                },
            )
            for _, d in worst_k.iterrows()
        ],
        "load exponent n max abs error": float(np.max(e_n)),
        "load exponent n median abs error": float(np.median(e_n)),
        "dh_c_dw vs difference of own h_c, max abs error in n": float(
            f["own difference [-]"].max()
        ),
        "points where the direct solve did not converge (skipped)": f.attrs["skipped"],
    }


def _where(d):
    return {k: float(d[c]) for k, c in (("M", "M [-]"), ("U", "U [-]"), ("SRR", "SRR [-]"))} | {
        "p_H [Pa]": float(d["p_H [Pa]"])
    }


def error_statement(err):
    """The measured error of :func:`measure_error` in words."""
    wa = err["h_c worst at"]
    wk = err["K_oil(h_s) worst at"]
    low = err["h_c max where p_H <= 1 GPa (the default case's reach)"]
    return (
        f"h_s (the film's share of the approach) against direct solves at {err['points']} "
        f"random points (seed {err['seed']}): median {100 * err['h_s median']:.2g} %, worst "
        f"{100 * err['h_s max']:.2g} %; K_oil(h_s): median "
        f"{100 * err['K_oil(h_s) median']:.2g} %, worst {100 * err['K_oil(h_s) max']:.2g} % "
        f"(at M = {wk['M']:.3g}, U = {wk['U']:.3g}, SRR = {wk['SRR']:.3g}; n_s direct "
        f"{wk['n_s direct']:.4f}, evaluator {wk['n_s evaluator']:.4f}). "
        f"h_c against direct solves at {err['points']} random points (seed {err['seed']}) "
        "inside the table's domain (Hertz pressure up to the cap, SRR up to the axis top at "
        f"each U): median {100 * err['h_c median']:.2g} %, worst "
        f"{100 * err['h_c max']:.2g} % (at M = {wa['M']:.3g}, U = {wa['U']:.3g}, "
        f"SRR = {wa['SRR']:.3g}, p_H = {wa['p_H [Pa]'] / 1e9:.2g} GPa); worst "
        f"{100 * low:.2g} % over the {err['points with p_H <= 1 GPa']} points with "
        "p_H <= 1 GPa, which covers what the default case reaches (0.9 GPa). K_oil: median "
        f"{100 * err['K_oil median (|n| >= 0.1)']:.2g} %, worst "
        f"{100 * err['K_oil max (|n| >= 0.1)']:.2g} % where |n| >= 0.1; the load exponent n "
        f"within {err['load exponent n max abs error']:.2g} (median "
        f"{err['load exponent n median abs error']:.2g}); dh_c_dw is the derivative of the "
        "evaluator's own h_c (difference check: "
        f"{err['dh_c_dw vs difference of own h_c, max abs error in n']:.1g} in n). Between "
        "the nodes and over cam cycles: python -m vtlib.ehl.evaluator check --points "
        "midcells|cycles (docs/numerics.md)."
    )


def midcell_points(ev):
    """(M, U, SRR) between the nodes of one axis, the other two on nodes, as
    ``{axis: points}``: the SRR cells' midpoints in the SRR coordinate (every fourth M node,
    the coarse U nodes), the M cells' log-midpoints (the coarse U nodes, SRR nodes 0, 3 and
    6 of each U line), the U cells' log-midpoints (every fourth M node, SRR nodes 0, 3, 6);
    only points inside the domain (p_H up to P_CAP, SRR up to the axis top)."""
    ax = ev.header["axes"]
    m_all, u_all = axis_nodes(ax, "M"), axis_nodes(ax, "U")
    ms, us = m_all[2::4], axis_nodes({"U": ax["U"]}, "U")
    few = [0, 3, 6]
    k = ax["SRR cluster"]
    t = np.linspace(0.0, math.log1p(k), ax["SRR"][2])
    t_mid = 0.5 * (t[1:] + t[:-1])

    def mid(nodes):
        return np.exp(0.5 * (np.log(nodes[1:]) + np.log(nodes[:-1])))

    sets = {
        "SRR": [(M, U, s) for M in ms for U in us for s in np.expm1(t_mid) * ev.srr_top(U) / k],
        "M": [(M, U, s) for U in us for s in srr_nodes(U, ax)[few] for M in mid(m_all)],
        "U": [(M, U, srr_nodes(U, ax)[j]) for M in ms for j in few for U in mid(u_all)],
    }
    return {
        key: [
            (float(M), float(U), float(s))
            for M, U, s in pts
            if _hertz_pressure(M, U, ev.e_prime) <= P_CAP and s <= ev.srr_top(U)
        ]
        for key, pts in sets.items()
    }


def _state(ev, M, U, srr):
    """(w, R, u_e, u_s) of the groups at R = 20 mm, or the smallest radius that keeps |u_e|
    above the entrainment floor (the answer in the groups does not depend on R)."""
    lub, ep = ev.lubricant, ev.e_prime
    R = max(0.02, 1.01 * ev.entrainment_floor * lub.eta0 / (U * ep))
    u = U * ep * R / lub.eta0
    return M * math.sqrt(2.0 * U) * ep * R, R, u, srr * u


def reference_grid(n_nodes):
    """``n_nodes`` checked as the direct solves' grid: "auto" (the solver's choice, the
    table's own cells) or a whole number of nodes from the solver's MIN_AUTO_NODES to its
    MAX_NODES."""
    if n_nodes == "auto":
        return n_nodes
    if isinstance(n_nodes, bool) or not isinstance(n_nodes, (int, np.integer)):
        raise ValueError(
            f"reference nodes = {n_nodes!r} (-): 'auto' or a whole number of grid nodes, "
            f"{MIN_AUTO_NODES} to {MAX_NODES}"
        )
    if not MIN_AUTO_NODES <= n_nodes <= MAX_NODES:
        raise ValueError(
            f"reference nodes = {n_nodes} (-): the direct solves' grid takes {MIN_AUTO_NODES} "
            f"to {MAX_NODES} nodes, or 'auto'"
        )
    return int(n_nodes)


def _direct(task):
    """Cold direct solves (h_c, dh_c/dw) at states (None where a solve does not converge);
    on a given grid, or the contact's a-priori need where that is finer."""
    states, lub, ep, n_nodes = task
    out = []
    for w, R, ue, us in states:
        n = n_nodes if n_nodes == "auto" else max(n_nodes, nodes_needed(w, R, ep, ue, lub))
        try:
            r = solve_line_contact(w, R, ep, ue, us, lub, n_nodes=n)
            out.append(_films(r))
        except EHLConvergenceError:
            out.append(None)
    return out


def compare(ev, states, workers=2, n_nodes=TABLE_NODES):
    """The evaluator against cold direct solves at states (w [N/m], R [m], u_e [m/s],
    u_s [m/s]), one row each (DataFrame); states below the entrainment floor (a rule, not an
    interpolation) and solves that do not converge are left out and counted in
    ``frame.attrs``. ``n_nodes``: the direct solves' grid (:func:`reference_grid`)."""
    n_nodes = reference_grid(n_nodes)
    states = [tuple(map(float, s)) for s in states]
    kept = [s for s in states if abs(s[2]) >= ev.entrainment_floor]
    n_tasks = max(1, min(len(kept), 8 * workers))
    tasks = [(kept[i::n_tasks], ev.lubricant, ev.e_prime, n_nodes) for i in range(n_tasks)]
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            parts = list(pool.map(_direct, tasks))
    else:
        parts = list(map(_direct, tasks))
    solved = [None] * len(kept)
    for i, part in enumerate(parts):
        solved[i::n_tasks] = part
    rows, failed = [], 0
    lub, ep = ev.lubricant, ev.e_prime
    for (w, R, ue, us), r in zip(kept, solved, strict=True):
        if r is None:
            failed += 1
            continue
        U = lub.eta0 * abs(ue) / (ep * R)
        M = w / (ep * R) / math.sqrt(2.0 * U)
        rows.append(_row(ev, M, U, abs(us / ue), w, R, r, ev.evaluate(w, R, ue, us)))
    frame = pd.DataFrame(rows)
    frame.attrs.update(floor=len(states) - len(kept), skipped=failed, nodes=n_nodes)
    return frame


def cycle_states(case, ev, cam_speed_rpm, force="simulated", cam_step_deg=CYCLE_STEP_DEG):
    """The film states (w, R, u_e, u_s) of the EHL regime of one cam cycle of ``case``.

    ``force="simulated"``: the states the evaluator saw in ``vtlib.simulate`` (the load per
    length the film carries, its radius and speeds); ``"rigid-train"``: the flat-tappet
    kinematics with ``vtlib.dynamics.rigid_train_force``.
    """
    from vtlib import dynamics, studies
    from vtlib.ehl.cycle import cycle

    if force == "simulated":
        from vtlib.dynamics.contact_law import REVERSAL_FLOOR
        from vtlib.ehl.evaluator.lookup import FilmEvaluator

        # the simulation's own evaluator: the same table, floored at |u_e| as the default law
        # floors it (the reversal on), so that the run is the default run
        sim = FilmEvaluator(ev.table, ev.header, entrainment_floor=REVERSAL_FLOOR)
        keys, calls = [], []

        def recorder(w, R, ue, us):
            s = sim.evaluate(w, R, ue, us)
            # with load sharing the film is evaluated at (w/gamma, gamma R, ...) and the frame
            # holds gamma h_c at the kinematic R: h_c R is the same product in both
            keys.append(s.h_c * R)
            calls.append((w, R, abs(ue), abs(us)))
            return s

        frame = dynamics.simulate(
            case,
            cam_speed_rpm=cam_speed_rpm,
            cam_step_deg=cam_step_deg,
            film_evaluator=recorder,
            warn=False,
        ).frame
        regime = studies.ehl_regime(frame) & np.isfinite(frame["K_oil [N/m]"].to_numpy())
        # each step's film is the evaluator's state of one of its calls, found by h_c R: to
        # round-off, or to the sharing's last step in ln gamma_1 taken on the film image's
        # tangent (below mixed.LINEAR_STEP, 3e-5); steps whose film is not an evaluator state
        # (the reversal's squeeze film) have no match and are left out
        f = frame.loc[regime]
        wanted = f["h_c [m]"].to_numpy() * f["radius of curvature [m]"].to_numpy()
        order = np.argsort(keys)
        ks = np.asarray(keys)[order]
        at = np.clip(np.searchsorted(ks, wanted), 1, len(ks) - 1)
        near = np.where(np.abs(ks[at - 1] - wanted) < np.abs(ks[at] - wanted), at - 1, at)
        found = np.abs(ks[near] / wanted - 1.0) <= 1e-4
        return [calls[order[i]] for i in near[found]]
    if force != "rigid-train":
        raise ValueError(f"force = {force!r}: 'simulated' or 'rigid-train'")
    g = case.train.cam_tappet
    dyn = dynamics.prepare(case)
    frame = cycle(
        case.cam,
        case.lubricant,
        lambda th: dynamics.rigid_train_force(case, th, cam_speed_rpm, dyn),
        cam_speed_rpm,
        g.base_radius,
        g.cam_width,
        g.e_prime,
        cam_angles_deg=np.arange(0.0, 360.0, cam_step_deg),
        evaluator=ev,
    )
    f = frame[frame["EHL regime"]]
    cols = ("load_per_length [N/m]", "radius [m]", "u_e [m/s]", "u_s [m/s]")
    return list(zip(*(f[c].to_numpy() for c in cols), strict=True))


def summarise(frame):
    """Median and worst of the h_s, K_oil(h_s), h_c and K_oil errors (K_oil(h_c) over
    |n| >= 0.1), where the worst lie, and the shares of K_oil errors above 1 %."""
    big = frame[np.abs(frame["n direct [-]"].to_numpy()) >= N_FLOOR]
    out = {"points": len(frame), "points with |n| >= 0.1": len(big)}
    if not frame.empty:
        out["K_oil(h_s) share above 1 %"] = float(
            np.mean(frame["K_oil(h_s) error [-]"].to_numpy() > 0.01)
        )
    for name, f in (("h_s", frame), ("K_oil(h_s)", frame), ("h_c", frame), ("K_oil", big)):
        if f.empty:
            continue
        e = f[f"{name} error [-]"].to_numpy()
        out[f"{name} median"] = float(np.median(e))
        out[f"{name} max"] = float(e.max())
        out[f"{name} worst at"] = f.iloc[int(np.argmax(e))]
    if not big.empty:
        out["K_oil share above 1 %"] = float(np.mean(big["K_oil error [-]"].to_numpy() > 0.01))
    return out


def report(label, frame):
    """The summary of a compared set in words (a few lines)."""
    s = summarise(frame)
    left = ", ".join(
        f"{frame.attrs[k]} {what}"
        for k, what in (("floor", "below the entrainment floor"), ("skipped", "not converged"))
        if frame.attrs.get(k)
    )
    lines = [f"{label}: {s['points']} points" + (f" ({left}, left out)" if left else "")]
    if s["points"] == 0:
        return lines[0]

    def at(d):
        return (
            f"M {d['M [-]']:.3g}, U {d['U [-]']:.3g}, SRR {d['SRR [-]']:.3g}, "
            f"p_H {d['p_H [Pa]'] / 1e9:.2g} GPa"
        )

    lines.append(
        f"  h_s: median {100 * s['h_s median']:.2g} %, worst {100 * s['h_s max']:.2g} % "
        f"(at {at(s['h_s worst at'])})"
    )
    d = s["K_oil(h_s) worst at"]
    lines.append(
        f"  K_oil(h_s): median {100 * s['K_oil(h_s) median']:.2g} %, worst "
        f"{100 * s['K_oil(h_s) max']:.3g} % (at {at(d)}; n_s direct {d['n_s direct [-]']:.4f}, "
        f"evaluator {d['n_s evaluator [-]']:.4f}), {100 * s['K_oil(h_s) share above 1 %']:.0f} % "
        "of the points above 1 %"
    )
    lines.append(
        f"  h_c: median {100 * s['h_c median']:.2g} %, worst {100 * s['h_c max']:.2g} % "
        f"(at {at(s['h_c worst at'])})"
    )
    if "K_oil max" in s:
        d = s["K_oil worst at"]
        lines.append(
            f"  K_oil(h_c) ({s['points with |n| >= 0.1']} points with |n| >= 0.1): median "
            f"{100 * s['K_oil median']:.2g} %, worst {100 * s['K_oil max']:.3g} % (at {at(d)}; "
            f"n direct {d['n direct [-]']:.4f}, evaluator {d['n evaluator [-]']:.4f}), "
            f"{100 * s['K_oil share above 1 %']:.0f} % of them above 1 %"
        )
    return "\n".join(lines)


def check(
    ev,
    points="random",
    case=None,
    count=40,
    seed=7,
    speeds_rpm=None,
    force="simulated",
    workers=2,
    reference_nodes=TABLE_NODES,
):
    """Print the evaluator's errors against direct solves for one set of ``points``
    ("random", "midcells" or "cycles"; the module docstring) and return their frames.
    ``reference_nodes``: the direct solves' grid (:func:`reference_grid`)."""
    reference_nodes = reference_grid(reference_nodes)
    against = "" if reference_nodes == "auto" else f", direct solves on {reference_nodes} nodes"
    t0 = time.perf_counter()
    frames = {}
    if points == "random":
        f = random_errors(ev, count, seed, n_nodes=reference_nodes)
        label = f"{count} random points (seed {seed}{against})"
        frames[label] = f
        print(report(label, f))
        print(
            "  dh_c_dw against a central difference of the evaluator's own h_c: within "
            f"{f['own difference [-]'].max():.1g} in n"
        )
    elif points == "midcells":
        for key, pts in midcell_points(ev).items():
            f = compare(ev, [_state(ev, *p) for p in pts], workers, reference_nodes)
            label = f"between the {key} nodes (the other two axes on nodes{against})"
            frames[label] = f
            print(report(label, f), flush=True)
    elif points == "cycles":
        if case is None:
            from vtlib.case import load_case

            case = load_case()
        default = SIMULATED_SPEEDS_RPM if force == "simulated" else RIGID_TRAIN_SPEEDS_RPM
        for rpm in speeds_rpm or default:
            f = compare(ev, cycle_states(case, ev, rpm, force), workers, reference_nodes)
            label = f"{rpm:.0f} r/min cycle ({force} force{against}), the EHL regime's angles"
            frames[label] = f
            print(report(label, f), flush=True)
    else:
        raise ValueError(f"points = {points!r}: 'random', 'midcells' or 'cycles'")
    print(f"({time.perf_counter() - t0:.0f} s)")
    return frames
