"""Steady (optionally squeeze) line-contact EHL: Reynolds-Eyring, Roelands, Dowson-Higginson.

Equations (docs/model.md section 4; the method and its accuracy in docs/numerics.md) in
Hertzian dimensionless variables X = x/b, P = p/p_H, H = h R/b^2 (b = sqrt(8 w R/(pi E')),
p_H = 2 w/(pi b)):

    d/dX( rho H^3 Phi / eta  dP/dX ) - lam d(rho H)/dX - sig rho = 0,     P >= 0,
    H(X) = H0 + X^2/2 - (1/pi) int P(S) ln|X - S| dS,
    int P dX = pi/2,

with lam = 12 eta0 u_e R^2/(b^3 p_H), sig = 12 eta0 R^3 (dh/dt)/(b^4 p_H) (squeeze, uniform
film change rate dh/dt), rho, eta relative to ambient, and the Ree-Eyring flow factor
Phi = sqrt(1 + (eta u_s/(tau0 h))^2) (Conry, Wang & Cusano 1987).

Discretisation: uniform grid with a node at x = 0 (the central film is a nodal value),
conservative central differences for the Poiseuille term,
second-order upwind for the wedge term, the line-contact kernel of piecewise constant
pressure (Venner & Lubrecht, Multilevel Methods in Lubrication, ch. 5) as a dense Toeplitz
matrix. Cavitation by complementarity, min(P_i, -A_i/|dA_i/dP_i|) = 0, which gives the
Reynolds (Swift-Stieber) outlet condition p = dp/dx = 0 at the free boundary.

Solution: semismooth (active-set) Newton on (P, H0) with the exact dense Jacobian, only the
pressurised nodes in the linear system (assembled in one pass by a compiled kernel,
``_assemble_block``, and factorised in single precision from
SINGLE_PRECISION_NODES of them: the steps are then accurate to about 1e-6, which the iteration
corrects; double precision if such a step gives no descent), backtracking line search that
keeps H > 0, the Jacobian kept while it contracts (chord steps). The film kernel is applied by
FFT (circulant embedding) from FFT_NODES nodes. Warm start from a previous result: on its grid
when that still suits the regime, from the previous solution's load tangent when only the load
changed (on a new grid: interpolated onto it), else from its pressure stretched with the
pressure zone and interpolated onto the new grid; if that fails, a cold start, and then
continuation in the pressure-viscosity coupling (ln eta scaled by t from 0 to 1). The load
derivatives solve the Newton system at the solution, by iterative refinement on the last
factorisation (a chord one when it is still close) with double-precision products: h_c's along
the grid path of cold solves (the nodes scaled with the inlet, x = 0 kept on its node), h_min's
and the warm-start tangent along nodes fixed in Hertz units (which follow the outlet
constriction). The central film h_c is the nodal film at x = 0.

The discrete cavitation boundary is pinned to a node, and the Newton derivative of one active
set is a sawtooth in the load that jumps each time the boundary crosses a node (+-0.002-0.007 in
the load exponent along nodes fixed in space, +-0.013-0.025 along nodes fixed in Hertz units).
The Reynolds condition makes the film stationary in the boundary's position, so h_c and its
derivative are taken at the boundary's sub-grid position instead (``_boundary_envelope``: the
maximum over the solutions with the last pressurised node moved by up to two nodes, found on
the same factorisation by bordering); that removes the sawtooth (the load exponent then
agrees with the difference quotient of h_c on one grid within about 1e-4). In thin elastic
films (heavy load), where the Richardson pair's derivatives still oscillate with the load
(+-0.005 at M 40, a source other than the outlet boundary), h_c's exponent comes from the
secants of the pair (``extrapolate`` below).

The computational domain adapts to the regime: the inlet spans 3.5 + 12 to 24 sqrt(2 H_est)
Hertz half-widths (tens of them in the rigid-isoviscous regime, a few at heavy load), the
outlet 1.3 + 2 sqrt(2 H_est), where H_est comes from the Moes formula.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace
from functools import cached_property

import numba
import numpy as np
import scipy.fft as sfft
import scipy.linalg as sla

from vtlib import _validate as V
from vtlib.ehl.lubricant import ROELANDS_P0, Lubricant
from vtlib.ehl.reference import (
    SQUEEZE_CYLINDER_COEFFICIENT,
    hertz_half_width,
    moes_dimensionless_film,
    moes_parameters,
)

# the coarsest grid a solve accepts
MIN_NODES = 65
# a-priori spacing, sqrt(2 H)/15 Hertz half-widths (H Moes's film): the rigid pressure zone
# and the elastic outlet constriction both scale with sqrt(2 H)
NODES_PER_SQRT_2H = 15.0
# a-posteriori: "auto" doubles the grid while the solved film has fewer nodes per sqrt(2 H_c)
# (the Richardson pair keeps h_c within 0.5 % of the fine-grid limit down to 7)
FILM_NODES_PER_SQRT_2H = 8.0
# the fewest and the most nodes of "auto"
MIN_AUTO_NODES = 513
MAX_AUTO_NODES = 2049
# the most nodes of any solve, and so the bound on a call's work: a 4097-node solve takes
# 0.5-3 min and under 1 GB on one core (M 1000 at 6 GPa: 29 s, 19 iterations; 1e8 N/m on
# 20 mm at 13 GPa: 167 s, 107 iterations), each doubling about 8 times the time and 4 times
# the memory (dense n x n Newton matrix); a contact whose Moes film needs more is refused
# before any allocation (docs/numerics.md, "The solver's domain")
MAX_NODES = 4097
# the model's validity (docs/numerics.md): a result beyond either is flagged "outside
# validity": the film thin against the radius (Reynolds' thin-film and the half-space's
# small-slope assumptions: the pressure zone is at least sqrt(2 R h) long, so h over it is
# below sqrt(h/(2 R)), 0.022 at the bound) and an engine's entrainment speeds
VALID_FILM_RATIO = 1e-3
VALID_SPEED = 100.0
# |u_e| [m/s] below which a steady film (no squeeze term) is flagged "reversal: quasi-steady
# invalid" (docs/model.md section 5.3): there the approach velocity of a cam contact is not
# small against the wedge term u_e h/b, and the film must come from squeeze
REVERSAL_SPEED = 0.1
# Moes's Hertzian films below which h_c's load exponent comes from the Richardson pair's
# secants (blended up to the second): there the pair's Newton derivatives oscillate with load
PAIR_SECANT_H = (0.05, 0.1)
# ... weighted in as the fine grid's resolution of the solved film, sqrt(2 H_c)/dX, rises
# over this range, where the coarse partner is in the asymptotic range for a secant
PAIR_SECANT_RESOLUTION = (8.0, 12.0)
# half-width of those secants in ln w: about two periods of the oscillation, and symmetric,
# so that n's slope along ln w does not enter
SECANT_LOG_STEP = 0.15
# the same for the load exponent of h_s, from Moes's Hertzian film SEPARATION_SECANT_H down
# and from Moes's L SEPARATION_SECANT_L up (both ramps linear): H0 (so h_s) feels the
# pressure spike's discrete load, which changes as the spike crosses the nodes (first order
# in the spacing, so Richardson does not remove it): the pair's Newton exponent of h_s
# oscillates with the load by +-10-25 % of n at L 15 and M 5-30, +-1-3 % at L 10, M 10-30,
# +-0.3-1 % at L 5-7.5; over +-0.3 in ln w the secants by +-0.2-0.7 % (they smooth n over
# that span too, by up to 3 % where it turns fast, hence only where the spike needs it)
SEPARATION_SECANT_H = (0.7, 1.4)
SEPARATION_SECANT_L = (7.0, 10.0)
SEPARATION_SECANT_LOG_STEP = 0.3
# free nodes from which the Newton matrix is factorised in single precision (about 1.8 times
# faster at 1000; the steps are accurate to about 1e-6, which the iteration corrects)
SINGLE_PRECISION_NODES = 400
# Moes's Hertzian films of the deep piezoviscous-rigid transition (n down to about -0.2):
# "auto" starts at TRANSITION_NODES, as the 257-node partner of 513 is not yet in the
# asymptotic range for the load derivative there (docs/numerics.md)
TRANSITION_H = (0.75, 2.5)
# outside TRANSITION_H that floor falls to 513 nodes linearly in ln H over this factor of H,
# so that the node count, and with it the load exponent, has no step
TRANSITION_RAMP = 1.5
TRANSITION_NODES = 1025
# h_c and its load derivative at the outlet boundary's sub-grid position
# (_boundary_envelope), which removes the sawtooth of the boundary pinned to a node
BOUNDARY_ENVELOPE = True
# complementarity tolerance of the solutions with the boundary moved (1e-7 in pressure moves
# h_c by about 1e-8 relative)
VIRTUAL_TOL = 1e-7
# the grid path of h_c's load derivative: "domain", that of cold solves (the derivative of
# the h_c the solver returns), or "physical", nodes fixed in space (_derivative_wrt_load)
CENTRAL_PATH = "domain"
# nodes from which the film kernel is applied by FFT (System.kernel)
FFT_NODES = 513


# the dry Hertz contact's offset H0_dry(dX) in the continuum, -(1/4 + ln 2/2) (docs/model.md
# section 5.1)
DRY_OFFSET_CONTINUUM = -(0.25 + 0.5 * math.log(2.0))
# grid spacings [Hertz half-widths] below which H0_dry(dX) is the quadratic in dX^2 through its
# direct values at DRY_DIRECT_SPACINGS and the continuum value at dX = 0 (within 1e-9 of the
# direct value at 0.005, tests): a direct solve there would have hundreds of contact nodes
DRY_DIRECT_SPACINGS = (0.02, 0.015, 0.01)
# below this many contact nodes either side of X = 0 the dry offset is the discrete contact's
# own (its edge on a node): the sub-grid edge needs two nodes inside the contact
DRY_SUB_GRID_NODES = 3
# from the largest of DRY_DIRECT_SPACINGS to this spacing (where the contact has at least
# DRY_SUB_GRID_NODES nodes a side) H0_dry(dX) is the cubic spline in ln dX of
# (H0_dry - DRY_OFFSET_CONTINUUM)/dX^2 through DRY_SPLINE_NODES direct values: within 2e-5 of
# the direct value (1e-7 below dX 0.05; the direct sub-grid edge keeps a wiggle of that size
# where few nodes are in contact, which the spline smooths), and a direct value costs
# 1-4 ms, a tenth of a warm solve
DRY_SPLINE_TOP = 0.28
DRY_SPLINE_NODES = 96


class EHLConvergenceError(RuntimeError):
    """The EHL Newton iteration did not converge; ``residual`` holds the last residual."""

    def __init__(self, message, residual):
        super().__init__(f"{message} (residual {residual:.3e})")
        self.residual = residual


@dataclass(frozen=True)
class EHLResult:
    """Converged line-contact EHL solution (SI).

    Attributes
    ----------
    x : node positions [m] (x = 0 at the centre of the Hertz zone; the inlet lies upstream
        of the entrainment direction: at x < 0 for u_e > 0, at x > 0 for u_e < 0)
    p : pressure [Pa]
    h : film thickness [m]
    h_c : central film thickness h(0) [m]
    h_min : minimum film thickness [m]
    h_s : the film's share of the approach [m]: the separation of points remote from the
        contact that the film adds over the dry contact at the same load,
        (b^2/R)(H0 - H0_dry) (docs/model.md section 5.1; H0_dry on this grid and kernel,
        :func:`dry_offset`)
    p_max : largest pressure [Pa]
    traction_per_length : Ree-Eyring (Couette) shear force per unit length over the
        pressurised zone [N/m] (sign of the sliding velocity)
    lambda_ratio : h_min / composite roughness (nan if no roughness given)
    converged : bool
    load_residual : |int p dx - w| / w
    iterations : Newton iterations (all continuation steps included)
    dh_c_dw, dh_min_dw, dh_s_dw : derivatives of h_c, h_min and h_s with respect to the load
        per length from the converged Newton system [m/(N/m)]; the oil film stiffness of
        each definition is ``k_oil(cam_width, definition)``
    d_approach_dw : derivative of the total approach of points at depth ``reference_depth``
        in both bodies [m/(N/m)]
    hertz_half_width b [m], hertz_pressure p_H [Pa], moes_M, moes_L : dimensionless groups
    load_per_length, radius, e_prime, entrainment_velocity, sliding_velocity, squeeze : inputs
    flag : "" or a note (e.g. "squeeze")
    grid_correction : relative change of h_c made by the grid extrapolation,
        h_c / h_c(finest grid) - 1 (nan: not extrapolated)
    """

    x: np.ndarray
    p: np.ndarray
    h: np.ndarray
    h_c: float
    h_min: float
    h_s: float
    p_max: float
    traction_per_length: float
    lambda_ratio: float
    converged: bool
    load_residual: float
    iterations: int
    dh_c_dw: float
    dh_min_dw: float
    dh_s_dw: float
    d_approach_dw: float
    hertz_half_width: float
    hertz_pressure: float
    moes_M: float
    moes_L: float
    load_per_length: float
    radius: float
    e_prime: float
    entrainment_velocity: float
    sliding_velocity: float
    squeeze: float | None
    reference_depth: float
    flag: str = ""
    grid_correction: float = math.nan
    # warm-start state (dimensionless grid and solution), not part of the physics
    _state: dict = field(default=None, repr=False, compare=False)

    def k_oil(self, cam_width, definition="separation"):
        """Oil film stiffness [N/m] over ``cam_width`` [m] by ``definition``
        (:func:`vtlib.ehl.stiffness.film_stiffness`)."""
        from vtlib.ehl.stiffness import film_stiffness

        return film_stiffness(self, cam_width, definition)


def approach(result: EHLResult) -> float:
    """Total approach delta [m] of points at ``result.reference_depth`` in both bodies.

    delta = -h0(d), h0(d) = (b^2/R)(H0 + ln(b/d)/2), the rigid separation in the film equation
    written with the kernel ln(|x - s|/d) (docs/model.md section 4, third stiffness definition).
    """
    st = result._state
    b = result.hertz_half_width
    return -(b**2 / result.radius) * (st["H0"] + 0.5 * math.log(b / result.reference_depth))


def film_kernel(n, dx):
    """The film's dependence on the interior pressures, dH_i/dP_j = -K_i,j+1 / pi (n x n-2;
    the boundary pressures are fixed at 0), from the line-contact influence matrix
    K_ij = int_cell_j ln|X_i - S| dS of piecewise constant pressure on a uniform grid (a
    Toeplitz matrix, built in one pass)."""

    def g(t):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(t == 0.0, 0.0, t * np.log(np.abs(t)) - t)

    m = np.arange(n) * dx
    col = (g(m + dx / 2) - g(m - dx / 2)) * (-1.0 / math.pi)  # -K_i0 / pi, K symmetric
    return sla.toeplitz(col[np.abs(np.arange(n) - 1)], col[1 : n - 1])


def _dry_fixed_set(dx, k):
    """H0 of the dry contact on the uniform grid of spacing ``dx`` (node at X = 0) with the
    nodes -k..k in contact and the others free (H = 0 on the contact nodes, load pi/2, the
    pressure of either sign): the same kernel as the solver's, piecewise constant pressure."""
    K = film_kernel(2 * k + 3, dx)[1:-1]  # the contact nodes' rows and columns
    X = (np.arange(2 * k + 1) - k) * dx
    m = X.size
    A = np.empty((m + 1, m + 1))
    A[:m, :m] = K
    A[:m, m] = 1.0
    A[m, :m] = dx
    A[m, m] = 0.0
    return float(np.linalg.solve(A, np.append(-0.5 * X**2, 0.5 * math.pi))[m])


def _dry_offset_direct(dx):
    """H0_dry of the dry Hertz contact on the grid of spacing ``dx`` [Hertz half-widths].

    The discrete contact (H >= 0, P >= 0 by complementarity) is the fixed contact set -k..k
    of the largest H0 (the set with P >= 0 and no penetration; a larger set pulls, a smaller
    one penetrates). Its edge pinned to a node makes H0_dry(dX) a sawtooth (its slope jumps
    by about 0.8 in dH0/d(dX) at dX = 0.01); as for the lubricated outlet boundary
    (:func:`_boundary_envelope`), H0 is stationary in the edge's position, and the maximum of
    the cubic through H0 of the four sets around the largest gives the offset with its edge
    between the nodes, smooth in dX (H0_dry - DRY_OFFSET_CONTINUUM = 0.0624 dX^2 within 1 %
    for dX <= 0.04). Fewer than DRY_SUB_GRID_NODES contact nodes a side: the discrete set's."""
    k0 = max(int(round(1.0 / dx)), 0)
    h = {}

    def at(k):
        if k not in h:
            h[k] = _dry_fixed_set(dx, k) if k >= 0 else -math.inf
        return h[k]

    k = k0
    while True:  # climb to the largest H0 (a few sets from 1/dX)
        if at(k + 1) > at(k):
            k += 1
        elif k > 0 and at(k - 1) > at(k):
            k -= 1
        else:
            break
    if k < DRY_SUB_GRID_NODES:
        return at(k)
    a, b0, c = at(k - 1), at(k), at(k + 1)
    den = a - 2.0 * b0 + c
    t = (a - c) / (2.0 * den) if den < 0.0 else 0.0
    ks = np.arange(k - 1, k + 3) if t >= 0.0 else np.arange(k - 2, k + 2)
    cub = np.polyfit(ks - k, [at(int(q)) for q in ks], 3)
    # the cubic's maximum: the root of its derivative 3 c0 t^2 + 2 c1 t + c2 where the
    # second derivative 6 c0 t + 2 c1 is negative
    c0, c1, c2 = 3.0 * cub[0], 2.0 * cub[1], cub[2]
    disc = c1 * c1 - 4.0 * c0 * c2
    if c0 == 0.0 or disc < 0.0:
        return b0
    r = [(-c1 + sg * math.sqrt(disc)) / (2.0 * c0) for sg in (1.0, -1.0)]
    r = [x for x in r if 2.0 * c0 * x + c1 < 0.0]
    if not r:
        return b0
    return float(np.polyval(cub, min(r, key=lambda x: abs(x - t))))


@functools.lru_cache(maxsize=1)
def _dry_offset_series():
    """Coefficients (c0, c1) of (H0_dry - DRY_OFFSET_CONTINUUM)/dX^2 = c0 + c1 dX^2 + c2 dX^4
    through the direct values at DRY_DIRECT_SPACINGS (c2 included)."""
    d = np.array(DRY_DIRECT_SPACINGS)
    f = np.array([(_dry_offset_direct(x) - DRY_OFFSET_CONTINUUM) / x**2 for x in d])
    return tuple(np.polyfit(d**2, f, 2)[::-1])


@functools.lru_cache(maxsize=1)
def _dry_offset_spline():
    """The cubic spline in ln dX of (H0_dry - DRY_OFFSET_CONTINUUM)/dX^2 through direct values
    from DRY_DIRECT_SPACINGS[0] to DRY_SPLINE_TOP."""
    from scipy.interpolate import CubicSpline

    x = np.geomspace(DRY_DIRECT_SPACINGS[0], DRY_SPLINE_TOP, DRY_SPLINE_NODES)
    f = [(_dry_offset_direct(float(d)) - DRY_OFFSET_CONTINUUM) / d**2 for d in x]
    return CubicSpline(np.log(x), f)


@functools.lru_cache(maxsize=512)
def dry_offset(dx):
    """H0_dry and dH0_dry/d(dX) of the dry Hertz contact on the solver's grid of spacing
    ``dx`` [Hertz half-widths] and its kernel (:func:`_dry_offset_direct`; below the largest
    of DRY_DIRECT_SPACINGS the quadratic in dX^2 through its direct values there and the
    continuum value at dX = 0, up to DRY_SPLINE_TOP a spline through direct values, above it
    the spline's top continued as f dX^2). The film's share of the approach is
    h_s = (b^2/R)(H0 - H0_dry) (docs/model.md section 5.1)."""
    dx = float(dx)
    if dx < DRY_DIRECT_SPACINGS[0]:
        c0, c1, c2 = _dry_offset_series()
        x2 = dx * dx
        return (
            DRY_OFFSET_CONTINUUM + x2 * (c0 + x2 * (c1 + x2 * c2)),
            dx * (2.0 * c0 + x2 * (4.0 * c1 + 6.0 * c2 * x2)),
        )
    sp = _dry_offset_spline()
    if dx <= DRY_SPLINE_TOP:
        t = math.log(dx)
        f, df = float(sp(t)), float(sp(t, 1))  # df = d f/d ln dX
        return DRY_OFFSET_CONTINUUM + dx * dx * f, dx * (2.0 * f + df)
    # fewer than DRY_SUB_GRID_NODES contact nodes a side: the discrete contact's own offset is
    # a sawtooth in dX (a few 1e-3; its slope, through dh_s/dw, would leave h_s's load
    # exponent inconsistent with its values by up to 0.01); these grids serve the thick films
    # of the rigid regime (h_s over ten Hertz units), where the continuation of the spline's
    # top, f dX^2, is within 0.06 of it (5e-4 of h_s), and smooth
    f = float(sp(math.log(DRY_SPLINE_TOP)))
    return DRY_OFFSET_CONTINUUM + dx * dx * f, 2.0 * f * dx


def _lagrange_at_zero(x):
    """Weights of the Lagrange interpolation through the nodes ``x`` at 0."""
    k = x.size
    return np.array(
        [np.prod([(0.0 - x[m]) / (x[j] - x[m]) for m in range(k) if m != j]) for j in range(k)]
    )


def _center_weights(X):
    """Nodes and weights of the cubic (four-point Lagrange) interpolation at X = 0."""
    i = int(np.searchsorted(X, 0.0)) - 1  # X[i] <= 0 < X[i+1]
    idx = np.arange(i - 1, i + 3)
    return idx, _lagrange_at_zero(X[idx])


def _moes_hc_hertzian(M, L):
    """Moes central film in Hertzian units H = h R / b^2 = pi H_Moes / (8 M)."""
    return math.pi * moes_dimensionless_film(M, L) / (8.0 * M)


@dataclass(frozen=True)
class _Problem:
    """Dimensionless data of one solve."""

    lam: float
    sig: float
    S: float  # eta0 u_s R / (tau0 b^2), Eyring parameter (0: Newtonian)
    p_h: float
    lub: Lubricant
    t: float  # pressure-viscosity continuation parameter (1: full)


def _props(P, prob, derivatives=True):
    """rho, d rho/dP, ln eta, d ln eta/dP (relative to ambient) at dimensionless P (the
    derivatives None without ``derivatives``)."""
    lub = prob.lub
    p = np.maximum(P, 0.0) * prob.p_h
    pos = P > 0
    drho = dleta = None
    if lub.density_model == "incompressible":
        rho = np.ones_like(P)
        if derivatives:
            drho = np.zeros_like(P)
    else:
        a, b = 5.9e8, 1.34
        rho = (a + b * p) / (a + p)
        if derivatives:
            drho = np.where(pos, a * (b - 1.0) / (a + p) ** 2 * prob.p_h, 0.0)
    if lub.viscosity_model == "barus":
        leta = lub.alpha * p
        if derivatives:
            dleta = np.where(pos, prob.t * lub.alpha * prob.p_h, 0.0)
    else:
        c = math.log(lub.eta0) + 9.67
        z = lub.roelands_z
        q = 1.0 + p / ROELANDS_P0
        qz = q**z
        leta = c * (qz - 1.0)
        if derivatives:
            dleta = np.where(pos, prob.t * c * z * (qz / q) / ROELANDS_P0 * prob.p_h, 0.0)
    return rho, drho, prob.t * leta, dleta


@numba.njit(cache=True, nogil=True)
def _assemble_block(G, bm1, b0, bp1, bm2, dl, lo, up, lo2, a, b, out):
    """Rows and columns a..b (interior indices, inclusive) of the Newton matrix d A / d P
    into ``out``: with i = a + r, j = a + q (r, q = 0..b-a), the dependence through the film,
    bm1[i] G[i, j] + b0[i] G[i+1, j] + bp1[i] G[i+2, j] + bm2[i] G[i-1, j] (the last for
    i >= 1; G = dH/dP at interior columns), plus the local band (dl on the diagonal, lo, up
    and lo2 at j = i-1, i+1, i-2), summed in double precision and stored in ``out``'s
    precision. One pass over the block, where whole-array products and sums would make eight
    (the assembly is a fifth of a solve's time with those)."""
    nb = b - a + 1
    for r in range(nb):
        i = a + r
        x0 = bm1[i]
        x1 = b0[i]
        x2 = bp1[i]
        x3 = bm2[i] if i >= 1 else 0.0
        g0 = G[i]
        g1 = G[i + 1]
        g2 = G[i + 2]
        g3 = G[i - 1] if i >= 1 else G[i]
        for q in range(nb):
            j = a + q
            out[r, q] = x0 * g0[j] + x1 * g1[j] + x2 * g2[j] + x3 * g3[j]
        # the band, added to the double-precision sums
        for q, band in ((r, dl[i]), (r - 1, lo[i]), (r + 1, up[i]), (r - 2, lo2[i])):
            if 0 <= q < nb:
                j = a + q
                out[r, q] = x0 * g0[j] + x1 * g1[j] + x2 * g2[j] + x3 * g3[j] + band


class _System:
    """Residual and Jacobian of the discrete EHL problem on one grid."""

    def __init__(self, X, Kpi, prob):
        self.X = X
        self.n = X.size
        self.dx = X[1] - X[0]
        # d H / d P at interior columns (boundary pressures are fixed at 0): film_kernel
        self.Kpi = Kpi
        self._kernel_fft = None
        self.prob = prob
        self.x2 = 0.5 * X**2
        # second-order upwind weights of the wedge term, first order at the first interior node
        c0 = np.full(self.n - 2, 1.5 / self.dx)
        c1 = np.full(self.n - 2, -2.0 / self.dx)
        c2 = np.full(self.n - 2, 0.5 / self.dx)
        c0[0], c1[0], c2[0] = 1.0 / self.dx, -1.0 / self.dx, 0.0
        self.upwind = (c0, c1, c2)

    # the central film, H at X = 0: the solver's grids have a node there (_grid_nodes, also on
    # the grids moved along the load derivative's paths), where the four-point Lagrange
    # weights are those of that node alone; on a grid without one, the cubic interpolant of
    # the nodal film (linear interpolation leaves up to H'' dX^2/8, 1e-4 of h_c in the
    # piezoviscous-rigid transition on 513 nodes; the film formula itself at X = 0 is worse:
    # off the cell centres piecewise constant pressure is first order). Built on first use:
    # the systems of the load derivative's residual differences never need it. With X = 0
    # between nodes, the four-point stencil switched as the grid moved with the load and the
    # load exponent jumped (by 0.016 on 1025 nodes at M 1.54, U 2.3e-11); blending the two
    # cubics of the cell (C1) removed the jump but not the evaluator's worst errors (then the
    # table's own grid switches), the node at X = 0 removes it (_grid_nodes)
    @cached_property
    def center_weights(self):
        return _center_weights(self.X)

    @cached_property
    def center_row(self):
        idx, wts = self.center_weights
        return wts @ self.Kpi[idx]

    @cached_property
    def center_x2(self):
        idx, wts = self.center_weights
        return float(wts @ self.x2[idx])

    def kernel(self, v):
        """Kpi @ v (v over the interior nodes): by FFT (circulant embedding of the symmetric
        Toeplitz kernel) from FFT_NODES nodes, 2-25 times faster than the dense product on
        513-2049 nodes, to round-off (1e-15 relative)."""
        n = self.n
        if n < FFT_NODES:
            return self.Kpi @ v
        if self._kernel_fft is None:
            N = sfft.next_fast_len(2 * n - 1, real=True)
            c = np.zeros(N)
            c[: n - 1] = self.Kpi[1:, 0]  # dH_i/dP_1 = col[|i - 1|]
            c[N - n + 2 :] = c[1 : n - 1][::-1]
            self._kernel_fft = (N, sfft.rfft(c))
        N, fc = self._kernel_fft
        u = np.zeros(N)
        u[1 : n - 1] = v
        return sfft.irfft(fc * sfft.rfft(u), N)[:n]

    def film(self, P, H0):
        return H0 + self.x2 + self.kernel(P[1:-1])

    def center(self, P, H0):
        """The film at X = 0."""
        return H0 + self.center_x2 + float(self.center_row @ P[1:-1])

    def center_derivative(self, P, dP, dH0, path=None):
        """d H(0)/dw for d(P, H0)/dw from :func:`_derivative_wrt_load` (same ``path``): the
        nodal derivatives of :func:`_film_derivative` interpolated as H, and the change of
        the interpolation weights as the nodes move past X = 0 (none for a scaling about 0)."""
        d = dH0 + float(self.center_row @ dP[1:-1])
        if path is not None:
            dc, dd = path
            idx, wts = self.center_weights
            X = self.X[idx]
            KP = float(self.center_row @ P[1:-1])
            d += float(wts @ (X * (X * dc + dd))) + dc * (KP - 0.5)
            if dd:
                # the weights at X = 0 of the nodes shifted by dd (per unit load)
                h = 1e-6 * (np.max(X) - np.min(X))
                dwts = (_lagrange_at_zero(X + h) - _lagrange_at_zero(X - h)) / (2.0 * h)
                Hn = self.x2[idx] + self.Kpi[idx] @ P[1:-1]
                d += dd * float(dwts @ Hn)
        return d

    def evaluate(self, P, H0, jacobian=False, H=None):
        """Reynolds residual A at interior nodes (and its pieces for the Jacobian); ``H``: the
        film of (P, H0) if the caller has it."""
        prob, dx = self.prob, self.dx
        if H is None:
            H = self.film(P, H0)
        if np.min(H) <= 0.0:
            return None
        rho, drho, leta, dleta = _props(P, prob, jacobian)
        # 1/eta underflows harmlessly to 0 where eta itself would overflow (ln eta of several
        # hundred at 4-6 GPa): the Eyring factor is formed as sqrt(1 + y^2)/eta =
        # sqrt(eta^-2 + (S/H)^2), and y^2/(1 + y^2) = (S/H)^2/(eta^-2 + (S/H)^2)
        inv_eta = np.exp(-leta)
        if prob.S:
            z2 = (prob.S / H) ** 2
            q2 = inv_eta * inv_eta + z2
            eps = rho * H**3 * np.sqrt(q2)
            y2_frac = z2 / q2  # y^2/(1 + y^2), y = eta S/H
        else:
            y2_frac = 0.0
            eps = rho * H**3 * inv_eta
        eps_h = 0.5 * (eps[1:] + eps[:-1])  # i+1/2 for i = 0..n-2
        epl = eps_h[:-1]  # i-1/2
        epr = eps_h[1:]  # i+1/2
        Pi = P[1:-1]
        dP = np.diff(P)
        A = (epr * dP[1:] - epl * dP[:-1]) / dx**2
        q = rho * H
        # second-order upwind wedge term, first order at the first interior node
        c0, c1, c2 = self.upwind
        wedge = c0 * q[1:-1] + c1 * q[:-2]
        wedge[1:] += c2[1:] * q[:-3]
        A -= prob.lam * wedge
        if prob.sig:
            A -= prob.sig * rho[1:-1]
        out = {"A": A, "H": H}
        if not jacobian:
            return out
        # d eps/dP and d eps/dH at nodes
        deps_dP = eps * (drho / rho - dleta * (1.0 - y2_frac))
        deps_dH = eps * (3.0 - y2_frac) / H
        dq_dP = drho * H
        n = self.n
        # local (tridiagonal + upwind) dependence on P through properties (not through H)
        # dA_i/deps_k for k = i-1, i, i+1
        dA_de_m = 0.5 * (-(Pi - P[:-2])) / dx**2
        dA_de_0 = 0.5 * ((P[2:] - Pi) - (Pi - P[:-2])) / dx**2
        dA_de_p = 0.5 * (P[2:] - Pi) / dx**2
        m = n - 2
        # through H_k (dense, via the kernel): coefficient of dH_k for k = i-2..i+1
        lam = prob.lam
        bm2 = -lam * c2 * np.concatenate(([0.0], rho[:-3]))
        bm1 = dA_de_m * deps_dH[:-2] - lam * c1 * rho[:-2]
        b0 = dA_de_0 * deps_dH[1:-1] - lam * c0 * rho[1:-1]
        bp1 = dA_de_p * deps_dH[2:]
        G = self.Kpi
        # local dependence on P (Poiseuille coefficients, eps(P_k), q(P_k)), interior columns
        dl = (
            -(epl + epr) / dx**2
            + dA_de_0 * deps_dP[1:-1]
            - lam * c0 * dq_dP[1:-1]
            - prob.sig * drho[1:-1]
        )
        lo = epl / dx**2 + dA_de_m * deps_dP[:-2] - lam * c1 * dq_dP[:-2]
        up = epr / dx**2 + dA_de_p * deps_dP[2:]
        lo2 = -lam * c2 * np.concatenate(([0.0], dq_dP[:-3]))
        # the diagonal without the dense rows (the active-set test and the merit scale)
        jd = bm1 * np.diagonal(G, 0) + b0 * np.diagonal(G, -1) + bp1 * np.diagonal(G, -2) + dl
        jd[1:] += bm2[1:] * np.diagonal(G, 1)

        def rows(idx):
            """Rows ``idx`` of d A / d P (interior nodes x interior columns), built on demand:
            the Newton matrix needs only the free nodes' rows. bm2[0] = 0 (c2[0] = 0)."""
            if 2 * idx.size > m:
                # most rows: the whole matrix from views of G (no gathers), then the rows
                J = bm1[:, None] * G[:-2]
                J += b0[:, None] * G[1:-1]
                J += bp1[:, None] * G[2:]
                J[1:] += bm2[1:, None] * G[: m - 1]
                if idx.size < m:
                    J = J[idx]
            else:
                J = bm1[idx, None] * G[idx]
                J += b0[idx, None] * G[idx + 1]
                J += bp1[idx, None] * G[idx + 2]
                J += bm2[idx, None] * G[np.maximum(idx - 1, 0)]
            k = np.arange(idx.size)
            J[k, idx] += dl[idx]
            s1 = idx >= 1
            J[k[s1], idx[s1] - 1] += lo[idx[s1]]
            s2 = idx <= m - 2
            J[k[s2], idx[s2] + 1] += up[idx[s2]]
            s3 = idx >= 2
            J[k[s3], idx[s3] - 2] += lo2[idx[s3]]
            return J

        def block(a, b, out):
            """Rows and columns a..b (interior indices, inclusive) of d A / d P into ``out``
            (a square view; single precision for a single-precision LU, half the memory
            traffic): the Newton matrix of a contiguous free set (:func:`_assemble_block`)."""
            _assemble_block(G, bm1, b0, bp1, bm2, dl, lo, up, lo2, a, b, out)
            return out

        def matvec(v):
            """d A / d P times v (v over the interior nodes) without forming the matrix."""
            Gv = self.kernel(v)
            y = bm1 * Gv[:-2] + b0 * Gv[1:-1] + bp1 * Gv[2:] + dl * v
            y[1:] += bm2[1:] * Gv[: m - 1] + lo[1:] * v[:-1]
            y[:-1] += up[:-1] * v[1:]
            y[2:] += lo2[2:] * v[:-2]
            return y

        out["J_rows"] = rows
        out["J_block"] = block
        out["J_matvec"] = matvec
        out["J_diag"] = jd
        out["J_H0"] = bm2 + bm1 + b0 + bp1  # d A / d H0
        return out


def _shear_stress(lub, p, rate):
    """Couette shear stress [Pa] at pressure ``p`` [Pa] and shear rate ``rate`` [1/s]:
    eta rate (Newtonian) or tau0 asinh(eta rate/tau0) (Ree-Eyring), formed from ln eta so
    that it cannot overflow: asinh(e^t) = t + ln(1 + sqrt(1 + e^-2t)) for
    t = ln(eta rate/tau0) > 0."""
    leta = lub.log_viscosity_ratio(p) + math.log(lub.eta0)
    with np.errstate(divide="ignore"):
        lr = np.log(rate)
    if lub.newtonian:
        return np.exp(leta + lr)  # inf only where the stress itself is beyond a double
    t = leta + lr - math.log(lub.tau0)
    big = t > 0.0
    out = np.empty_like(t)
    out[~big] = np.arcsinh(np.exp(t[~big]))
    tb = t[big]
    out[big] = tb + np.log1p(np.sqrt(1.0 + np.exp(-2.0 * tb)))
    return lub.tau0 * out


def _dimensionless(w, R, ep, ue, us, lub, squeeze):
    b = hertz_half_width(w, R, ep)
    p_h = 2.0 * w / (math.pi * b)
    lam = 12.0 * lub.eta0 * abs(ue) * R**2 / (b**3 * p_h)
    sig = 0.0 if squeeze is None else 12.0 * lub.eta0 * R**3 * squeeze / (b**4 * p_h)
    S = 0.0 if lub.newtonian else lub.eta0 * abs(us) * R / (lub.tau0 * b**2)
    return b, p_h, lam, sig, S


def moes_groups(w, R, ep, ue, lub):
    """Moes M and L with the sum velocity 2 |u_e| (docs/validation.md)."""
    return moes_parameters(w, R, ep, ue, lub.eta0, lub.alpha)


def _squeeze_film_hertzian(w, R, ep, lub, squeeze):
    """Hertzian film H = h R/b^2 of the rigid isoviscous squeeze film that carries w at the
    approach velocity V = -squeeze (:func:`vtlib.ehl.reference.rigid_squeeze_film_load`
    solved for h); 0 without an approach."""
    if squeeze is None or not squeeze < 0.0:
        return 0.0
    h = (SQUEEZE_CYLINDER_COEFFICIENT * lub.eta0 * R**1.5 * -squeeze / w) ** (2.0 / 3.0)
    return h * R / hertz_half_width(w, R, ep) ** 2


def _estimates(w, R, ep, ue, lub, squeeze):
    """(M, L, H_est, H_squeeze): Moes's groups (inf without entrainment), the Hertzian film
    estimate that sizes the grid and the domain (Moes's film, or the rigid squeeze film's
    where thicker; at least 0.05 without entrainment) and the squeeze film's estimate."""
    h_sq = _squeeze_film_hertzian(w, R, ep, lub, squeeze)
    if ue == 0.0:
        return math.inf, math.inf, max(0.05, h_sq), h_sq
    M, L = moes_groups(w, R, ep, ue, lub)
    if not (0.0 < M < math.inf and L < math.inf):
        raise ValueError(
            f"the EHL contact of load_per_length = {w:.4g} N/m on radius = {R:.4g} m at "
            f"entrainment_velocity = {ue:.4g} m/s has Moes's M = {M:.3g}, L = {L:.3g}: the "
            "solver sizes its grid from them and needs both finite, M > 0"
        )
    return M, L, max(_moes_hc_hertzian(M, L), h_sq), h_sq


def _domain(h_est, squeeze_only, h_squeeze=0.0):
    """(inlet, outlet) ends [Hertz half-widths] for the film estimate ``h_est`` (and the
    squeeze film's, ``h_squeeze``)."""
    r = math.sqrt(2.0 * h_est)
    # a squeeze film's pressure, 6 eta V R/h(x)^2 when rigid, falls as x^-4 beyond
    # sqrt(2 R h): 7 of those carry all but about 0.5 % of its load
    squeeze_half = 2.5 + 7.0 * math.sqrt(2.0 * h_squeeze) if h_squeeze > 0.0 else 0.0
    if squeeze_only:
        half = max(squeeze_half, 2.5 + 3.0 * r)
        return -half, half
    # the rigid-isoviscous pressure decays slowly upstream (load lost ~ 1/inlet length):
    # 24 sqrt(2 H) keeps Martin's load within 0.5 %; 12 suffices once elasticity dominates
    x_in = -(3.5 + 12.0 * r + 12.0 * r * min(1.0, r / 2.0))
    return min(x_in, -squeeze_half), max(1.3 + 2.0 * r, squeeze_half)


def _grid_nodes(x_in, x_out, n):
    """``n`` uniform nodes from ``x_in`` (< 0) to within a spacing of ``x_out`` with X = 0 on
    node k, k even, so that it is a node of the Richardson partner (every other node) too.

    The central film is then a nodal value, and the load exponent runs smoothly as the grid
    moves with the load (a four-point stencil between nodes would switch as X = 0 passes a
    node, and n would jump where the film has node-scale structure near X = 0)."""
    k = 2 * round(0.5 * (n - 1) * -x_in / (x_out - x_in))
    return (np.arange(n) - k) * (-x_in / k)


def required_spacing(h_est):
    """Largest grid spacing [Hertz half-widths] accepted for a film estimate H (Hertzian)."""
    return min(0.1 * max(1.0, math.sqrt(2.0 * h_est)), math.sqrt(2.0 * h_est) / NODES_PER_SQRT_2H)


def nodes_needed(load_per_length, radius, e_prime, entrainment_velocity, lubricant, squeeze=None):
    """Smallest odd node count the solver accepts for this contact (2^k + 1 >= 513); a count
    above ``MAX_NODES`` (the first 2^k + 1 beyond it) means the solver refuses the contact."""
    ue = entrainment_velocity
    _, _, h, h_sq = _estimates(load_per_length, radius, e_prime, ue, lubricant, squeeze)
    x_in, x_out = _domain(h, ue == 0.0, h_sq)
    return _doubled_nodes(x_out - x_in, required_spacing(h), 2 * MAX_NODES - 1)


def _doubled_nodes(span, dx_max, n_max):
    """Smallest 2^k + 1 >= 513 nodes (at most ``n_max``) whose spacing over ``span`` is
    at most ``dx_max`` (both in Hertz half-widths)."""
    n = MIN_AUTO_NODES
    while not span / (n - 1) <= dx_max and n < n_max:
        n = 2 * n - 1
    return n


def _check_node_cap(n, w, R, ep, what):
    """ValueError if ``n`` nodes (``what``: where the count comes from) exceed ``MAX_NODES``,
    naming the contact's load [N/m] and radius [m], before any grid is allocated."""
    if n <= MAX_NODES:
        return
    p_h = math.sqrt(w * ep / (2.0 * math.pi * R))
    raise ValueError(
        f"the EHL contact of load_per_length = {w:.4g} N/m on radius = {R:.4g} m (Hertz "
        f"pressure {p_h / 1e9:.3g} GPa) needs {what} {n} nodes, more than the solver's cap "
        f"MAX_NODES = {MAX_NODES} (which bounds a call to a few minutes and 1 GB): valid are "
        "contacts whose film a grid of at most that many nodes resolves (Hertz pressures up "
        "to about 6 GPa at radii of millimetres to centimetres, docs/numerics.md)"
    )


def _validity_flag(res, squeeze=None):
    """``res`` with "outside validity: ..." added to its flag where the film is not thin
    against the radius or the entrainment speed exceeds an engine's (``VALID_FILM_RATIO``,
    ``VALID_SPEED``), and "reversal: quasi-steady invalid" where a steady film (no
    ``squeeze``) was solved at an entrainment speed below ``REVERSAL_SPEED``."""
    notes = []
    if not squeeze and abs(res.entrainment_velocity) < REVERSAL_SPEED:
        notes.append(
            f"reversal: quasi-steady invalid (|u_e| {abs(res.entrainment_velocity):.3g} m/s "
            f"below {REVERSAL_SPEED:g} m/s without a squeeze term: a transient contact's film "
            "there comes from squeeze)"
        )
    h = max(res.h_c, res.h_s, res.h_min)
    if h > VALID_FILM_RATIO * res.radius:
        notes.append(
            f"outside validity: film {h:.3g} m is {h / res.radius:.3g} of the radius "
            f"(thin film: below {VALID_FILM_RATIO:g})"
        )
    u = abs(res.entrainment_velocity)
    if u > VALID_SPEED:
        notes.append(f"outside validity: entrainment speed {u:.3g} m/s above {VALID_SPEED:g} m/s")
    if not notes:
        return res
    flag = "; ".join(([res.flag] if res.flag else []) + notes)
    return replace(res, flag=flag)


def _transition_floor(h_est):
    """Fewest nodes (odd) of "auto" with Richardson extrapolation for Moes's Hertzian film
    ``h_est``: TRANSITION_NODES within TRANSITION_H, falling to 513 linearly in ln H over a
    factor TRANSITION_RAMP of H outside each end."""
    lo, hi = TRANSITION_H
    lr = math.log(TRANSITION_RAMP)
    up = math.log(h_est / lo) / lr + 1.0
    down = math.log(hi / h_est) / lr + 1.0
    t = min(1.0, max(0.0, up), max(0.0, down))
    n = MIN_AUTO_NODES + t * (TRANSITION_NODES - MIN_AUTO_NODES)
    return 2 * math.ceil(0.5 * (n - 1)) + 1


def _matched_h0(st, X, Kpi, P, h_est):
    """H0 for pressure P on grid X that gives the previous solve's (state ``st``) smallest
    film over the pressurised zone, scaled by the change of Moes's estimate: a shear-thinned
    film can be far thinner than the estimate, so a shift by the estimate's change could
    make it negative."""
    zone_prev = st["P"] > 0.05 * np.max(st["P"])
    h_prev = st["H0"] + 0.5 * st["X"] ** 2 + st["Kpi"] @ st["P"][1:-1]
    zone = P > 0.05 * np.max(P)
    h_new = 0.5 * X**2 + Kpi @ P[1:-1]
    return float(np.min(h_prev[zone_prev])) * h_est / st["h_est"] - float(np.min(h_new[zone]))


def _pressure_on(X_new, X_old, P_old, stretch=1.0):
    """P_old (on nodes X_old) interpolated onto X_new / stretch and rescaled to carry the load
    (int P dX = pi/2); None if nothing of it lands on the new grid."""
    P = np.interp(X_new / stretch, X_old, P_old, left=0.0, right=0.0)
    P[0] = P[-1] = 0.0
    carried = (X_new[1] - X_new[0]) * float(np.sum(P))
    return P * (0.5 * math.pi / carried) if carried > 0.0 else None


def _physical_grid(X, load_ratio):
    """(X, Kpi) of the nodes X [Hertz half-widths at load w] at the load w load_ratio: the
    same physical positions, X / sqrt(load_ratio) since b ~ sqrt(w)."""
    Xs = X / math.sqrt(load_ratio)
    return Xs, film_kernel(X.size, Xs[1] - Xs[0])


def _zone_width(h_est):
    """Half-width of the pressure zone [Hertz half-widths]: 1 (Hertz) in thin films, about
    1.5 sqrt(2 H) in the rigid regime."""
    return max(1.0, 1.5 * math.sqrt(2.0 * h_est))


def _initial_guess(X, h_est):
    """Hertzian pressure spread over the rigid pressure zone when the film is thick."""
    r = math.sqrt(2.0 * h_est)
    width = _zone_width(h_est)
    P = np.sqrt(np.clip(1.0 - ((X + 0.1 * r) / width) ** 2, 0.0, None))
    P[0] = P[-1] = 0.0
    return P * (0.5 * math.pi / (np.sum(P) * (X[1] - X[0])))


def _diag(ev):
    return np.abs(ev["J_diag"]) + 1e-300


def _merit(A, P, diag, dx):
    """Complementarity residual in pressure units, and the load residual."""
    r = np.minimum(P[1:-1], -A / diag)
    return max(float(np.max(np.abs(r))), abs(dx * np.sum(P) - 0.5 * math.pi))


def _factor(ev, active, dx, full=False, single=None):
    """LU of the reduced Newton matrix: free interior nodes and H0 (active: P = 0).

    ``full``: the plain variant, all interior nodes in the matrix (identity rows for the
    active ones), for the benchmark's reference. ``single``: the LU in single precision
    (default: from SINGLE_PRECISION_NODES free nodes); see :func:`_lu_solve`.
    """
    free = np.nonzero(~active)[0]
    act = np.nonzero(active)[0]
    nf = free.size
    if full:
        m = active.size
        J = ev["J_rows"](np.arange(m))
        mat = np.zeros((m + 1, m + 1))
        mat[:m, :m] = J
        mat[:m, m] = ev["J_H0"]
        mat[m, :m] = dx
        mat[act, :] = 0.0
        mat[act, act] = 1.0
        return {
            "lu": sla.lu_factor(mat, check_finite=False),
            "free": free,
            "act": act,
            "active": active,
            "diag": _diag(ev),
            "full": True,
        }
    if single is None:
        single = nf >= SINGLE_PRECISION_NODES
    mat = np.empty((nf + 1, nf + 1), dtype=np.float32 if single else np.float64)
    if nf and free[-1] - free[0] + 1 == nf:
        # the pressure zone in one piece (the usual case): the block without gathers
        ev["J_block"](int(free[0]), int(free[-1]), mat[:nf, :nf])
    else:
        mat[:nf, :nf] = ev["J_rows"](free)[:, free]
    mat[:nf, nf] = ev["J_H0"][free]
    mat[nf, :nf] = dx
    mat[nf, nf] = 0.0
    lu = sla.lu_factor(mat, overwrite_a=True, check_finite=False)
    return {
        "lu": lu,
        "single": single,
        "ev": ev,
        "free": free,
        "act": act,
        # the free rows' dependence on the active nodes, as a product (the chord steps')
        "matvec": ev["J_matvec"],
        "m": active.size,
        "active": active,
        "diag": _diag(ev),
    }


def _lu_solve(fac, rhs):
    """The reduced Newton system's solution for ``rhs`` from the factorisation ``fac``. A
    single-precision LU solves to about 1e-6 relative (measured 4e-7 to 2e-6 on 1025-node
    Newton matrices): enough for a Newton or chord step, which the iteration corrects; where
    the exact answer matters (the load derivatives) :func:`_solve_at_solution` refines it on
    double-precision products."""
    if "solve" in fac:
        return fac["solve"](rhs)
    if fac.get("single"):
        return sla.lu_solve(fac["lu"], rhs.astype(np.float32), check_finite=False).astype(float)
    return sla.lu_solve(fac["lu"], rhs, check_finite=False)


def _newton_step(fac, A, P, dx):
    Pi = P[1:-1]
    if fac.get("full"):
        rhs = np.append(-A, -(dx * np.sum(P) - 0.5 * math.pi))
        rhs[fac["act"]] = -Pi[fac["act"]]
        sol = sla.lu_solve(fac["lu"], rhs, check_finite=False)
        dP = np.zeros_like(P)
        dP[1:-1] = sol[:-1]
        return dP, float(sol[-1])
    free, act = fac["free"], fac["act"]
    dP_act = -Pi[act]
    coupling = 0.0
    if act.size and np.any(dP_act):
        v = np.zeros(fac["m"])
        v[act] = dP_act
        coupling = fac["matvec"](v)[free]
    rhs = np.append(-A[free] - coupling, -(dx * np.sum(P) - 0.5 * math.pi) - dx * np.sum(dP_act))
    sol = _lu_solve(fac, rhs)
    dP = np.zeros_like(P)
    dP[1:-1][free] = sol[:-1]
    dP[1:-1][act] = dP_act
    return dP, float(sol[-1])


def _newton(sysm, P, H0, tol, max_iter, plain=False, final_factor=True):
    """Semismooth Newton (active set) on (P, H0), reusing the Jacobian while it contracts.

    Returns (P, H0, iterations, converged, residual, factor); ``factor`` is the LU of the
    Newton matrix at (or within 1e-6 of) the solution, for the load derivative.
    """
    dx = sysm.dx
    ev = sysm.evaluate(P, H0, jacobian=True)
    if ev is None:
        return P, H0, 0, False, math.inf, None
    diag = _diag(ev)
    fac = None
    drift = 0.0  # distance travelled since the last factorisation
    double = False  # set when a single-precision LU gave no descent
    m0 = _merit(ev["A"], P, diag, dx)
    it = 0
    while it < max_iter:
        if m0 < tol:
            break
        it += 1
        active = P[1:-1] < -ev["A"] / fac["diag"] if fac is not None else None
        if fac is None or plain or not np.array_equal(active, fac["active"]):
            if "J_rows" not in ev:
                ev = sysm.evaluate(P, H0, jacobian=True)
            diag = _diag(ev)
            active = P[1:-1] < -ev["A"] / diag
            try:
                fac = _factor(ev, active, dx, full=plain, single=False if double else None)
            except (sla.LinAlgError, ValueError):
                return P, H0, it, False, m0, None
            drift = 0.0
            fresh = True
        else:
            fresh = False
        dP, dH0 = _newton_step(fac, ev["A"], P, dx)
        if not (np.all(np.isfinite(dP)) and math.isfinite(dH0)):
            return P, H0, it, False, m0, None
        step, accepted = 1.0, False
        best = None
        for _ in range(12):
            Pn = P + step * dP
            H0n = H0 + step * dH0
            # a trial far off (a long first step) can overflow the viscosity: it is
            # rejected by its non-finite merit, and the step shortened
            with np.errstate(over="ignore", invalid="ignore"):
                evn = sysm.evaluate(Pn, H0n)
                mn = math.inf if evn is None else _merit(evn["A"], Pn, fac["diag"], dx)
            if math.isfinite(mn):
                if mn <= (1.0 - 1e-4 * step) * m0 or mn < tol:
                    accepted = True
                    break
                if best is None or mn < best[0]:
                    best = (mn, step)
            if not fresh:
                break  # a stale Jacobian: refresh it rather than shorten the step
            step *= 0.5
        if not accepted:
            if not fresh:
                ev = sysm.evaluate(P, H0, jacobian=True)
                fac = None
                continue
            if fac.get("single") and not double:
                # no descent from the single-precision LU: the rest of this solve in double
                double = True
                ev = sysm.evaluate(P, H0, jacobian=True)
                fac = None
                continue
            if best is None:
                return P, H0, it, False, m0, None
            # non-monotone step: the semismooth merit may rise while the active set settles
            step = best[1]
            Pn = P + step * dP
            H0n = H0 + step * dH0
            evn = sysm.evaluate(Pn, H0n)
            mn = best[0]
        if step < 1.0:
            Pn = np.maximum(Pn, 0.0)
            evn = sysm.evaluate(Pn, H0n)
            if evn is None:
                return P, H0, it, False, m0, None
            mn = _merit(evn["A"], Pn, fac["diag"], dx)
        drift += step * max(float(np.max(np.abs(dP))), abs(dH0))
        P, H0, ev = Pn, H0n, evn
        # keep the Jacobian while the residual falls fast enough (chord steps)
        if mn > 0.2 * m0 and mn >= tol:
            ev = sysm.evaluate(P, H0, jacobian=True)
            fac = None
        m0 = mn
    if m0 >= tol:
        return P, H0, it, False, m0, None
    P = np.maximum(P, 0.0)
    if final_factor and (fac is None or drift > 1e-6 or fac.get("full")):
        ev = sysm.evaluate(P, H0, jacobian=True)
        active = P[1:-1] < -ev["A"] / _diag(ev)
        if fac is not None and not fac.get("full") and np.array_equal(active, fac["active"]):
            # the chord factorisation, with the Jacobian at the solution for its products:
            # the load derivative iterates on it (refinement) instead of a new LU
            fac = dict(fac, exact=ev)
        else:
            fac = _factor(ev, active, dx)
    return P, H0, it, True, m0, fac


def _physical_path(w):
    """The grid path of nodes fixed in space, as (dc/dw, d delta/dw) of X -> c X + delta
    (Hertz units, b ~ w^(1/2)): c = (w0/w)^(1/2)."""
    return -0.5 / w, 0.0


def _domain_path(w, R, ep, ue, lub, squeeze_only):
    """The grid path of cold solves (:func:`_domain` of Moes's film at each load, the node
    count fixed), as (dc/dw, d delta/dw) of X -> c X + delta: the path along which the
    solver's own h_c(w) runs, its truncated inlet and its spacing included. The nodes scale
    with the inlet end and X = 0 stays on its node (:func:`_grid_nodes`), so delta = 0."""
    if squeeze_only:
        return 0.0, 0.0
    ends = [
        _domain(_moes_hc_hertzian(*moes_groups(ww, R, ep, ue, lub)), False)[0]
        for ww in (w * (1.0 + 1e-6), w * (1.0 - 1e-6))
    ]
    a0 = _domain(_moes_hc_hertzian(*moes_groups(w, R, ep, ue, lub)), False)[0]
    c = [a / a0 for a in ends]
    return (c[0] - c[1]) / (2e-6 * w), 0.0


def _derivative_wrt_load(sysm, P, H0, w, args, fac, path=None, guess=None, rtol=1e-10):
    """d(P, H0)/dw from the converged system: J dz = -dF/dw.

    ``path``: how the grid moves with the load, (dc/dw, d delta/dw) of the nodes
    X -> c X + delta in Hertz units (:func:`_physical_path`, :func:`_domain_path`), with the
    kernel K(c dX) = c (K(dX) + dX ln c) and the load integral c dX sum P; default: nodes
    fixed in Hertz units (the tangent that predicts the next solve on the same grid). The
    discrete cavitation boundary, pinned to a node, moves across the nodes far more slowly in
    space than in Hertz units, so the derivative of one active set is a sawtooth of about
    +-0.002-0.007 in the load exponent on 513 nodes along nodes fixed in space, against
    +-0.013-0.025 on Hertz-fixed nodes, before the sub-grid boundary
    (:func:`_boundary_envelope`) removes it. ``guess``: a nearby system's d(P, H0)/dw to start
    the refinement from, with ``rtol`` its tolerance (:func:`_solve_at_solution`)."""
    R, ep, ue, us, lub, squeeze = args
    dw = 1e-6 * w
    KP = sysm.kernel(P[1:-1])
    log_term = sysm.dx * float(np.sum(P[1:-1])) / math.pi
    dc, dd = (0.0, 0.0) if path is None else path
    out = []
    for ww in (w + dw, w - dw):
        b, p_h, lam, sig, S = _dimensionless(ww, R, ep, ue, us, lub, squeeze)
        prob = _Problem(lam=lam, sig=sig, S=S, p_h=p_h, lub=lub, t=1.0)
        if path is not None:
            # the film on the moved nodes: Kpi(c dX) P = c (Kpi P - ln c dX sum P / pi)
            c = 1.0 + dc * (ww - w)
            sp = _System(sysm.X * c + dd * (ww - w), sysm.Kpi, prob)
            H = H0 + sp.x2 + c * (KP - math.log(c) * log_term)
        else:
            sp = _System(sysm.X, sysm.Kpi, prob)
            H = H0 + sp.x2 + KP
        out.append(sp.evaluate(P, H0, H=H)["A"])
    dA_dw = (out[0] - out[1]) / (2 * dw)
    free = fac["free"]
    # the load equation c dX sum P = pi/2: d/dw of its left side at fixed P is dc/dw pi/2
    rhs = np.append(-dA_dw[free], -0.5 * math.pi * dc)
    x0 = None if guess is None else np.append(guess[0][1:-1][free], guess[1])
    sol = _solve_at_solution(sysm, fac, rhs, P, H0, x0=x0, rtol=rtol)
    dP = np.zeros(sysm.n)
    dP[1:-1][free] = sol[:-1]
    return dP, float(sol[-1])


def _film_derivative(sysm, P, dP, dH0, w, path=None):
    """dH/dw at the nodes for d(P, H0)/dw from :func:`_derivative_wrt_load` (same path)."""
    dH = dH0 + sysm.kernel(dP[1:-1])
    if path is not None:
        # H = H0 + (c X + delta)^2/2 - K(c dX) P / pi at c = 1, delta = 0, dX sum P = pi/2
        dc, dd = path
        dH += sysm.X * (sysm.X * dc + dd) + dc * (sysm.kernel(P[1:-1]) - 0.5)
    return dH


def _solve_at_solution(sysm, fac, rhs, P, H0, x0=None, rtol=1e-10):
    """Solve the Newton system at the solution for ``rhs`` (free nodes, then the load row).

    With a chord factorisation from near the solution (``fac["exact"]`` holds the Jacobian
    at the solution), iterative refinement on the exact products converges to the exact
    system's answer (relative residual ``rtol``; round-off leaves about 5e-12), from ``x0``
    if given; it falls back to a new factorisation if it does not within 12 sweeps."""
    sol = _lu_solve(fac, rhs) if x0 is None else x0
    ev = fac.get("exact")
    if ev is None and fac.get("single"):
        ev = fac["ev"]  # a single-precision LU at the solution: refine on its own Jacobian
    if ev is None:
        return sol
    free = fac["free"]
    m = sysm.n - 2
    scale = float(np.max(np.abs(rhs))) + 1e-300
    for _ in range(12):
        v = np.zeros(m)
        v[free] = sol[:-1]
        r = rhs - np.append(
            ev["J_matvec"](v)[free] + ev["J_H0"][free] * sol[-1], sysm.dx * np.sum(sol[:-1])
        )
        if float(np.max(np.abs(r))) <= rtol * scale:
            return sol
        sol = sol + _lu_solve(fac, r)
    exact = _factor(ev, fac["active"], sysm.dx, single=False)
    return _lu_solve(exact, rhs)


def _vertex(a, b0, c):
    """Vertex (t, value) of the parabola through (-1, a), (0, b0), (1, c); den = a - 2 b0 + c
    must not be 0."""
    den = a - 2 * b0 + c
    return (a - c) / (2 * den), b0 - (a - c) ** 2 / (8 * den)


def _hmin(X, H):
    """Minimum of H by a parabola through the smallest node and its neighbours.

    Returns (H_min, i, t): the vertex lies at X[i] + t dX, t in [-1/2, 1/2].
    """
    i = int(np.argmin(H))
    if 0 < i < H.size - 1:
        a, b0, c = H[i - 1], H[i], H[i + 1]
        if a - 2 * b0 + c > 0:
            t, hv = _vertex(a, b0, c)
            # an unresolved (too sharp) constriction can put the vertex far below the
            # nodes: then the smallest nodal film is reported
            if hv >= 0.5 * b0:
                return float(hv), i, t
    return float(H[i]), i, 0.0


def _at_vertex(F, i, t):
    """Quadratic interpolation of F at X[i] + t dX (envelope theorem for d min H)."""
    if 0 < i < F.size - 1:
        return float(
            F[i] + t * (F[i + 1] - F[i - 1]) / 2 + t**2 * (F[i + 1] - 2 * F[i] + F[i - 1]) / 2
        )
    return float(F[i])


def _moved_factor(fac, add, drop, dx):
    """The Newton system of ``fac``'s free set with the interior nodes ``add`` made free and
    ``drop`` made active (the outlet boundary moved), on ``fac``'s factorisation and
    Jacobian, by bordering: the added nodes' rows and columns and a multiplier per removed
    node (whose equation is dropped and whose pressure is held), solved through the Schur
    complement of that border. A factorisation for :func:`_newton_step` and
    :func:`_solve_at_solution` (``"solve"``); the border costs a few solves on the LU, not a
    new LU."""
    ev = fac["ev"]
    free = fac["free"]
    nf, m = free.size, fac["m"]
    active = fac["active"].copy()
    active[add] = False
    active[drop] = True
    new_free = np.nonzero(~active)[0]
    add = np.asarray(add, dtype=int)
    drop = np.searchsorted(free, drop)  # positions in ``free``
    a = add.size
    nb = a + drop.size
    B = np.zeros((nf + 1, nb))
    C = np.zeros((nb, nf + 1))
    D = np.zeros((nb, nb))
    if a:
        for c, j in enumerate(add):
            e = np.zeros(m)
            e[j] = 1.0
            B[:nf, c] = ev["J_matvec"](e)[free]
        B[nf, :a] = dx
        rows = ev["J_rows"](add)
        C[:a, :nf] = rows[:, free]
        C[:a, nf] = ev["J_H0"][add]
        D[:a, :a] = rows[:, add]
    B[drop, a + np.arange(drop.size)] = 1.0
    C[a + np.arange(drop.size), drop] = 1.0
    Z = _lu_solve(fac, B)
    schur = D - C @ Z
    keep = np.nonzero(~active[free])[0]  # positions in ``free`` of the nodes still free
    in_new_keep = np.searchsorted(new_free, free[keep])
    in_new_add = np.searchsorted(new_free, add)

    def solve(rhs):
        """rhs over the new free nodes, then the load row."""
        rF = np.zeros(nf + 1)
        rF[keep] = rhs[in_new_keep]
        rF[nf] = rhs[-1]
        r2 = np.zeros(nb)
        r2[:a] = rhs[in_new_add]
        y0 = _lu_solve(fac, rF)
        z = np.linalg.solve(schur, r2 - C @ y0)
        y = y0 - Z @ z
        out = np.empty(new_free.size + 1)
        out[in_new_keep] = y[keep]
        out[in_new_add] = z[:a]
        out[-1] = y[nf]
        return out

    return {
        "free": new_free,
        "act": np.nonzero(active)[0],
        "active": active,
        "matvec": ev["J_matvec"],
        "m": m,
        "diag": fac["diag"],
        "solve": solve,
    }


def _fixed_set_solution(sysm, fac, start, add, drop, tol, derivative):
    """The discrete problem solved with ``fac``'s active set changed by ``add`` and ``drop``
    (:func:`_moved_factor`; complementarity not enforced: a forced free node may carry a
    small negative pressure), by chord steps on ``fac`` from ``start`` = (P, H0, its
    residual A) nearby; returns (P, H0, A, factor for the load derivative if ``derivative``)
    or None. From the solution with the outlet boundary a node or two away the steps contract
    by about 1e-2 each (measured over the regimes of the table)."""
    dx = sysm.dx
    mf = _moved_factor(fac, add, drop, dx)
    free = mf["free"]
    P, H0, A = start
    for _ in range(16):
        dP, dH0 = _newton_step(mf, A, P, dx)
        P, H0 = P + dP, H0 + dH0
        ev = sysm.evaluate(P, H0)
        if ev is None or not math.isfinite(H0):
            return None
        A = ev["A"]
        r = max(
            float(np.max(np.abs(A[free] / mf["diag"][free]))),
            abs(dx * np.sum(P) - 0.5 * math.pi),
        )
        if r < tol:
            if not derivative:
                return P, H0, A, None
            # refined on the Jacobian at this solution for the load derivative
            ev = sysm.evaluate(P, H0, jacobian=True, H=ev["H"])
            return P, H0, A, dict(mf, exact=ev)
    return None


def _boundary_envelope(sysm, P, H0, A, w, args, fac, Hc, dHc, dH0, tol, path, guess):
    """Central film, offset and their load derivatives (along ``path``, see
    :func:`_derivative_wrt_load`) with the outlet boundary between the nodes:
    (Hc, dHc, H0, dH0) at the film's maximum over the outlet boundary's position, from the
    solutions with the last pressurised node moved up to two nodes upstream or downstream
    (``dH0``: the pinned solution's dH0/dw along ``path``); None where that does not apply.

    The Reynolds condition (p = dp/dx = 0 at the free boundary) makes the film stationary in
    the boundary's position: h_c(w, x_c) = h_c*(w) - C (x_c - x_c*(w))^2 + ... , and the
    discrete solution, its boundary pinned to a node x_k, sits on this curve. The Newton
    derivative at a fixed node is d h_c/dw at x_k, which runs off the envelope's slope
    d h_c*/dw = d h_c/dw at x_c* (envelope theorem) linearly in x_k - x_c*: the sawtooth that
    jumps each time the boundary crosses a node. The parabola through the films with the
    boundary at x_(k-1), x_k, x_(k+1) tells on which side of x_k the maximum lies; the cubic
    through the four nodes around it (k-1..k+2 or k-2..k+1: the same four on both sides of a
    switch of the pinned node, so that h_c* does not jump there; the three-point vertex
    jumped by 8e-5 of h_c in the piezoviscous-rigid transition, where C changes by a third
    from one node to the next) gives x_c* and h_c*, and the derivative is interpolated there
    by the parabola through its values at the three nodes (linear interpolation between the
    two nodes around x_c* left 4e-4-8e-4 in the load exponent against the secant of h_c*,
    the parabola 2e-5-6e-5). The whole solution is stationary there, the offset H0 too: it
    and its derivative are interpolated at the same x_c* by the same cubic and parabola (the
    film's share of the approach, h_s ~ H0 - H0_dry)."""
    if fac.get("full") or "ev" not in fac:
        return None
    active = fac["active"]
    free = fac["free"]
    if free.size < 4:
        return None
    k = int(free[-1])
    if k + 2 >= active.size or active[k - 2] or active[k - 1]:
        return None

    def moved(shift, start, derivative):
        """The solution with the last free node at k + shift, started from ``start``."""
        add = list(range(k + 1, k + shift + 1))
        drop = list(range(k + shift + 1, k + 1))
        return _fixed_set_solution(sysm, fac, start, add, drop, max(tol, VIRTUAL_TOL), derivative)

    sols = {}
    for shift in (-1, 1):
        sols[shift] = moved(shift, (P, H0, A), True)
        if sols[shift] is None:
            return None
    h = {0: Hc, -1: sysm.center(*sols[-1][:2]), 1: sysm.center(*sols[1][:2])}
    g = {0: H0, -1: sols[-1][1], 1: sols[1][1]}
    if not h[-1] - 2.0 * Hc + h[1] < 0.0:
        return None  # not a maximum: the differences are round-off (thin elastic films)
    t = _vertex(h[-1], Hc, h[1])[0]
    if abs(t) > 0.75:
        return None
    far = 2 if t >= 0.0 else -2
    sol = moved(far, sols[far // 2][:3], False)
    if sol is None:
        return None
    h[far] = sysm.center(sol[0], sol[1])
    g[far] = sol[1]
    s = np.array(sorted(h))
    c = np.polyfit(s, [h[i] for i in s], 3)
    roots = np.roots(np.polyder(c))
    roots = roots[np.isreal(roots)].real
    roots = roots[np.polyval(np.polyder(c, 2), roots) < 0.0]
    if roots.size == 0:
        return None
    t = float(roots[np.argmin(np.abs(roots - t))])
    if abs(t) > 0.75:
        return None
    d, dg = [], []
    for shift in (-1, 1):
        Pv, H0v, _, facv = sols[shift]
        # from the pinned solution's derivative: only the difference enters, scaled by |t|
        dPv, dH0v = _derivative_wrt_load(
            sysm, Pv, H0v, w, args, facv, path=path, guess=guess, rtol=1e-6
        )
        d.append(sysm.center_derivative(Pv, dPv, dH0v, path))
        dg.append(dH0v)
    cg = np.polyfit(s, [g[i] for i in s], 3)
    return (
        float(np.polyval(c, t)),
        _at_vertex(np.array([d[0], dHc, d[1]]), 1, t),
        float(np.polyval(cg, t)),
        _at_vertex(np.array([dg[0], dH0, dg[1]]), 1, t),
    )


def solve_line_contact(
    load_per_length,
    radius,
    e_prime,
    entrainment_velocity,
    sliding_velocity=0.0,
    lubricant=None,
    n_nodes="auto",
    previous=None,
    squeeze=None,
    roughness=None,
    reference_depth=None,
    tol=1e-9,
    max_iter=60,
    method="newton",
    extrapolate=True,
    reuse_grid=True,
) -> EHLResult:
    """Solve the steady (or squeeze) line-contact EHL problem.

    Parameters
    ----------
    load_per_length : float
        w [N/m] (> 0).
    radius : float
        Equivalent radius of curvature R [m] (the tappet is flat: R is the cam's).
    e_prime : float
        Reduced modulus E' = 2 / [(1 - nu1^2)/E1 + (1 - nu2^2)/E2] [Pa].
    entrainment_velocity : float
        Mean surface speed u_e = (u1 + u2)/2 [m/s]; its sign sets the inlet side. Zero only
        with a squeeze term.
    sliding_velocity : float
        u_s = u1 - u2 [m/s] (Ree-Eyring flow factor and traction).
    lubricant : Lubricant
        Default: ``load_lubricant()``.
    n_nodes : int or "auto"
        Grid nodes (odd numbers put a node at x = 0). "auto" (default): the a-priori rule
        (:func:`nodes_needed`, from Moes's film), then doubled while the solved central film
        is too thin for the spacing (dX > sqrt(2 H_c)/8, up to 2049 nodes). A given count is
        checked a priori (ValueError if too coarse for Moes's film) and a posteriori (a note
        in ``flag`` if too coarse for the solved film).
    previous : EHLResult, optional
        Warm start: its grid is reused when it still suits the regime (and its load tangent
        predicts the solution when only the load changed); otherwise its pressure is
        interpolated onto the new grid. The answer is that of a cold solve on the same grid.
    reuse_grid : bool
        With ``previous``: keep its grid while it still suits the regime (default; the
        fastest warm start), or only where it is the very grid a cold solve of this contact
        builds (False: the answer is that of a cold solve whatever came before, as for a
        cam cycle, where reuse over a range of domains leaves the load exponent n up to
        0.003 off the cold solve's: the inlet length and the spacing enter its
        discretisation error; a node count kept from a refined previous solve likewise).
    squeeze : float, optional
        Rate of change of the film thickness dh/dt [m/s] (negative: the surfaces approach),
        uniform over the contact (rigid approach); needed when u_e = 0.
    roughness : float, optional
        Composite surface roughness [m] for the lambda ratio.
    reference_depth : float, optional
        Depth of the points whose approach defines the total approach [m]; default R.
    tol : float
        Complementarity residual tolerance (dimensionless pressure).
    method : {"newton", "plain"}
        "plain": dense Newton on the full system from a cold start each time (benchmark
        reference, no warm start, no continuation).
    extrapolate : bool
        Richardson extrapolation of the film values to zero grid spacing (default). The
        discretisation error of h_c and h_min is second order in the spacing with a
        constant that grows with M (one grid of ``n_nodes`` leaves h_c 0.1-0.5 % thin at
        M <= 3 and 1-4 % thin at M = 10-100); a second solve on every other node (warm
        started from this one, about a quarter of its cost) gives
        h = (4 h_fine - h_coarse) / 3 for h_c and h_min and for their load derivatives (each
        grid's h_c and its derivative at the sub-grid outlet boundary; in thin elastic films,
        Moes's Hertzian film below ``PAIR_SECANT_H`` (heavy load), h_c's exponent comes from
        the secants of the fine grid and of its partner over w exp(+-``SECANT_LOG_STEP``),
        extrapolated in the same way, since there the pair's Newton derivatives oscillate
        with the load, up to +-0.005 in the exponent; in the deepest part of the transition,
        Moes's Hertzian film within ``TRANSITION_H``, ``"auto"`` starts at 1025 nodes, as the
        257-node partner of 513 is not yet in the asymptotic range for the derivative, and
        at fewer, down to 513, over a factor ``TRANSITION_RAMP`` of that film outside it), and the
        lambda ratio from that h_min. x, p, h, p_max, traction and the approach are those of
        the ``n_nodes`` grid. ``grid_correction`` records the change of h_c. Not applied with
        ``method="plain"``, below 2 * 65 - 1 nodes, or when the coarse solve fails.

    Returns
    -------
    EHLResult

    Raises
    ------
    ValueError
        Negative or zero load, radius, modulus; zero entrainment without squeeze; a grid too
        coarse for the contact.
    EHLConvergenceError
        Newton failed, also after continuation.
    """
    auto = isinstance(n_nodes, str)
    if auto and n_nodes != "auto":
        raise ValueError(f"n_nodes must be an integer >= {MIN_NODES} or 'auto', got {n_nodes!r}")
    kw = dict(
        load_per_length=load_per_length,
        radius=radius,
        e_prime=e_prime,
        entrainment_velocity=entrainment_velocity,
        sliding_velocity=sliding_velocity,
        lubricant=lubricant,
        n_nodes=n_nodes,
        previous=previous,
        squeeze=squeeze,
        roughness=roughness,
        reference_depth=reference_depth,
        tol=tol,
        max_iter=max_iter,
        method=method,
        reuse_grid=reuse_grid,
    )
    if not auto:
        res = _solve_extrapolated(extrapolate, **kw)
        need = _film_nodes(res)
        if need > n_nodes:
            h_film = res.h_c * res.radius / res.hertz_half_width**2
            note = (
                f"grid coarse for the film: h_c is {h_film:.3g} Hertz units, {need} nodes "
                "would resolve it"
            )
            res = replace(res, flag=f"{res.flag}; {note}" if res.flag else note)
        return _validity_flag(res, squeeze)
    # "auto": the grid of the a-priori rule (Moes's film), refined while the solved film is
    # thinner than that estimate allows (shear thinning at high slide-to-roll ratio can make
    # h_c twenty times thinner than the Newtonian estimate)
    V.positive("load_per_length", load_per_length, "N/m")
    V.positive("radius", radius, "m")
    V.positive("e_prime", e_prime, "Pa")
    ue = V.finite("entrainment_velocity", entrainment_velocity, "m/s")
    lub = _default_lubricant(lubricant)
    n0 = nodes_needed(load_per_length, radius, e_prime, ue, lub, squeeze)
    _check_node_cap(n0, load_per_length, radius, e_prime, "at least")
    if ue != 0.0 and extrapolate:
        h_est = _moes_hc_hertzian(*moes_groups(load_per_length, radius, e_prime, ue, lub))
        n0 = max(n0, _transition_floor(h_est))
    n = n0
    st = previous._state if previous is not None else None
    if reuse_grid and st is not None and st.get("refined") and st["n"] > n:
        n = st["n"]  # the previous solve needed a finer grid for its film: start there
    warm = previous  # on another grid, its pressure is interpolated onto the new one
    while True:
        res = _solve_extrapolated(
            extrapolate, exponents=False, **dict(kw, lubricant=lub, n_nodes=n, previous=warm)
        )
        need = _film_nodes(res)
        if need <= n or n >= MAX_AUTO_NODES:
            break
        # a start on the transition ramp (_transition_floor) is not 2^k + 1: doubled, it could
        # pass the largest auto grid
        n = min(2 * n - 1, MAX_AUTO_NODES)
        warm = res
    res._state["refined"] = n > n0
    return _validity_flag(_pair_secant_exponent(res), squeeze)


def _default_lubricant(lubricant):
    from vtlib.ehl.lubricant import load_lubricant

    return load_lubricant() if lubricant is None else lubricant


def _film_nodes(res):
    """Node count (2^k + 1) whose spacing suits the solved central film (a-posteriori rule)."""
    if res.squeeze is not None and res.entrainment_velocity == 0.0:
        return res.x.size
    b = res.hertz_half_width
    hc = res.h_c * res.radius / b**2
    span = (res.x[-1] - res.x[0]) / b
    return _doubled_nodes(span, math.sqrt(2.0 * hc) / FILM_NODES_PER_SQRT_2H, MAX_AUTO_NODES)


def _solve_extrapolated(extrapolate, exponents=True, **kw):
    """One solve (``kw``: the arguments of :func:`_solve`) and, with ``extrapolate``, its
    Richardson partner on every other node. ``exponents=False`` leaves out the pair's secants
    of elastic films (:func:`_pair_secant_exponent`; the caller applies them)."""
    n_nodes, previous = kw["n_nodes"], kw["previous"]
    if not extrapolate or kw["method"] == "plain" or n_nodes < 2 * MIN_NODES - 1:
        return _solve(**kw)
    # the sub-grid boundary (_boundary_envelope) only where the Newton pair's exponent is used
    fine = _solve(**kw, _envelope=False)
    e = _pair_secant_weight(fine)
    e_s = _pair_secant_weight(fine, SEPARATION_SECANT_H)
    if e_s > 0.0:
        lo, hi = SEPARATION_SECANT_L
        e_s *= min(1.0, max(0.0, (fine.moes_L - lo) / (hi - lo)))
    newton = min(e, e_s) < 1.0  # the Newton pair's exponent of h_c or of h_s enters
    st = fine._state
    sub_grid = st.pop("sub_grid", None)
    if newton and sub_grid is not None:
        env = sub_grid()
        if env is not None:
            st["pinned"] = {k: getattr(fine, k) for k in env}
            fine = replace(fine, **env)
    X = st["X"]
    prev_st = previous._state if previous is not None else None
    delta = None
    if prev_st is not None and prev_st["X"] is X and "coarse" in prev_st:
        grid = prev_st["coarse"]
        # the coarse-minus-fine difference of the previous pair predicts this one's
        delta = prev_st.get("coarse_delta")
    else:
        Xc = X[::2] if X.size % 2 else np.linspace(X[0], X[-1], (X.size + 1) // 2)
        grid = (Xc, film_kernel(Xc.size, Xc[1] - Xc[0]))
    st["coarse"] = grid
    fP = st["P"][::2] if X.size % 2 else np.interp(grid[0], X, st["P"])
    Pc = fP
    H0c = st["H0"]
    if delta is not None:
        Pc = np.maximum(fP + delta[0], 0.0)
        H0c = H0c + delta[1]
    # the coarse grid's load derivative enters the Newton pair's exponents (not where the
    # pair's secants alone give them); its load tangent starts the pair's secants
    coarse_derivatives = True if newton else "tangent"
    coarse_kw = dict(
        kw,
        n_nodes=grid[0].size,
        previous=None,
        # 1e-7 in pressure moves the coarse h_c by ~1e-8 relative, far below its weight in
        # the extrapolation; it saves an iteration
        tol=max(kw["tol"], 1e-7),
        roughness=None,
        method="newton",
        _grid=grid,
        _warm=(Pc, H0c),
        _derivatives=coarse_derivatives,
    )
    try:
        coarse = _solve(**coarse_kw)
    except EHLConvergenceError:
        return fine
    cs = coarse._state
    st["coarse_delta"] = (cs["P"] - fP, cs["H0"] - st["H0"])
    if "pinned" in st and "pinned" not in cs:
        # the sub-grid boundary on the fine grid alone: the pair extrapolates the pinned values
        fine = replace(fine, **st["pinned"])

    def rich(a, b):
        return (4.0 * a - b) / 3.0

    h_c = rich(fine.h_c, coarse.h_c)
    h_min = rich(fine.h_min, coarse.h_min)
    h_s = rich(fine.h_s, coarse.h_s)
    if not (h_c > 0.0 and h_min > 0.0 and h_s > 0.0):
        return fine
    # the load exponents, extrapolated with the film
    w = fine.load_per_length
    n_c = -rich(fine.dh_c_dw, coarse.dh_c_dw) * w / h_c
    n_min = -rich(fine.dh_min_dw, coarse.dh_min_dw) * w / h_min
    n_s = -rich(fine.dh_s_dw, coarse.dh_s_dw) * w / h_s
    # the weights given to the pair's secants, and the fine grid's films (the increment
    # route's, vtlib.ehl.stiffness)
    st["pair_weight"] = {"h_c": e, "h_s": e_s}
    st["fine films"] = {"h_c": fine.h_c, "h_s": fine.h_s}
    if max(e, e_s) > 0.0:  # for _pair_secant_exponent (which clears it)
        st["pair"] = (coarse, coarse_kw, dict(kw, previous=None), (e, e_s), (n_c, n_s))
    res = replace(
        fine,
        h_c=h_c,
        h_min=h_min,
        h_s=h_s,
        dh_c_dw=-n_c * h_c / w,
        dh_min_dw=-n_min * h_min / w,
        dh_s_dw=-n_s * h_s / w,
        lambda_ratio=math.nan if kw["roughness"] is None else h_min / kw["roughness"],
        iterations=fine.iterations + coarse.iterations,
        grid_correction=h_c / fine.h_c - 1.0,
    )
    return _pair_secant_exponent(res) if exponents else res


def _pair_secant_exponent(res):
    """``res`` (a Richardson pair's result) with the load exponents of elastic films from the
    secants of the fine grid and of its partner, each on its own physical nodes, extrapolated
    like the film: n = (4 n_fine - n_coarse)/3, blended with the Newton pair's in between:
    h_c's over w exp(+-SECANT_LOG_STEP) below Moes's Hertzian film ``PAIR_SECANT_H``, h_s's
    over w exp(+-SEPARATION_SECANT_LOG_STEP) below ``SEPARATION_SECANT_H``. Each unchanged
    where its weight is 0, where it was applied already, or if a secant's solve fails."""
    pair = res._state.pop("pair", None)
    if pair is None:
        return res
    coarse, coarse_kw, kw, weights, n_newton = pair
    out = {}
    # the secants' solve tolerance (pressure): 1e-7 moves h by about 1e-8 relative; over the
    # wider span of h_s's secants 1e-6 leaves its exponent within 1e-6
    for j, (name, e, step, tol) in enumerate(
        (
            ("h_c", weights[0], SECANT_LOG_STEP, 1e-7),
            ("h_s", weights[1], SEPARATION_SECANT_LOG_STEP, 1e-6),
        )
    ):
        if e <= 0.0:
            continue
        f = (math.exp(step), math.exp(-step))
        n_f = _secant_exponents(res, kw, f, tol)
        n_k = _secant_exponents(coarse, coarse_kw, f, tol)
        i = 2 * j  # h_c's and h_s's: the first and third of the secants' exponents
        if n_f[i] is None or n_k[i] is None:
            continue
        n = (1.0 - e) * n_newton[j] + e * (4.0 * n_f[i] - n_k[i]) / 3.0
        out[f"d{name}_dw"] = -n * getattr(res, name) / res.load_per_length
    return replace(res, **out)


def _again_kw(base, load_ratio, **extra):
    """The arguments of :func:`_solve` for ``base`` again at the load w ``load_ratio``."""
    R, ep, ue, us, squeeze, lub = base._state["kinematics"]
    return dict(
        load_per_length=base.load_per_length * load_ratio,
        radius=R,
        e_prime=ep,
        entrainment_velocity=ue,
        sliding_velocity=us,
        lubricant=lub,
        n_nodes=base._state["n"],
        squeeze=squeeze,
        roughness=None,
        reference_depth=base.reference_depth,
        tol=1e-9,
        max_iter=60,
        method="newton",
        **extra,
    )


def _on_physical_nodes(base, load_ratio, extrapolate, derivatives=True):
    """``base`` solved again at the load w ``load_ratio`` on the same physical nodes, started
    from its pressure; with ``extrapolate``, with its Richardson partner as in the default
    solve (the fits of :func:`_fixed_node_exponent`, the sweeps of the tests)."""
    st = base._state
    grid = _physical_grid(st["X"], load_ratio)
    warm = (_pressure_on(grid[0], st["X"], st["P"]), st["H0"])
    kw = _again_kw(base, load_ratio, previous=None, _grid=grid, _warm=warm)
    if extrapolate:
        # h_c alone is wanted: not the pair's secants
        return _solve_extrapolated(True, exponents=False, **kw)
    return _solve(**kw, _derivatives=derivatives)


def _on_domain_path(base, load_ratio):
    """``base`` solved again at the load w ``load_ratio`` on the grid a cold solve of that
    load builds with ``base``'s node count (the path of h_c's load derivative,
    ``CENTRAL_PATH`` "domain"), started from its pressure, with its Richardson partner where
    ``base`` has one (the load increment of :func:`oil_film_stiffness` for h_c)."""
    kw = _again_kw(base, load_ratio, previous=base, reuse_grid=False)
    # h_c alone is wanted: not the pair's secants
    return _solve_extrapolated(math.isfinite(base.grid_correction), exponents=False, **kw)


def _fixed_node_exponent(base, factors, degree):
    """Load exponent n = -d ln h_c/d ln w of ``base`` (a solve on one grid, not extrapolated)
    from a polynomial fit (``degree``) of ln h_c against ln f over solves at the loads
    w f (``factors``), each on the same physical nodes as ``base`` and warm-started from its
    pressure. The fit runs through the discrete film across several teeth of the
    pinned-cavitation-node sawtooth and averages it out: a grid-convergence reference for
    the tests (fits on 1025 and 2049 nodes, extrapolated), about ``len(factors)`` solves."""
    log_h = [
        math.log(_on_physical_nodes(base, f, extrapolate=False, derivatives=False).h_c)
        for f in factors
    ]
    return float(-np.polyfit(np.log(factors), log_h, degree)[-2])


def _pair_secant_weight(fine, h_range=None):
    """Weight of the pair's secants in a load exponent (:func:`_pair_secant_exponent`):
    1 below h_range[0] (Moes's Hertzian film; PAIR_SECANT_H for h_c, SEPARATION_SECANT_H for
    h_s; None: PAIR_SECANT_H), 0 above h_range[1], linear between, times the ramp of the fine
    grid's film resolution over PAIR_SECANT_RESOLUTION."""
    if not math.isfinite(fine.moes_M):
        return 0.0
    e = _elastic_weight(fine.moes_M, fine.moes_L, h_range)
    if e > 0.0:
        X = fine._state["X"]
        film = fine.h_c * fine.radius / fine.hertz_half_width**2
        lo, hi = PAIR_SECANT_RESOLUTION
        e *= min(1.0, max(0.0, (math.sqrt(2.0 * film) / (X[1] - X[0]) - lo) / (hi - lo)))
    return e


def _elastic_weight(M, L, h_range=None):
    """The pair secant's weight for Moes's groups M, L (see :func:`_pair_secant_weight`)."""
    lo, hi = PAIR_SECANT_H if h_range is None else h_range
    return min(1.0, max(0.0, (hi - _moes_hc_hertzian(M, L)) / (hi - lo)))


def _secant_exponents(fine, kw, factors, tol=1e-7):
    """Load exponents -d ln h/d ln w of h_c, h_min and h_s from solves at w ``factors`` (up,
    down) on the physical grid of ``fine``, each started from its load tangent; Nones if one
    fails."""
    st = fine._state
    if "dP_dw" not in st:
        return None, None, None
    w = fine.load_per_length
    X = st["X"]
    h = []
    for f in factors:
        dw = w * (f - 1.0)
        # the same physical grid: a grid fixed in Hertz units would lengthen the inlet with
        # the load, and the truncated inlet's film with it
        grid = _physical_grid(X, f)
        Pw = _pressure_on(grid[0], X, np.maximum(st["P"] + st["dP_dw"] * dw, 0.0))
        if Pw is None:
            return None, None, None
        try:
            r = _solve(
                **dict(
                    kw,
                    load_per_length=w * f,
                    previous=None,
                    # (the caller's tolerance: 1e-7 in pressure moves h by ~1e-8 relative,
                    # far below what the secant resolves)
                    tol=max(kw["tol"], tol),
                    roughness=None,
                    method="newton",
                    _grid=grid,
                    _warm=(Pw, st["H0"] + st["dH0_dw"] * dw),
                    _derivatives=False,
                )
            )
        except EHLConvergenceError:
            return None, None, None
        h.append((r.h_c, r.h_min, r.h_s))
    span = math.log(factors[0] / factors[1])
    return tuple(-math.log(h[0][j] / h[1][j]) / span for j in range(3))


def _solve(
    load_per_length,
    radius,
    e_prime,
    entrainment_velocity,
    sliding_velocity,
    lubricant,
    n_nodes,
    previous,
    squeeze,
    roughness,
    reference_depth,
    tol,
    max_iter,
    method,
    reuse_grid=True,
    _grid=None,
    _warm=None,
    _derivatives=True,
    _envelope=True,
):
    """One solve on one grid (``_grid``: a given grid (X, Kpi) with a warm start
    ``_warm`` = (P, H0), no spacing check: the coarse grid of the extrapolation)."""
    w = V.positive("load_per_length", load_per_length, "N/m")
    R = V.positive("radius", radius, "m")
    ep = V.positive("e_prime", e_prime, "Pa")
    ue = V.finite("entrainment_velocity", entrainment_velocity, "m/s")
    us = V.finite("sliding_velocity", sliding_velocity, "m/s")
    lub = _default_lubricant(lubricant)
    if not isinstance(lub, Lubricant):
        raise ValueError(f"lubricant must be a vtlib.ehl.Lubricant, got {type(lub).__name__}")
    if squeeze is not None:
        squeeze = V.finite("squeeze", squeeze, "m/s")
    if not isinstance(n_nodes, (int, np.integer)) or n_nodes < MIN_NODES:
        raise ValueError(f"n_nodes must be an integer >= {MIN_NODES}, got {n_nodes!r}")
    _check_node_cap(n_nodes, w, R, ep, "n_nodes =")
    V.choice("method", method, ("newton", "plain"))
    if not isinstance(reuse_grid, (bool, np.bool_)):
        raise ValueError(f"reuse_grid must be True or False, got {reuse_grid!r}")
    squeeze_only = ue == 0.0
    if squeeze_only and (squeeze is None or squeeze >= 0.0):
        raise ValueError(
            "entrainment_velocity = 0 m/s carries no load without a squeeze term: give "
            f"squeeze = dh/dt < 0 [m/s] (approach), got squeeze = {squeeze!r}"
        )
    d_ref = R if reference_depth is None else V.positive("reference_depth", reference_depth, "m")

    b, p_h, lam, sig, S = _dimensionless(w, R, ep, ue, us, lub, squeeze)
    M, L, h_est, h_sq = _estimates(w, R, ep, ue, lub, squeeze)

    # grid: reuse the previous one if its domain still suits the regime
    X = None
    warm_starts = []  # (P, H0) to try in turn before a cold start
    if _grid is not None:
        X, Kpi = _grid
        warm_starts.append(_warm)
    elif (
        previous is not None
        and previous._state is not None
        and method == "newton"
        and previous._state["n"] == n_nodes
        and previous._state["squeeze_only"] == squeeze_only
    ):
        st = previous._state
        x_in, x_out = _domain(h_est, squeeze_only, h_sq)
        if reuse_grid:
            suits = 0.75 <= st["X"][0] / x_in <= 1.6 and 0.75 <= st["X"][-1] / x_out <= 1.6
        else:
            Xn = _grid_nodes(x_in, x_out, n_nodes)
            suits = st["X"][0] == Xn[0] and st["X"][-1] == Xn[-1]
        if suits and st["X"][1] - st["X"][0] <= required_spacing(h_est):
            X, Kpi = st["X"], st["Kpi"]
            P0 = st["P"]
            if st.get("kinematics") == (R, ep, ue, us, squeeze, lub) and "dP_dw" in st:
                # only the load changed: the tangent of the previous solution predicts this one
                dw = w - st["w"]
                warm_starts.append(
                    (np.maximum(P0 + st["dP_dw"] * dw, 0.0), st["H0"] + st["dH0_dw"] * dw)
                )
            else:
                # the previous film shifted by the change of the estimate
                warm_starts.append((P0.copy(), st["H0"] + (h_est - st["h_est"])))
            warm_starts.append((P0.copy(), _matched_h0(st, X, Kpi, P0, h_est)))
    if X is None:
        x_in, x_out = _domain(h_est, squeeze_only, h_sq)
        X = _grid_nodes(x_in, x_out, n_nodes)
        Kpi = film_kernel(n_nodes, X[1] - X[0])
        if (
            previous is not None
            and previous._state is not None
            and method == "newton"
            and previous._state["squeeze_only"] == squeeze_only
        ):
            # a new grid for this regime: the previous pressure (Hertz-scaled) interpolated
            # onto it, rescaled to carry the load, as the starting point
            st = previous._state
            if st.get("kinematics") == (R, ep, ue, us, squeeze, lub) and "dP_dw" in st:
                # only the load changed: the previous solution's load tangent (in Hertz units)
                # predicts this one, interpolated onto the new grid
                dw = w - st["w"]
                Pt = _pressure_on(X, st["X"], np.maximum(st["P"] + st["dP_dw"] * dw, 0.0))
                if Pt is not None:
                    warm_starts.append((Pt, _matched_h0(st, X, Kpi, Pt, h_est)))
            # stretched with the width of the pressure zone (rigid: ~ sqrt(2 H) half-widths)
            stretch = _zone_width(h_est) / _zone_width(st["h_est"])
            P0 = _pressure_on(X, st["X"], st["P"], stretch)
            if P0 is not None:
                warm_starts.append((P0, _matched_h0(st, X, Kpi, P0, h_est)))
    dx = X[1] - X[0]
    dx_max = required_spacing(h_est)
    if dx > dx_max and _grid is None:
        raise ValueError(
            f"grid too coarse for the contact: n_nodes = {n_nodes} gives a spacing of "
            f"{dx:.3g} Hertz half-widths over the domain [{X[0]:.3g}, {X[-1]:.3g}]; this "
            f"regime (Moes M = {M:.3g}) needs at most {dx_max:.3g}, i.e. about "
            f"{int((X[-1] - X[0]) / dx_max) + 2} nodes"
        )
    iters = 0
    sol = None
    t_full = 1.0

    def attempt(P_start, H0_start, t, plain=False):
        prob = _Problem(lam=lam, sig=sig, S=S, p_h=p_h, lub=lub, t=t)
        sysm = _System(X, Kpi, prob)
        return sysm, _newton(
            sysm, P_start, H0_start, tol, max_iter, plain=plain, final_factor=_derivatives
        )

    def h0_for(P):
        # H0 such that the smallest film over the pressurised zone equals the estimate
        Hs = X**2 / 2 + Kpi @ P[1:-1]
        zone = P > 0.05 * np.max(P)
        return h_est - float(np.min(Hs[zone])) if np.any(zone) else h_est

    for P0, H00 in warm_starts:
        sysm, out = attempt(P0, H00, t_full)
        iters += out[2]
        if out[3]:
            sol = (sysm, out)
            break
    if sol is None and warm_starts and _grid is None:
        # the warm start failed: start afresh on the grid made for this regime
        x_in, x_out = _domain(h_est, squeeze_only, h_sq)
        X = _grid_nodes(x_in, x_out, n_nodes)
        Kpi = film_kernel(n_nodes, X[1] - X[0])
        dx = X[1] - X[0]
    if sol is None:
        Pg = _initial_guess(X, h_est)
        sysm, out = attempt(Pg, h0_for(Pg), t_full, plain=(method == "plain"))
        iters += out[2]
        if out[3]:
            sol = (sysm, out)
        elif method == "plain":
            raise EHLConvergenceError("plain Newton did not converge", out[4])
    if sol is None:
        # continuation in the pressure-viscosity coupling: t from 0 (isoviscous) to 1
        Pc = _initial_guess(X, h_est)
        Hc = h0_for(Pc)
        t, dt = 0.0, 0.25
        last = None
        while True:
            sysm, out = attempt(Pc, Hc, t)
            iters += out[2]
            if out[3]:
                Pc, Hc = out[0], out[1]
                last = (sysm, out)
                if t >= 1.0:
                    sol = last
                    break
                t_prev = t
                t = min(1.0, t + dt)
                dt *= 1.5
            else:
                if last is None and t == 0.0:
                    raise EHLConvergenceError(
                        "EHL Newton failed even for the isoviscous problem", out[4]
                    )
                dt *= 0.3
                if dt < 1e-3:
                    raise EHLConvergenceError(
                        f"EHL continuation stalled at pressure-viscosity fraction {t:.3f}",
                        out[4],
                    )
                t = t_prev + dt
    sysm, (P, H0, _, _, res, fac) = sol
    H = sysm.film(P, H0)
    load_res = abs(dx * np.sum(P) - 0.5 * math.pi) / (0.5 * math.pi)
    scale_h = b**2 / R
    Hc = sysm.center(P, H0)
    Hmin, imin, tmin = _hmin(X, H)
    # the film's share of the approach: the offset over the dry Hertz contact's on this grid
    H0_dry, dH0_dry_ddx = dry_offset(dx)
    Hs = H0 - H0_dry

    # derivatives with respect to the load from the converged Newton system
    pinned = sub_grid_later = None
    h_c = Hc * scale_h
    h_s = Hs * scale_h
    if fac is not None and _derivatives:
        args = (R, ep, ue, us, lub, squeeze)
        # two paths: nodes fixed in Hertz units (the tangent that predicts the next solve on
        # this grid: warm starts, the secant's solves) and nodes fixed in space. h_c's node
        # (x = 0) is on both; along the physical path the discrete cavitation boundary moves
        # across the nodes far more slowly, so h_c's derivative is taken there. h_min's
        # vertex, the outlet constriction, stays nearly fixed in Hertz units and sweeps
        # across physical nodes, so its derivative is taken on the Hertz path (at M 2.8 the
        # physical path leaves its exponent 6 % low, the Hertz path 1.5 % high, against
        # fixed-node fits). "tangent": the Hertz path alone (the coarse partner where the
        # pair's secants give the exponent)
        dP, dH0 = _derivative_wrt_load(sysm, P, H0, w, args, fac)
        dH = _film_derivative(sysm, P, dP, dH0, w)
        if _derivatives != "tangent":
            if CENTRAL_PATH == "domain":
                path = _domain_path(w, R, ep, ue, lub, squeeze_only)
            else:
                path = _physical_path(w)
            dPs, dH0s = _derivative_wrt_load(sysm, P, H0, w, args, fac, path=path)
            dHc = sysm.center_derivative(P, dPs, dH0s, path)
            # the grid's spacing changes along the path (X -> c X), and H0_dry with it
            dH0_dry = dH0_dry_ddx * dx * path[0]
        else:
            dHc = sysm.center_derivative(P, dP, dH0)
            dH0s, dH0_dry = dH0, 0.0
        db2R_dw = scale_h / w  # b^2/R is proportional to w
        dh_c_dw = scale_h * dHc + Hc * db2R_dw
        dh_s_dw = scale_h * (dH0s - dH0_dry) + Hs * db2R_dw
        if _derivatives != "tangent" and BOUNDARY_ENVELOPE:

            def sub_grid():
                """h_c, h_s and their load derivatives with the outlet boundary between the
                nodes (a dict of EHLResult fields), or None."""
                A = sysm.evaluate(P, H0)["A"]
                env = _boundary_envelope(
                    sysm, P, H0, A, w, args, fac, Hc, dHc, dH0s, tol, path, (dPs, dH0s)
                )
                if env is None:
                    return None
                hc, dhc, h0, dh0 = env
                return {
                    "h_c": hc * scale_h,
                    "dh_c_dw": scale_h * dhc + hc * db2R_dw,
                    "h_s": (h0 - H0_dry) * scale_h,
                    "dh_s_dw": scale_h * (dh0 - dH0_dry) + (h0 - H0_dry) * db2R_dw,
                }

            if _envelope:
                env = sub_grid()
                if env is not None:
                    # the pinned boundary's values, for a Richardson partner without them
                    pinned = {"h_c": h_c, "dh_c_dw": dh_c_dw, "h_s": h_s, "dh_s_dw": dh_s_dw}
                    h_c, dh_c_dw = env["h_c"], env["dh_c_dw"]
                    h_s, dh_s_dw = env["h_s"], env["dh_s_dw"]
            else:
                sub_grid_later = sub_grid
        dh_min_dw = scale_h * _at_vertex(dH, imin, tmin) + Hmin * db2R_dw
        # total approach delta = -h0(d) = -(b^2/R)(H0 + 0.5 ln(b/d)); d(ln b)/dw = 1/(2w)
        h0d = H0 + 0.5 * math.log(b / d_ref)
        d_approach_dw = -(scale_h * (dH0 + 0.5 / (2 * w)) + h0d * db2R_dw)
    else:
        dh_c_dw = dh_min_dw = dh_s_dw = d_approach_dw = math.nan

    # Ree-Eyring (Couette) traction over the pressurised zone
    p = P * p_h
    h = H * scale_h
    tr = 0.0
    if us != 0.0:
        zone = P > 0
        tau = _shear_stress(lub, p[zone], abs(us) / h[zone])
        tr = math.copysign(float(np.sum(tau) * dx * b), us)
    x = X * b
    if ue < 0:  # mirror: the inlet is on the +x side
        x = -x[::-1]
        p = p[::-1].copy()
        h = h[::-1].copy()
    lam_ratio = math.nan if roughness is None else Hmin * scale_h / roughness
    state = {
        "X": X,
        "Kpi": Kpi,
        "P": P,
        "H0": H0,
        "n": n_nodes,
        "h_est": h_est,
        "squeeze_only": squeeze_only,
        "w": w,
        "kinematics": (R, ep, ue, us, squeeze, lub),
    }
    if fac is not None and _derivatives:
        state["dP_dw"], state["dH0_dw"] = dP, dH0
    if pinned is not None:
        state["pinned"] = pinned
    if sub_grid_later is not None:
        state["sub_grid"] = sub_grid_later
    return EHLResult(
        x=x,
        p=p,
        h=h,
        h_c=h_c,
        h_min=Hmin * scale_h,
        h_s=h_s,
        p_max=float(np.max(p)),
        traction_per_length=tr,
        lambda_ratio=lam_ratio,
        converged=True,
        load_residual=load_res,
        iterations=iters,
        dh_c_dw=dh_c_dw,
        dh_min_dw=dh_min_dw,
        dh_s_dw=dh_s_dw,
        d_approach_dw=d_approach_dw,
        hertz_half_width=b,
        hertz_pressure=p_h,
        moes_M=M,
        moes_L=L,
        load_per_length=w,
        radius=R,
        e_prime=ep,
        entrainment_velocity=ue,
        sliding_velocity=us,
        squeeze=squeeze,
        reference_depth=d_ref,
        flag="squeeze" if squeeze is not None else "",
        _state=state,
    )
