"""The evaluator's audit command against direct solves (vtlib.ehl.evaluator.check)."""

import math

import numpy as np
import pytest

import vtlib
from vtlib.ehl.evaluator import film_evaluator
from vtlib.ehl.evaluator.__main__ import main
from vtlib.ehl.evaluator.build import _solve_point
from vtlib.ehl.evaluator.check import (
    _state,
    compare,
    cycle_states,
    midcell_points,
    random_errors,
    reference_grid,
    report,
)
from vtlib.ehl.evaluator.lookup import axis_nodes

CASE = vtlib.load_case()
HC_TOL = 0.005  # the evaluator's stated h_c accuracy (docs/numerics.md)


def test_check_command_compares_with_direct_solves(capsys):
    ev = film_evaluator(CASE.lubricant, CASE.train.cam_tappet.e_prime)
    # the random audit from the command line: h_c and K_oil against direct solves, in words
    main(["check", "--points", "random", "--count", "3", "--seed", "2"])
    out = capsys.readouterr().out
    assert "h_c: median" in out and "K_oil" in out, f"the report names h_c and K_oil: {out}"
    # the mid-cell points of M lie at the log-midpoints of the M cells, inside the domain
    pts = midcell_points(ev)
    lnm = np.log(axis_nodes(ev.header["axes"], "M"))
    mids = 0.5 * (lnm[1:] + lnm[:-1])
    assert all(np.min(np.abs(mids - math.log(M))) < 1e-12 for M, _, _ in pts["M"]), (
        "every M audit point at a cell's log-midpoint"
    )
    f = compare(ev, [_state(ev, *p) for p in pts["M"][::150]], workers=1)
    assert len(f) == len(pts["M"][::150]), "every point solved and compared"
    assert f["h_c error [-]"].max() < HC_TOL, "h_c within the stated 0.5 % between M nodes"
    assert "h_c: median" in report("M mid-cells", f), "the report in words"
    # the film states of a rigid-train cycle: loaded, above the entrainment floor
    states = np.array(cycle_states(CASE, ev, 2000.0, force="rigid-train"))
    assert len(states) > 100 and np.all(states[:, 0] > 0.0), "the EHL regime's loaded angles"
    assert np.all(np.abs(states[:, 2]) > ev.entrainment_floor), "above the entrainment floor"


def test_simulated_cycle_states_are_the_evaluator_states_the_simulation_used():
    """With load sharing the simulation evaluates the film at (w/gamma, gamma R, u_e/gamma^2,
    u_s/gamma): the audit finds each EHL-regime step's film state among the evaluator's calls
    (by h_c R, which the scaling keeps), so every state it returns is one the law used."""
    ev = film_evaluator(CASE.lubricant, CASE.train.cam_tappet.e_prime)
    frame = vtlib.simulate(CASE, cam_speed_rpm=2300.0, cam_step_deg=1.0, warn=False).frame
    regime = vtlib.studies.ehl_regime(frame) & np.isfinite(frame["K_oil [N/m]"].to_numpy())
    shared = (frame.loc[regime, "asperity load share [-]"] > 1e-6).sum()
    states = cycle_states(CASE, ev, 2300.0, cam_step_deg=1.0)
    assert shared > 0, "the cycle has load-sharing steps (gamma > 1) to find"
    assert len(states) >= 0.95 * regime.sum(), (
        f"{len(states)} of {regime.sum()} EHL-regime steps found among the evaluator's calls"
    )
    products = sorted(ev.evaluate(*s).h_c * s[1] for s in states)
    wanted = frame.loc[regime, "h_c [m]"] * frame.loc[regime, "radius of curvature [m]"]
    near = np.min(np.abs(np.log(products)[:, None] - np.log(wanted.to_numpy())[None, :]), axis=1)
    assert near.max() <= 1e-4, "each found state gives its step's h_c R (to the sharing's step)"


def test_random_audit_on_a_given_grid_is_the_solve_on_that_grid(capsys):
    """``--reference-nodes``: the direct answer is the solver's on that grid (or the contact's
    a-priori need where finer), not its default grid; a grid outside 513-4097 is refused."""
    ev = film_evaluator(CASE.lubricant, CASE.train.cam_tappet.e_prime)
    f = random_errors(ev, 1, seed=3, n_nodes=1025)
    d = f.iloc[0]
    args = (d["M [-]"], d["U [-]"], d["SRR [-]"], ev.lubricant, ev.e_prime)
    fixed, _ = _solve_point(*args, R=d["radius [m]"], n_nodes=1025)
    assert fixed.x.size >= 1025, "the reference solved on at least the given grid"
    assert d["h_s direct [m]"] == pytest.approx(fixed.h_s, rel=1e-12), "the given grid's h_s"
    assert f.attrs["nodes"] == 1025, "the frame records its reference grid"
    main(
        ["check", "--points", "random", "--count", "1", "--seed", "3", "--reference-nodes", "1025"]
    )
    assert "direct solves on 1025 nodes" in capsys.readouterr().out, "the report names the grid"
    for bad in (257, 8193, 1025.0, "fine"):
        with pytest.raises(ValueError, match="reference nodes"):
            reference_grid(bad)
