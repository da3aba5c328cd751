"""Line-contact EHL solver against known results (docs/validation.md), tolerances stated.

The load exponent n = -d ln h_c/d ln w sets K_oil = w L/(n h_c): K_oil within 1 % needs n
within 1 % of itself, the target the grid choices below are held to (docs/numerics.md).
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import vtlib
from vtlib import ehl
from vtlib.ehl import Lubricant, solver

E_PRIME = vtlib.load_case().train.cam_tappet.e_prime  # the default case's steel on steel [Pa]
R = 0.01
# each fit under its own conditions
MOES_OIL = Lubricant(viscosity_model="barus", density_model="incompressible", tau0=math.inf)
PAN_OIL = Lubricant(tau0=math.inf)  # Roelands + Dowson-Higginson, Newtonian
RIGID_OIL = Lubricant(
    alpha=0.0, viscosity_model="barus", density_model="incompressible", tau0=math.inf
)


def test_rigid_isoviscous_limit_is_martin():
    # M = 0.014: elastic deflection ~1e-4 of the film; Reynolds outlet: w h0/(eta0 u R) = 4.895
    w, u = 100.0, 1.0
    r = ehl.solve_line_contact(w, R, E_PRIME, u, 0.0, RIGID_OIL)
    assert r.moes_M < 0.05, f"rigid-isoviscous regime (M = {r.moes_M:.3g})"
    martin = w * r.h_min / (RIGID_OIL.eta0 * u * R)
    assert martin == pytest.approx(4.895, rel=0.01), (
        f"Martin's w h0/(eta0 u R) = 4.895 within 1 % (inlet truncation, elasticity): {martin:.4f}"
    )
    assert r.load_residual <= 1e-6, "load balance to 1e-6"
    # K_oil = w L/h exactly when h ~ 1/w (tolerance 0.5 %: the residual elasticity)
    k = ehl.oil_film_stiffness(w, R, E_PRIME, u, 0.014, 0.0, RIGID_OIL, result=r)
    assert k == pytest.approx(w * 0.014 / r.h_c, rel=5e-3), (
        "K_oil = w L/h within 0.5 % in the rigid-isoviscous limit (h proportional to 1/w)"
    )


def test_dry_offset_tends_to_the_continuum_and_is_smooth():
    # H0_dry on the solver's grid and kernel -> -(1/4 + ln 2/2) = -0.5966 as dX^2 (the
    # offset of the dry Hertz contact, docs/model.md section 5.1)
    exact = -(0.25 + 0.5 * math.log(2.0))
    err = [solver.dry_offset(dx)[0] - exact for dx in (0.08, 0.04, 0.02)]
    assert abs(err[-1]) < 3e-5, f"within 3e-5 of -0.5966 at dX 0.02: {err[-1]:.1e}"
    for a, b in zip(err, err[1:], strict=False):
        assert b / a == pytest.approx(0.25, abs=0.02), "second order: halving dX quarters it"
    # below dX 0.02 the quadratic in dX^2 through the direct values stands for them
    direct = solver._dry_offset_direct(0.005)
    assert solver.dry_offset(0.005)[0] == pytest.approx(direct, abs=1e-9), (
        "the series within 1e-9 of the direct dry contact at dX 0.005"
    )
    # from dX 0.02 the spline through direct values stands for them (within their own
    # residual wiggle at few contact nodes, and far below the films of such coarse grids)
    for dx, tol in ((0.031, 1e-7), (0.0873, 1e-6), (0.2, 2e-5)):
        assert solver.dry_offset(dx)[0] == pytest.approx(solver._dry_offset_direct(dx), abs=tol)
    # the edge between the nodes: no sawtooth, dH0/d(dX) is its own difference quotient
    for dx in (0.0317, 0.0501):
        h = 1e-3 * dx
        fd = (solver.dry_offset(dx + h)[0] - solver.dry_offset(dx - h)[0]) / (2 * h)
        assert solver.dry_offset(dx)[1] == pytest.approx(fd, rel=2e-2), (
            f"dH0_dry/d(dX) is the derivative of H0_dry (dX {dx})"
        )


def _map_exponents(M, L, **kw):
    """(n_c, n_s) of the solve at Moes's M, L (``_map_state``): -d ln h/d ln w."""
    r = ehl.solve_line_contact(*_map_state(M, L, 0.0, **kw))
    w = r.load_per_length
    return -r.dh_c_dw * w / r.h_c, -r.dh_s_dw * w / r.h_s, r


def test_separation_is_martins_rigid_film_in_the_rigid_isoviscous_limit():
    # h_s = h_c + the centre deflection of the dry Hertz contact less that of the film's
    # pressure, spread over sqrt(2 R h): a relative excess of order ln(H)/H (H = h R/b^2),
    # which vanishes as M -> 0 (measured +0.04 % at M 0.014, +0.68 % at M 0.054, +1.8 % at
    # M 0.1, where H is 95: h_s is Martin's film within 1 % up to M of about 0.07 only, while
    # h_c stays within 0.5 % of it; against Martin both films are also about 0.3 % thin from
    # the truncated inlet)
    excess = []
    for w in (100.0, 400.0, 740.0):  # M 0.014, 0.054 and 0.1
        r = ehl.solve_line_contact(w, R, E_PRIME, 1.0, 0.0, RIGID_OIL)
        martin = ehl.martin_rigid_film(w, R, 1.0, RIGID_OIL.eta0)
        excess.append(r.h_s / r.h_c - 1.0)
        H = r.h_c * R / r.hertz_half_width**2
        assert 0.0 < excess[-1] < math.log(H) / H, f"the excess below ln(H)/H at H {H:.0f}"
        assert r.h_c == pytest.approx(martin, rel=5e-3), f"h_c: Martin's at M {r.moes_M:.3g}"
        n_s = -r.dh_s_dw * w / r.h_s
        if r.moes_M > 0.07:
            assert 0.01 < r.h_s / martin - 1.0 < 0.025, "M 0.1: h_s 1-2.5 % above Martin"
            continue
        assert r.h_s == pytest.approx(martin, rel=5e-3), (
            f"h_s within 0.5 % of Martin's film at M {r.moes_M:.3g}: {r.h_s / martin - 1:+.2%}"
        )
        assert n_s == pytest.approx(1.0, abs=0.02), (
            f"h_s proportional to 1/w within 0.02 in the exponent (M {r.moes_M:.3g}): {n_s:.4f}"
        )
        assert ehl.oil_film_stiffness(w, R, E_PRIME, 1.0, 0.014, 0.0, RIGID_OIL, result=r) == (
            pytest.approx(w * 0.014 / (n_s * r.h_s), rel=1e-12)
        ), "K_oil = -L dw/dh_s, the default definition"
    assert 0.0 < excess[0] < excess[1] < excess[2] < 0.025, (
        f"h_s exceeds h_c by under 2.5 %, more as M grows (elasticity): {np.round(excess, 5)}"
    )


def test_separation_is_nearly_load_independent_in_the_piezoviscous_rigid_regime():
    # L 20, M 0.6-2.5: Moes's piezoviscous-rigid plateau (H_RP above H_RI and below H_EP),
    # where h_c at x = 0 rises with load (n_c down to -0.26) while the bodies' separation
    # hardly moves: |n_s| <= 0.1, a tenth of the rigid-isoviscous exponent
    plateau = (0.6, 0.86, 1.22, 1.73, 2.46)
    n_c, n_s = zip(*(_map_exponents(M, 20.0)[:2] for M in plateau), strict=True)
    assert max(abs(n) for n in n_s) <= 0.1, f"|n_s| <= 0.1 over the plateau: {np.round(n_s, 3)}"
    assert min(n_s) > 0.0, f"h_s falls with load (K_oil(h_s) > 0): {np.round(n_s, 3)}"
    assert min(n_c) < -0.1, f"where h_c rises with load: {np.round(n_c, 3)}"


@pytest.mark.parametrize("M, L", [(1.6, 10.0), (1.22, 20.0)])
def test_separation_stiffness_is_positive_where_the_central_one_is_negative(M, L):
    # the piezoviscous-rigid transition (the default cam's flanks): x = 0 lies on the inlet
    # slope while the pressure peak sweeps across it, so h_c rises with load (measured
    # n_c -0.20 and -0.26); the separation falls (n_s 0.09, 0.03)
    n_c, n_s, r = _map_exponents(M, L)
    L_cam = 0.014
    k_s, k_c = r.k_oil(L_cam), r.k_oil(L_cam, "central")
    assert n_c < -0.1 and k_c < 0.0, f"K_oil(h_c) < 0 here: n_c {n_c:.3f}"
    assert n_s > 0.01 and k_s > 0.0, f"K_oil(h_s) > 0: n_s {n_s:.3f}"
    assert k_s == pytest.approx(r.load_per_length * L_cam / (n_s * r.h_s), rel=1e-12)
    assert r.h_s > r.h_min > 0.0, "the separation exceeds the minimum film"


# (w [N/m], u_mean [m/s]) with M from 5.8 to 58, L from 3.9 to 12, p_H 0.34-1.04 GPa
MOES_POINTS = [(3e4, 0.05), (3e4, 0.5), (1e5, 0.5), (1e5, 5.0), (3e5, 0.5), (3e5, 5.0)]


@pytest.mark.parametrize("w,u", MOES_POINTS)
def test_central_film_matches_moes(w, u):
    n = ehl.nodes_needed(w, R, E_PRIME, u, MOES_OIL)
    r = ehl.solve_line_contact(w, R, E_PRIME, u, 0.0, MOES_OIL, n_nodes=n)
    assert 5 <= r.moes_M <= 60 and r.hertz_pressure < 1.5e9, "where Moes's elastic terms rule"
    hm = ehl.moes_central_film(w, R, E_PRIME, u, MOES_OIL.eta0, MOES_OIL.alpha)
    assert r.h_c == pytest.approx(hm, rel=0.05), (
        f"h_c within 5 % of Moes (his fit scatters a few % about solutions): {r.h_c / hm - 1:+.2%}"
    )
    assert r.load_residual <= 1e-6, "load balance to 1e-6"


@pytest.mark.parametrize("w,u", [(3e4, 0.5), (1e5, 0.5), (3e5, 0.5), (3e5, 5.0)])
def test_minimum_film_matches_pan_hamrock(w, u):
    n = ehl.nodes_needed(w, R, E_PRIME, u, PAN_OIL)
    r = ehl.solve_line_contact(w, R, E_PRIME, u, 0.0, PAN_OIL, n_nodes=n)
    hp = ehl.pan_hamrock_min_film(w, R, E_PRIME, u, PAN_OIL.eta0, PAN_OIL.alpha)
    assert r.h_min == pytest.approx(hp, rel=0.15), (
        f"h_min within 15 % of Pan & Hamrock's fit (its stated scatter): {r.h_min / hp - 1:+.1%}"
    )


def test_heavy_load_approaches_hertz():
    # M = 182, p_H = 1.0 GPa (on the grid the solver asks for): the pressure zone ends at the
    # Hertz half-width (within 2 %), and the pressure away from inlet and spike is Hertzian
    # (within 2 % of p_H)
    w, u = 3e5, 0.05
    n = ehl.nodes_needed(w, R, E_PRIME, u, MOES_OIL)
    r = ehl.solve_line_contact(w, R, E_PRIME, u, 0.0, MOES_OIL, n_nodes=n)
    assert r.moes_M > 150, f"heavy load (M = {r.moes_M:.0f})"
    hz = ehl.hertz_line_contact(w, R, E_PRIME)
    assert r.hertz_half_width == pytest.approx(hz.half_width, rel=1e-12), "Hertz's b (Johnson)"
    X = r.x / hz.half_width
    P = r.p / hz.max_pressure
    assert X[P > 0][-1] == pytest.approx(1.0, abs=0.02), (
        "the pressure zone ends at the Hertz half-width (2 %)"
    )
    for xq in (-0.7, -0.3, 0.0, 0.4):
        assert np.interp(xq, X, P) == pytest.approx(math.sqrt(1 - xq**2), abs=0.02), (
            f"Hertz's elliptic pressure at X = {xq} within 2 % of p_H"
        )


def test_eyring_without_sliding_is_newtonian_and_sliding_thins_the_film():
    args = (2e5, 0.01, E_PRIME, 1.0)
    newt = ehl.solve_line_contact(*args, 0.0, Lubricant(tau0=math.inf))
    ey0 = ehl.solve_line_contact(*args, 0.0, Lubricant(tau0=5e6))
    assert ey0.h_c == pytest.approx(newt.h_c, rel=1e-10), "no sliding: Eyring is Newtonian"
    # slide-to-roll ratio 6 with a 5 MPa Eyring stress: both films thinner by more than 1 %;
    # at light load and moderate sliding h_c can rise by under 1 % while h_min still falls,
    # so the assertion is made where shear thinning acts
    ey = ehl.solve_line_contact(*args, 6.0, Lubricant(tau0=5e6))
    assert ey.h_c < 0.99 * newt.h_c, "shear thinning thins the central film (by over 1 %)"
    assert ey.h_min < 0.99 * newt.h_min, "and the minimum film"
    assert ey.traction_per_length > 0, "traction in the sliding direction"


# a coarse version of Moes's map M 1-1000 x L 0-20 x SRR {0, 2} (benchmarks/ehl_map.py runs
# the full one) at the speed number 1e-11, Roelands, Eyring tau0 10 MPa: the corners and the
# middle (M 1000 at L 0 left out: a constant viscosity cannot overflow, and its 2049-node
# solves take a minute) and the point M 373, L 20, SRR 2 (p_H 3.7 GPa)
MAP_POINTS = [
    (M, L, srr)
    for M, L in ((1.0, 0.0), (1.0, 20.0), (31.6, 0.0), (31.6, 20.0), (1000.0, 20.0))
    for srr in (0.0, 2.0)
] + [(373.0, 20.0, 2.0)]


def _map_state(M, L, srr, U=1e-11, radius=0.02):
    lub = ehl.load_lubricant()
    w, u, alpha = ehl.reference.moes_state(M, L, U, radius, E_PRIME, lub.eta0)
    return (w, radius, E_PRIME, u, srr * u, lub.with_changes(alpha=alpha, tau0=10e6))


def test_eyring_solver_converges_over_a_coarse_moes_map():
    failed = []
    for M, L, srr in MAP_POINTS:
        args = _map_state(M, L, srr)
        try:
            r = ehl.solve_line_contact(*args)
        except ehl.EHLConvergenceError as e:
            failed.append((M, L, srr, str(e)))
            continue
        assert r.moes_M == pytest.approx(M, rel=1e-9) and r.moes_L == pytest.approx(L, abs=1e-9)
        assert np.isfinite(r.traction_per_length) and r.load_residual <= 1e-6, (
            f"a finite traction and the load balanced at M {M}, L {L}, SRR {srr}"
        )
        n_s = -r.dh_s_dw * r.load_per_length / r.h_s
        # where h_s is load-independent within the solver's resolution (the piezoviscous-rigid
        # plateau at L 20 with sliding: n_s -0.005) the sign of K_oil(h_s) is not resolved
        assert n_s > 0.0 or abs(n_s) < ehl.stiffness.SEPARATION_EXPONENT_RESOLUTION, (
            f"h_s falls with load, K_oil(h_s) > 0 (M {M}, L {L}, SRR {srr}): n_s {n_s:.4f}"
        )
    assert not failed, f"every point of the map converges (Hertz pressures up to 6 GPa): {failed}"


def test_the_film_never_stiffens_the_contact_over_the_map():
    """Issue 24's map M 0.1-1000 x L 0-20 (pure rolling, U 1e-11): h_s falls with load at
    every point, so K_oil(h_s) > 0 and the series contact 1/K_d + 1/K_oil is never stiffer
    than the dry contact (M 1000 at L 0 left out: its 2049-node solves take a minute; L 20
    is in the coarse map above). Measured n_s from 0.04 (M 1.2, L 20) to 0.96 (M 0.1, L 0)."""
    points = [
        (M, L)
        for M in (0.1, 0.3, 1.0, 3.0, 10.0, 100.0, 1000.0)
        for L in (0.0, 5.0, 10.0, 20.0)
        if not (M == 1000.0 and L in (0.0, 20.0))
    ] + [(1.22, 20.0), (1.6, 10.0)]
    exponents = {p: _map_exponents(*p)[1] for p in points}
    low = {p: round(n, 4) for p, n in exponents.items() if not n > 0.0}
    assert not low, f"n_s > 0 (K_oil(h_s) > 0) everywhere on the map: {low}"


def test_eyring_shear_stress_cannot_overflow():
    lub = Lubricant(tau0=10e6, viscosity_model="barus")  # ln(eta/eta0) = 1000 at 50 GPa
    p = np.array([0.0, 1e9, 6e9, 5e10])
    rate = np.full(p.shape, 1e7)
    tau = solver._shear_stress(lub, p, rate)
    with np.errstate(over="ignore"):
        x = lub.viscosity(p) * rate / lub.tau0
        direct = lub.tau0 * np.arcsinh(x)
    ok = np.isfinite(direct)
    assert np.allclose(tau[ok], direct[ok], rtol=1e-12), "tau0 asinh(eta rate/tau0) where finite"
    assert not ok.all() and np.all(np.isfinite(tau)), "finite where eta itself overflows"
    leta = lub.log_viscosity_ratio(p[-1]) + math.log(lub.eta0)
    assert tau[-1] == pytest.approx(lub.tau0 * (leta + math.log(1e7 / lub.tau0) + math.log(2))), (
        "asinh(x) = ln(2 x) for large x"
    )


def test_grid_convergence_on_a_cam_flank():
    # a default-cam flank point: 1000 N on 14 mm, R = 30 mm, u_e = 3 m/s, u_s = 4 m/s
    args = (1000 / 0.014, 0.03, E_PRIME, 3.0, 4.0, ehl.load_lubricant())
    a = ehl.solve_line_contact(*args, n_nodes=513)
    b = ehl.solve_line_contact(*args, n_nodes=1025)
    e = abs(b.h_c / a.h_c - 1)
    assert e < 5e-3, f"h_c grid-converged to 0.5 % (well inside Moes's few %): {e:.2%}"
    assert max(a.load_residual, b.load_residual) <= 1e-6, "load balance to 1e-6"


def _dimensionless_point(M, U, srr, lub, radius=0.02):
    """(w, R, u_e, u_s) of Moes's M (sum velocity), the mean-speed number U and SRR."""
    u = U * E_PRIME * radius / lub.eta0
    return M * math.sqrt(2.0 * U) * E_PRIME * radius, radius, u, srr * u


def test_grid_error_is_second_order_and_extrapolation_removes_it():
    # M = 30 (p_H 1.05 GPa): one grid leaves h_c thin by ~ C dX^2; the Richardson pair of
    # 513 (+ 257) nodes then matches the pair of 1025 (+ 513) within 0.2 % in h_c; h_min, the
    # film's minimum at the outlet constriction, resolved less well, within 0.6 %
    lub = ehl.load_lubricant()
    w, r, u, us = _dimensionless_point(30.0, 1e-11, 10.0, lub)
    args = (w, r, E_PRIME, u, us, lub)
    single = [ehl.solve_line_contact(*args, n_nodes=n, extrapolate=False) for n in (513, 1025)]
    rich = [ehl.solve_line_contact(*args, n_nodes=n) for n in (513, 1025)]
    assert abs(rich[0].h_c / rich[1].h_c - 1) < 2e-3, "the two pairs' h_c within 0.2 %"
    assert abs(rich[0].h_min / rich[1].h_min - 1) < 6e-3, "their h_min within 0.6 %"
    e513, e1025 = (1 - s.h_c / rich[1].h_c for s in single)
    assert e513 > 0.01, f"one 513-node grid is more than 1 % thin here: {e513:.2%}"
    assert e513 / e1025 == pytest.approx(4.0, rel=0.15), (
        f"second order: halving dX quarters the error (15 %): {e513 / e1025:.2f}"
    )
    assert rich[0].grid_correction == pytest.approx(rich[0].h_c / single[0].h_c - 1), (
        "grid_correction records the extrapolation's change of h_c"
    )
    # the load exponent is extrapolated with the film
    n = [-x.dh_c_dw * w / x.h_c for x in rich]
    assert abs(n[0] - n[1]) < 0.01, f"n of the two pairs within 0.01: {abs(n[0] - n[1]):.1e}"


def _converged_exponent(w, r, u, us, lub):
    """Grid-converged load exponent of h_c: fixed-node fits (13 loads over +-15 %, a quintic)
    on 1025 and 2049 nodes, extrapolated as (4 n_2049 - n_1025)/3 (docs/numerics.md)."""
    n = []
    for nodes in (1025, 2049):
        base = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub, n_nodes=nodes, extrapolate=False)
        n.append(solver._fixed_node_exponent(base, np.linspace(0.85, 1.15, 13), 5))
    return (4.0 * n[1] - n[0]) / 3.0


def test_load_exponent_through_the_piezoviscous_rigid_transition():
    # M = 1.53, U 8e-12, SRR 0.77 (a flank angle of the default cycle at 2000 r/min): h_c
    # rises with load (n about -0.21). The default there is the 1025 + 513 pair
    # (TRANSITION_H) and its n is within 1 % of the grid-converged exponent (K_oil within
    # 1 %); the 513 + 257 pair misses that (the reason for TRANSITION_NODES)
    lub = ehl.load_lubricant()
    w, r, u, us = _dimensionless_point(1.53, 8e-12, 0.77, lub)
    args = (w, r, E_PRIME, u, us, lub)

    def n_of(res):
        return -res.dh_c_dw * w / res.h_c

    ref = _converged_exponent(w, r, u, us, lub)
    default = ehl.solve_line_contact(*args)
    assert default.x.size == solver.TRANSITION_NODES, "the transition's grid"
    assert ref < -0.15, f"h_c rises with load here (n = {ref:.3f})"
    e = abs(n_of(default) - ref)
    assert e < 0.01 * abs(ref), f"n within 1 % of the converged n (K_oil to 1 %): {e:.1e}"
    e513 = abs(n_of(ehl.solve_line_contact(*args, n_nodes=513)) - ref)
    assert 0.01 * abs(ref) < e513 < 1e-2, (
        f"the 513 + 257 pair misses the 1 % (and is within 0.01, converging): {e513:.1e}"
    )


def test_thick_film_load_exponent_at_the_sub_grid_boundary(monkeypatch):
    # rigid-isoviscous limit: h ~ 1/w, so n = 1 at every load (Martin), within 0.1 % (the
    # derivative along the grids of cold solves, whose inlet scales with the film)
    for w in (80.0, 100.0, 125.0):
        r = ehl.solve_line_contact(w, R, E_PRIME, 1.0, 0.0, RIGID_OIL)
        n = -r.dh_c_dw * w / r.h_c
        assert n == pytest.approx(1.0, abs=1e-3), f"n = 1 in the rigid limit (0.1 %): {n:.5f}"
    # the fixed-node fit that serves as the reference below gives the same limit, less the
    # truncated inlet's share along nodes fixed in space (up to 0.35 %)
    one = ehl.solve_line_contact(
        100.0, R, E_PRIME, 1.0, 0.0, RIGID_OIL, n_nodes=513, extrapolate=False
    )
    assert solver._fixed_node_exponent(one, np.linspace(0.9, 1.1, 5), 2) == pytest.approx(
        1.0, abs=4e-3
    ), "the fixed-node fit gives n = 1 less the truncated inlet's share (0.4 %)"
    # piezoviscous thick films (M 0.26, SRR 57; M 0.03, U 1e-13, SRR 0): against fits of
    # 1025-node films over +-15 % of the load on one physical grid, the default n is within
    # 0.004 (the reference leaves out the truncated inlet's share, up to 0.0035: K_oil within
    # 1 % at n 0.4-1); at the second, one 513-node Newton derivative along nodes fixed in
    # space at the sub-grid boundary is within 0.002, with the boundary pinned to its node
    # more than 0.006 off (the sawtooth)
    lub = ehl.load_lubricant()
    for point, check_single in (((0.264, 1.551e-12, 56.88), False), ((0.03, 1e-13, 0.0), True)):
        w, r_, u, us = _dimensionless_point(*point, lub)
        base = ehl.solve_line_contact(w, r_, E_PRIME, u, us, lub, n_nodes=1025, extrapolate=False)
        n_ref = solver._fixed_node_exponent(base, np.linspace(0.85, 1.15, 13), 3)
        default = ehl.solve_line_contact(w, r_, E_PRIME, u, us, lub)
        e = abs(-default.dh_c_dw * w / default.h_c - n_ref)
        assert e < 0.004, f"thick-film n within 0.004 of the fixed-node fit ({n_ref:.3f}): {e:.1e}"
        if check_single:
            # the single grid's derivative along the reference's path (nodes fixed in space)
            monkeypatch.setattr(solver, "CENTRAL_PATH", "physical")

            def single(w=w, r_=r_, u=u, us=us, n_ref=n_ref):
                r = ehl.solve_line_contact(
                    w, r_, E_PRIME, u, us, lub, n_nodes=513, extrapolate=False
                )
                return abs(-r.dh_c_dw * w / r.h_c - n_ref)

            assert single() < 0.002, "one grid's n at the sub-grid boundary within 0.002"
            monkeypatch.setattr(solver, "BOUNDARY_ENVELOPE", False)
            assert single() > 0.006, "with the boundary pinned to a node, the sawtooth"
            monkeypatch.setattr(solver, "BOUNDARY_ENVELOPE", True)


def test_sub_grid_boundary_removes_the_sawtooth(monkeypatch):
    # M 0.93, U 9e-12 (piezoviscous-rigid transition), one 513-node grid fixed in space, loads
    # 1 % apart across a switch of the pinned outlet node (near +19 %; the next is near -15 %):
    # with the boundary at its sub-grid position the load exponent varies smoothly (second
    # differences under 3e-4) and agrees with the difference quotient of the film it gives
    # within 2e-4; pinned to the node, it jumps (second differences over 3e-3) and misses the
    # difference quotient by more than 1e-3
    lub = ehl.load_lubricant()
    w, r_, u, us = _dimensionless_point(0.931, 9e-12, 0.0, lub)
    base = ehl.solve_line_contact(w, r_, E_PRIME, u, us, lub, n_nodes=513, extrapolate=False)
    f = np.linspace(1.14, 1.24, 11)
    # the derivative along the sweep's path
    monkeypatch.setattr(solver, "CENTRAL_PATH", "physical")

    def sweep():
        rs = [solver._on_physical_nodes(base, x, extrapolate=False) for x in f]
        n = np.array([-r.dh_c_dw * r.load_per_length / r.h_c for r in rs])
        lh = np.log([r.h_c for r in rs])
        quotient = -(lh[2:] - lh[:-2]) / np.log(f[2:] / f[:-2])
        return np.max(np.abs(np.diff(n, 2))), np.max(np.abs(n[1:-1] - quotient))

    jumps, off = sweep()
    assert jumps < 3e-4 and off < 2e-4, (
        f"sub-grid boundary: n smooth (second differences {jumps:.1e} < 3e-4) and the "
        f"derivative of its own film ({off:.1e} < 2e-4)"
    )
    monkeypatch.setattr(solver, "BOUNDARY_ENVELOPE", False)
    jumps, off = sweep()
    assert jumps > 3e-3 and off > 1e-3, f"pinned boundary: the sawtooth ({jumps:.1e}, {off:.1e})"


def test_moved_boundary_system_is_the_moved_factorisation():
    # the Newton system with the outlet boundary moved one node either way, solved by bordering
    # on the pinned solution's factorisation, equals that of a new factorisation (1e-10)
    lub = ehl.load_lubricant()
    w, r_, u, us = _dimensionless_point(0.931, 9e-12, 0.0, lub)
    res = ehl.solve_line_contact(w, r_, E_PRIME, u, us, lub, n_nodes=513, extrapolate=False)
    st = res._state
    b, p_h, lam, sig, S = solver._dimensionless(w, r_, E_PRIME, u, us, lub, None)
    prob = solver._Problem(lam=lam, sig=sig, S=S, p_h=p_h, lub=lub, t=1.0)
    sysm = solver._System(st["X"], st["Kpi"], prob)
    ev = sysm.evaluate(st["P"], st["H0"], jacobian=True)
    active = st["P"][1:-1] <= 0.0
    fac = solver._factor(ev, active, sysm.dx, single=False)
    k = int(fac["free"][-1])
    rng = np.random.default_rng(3)
    for add, drop in (([k + 1], []), ([], [k]), ([k + 1, k + 2], []), ([], [k - 1, k])):
        moved = solver._moved_factor(fac, add, drop, sysm.dx)
        direct = solver._factor(ev, moved["active"], sysm.dx, single=False)
        rhs = rng.normal(size=moved["free"].size + 1)
        a, d = moved["solve"](rhs), solver._lu_solve(direct, rhs)
        assert np.max(np.abs(a - d)) <= 1e-10 * np.max(np.abs(d)), (
            f"bordering gives the moved system's solution to 1e-10 (add {add}, drop {drop})"
        )


def test_film_kernel_by_fft_is_the_dense_product():
    # the circulant embedding reproduces the Toeplitz product to round-off, and the cubic
    # central film is exact for the pressure-free film H0 + X^2/2 (linear interpolation
    # between the nodes around X = 0 would leave H'' dX^2/8 at most)
    rng = np.random.default_rng(0)
    for n in (257, 513, 1025):
        X = np.linspace(-4.1, 1.7, n)
        sysm = solver._System(X, solver.film_kernel(n, X[1] - X[0]), None)
        v = rng.uniform(0.0, 1.0, n - 2)
        dense = sysm.Kpi @ v
        assert np.max(np.abs(sysm.kernel(v) - dense)) <= 1e-13 * np.max(np.abs(dense)), (
            f"FFT kernel product is the dense one to round-off ({n} nodes)"
        )
        assert sysm.center(np.zeros(n), 0.25) == pytest.approx(0.25, abs=1e-15), (
            "the central film of a pressure-free film is H0"
        )


def test_heavy_load_exponent_from_the_pair_secants(monkeypatch):
    # M 39.6-42.4, U 2.32e-11, SRR 0.94 (p_H 1.5 GPa, Moes's Hertzian film 0.05): the
    # grid-converged load exponent, about 0.143, varies smoothly with the load. The default
    # (the Richardson pair's secants) stays within 0.0015 (K_oil within 1 %) over loads 2.3 %
    # apart and of the converged fit; the pair's Newton derivatives jump by more than 0.005
    # (K_oil by 4 %) over them
    lub = ehl.load_lubricant()
    points = [_dimensionless_point(M, 2.32e-11, 0.9404, lub) for M in (39.59, 40.51, 41.46, 42.43)]

    def exponents():
        out = []
        for w, r, u, us in points:
            res = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub)
            out.append(-res.dh_c_dw * w / res.h_c)
        return np.array(out)

    n = exponents()
    assert np.ptp(n) < 1.5e-3, f"n smooth over the loads (K_oil within 1 %): {np.ptp(n):.1e}"
    w, r, u, us = points[1]
    e = abs(n[1] - _converged_exponent(w, r, u, us, lub))
    assert e < 1.5e-3, f"n within 1 % of the grid-converged fit (0.0015 of 0.143): {e:.1e}"
    monkeypatch.setattr(solver, "PAIR_SECANT_H", (-2.0, -1.0))  # the Newton pair alone
    assert np.ptp(exponents()) > 5e-3, "the Newton pair's derivatives oscillate with the load"


def test_auto_grid_follows_a_shear_thinned_film():
    # SRR 50 at M = 56: Eyring thinning leaves h_c ~ 1/6 of the Newtonian estimate, too thin
    # for the 513 nodes that estimate asks for
    lub = ehl.load_lubricant()
    w, r, u, us = _dimensionless_point(56.2, 1.69e-11, 49.5, lub)
    assert ehl.nodes_needed(w, r, E_PRIME, u, lub) == 513, "Moes's estimate asks for 513"
    given = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub, n_nodes=513)
    assert "grid coarse for the film" in given.flag, "a given grid too coarse is flagged"
    auto = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub)
    assert auto.x.size == 1025 and "coarse" not in auto.flag, "auto refines for the thin film"
    fine = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub, n_nodes=2049)
    e = abs(auto.h_c / fine.h_c - 1)
    assert e < 2e-3, f"auto's h_c within 0.2 % of the 2049-node solve: {e:.2%}"


@pytest.mark.parametrize(
    "definition, w",
    # h_s at a lighter load, M 1.7: at the flank's M 2.8 its exponent is partly the secants'
    # (SEPARATION_SECANT_H), which a small increment does not span
    [("separation", 3e4), ("central", 5e4), ("minimum", 5e4), ("approach", 5e4)],
)
def test_film_stiffness_routes_agree(definition, w):
    lub = ehl.load_lubricant()
    args = (w, 0.02, E_PRIME, 3.0, 0.014, 4.0, lub)
    r = ehl.solve_line_contact(w, 0.02, E_PRIME, 3.0, 4.0, lub)
    k_newton = ehl.oil_film_stiffness(*args, definition=definition, result=r)
    k_incr = ehl.oil_film_stiffness(*args, definition=definition, route="increment", result=r)
    assert k_newton > 0, f"{definition} stiffness positive on this elastic flank"
    assert k_newton == pytest.approx(k_incr, rel=1e-3), (
        f"Newton and increment routes agree within 0.1 % ({definition})"
    )


@pytest.mark.parametrize(
    "point, eps",
    [
        # thick film, M 0.26, SRR 57: the sub-grid boundary leaves no sawtooth for a small
        # increment to catch
        ((0.264, 1.551e-12, 56.88), 1e-3),
        # heavy load, M 40.5, p_H 1.5 GPa: the pair's secants span w exp(+-0.15), and so
        # must the increment (a small one catches the thin film's oscillation)
        ((40.51, 2.32e-11, 0.9404), 0.15),
    ],
)
def test_film_stiffness_routes_agree_where_a_secant_gives_the_exponent(point, eps):
    # an increment that spans the thin film's oscillation agrees with the solver's secants,
    # and a small one with the thick film's derivative at the sub-grid boundary, within 1 %
    lub = ehl.load_lubricant()
    w, r_, u, us = _dimensionless_point(*point, lub)
    r = ehl.solve_line_contact(w, r_, E_PRIME, u, us, lub)
    args = (w, r_, E_PRIME, u, 0.014, us, lub)
    k_newton = ehl.oil_film_stiffness(*args, definition="central", result=r)
    k_incr = ehl.oil_film_stiffness(
        *args, definition="central", route="increment", eps=eps, result=r
    )
    assert k_newton == pytest.approx(k_incr, rel=1e-2), (
        f"the routes agree within K_oil's 1 % (eps {eps}): {k_newton / k_incr - 1:+.2%}"
    )


def test_film_stiffness_exponent_is_between_rigid_and_elastic():
    # K_oil = w L/(n h) with n between Dowson-Toyoda's 0.10 and rigid 1, for h_s (the
    # default) and h_c on this flank
    lub = ehl.load_lubricant()
    r = ehl.solve_line_contact(5e4, 0.02, E_PRIME, 3.0, 4.0, lub)
    for definition, h in (("separation", r.h_s), ("central", r.h_c)):
        k = ehl.oil_film_stiffness(5e4, 0.02, E_PRIME, 3.0, 0.014, result=r, definition=definition)
        n = 5e4 * 0.014 / (h * k)
        assert 0.05 < n < 1.0, f"n between elastic (0.10) and rigid (1), {definition}: {n:.3f}"


def test_negative_entrainment_mirrors_the_solution():
    lub = ehl.load_lubricant()
    a = ehl.solve_line_contact(5e4, 0.02, E_PRIME, 3.0, 4.0, lub)
    b = ehl.solve_line_contact(5e4, 0.02, E_PRIME, -3.0, 4.0, lub)
    assert b.h_c == pytest.approx(a.h_c, rel=1e-12), "reversed entrainment: the same film"
    assert np.allclose(b.p, a.p[::-1]) and np.allclose(b.x, -a.x[::-1]), "mirrored in x"


def test_warm_start_gives_the_same_answer_in_fewer_iterations():
    lub = ehl.load_lubricant()
    a = ehl.solve_line_contact(5e4, 0.02, E_PRIME, 3.0, 4.0, lub)
    cold = ehl.solve_line_contact(5.2e4, 0.02, E_PRIME, 3.1, 4.0, lub)
    warm = ehl.solve_line_contact(5.2e4, 0.02, E_PRIME, 3.1, 4.0, lub, previous=a)
    assert warm.h_c == pytest.approx(cold.h_c, rel=1e-3), (
        "the warm start keeps the previous grid: equal within the discretisation error (0.1 %)"
    )
    assert warm.iterations < cold.iterations, "in fewer Newton iterations"


def test_warm_starts_without_grid_reuse_do_not_depend_on_the_history():
    # along a cam flank the kinematics change from one angle to the next; with
    # reuse_grid=False (what the cam cycle uses) each warm start gives the cold solve's
    # answer. With the default reuse the grid of a previous angle, kept over a range of
    # domains, leaves the load exponent off by more than K_oil's 1 % allows at small n
    lub = ehl.load_lubricant()
    prev = None
    for k in range(5):
        kw = dict(
            load_per_length=6e4 * (1 + 0.03 * k),
            radius=0.03 * (1 - 0.04 * k),
            e_prime=E_PRIME,
            entrainment_velocity=2.0 * (1 + 0.05 * k),
            sliding_velocity=1.5,
            lubricant=lub,
        )
        warm = ehl.solve_line_contact(**kw, previous=prev, reuse_grid=False)
        cold = ehl.solve_line_contact(**kw)
        assert warm.x[0] == cold.x[0] and warm.x.size == cold.x.size, "the cold solve's grid"
        assert warm.h_c == pytest.approx(cold.h_c, rel=1e-6), "its h_c (solver tolerance)"
        assert warm.dh_c_dw == pytest.approx(cold.dh_c_dw, rel=1e-5), "and its dh_c/dw"
        prev = warm
    with pytest.raises(ValueError, match="reuse_grid"):
        ehl.solve_line_contact(**kw, reuse_grid="no")


def test_warm_start_on_a_new_grid_and_after_a_load_change():
    lub = ehl.load_lubricant()
    # a load 4 times larger needs another domain: the previous pressure is interpolated onto
    # the new grid, which is the cold solve's grid, so the answers agree to the solver's
    # tolerance
    a = ehl.solve_line_contact(2e4, 0.02, E_PRIME, 3.0, 4.0, lub)
    cold = ehl.solve_line_contact(8e4, 0.02, E_PRIME, 3.0, 4.0, lub)
    warm = ehl.solve_line_contact(8e4, 0.02, E_PRIME, 3.0, 4.0, lub, previous=a)
    assert warm.x[0] == cold.x[0] and warm.x.size == cold.x.size, "the cold solve's grid"
    assert warm.h_c == pytest.approx(cold.h_c, rel=1e-6), "its h_c (solver tolerance)"
    assert warm.dh_c_dw == pytest.approx(cold.dh_c_dw, rel=1e-5), "and its dh_c/dw"
    # only the load changed (2 %): the previous solution's tangent predicts the new one
    b = ehl.solve_line_contact(8.16e4, 0.02, E_PRIME, 3.0, 4.0, lub, previous=cold)
    b_cold = ehl.solve_line_contact(8.16e4, 0.02, E_PRIME, 3.0, 4.0, lub)
    # the kept grid differs slightly from the cold solve's: equal within 0.1 %
    assert b.h_c == pytest.approx(b_cold.h_c, rel=1e-3), "h_c within the grid's error (0.1 %)"
    assert b.dh_c_dw == pytest.approx(b_cold.dh_c_dw, rel=1e-2), "dh_c/dw within 1 %"
    assert 2 * b.iterations <= b_cold.iterations, "the tangent halves the iterations at least"


def test_squeeze_film_carries_load_without_entrainment():
    lub = ehl.load_lubricant()
    r = ehl.solve_line_contact(2e4, 0.01, E_PRIME, 0.0, 0.0, lub, squeeze=-1e-4)
    assert r.flag == "squeeze" and r.h_c > 0 and r.load_residual <= 1e-6, (
        "a squeeze film carries the load without entrainment, flagged"
    )
    # a faster approach needs a thicker film to carry the same load (rigid: h ~ V^(2/3))
    r2 = ehl.solve_line_contact(2e4, 0.01, E_PRIME, 0.0, 0.0, lub, squeeze=-8e-4)
    assert r2.h_c > r.h_c, "a faster approach, a thicker film at the same load"


def test_a_steady_film_at_a_vanishing_entrainment_speed_is_flagged():
    """Never a film from a vanishing u_e without a flag: a steady solve (no squeeze term)
    below solver.REVERSAL_SPEED says the quasi-steady film is invalid there; with the
    approach velocity's squeeze term it is the squeeze film, and above it nothing."""
    from vtlib.ehl.solver import REVERSAL_SPEED

    lub = ehl.load_lubricant()
    slow = ehl.solve_line_contact(2e4, 0.02, E_PRIME, 2e-3, 0.0, lub)
    assert slow.flag.startswith("reversal: quasi-steady invalid") and "0.002 m/s" in slow.flag
    squeezed = ehl.solve_line_contact(2e4, 0.02, E_PRIME, 2e-3, 0.0, lub, squeeze=-5e-5)
    assert squeezed.flag == "squeeze" and squeezed.h_c > 10 * slow.h_c
    fast = ehl.solve_line_contact(2e4, 0.02, E_PRIME, 1.01 * REVERSAL_SPEED, 0.0, lub)
    assert "reversal" not in fast.flag


def test_squeeze_film_without_entrainment_is_the_rigid_closed_form():
    # u_e = 0 with a known approach velocity V: where the film is rigid and isoviscous
    # (Hertzian film H = h R/b^2 of 380-3900, the rigid oil) the solver's central film is
    # the closed form's h0 of w = 3 sqrt(2) pi eta0 R^1.5 V/h0^1.5 within 1 % (measured
    # -0.2 and -0.3 %, the truncated domain's lost load); where elasticity enters (H 8) the
    # film is flatter and thicker than the rigid one
    V = 1e-3
    for w in (50.0, 200.0, 2000.0):
        r = ehl.solve_line_contact(w, R, E_PRIME, 0.0, 0.0, RIGID_OIL, squeeze=-V)
        h0 = (ehl.reference.SQUEEZE_CYLINDER_COEFFICIENT * RIGID_OIL.eta0 * R**1.5 * V / w) ** (
            2.0 / 3.0
        )
        H = h0 * R / r.hertz_half_width**2
        if H > 100.0:
            assert r.h_c == pytest.approx(h0, rel=1e-2), (
                f"h_c within 1 % of the rigid squeeze film (H {H:.0f}): {r.h_c / h0 - 1:+.2%}"
            )
            w_sq = ehl.reference.rigid_squeeze_film_load(R, r.h_c, V, RIGID_OIL.eta0)
            assert w_sq == pytest.approx(w, rel=1.5e-2), "and the load it carries within 1.5 %"
            assert r.h_s == pytest.approx(r.h_c, rel=5e-3), "h_s the rigid film too"
        else:
            assert r.h_c > 1.02 * h0, f"elastic (H {H:.1f}): thicker than the rigid film"
        assert r.flag == "squeeze" and r.load_residual <= 1e-6, "flagged, the load balanced"


def test_bad_input_raises():
    lub = ehl.load_lubricant()
    with pytest.raises(ValueError, match="load_per_length"):
        ehl.solve_line_contact(-1.0, R, E_PRIME, 1.0, 0.0, lub)
    with pytest.raises(ValueError, match="squeeze"):
        ehl.solve_line_contact(1e4, R, E_PRIME, 0.0, 0.0, lub)
    with pytest.raises(ValueError, match="too coarse"):
        ehl.solve_line_contact(100.0, R, E_PRIME, 1.0, 0.0, lub, n_nodes=65)
    # M = 600: the outlet constriction needs more than 513 nodes
    with pytest.raises(ValueError, match="too coarse"):
        ehl.solve_line_contact(1e6, R, E_PRIME, 0.05, 0.0, lub, n_nodes=513)
    with pytest.raises(ValueError, match="eta0"):
        Lubricant(eta0=-0.01)
    with pytest.raises(ehl.EHLConvergenceError) as exc:
        ehl.solve_line_contact(1e5, R, E_PRIME, 0.5, 0.0, lub, max_iter=1)
    assert exc.value.residual > 0, "the error carries its residual"


@settings(max_examples=60, deadline=None)
@given(
    log_w=st.floats(6.0, 300.0),
    log_r=st.floats(-300.0, 0.0),
    u=st.floats(1e-3, 1e3),
    n_nodes=st.one_of(st.just("auto"), st.integers(solver.MAX_NODES + 1, 2**62)),
)
def test_solver_refuses_a_contact_beyond_its_node_cap_before_allocating(log_w, log_r, u, n_nodes):
    # the cap bounds a call's work (docs/numerics.md): a contact whose Moes film needs more
    # than MAX_NODES nodes, or a count above it, is refused naming the load, the radius and
    # the cap, before any grid or kernel is built
    w, radius = 10.0**log_w, 10.0**log_r
    lub = ehl.load_lubricant()
    named = f"load_per_length = {w:.4g} N/m on radius = {radius:.4g} m"
    if n_nodes == "auto":
        try:
            need = ehl.nodes_needed(w, radius, E_PRIME, u, lub)
        except ValueError as e:
            # Moes's groups overflow: no grid can be sized, refused as well
            assert named in str(e) and "Moes's M" in str(e), str(e)
            return
        assume(need > solver.MAX_NODES)

    def no_grid(*args):
        raise AssertionError("a grid was built before the cap was checked")

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(solver, "film_kernel", no_grid)
        mp.setattr(solver, "_grid_nodes", no_grid)
        with pytest.raises(ValueError) as exc:
            ehl.solve_line_contact(w, radius, E_PRIME, u, 0.0, lub, n_nodes=n_nodes)
    msg = str(exc.value)
    assert named in msg and f"MAX_NODES = {solver.MAX_NODES}" in msg, msg


def test_absurd_contacts_of_the_review_are_refused_or_flagged():
    lub = ehl.load_lubricant()
    # 1e9 N/m and a radius of 1e-30 m asked for 8 GiB to 2 PiB: refused at once
    for w, radius in ((1e9, 0.02), (1e4, 1e-30)):
        with pytest.raises(ValueError, match="MAX_NODES"):
            ehl.solve_line_contact(w, radius, E_PRIME, 3.0, 0.0, lub)
    # a film of millimetres at 1 N/m (h/R 0.18) and an entrainment speed of 150 m/s: solved,
    # flagged outside the model's validity
    thick = ehl.solve_line_contact(1.0, 0.02, E_PRIME, 3.0, 0.0, lub)
    assert thick.h_c > solver.VALID_FILM_RATIO * 0.02, "a film not thin against the radius"
    assert "outside validity: film" in thick.flag, f"flagged: {thick.flag!r}"
    fast = ehl.solve_line_contact(1e5, 0.02, E_PRIME, 150.0, 0.0, lub)
    assert "outside validity: entrainment speed 150 m/s" in fast.flag, f"{fast.flag!r}"
    # a cam flank state (1000 N on 14 mm, R 30 mm, 3 m/s, sliding 4 m/s): nothing flagged
    flank = ehl.solve_line_contact(1000 / 0.014, 0.03, E_PRIME, 3.0, 4.0, lub)
    assert flank.flag == "", f"inside the model's validity: {flank.flag!r}"


def test_single_precision_newton_matrix_gives_the_double_precision_solution(monkeypatch):
    # 1025 nodes in the transition (about 950 free nodes: factorised in single precision by
    # default); the converged film and its load derivative (refined on double-precision
    # products) match an all-double solve
    lub = ehl.load_lubricant()
    w, r, u, us = _dimensionless_point(1.53, 8e-12, 0.77, lub)
    single = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub)
    monkeypatch.setattr(solver, "SINGLE_PRECISION_NODES", 10**9)
    double = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub)
    assert single.x.size == double.x.size == 1025, "the transition's grid"
    assert single.h_c == pytest.approx(double.h_c, rel=1e-9), "h_c of the double solve (1e-9)"
    assert single.h_min == pytest.approx(double.h_min, rel=1e-9), "h_min (1e-9)"
    assert single.dh_c_dw == pytest.approx(double.dh_c_dw, rel=1e-6), "dh_c/dw (refined, 1e-6)"
    assert single.load_residual <= 1e-6, "load balance to 1e-6"


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_newton_matrix_block_is_the_jacobian(dtype):
    # the one-pass assembly of the Newton matrix's free block (the fast path) against the
    # whole-array expression of the same rows (J_rows), and against a finite difference of the
    # residual; at a converged 513-node transition film, in both precisions of the LU
    lub = ehl.load_lubricant()
    w, r, u, us = _dimensionless_point(1.2, 3e-12, 2.0, lub)
    res = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub, n_nodes=513, extrapolate=False)
    st = res._state
    lam, sig, S = solver._dimensionless(w, r, E_PRIME, u, us, lub, None)[2:]
    prob = solver._Problem(lam=lam, sig=sig, S=S, p_h=res.hertz_pressure, lub=lub, t=1.0)
    sysm = solver._System(st["X"], st["Kpi"], prob)
    P, H0 = st["P"], st["H0"]
    ev = sysm.evaluate(P, H0, jacobian=True)
    free = np.nonzero(P[1:-1] > 0.0)[0]
    a, b = int(free[0]), int(free[-1])
    assert b - a + 1 == free.size > 100, "one pressure zone"
    ref = ev["J_rows"](free)[:, free]
    for lo, hi in ((a, b), (0, b)):  # from the first interior node too (no G[i-1] term)
        out = np.empty((hi - lo + 1, hi - lo + 1), dtype)
        ev["J_block"](lo, hi, out)
        want = ev["J_rows"](np.arange(lo, hi + 1))[:, lo : hi + 1]
        tol = 1e-12 if dtype == np.float64 else 1e-6  # relative to the largest entry
        assert np.max(np.abs(out - want)) <= tol * np.max(np.abs(want)), (
            f"one-pass block is the Jacobian's rows ({np.dtype(dtype).name} round-off)"
        )
    # one column against a central difference of the residual
    out = np.empty((free.size, free.size))
    ev["J_block"](a, b, out)
    k = free.size // 2
    e = np.zeros_like(P)
    e[1 + free[k]] = 1e-7
    dA = (sysm.evaluate(P + e, H0)["A"] - sysm.evaluate(P - e, H0)["A"]) / 2e-7
    assert out[:, k] == pytest.approx(dA[free], rel=1e-5, abs=1e-6 * np.max(np.abs(ref))), (
        "a column of the block against a central difference of the residual"
    )


def test_film_kernel_is_the_integral_of_the_log_kernel():
    # dH_i/dP_j = -(1/pi) int over cell j+1 of ln|X_i - S| dS (the interior columns of the
    # influence matrix of piecewise constant pressure), against adaptive quadrature, with the
    # cell containing X_i (log singularity) among the checked entries
    from scipy.integrate import quad

    n, dx = 9, 0.3
    X = np.arange(n) * dx - 1.0
    G = solver.film_kernel(n, dx)
    assert G.shape == (n, n - 2)
    for i in range(n):
        for j in range(n - 2):
            c = X[j + 1]
            pts = [X[i]] if abs(X[i] - c) <= dx / 2 else None
            val = quad(lambda s, x=X[i]: math.log(abs(x - s)), c - dx / 2, c + dx / 2, points=pts)[
                0
            ]
            assert G[i, j] == pytest.approx(-val / math.pi, rel=1e-9, abs=1e-12), (
                f"kernel entry ({i}, {j}) is the log kernel's integral (quadrature, 1e-9)"
            )


def test_grid_has_a_node_at_the_centre_and_the_load_exponent_does_not_jump():
    # every grid has a node at X = 0, on an even index (a node of the Richardson partner too),
    # and the inlet end where the domain puts it
    X = solver._grid_nodes(-45.1406, 5.1, 1025)
    k = int(np.flatnonzero(X == 0.0)[0])
    assert k % 2 == 0 and X[0] == pytest.approx(-45.1406, rel=1e-12), (
        "X = 0 on an even node (one of the partner's too), the inlet where the domain puts it"
    )
    assert abs(X[-1] - 5.1) <= X[1] - X[0], "the outlet within a spacing of its end"
    # M 1.583-1.604, U 1.44e-11, SRR 0.36 (the deep transition at high speed number, where
    # the film has node-scale structure near X = 0): with the node at X = 0 the load
    # exponent's second differences over steps of 0.32 % in M stay under 1e-3
    lub = ehl.load_lubricant()
    n = []
    for M in np.exp(np.linspace(math.log(1.5832), math.log(1.6035), 5)):
        w, r, u, us = _dimensionless_point(M, 1.4428e-11, 0.3553, lub)
        res = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub)
        assert res.x.size == solver.TRANSITION_NODES, "the transition's grid"
        n.append(-res.dh_c_dw * w / res.h_c)
    d2 = np.max(np.abs(np.diff(n, 2)))
    assert d2 < 1e-3, f"n smooth as the grid moves (second differences < 1e-3): {d2:.1e}"


def test_transition_floor_has_no_step():
    # the fewest nodes of "auto": TRANSITION_NODES inside TRANSITION_H, 513 beyond a factor
    # TRANSITION_RAMP outside it, odd, and no step larger than two nodes for a change of
    # 0.06 % in the film estimate anywhere
    lo, hi = solver.TRANSITION_H
    ramp = solver.TRANSITION_RAMP
    assert solver._transition_floor(math.sqrt(lo * hi)) == solver.TRANSITION_NODES, "inside"
    assert solver._transition_floor(lo / ramp / 1.01) == solver.MIN_AUTO_NODES, "below the ramp"
    assert solver._transition_floor(hi * ramp * 1.01) == solver.MIN_AUTO_NODES, "above it"
    h = np.exp(np.linspace(math.log(lo / ramp / 1.1), math.log(hi * ramp * 1.1), 4001))
    floor = np.array([solver._transition_floor(x) for x in h])
    assert np.all(floor % 2 == 1), "odd node counts (a node at X = 0)"
    assert np.max(np.abs(np.diff(floor))) <= 2, "no step larger than two nodes"


def test_refined_auto_grid_stops_at_the_largest(monkeypatch):
    # a start on the transition ramp (M 2.5, U 1.2e-12: Moes's film 0.74 Hertz units, 1017
    # nodes) doubled twice would pass MAX_AUTO_NODES (4065); with the solved film asking
    # for the finest grid, "auto" ends there
    lub = ehl.load_lubricant()
    w, r, u, us = _dimensionless_point(2.5, 1.2e-12, 0.0, lub)
    h_est = solver._moes_hc_hertzian(*solver.moes_groups(w, r, E_PRIME, u, lub))
    assert solver.MIN_AUTO_NODES < solver._transition_floor(h_est) < solver.TRANSITION_NODES, (
        "a start on the transition ramp"
    )
    monkeypatch.setattr(solver, "_film_nodes", lambda res: solver.MAX_AUTO_NODES)
    res = ehl.solve_line_contact(w, r, E_PRIME, u, us, lub)
    assert res.x.size == solver.MAX_AUTO_NODES, "refinement ends at the largest auto grid"
