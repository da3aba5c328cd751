"""The evaluator's table lookup: :class:`FilmEvaluator` and :func:`film_evaluator`.

The table's axes (:func:`axis_nodes`, :func:`srr_nodes`) and the interpolant's nodal data
(slopes from the load exponent, the fit above the refined M segment, the C3 curvatures) are
set up here when a table is loaded; ``vtlib.ehl.evaluator.build`` makes the table.
"""

from __future__ import annotations

import hashlib
import json
import math
import zipfile
import zlib
from dataclasses import asdict, dataclass
from pathlib import Path

import numba
import numpy as np

from vtlib import _validate as V
from vtlib._paths import data_path
from vtlib.ehl.lubricant import Lubricant
from vtlib.ehl.reference import (
    moes_dimensionless_film,
    moes_dimensionless_film_slope,
)
from vtlib.ehl.solver import REVERSAL_SPEED as _SOLVER_REVERSAL_SPEED
from vtlib.ehl.solver import VALID_FILM_RATIO, VALID_SPEED

TABLE_FILE = "ehl_film_table.npz"
# the domain's Hertz pressure (the default case reaches 0.9 GPa): evaluate() flags states
# above it "clamped"; the build solves the first cell above it on each line for the stencils
P_CAP = 2.0e9
# the scatter of the cells' g and n above the refined M segment (Richardson-extrapolated
# films), the weights of the fit of g to the nodal slopes there (_fit_to_slopes)
FIT_SIGMA_G = 1e-3
FIT_SIGMA_N = 5e-4
INTERPOLATION = (
    "log_hc_ratio and log_hs_ratio, each: quintic Hermite along ln M (nodal slopes from n_c, "
    "resp. n_s, the solver's load exponent; nodal curvatures making the quintic C3 along "
    "ln M) x cubic Hermite "
    "along ln U (three-point slopes; Catmull-Rom where uniform) x Catmull-Rom along the SRR "
    "coordinate ln(1 + k SRR / S_top(U)) (zero slope at SRR = 0: the padding layer mirrors "
    "the first SRR node); above the "
    "refined M segment the nodal log_hc_ratio first fitted by weighted least squares to the "
    "integrals of the nodal slopes (sigma 1e-3 in g, 5e-4 in n; the last refined node held); "
    "dh_c/dw and dh_s/dw from the derivatives of the same interpolants; trilinear for "
    "log_hmin_ratio, log_pmax_ratio, traction_coefficient, n_min (dh_min/dw = -n_min h_min/w)"
)
FIELDS = (
    "log_hc_ratio",
    "n_c",
    "log_hmin_ratio",
    "log_pmax_ratio",
    "traction_coefficient",
    "log_hs_ratio",
    "n_s",
    "n_min",
)
FIELD_MEANINGS = {
    "log_hc_ratio": "ln(h_c/h_c,Moes), h_c the central film, h_c,Moes Moes's formula "
    "(vtlib.ehl.reference.moes_central_film)",
    "n_c": "-d ln h_c/d ln w, the central film's load exponent",
    "log_hmin_ratio": "ln(h_min/h_c)",
    "log_pmax_ratio": "ln(p_max/p_H), p_H the Hertz pressure",
    "traction_coefficient": "Ree-Eyring traction per length over the load per length, T/w",
    "log_hs_ratio": "ln(h_s/h_c,Moes), h_s the film's share of the approach (the bodies' "
    "separation over the dry contact at the same load, docs/model.md section 5.1)",
    "n_s": "-d ln h_s/d ln w, h_s's load exponent (K_oil = w L/(n_s h_s))",
    "n_min": "-d ln h_min/d ln w, h_min's load exponent",
}
# the (value, load exponent) field pairs interpolated by the quintic Hermite along ln M
HERMITE_FIELDS = ((0, 1), (5, 6))
# the fields interpolated trilinearly: h_min, p_max, traction, n_min
TRILINEAR_FIELDS = (2, 3, 4, 7)
REVERSAL_SPEED = _SOLVER_REVERSAL_SPEED
"""|u_e| [m/s] below which the quasi-steady film is flagged "reversal: quasi-steady invalid"
(docs/model.md section 5.3): the film's approach velocity near the default cam's nose,
1e-5 to 1e-4 m/s, matches the wedge term u_e h/b (b about 0.2 mm, h about 0.1 um) at u_e of
0.02-0.2 m/s, so below 0.1 m/s the squeeze term is not small and the film must come from
squeeze (vtlib.ehl.cycle with direct solves; the contact law's squeeze film)."""


@dataclass(frozen=True)
class FilmState:
    """Film at one instant (SI): the central film h_c, the minimum film h_min and the film's
    share of the approach h_s [m] (docs/model.md section 5.1), their derivatives with respect
    to the load per length [m/(N/m)], the largest pressure [Pa], the traction per length
    [N/m] and the flag. The oil film stiffness of each definition: ``k_oil(cam_width,
    definition)`` (-cam_width / dh_dw; "separation", the default, "central", "minimum")."""

    h_c: float
    dh_c_dw: float
    h_min: float
    p_max: float
    traction_per_length: float
    flag: str
    h_s: float = math.nan
    dh_s_dw: float = math.nan
    dh_min_dw: float = math.nan

    def k_oil(self, cam_width, definition="separation"):
        """Oil film stiffness [N/m] over ``cam_width`` [m] by ``definition``
        (:func:`vtlib.ehl.stiffness.film_stiffness`)."""
        from vtlib.ehl.stiffness import film_stiffness

        return film_stiffness(self, cam_width, definition)


def _dln_moes(M, L, e=1e-4):
    """d ln H_Moes / d ln M (central difference, relative step e)."""
    H = moes_dimensionless_film
    return math.log(H(M * (1 + e), L) / H(M * (1 - e), L)) / (math.log1p(e) - math.log1p(-e))


class FilmEvaluator:
    """The film table of one oil and E' in (ln M, ln U, ln(1 + k SRR/S_top(U))), ready to
    interpolate (the package docstring says how); ``evaluate`` gives the film at a state."""

    def __init__(self, table, header, entrainment_floor=0.05, reversal_speed=REVERSAL_SPEED):
        self.header = header
        self.lubricant = Lubricant(**header["lubricant"])
        self.e_prime = float(header["e_prime"])
        self.entrainment_floor = V.positive("entrainment_floor", entrainment_floor, "m/s")
        self.reversal_speed = V.non_negative("reversal_speed", reversal_speed, "m/s")
        ax = header["axes"]
        lnm = np.log(axis_nodes(ax, "M"))
        lnu = np.log(axis_nodes(ax, "U"))
        if "SRR cluster" not in ax:
            raise ValueError(
                "the table's header has no 'SRR cluster' axis entry (SRR nodes uniform in "
                "ln(1 + k SRR/S_top(U))): rebuild it: python -m vtlib.ehl.evaluator build"
            )
        self._srr_k = float(ax["SRR cluster"])
        self._n = [lnm.size, lnu.size, ax["SRR"][2]]
        # the M and U coordinates from their nodes; SRR uniform in its coordinate
        # contiguous float arrays: the compiled kernel (_evaluate) reads them
        self._lnm = np.ascontiguousarray(lnm)
        self._lnu = np.ascontiguousarray(lnu)
        self._srr_dt = math.log1p(self._srr_k) / (self._n[2] - 1)
        self._m_fit_from = _refine_end(lnm, ax, "M")
        self._m_width = np.diff(lnm)
        # per U cell, the slope rows (1 and 3) of its stencil matrix (the value rows are unit
        # vectors): shape (cells, 2, 4)
        self._u_stencil = np.ascontiguousarray(
            [(m[1], m[3]) for m in _stencil_weights(lnu)], dtype=float
        )
        t = np.asarray(table, dtype=float)
        if t.shape != (len(FIELDS), *self._n) or min(self._n) < 3:
            raise ValueError(
                f"table shape {t.shape} does not match its header axes {self._n} "
                "(at least 3 points per axis)"
            )
        self.table = t
        # the trilinear fields interleaved per node (h_min, p_max, traction, n_min at 4 k ..
        # 4 k + 3), flattened
        self._tri = np.stack([t[k] for k in TRILINEAR_FIELDS], axis=-1).ravel()
        lub = self.lubricant
        self._G = lub.alpha * self.e_prime
        # slope of g along ln M at the nodes, from the stored load exponent:
        # d ln h/d ln M = -n, so dg/d ln M = -n - d ln H_Moes/d ln M
        dln_moes = np.empty(self._n[:2])
        for i in range(self._n[0]):
            M = math.exp(lnm[i])
            for j in range(self._n[1]):
                L = self._G * (2.0 * math.exp(lnu[j])) ** 0.25
                dln_moes[i, j] = _dln_moes(M, L)
        # per Hermite field (g = ln(h_c/h_c,Moes), g_s = ln(h_s/h_c,Moes)): above the refined M
        # segment the nodal values fitted to the nodal slopes (_fit_to_slopes; the last
        # refined node held); the nodal curvatures that make the quintic C3 (_c3_curvatures);
        # the fields are even in u_s, so their slope along SRR is zero at SRR = 0: the layer
        # below it mirrors the first node above. Stored interleaved per node: value, slope,
        # curvature of g, then of g_s (6 k .. 6 k + 5)
        nodal = []
        self.g_fitted = []
        for kv, kn in HERMITE_FIELDS:
            slope = -t[kn] - dln_moes[:, :, None]
            fitted = _fit_to_slopes(t[kv], slope, lnm, self._m_fit_from)
            self.g_fitted.append(fitted)
            curv = _c3_curvatures(fitted, slope, lnm)
            nodal += [_pad(a, axes=(1, 2), even_low=(2,)) for a in (fitted, slope, curv)]
        self._hermite = np.ascontiguousarray(np.stack(nodal, axis=-1))
        self._eta0 = lub.eta0
        self._tau0 = lub.tau0
        # S_top(U) = sqrt(2) / sqrt(a + (U b)^2) (srr_top)
        slide = ax.get("sliding number U SRR max")
        self._srr_a = float(ax["SRR"][1]) ** -2
        self._srr_b = 0.0 if slide is None else 1.0 / float(slide)
        self._srr_c = 1.0 if slide is None else math.sqrt(2.0)

    def srr_top(self, U):
        """The largest SRR the table covers at speed number ``U`` (:func:`srr_top`, from
        constants set once); above it evaluate() holds SRR there and flags the state
        "clamped"."""
        return self._srr_c / math.sqrt(self._srr_a + (U * self._srr_b) ** 2)

    def _cells(self, c):
        """Cell indices, fractions and whether each coordinate was clamped."""
        i0, i1, i2, f0, f1, f2, o0, o1, o2 = _cells(c[0], c[1], c[2], *self._n)
        return (i0, i1, i2), (f0, f1, f2), (o0, o1, o2)

    def _hermite_g(self, idx, frac):
        """g = ln(h_c/h_c,Moes) and g_s = ln(h_s/h_c,Moes) with their derivatives along ln M
        (:func:`_hermite_g`)."""
        return _hermite_g(self._hermite, self._u_stencil, self._m_width, *idx, *frac)

    def evaluate(self, load_per_length, radius, entrainment_velocity, sliding_velocity=0.0):
        """Film state for scalars (SI): w [N/m], R [m], u_e [m/s], u_s [m/s].

        A non-finite load or velocity, or a radius that is not finite and > 0, is a
        ValueError; any other input gets an answer. ``dh_c_dw`` and ``dh_s_dw`` are the
        derivatives of the returned h_c and h_s with respect to w (same interpolants);
        ``dh_min_dw`` is -n_min h_min/w with n_min trilinear. Flagged in ``flag``:

        - |u_e| below ``reversal_speed``: "reversal: quasi-steady invalid" (the entrainment
          reversal, docs/model.md section 5.3: the film comes from squeeze there, which this
          quasi-steady table does not hold; the contact law's squeeze film replaces it);
        - M below the table (light load, thick film): the rigid-isoviscous limit continues
          it, h_c and h_s proportional to 1/w, n = 1 (docs/model.md section 5):
          "rigid-isoviscous";
        - |u_e| below ``entrainment_floor``: evaluated at |u_e| = floor: "entrainment floor";
        - U or M above the table, SRR above S_top(U): held at the edge (beyond the top M,
          g is held, so h_c follows Moes's load dependence); p_H above ``P_CAP`` (cells
          continued from the last solved one): "clamped";
        - a film thicker than ``VALID_FILM_RATIO`` of the radius (the rigid-isoviscous
          continuation at very light loads) or an entrainment speed above ``VALID_SPEED``,
          the direct solver's bounds (docs/numerics.md): "outside validity";
        - w <= 0: every quantity NaN, "unloaded".
        """
        w, R = load_per_length, radius
        u_e, u_s = entrainment_velocity, sliding_velocity
        # the dynamics' floats pass in one test; anything else through the full checks
        if not (
            type(w) is type(R) is type(u_e) is type(u_s) is float
            and math.isfinite(w + u_e + u_s)
            and 0.0 < R < math.inf
        ):
            w = V.finite("load_per_length", w, "N/m")
            R = V.positive("radius", R, "m")
            V.finite("entrainment_velocity", u_e, "m/s")
            V.finite("sliding_velocity", u_s, "m/s")
        if not w > 0.0:
            nan = math.nan
            return FilmState(nan, nan, nan, nan, nan, "unloaded")
        ep = self.e_prime
        flags = []
        u = abs(float(entrainment_velocity))
        if u < self.reversal_speed:
            flags.append("reversal: quasi-steady invalid")
        if u < self.entrainment_floor:
            u = self.entrainment_floor
            flags.append("entrainment floor")
        us = abs(float(sliding_velocity))
        (hc, hs, h_min, p_max, mu, n_c, n_s, n_min, rigid, clamped) = _evaluate(
            w, R, u, us, ep, self._eta0, self._G, self._srr_a, self._srr_b, self._srr_c,
            self._srr_k, self._srr_dt, self._lnm, self._lnu, self._n[0], self._n[1],
            self._n[2], self._m_width, self._u_stencil, self._hermite, self._tri, P_CAP,
        )  # fmt: skip
        if rigid:
            flags.append("rigid-isoviscous")
        if clamped:
            flags.append("clamped")
        if max(hc, hs) > VALID_FILM_RATIO * R or u > VALID_SPEED:
            flags.append("outside validity")
        return FilmState(
            h_c=hc,
            dh_c_dw=-n_c * hc / w,
            h_min=h_min,
            p_max=p_max,
            traction_per_length=math.copysign(mu * w, float(sliding_velocity)),
            flag=", ".join(flags),
            h_s=hs,
            dh_s_dw=-n_s * hs / w,
            dh_min_dw=-n_min * h_min / w,
        )


# ---------------------------------------------------------------- the compiled kernel
# evaluate() runs for every film state of a simulation (two to three per step): its arithmetic
# is compiled once (numba, cached beside the module) and reads the evaluator's arrays


@numba.njit(cache=True, nogil=True)
def _coordinate(x, nodes):
    """Fractional node index of log value ``x`` on the ascending log ``nodes`` (an array),
    continued linearly beyond the end cells."""
    i = min(max(np.searchsorted(nodes, x, side="right") - 1, 0), nodes.size - 2)
    return i + (x - nodes[i]) / (nodes[i + 1] - nodes[i])


@numba.njit(cache=True, nogil=True)
def _cell(x, n):
    """Cell index, fraction and whether the coordinate ``x`` was clamped to [0, n - 1]."""
    out = False
    if x < 0.0:
        x, out = 0.0, True
    elif x > n - 1:
        x, out = float(n - 1), True
    i = min(int(x), n - 2)
    return i, x - i, out


@numba.njit(cache=True, nogil=True)
def _cells(c0, c1, c2, n0, n1, n2):
    """Cell indices, fractions and clamp flags of the three coordinates."""
    i0, f0, o0 = _cell(c0, n0)
    i1, f1, o1 = _cell(c1, n1)
    i2, f2, o2 = _cell(c2, n2)
    return i0, i1, i2, f0, f1, f2, o0, o1, o2


@numba.njit(cache=True, nogil=True)
def _trilinear(tri, s0, s1, i0, i1, i2, f0, f1, f2):
    """Trilinear interpolation of h_min, p_max, traction and n_min (TRILINEAR_FIELDS)."""
    base = i0 * s0 + i1 * s1 + i2
    g0, g1, g2 = 1.0 - f0, 1.0 - f1, 1.0 - f2
    out = np.zeros(4)
    for a in range(2):
        wa = f0 if a else g0
        for b in range(2):
            wb = wa * (f1 if b else g1)
            for c in range(2):
                wt = wb * (f2 if c else g2)
                k = 4 * (base + a * s0 + b * s1 + c)
                for m in range(4):
                    out[m] += wt * tri[k + m]
    return out[0], out[1], out[2], out[3]


@numba.njit(cache=True, nogil=True)
def _hermite_g(hermite, u_stencil, m_width, i0, i1, i2, f0, f1, f2):
    """g = ln(h_c/h_c,Moes) and g_s = ln(h_s/h_c,Moes) with their derivatives along ln M:
    (g, dg/d ln M, g_s, dg_s/d ln M). Quintic Hermite along M with the nodal values, the
    nodal slopes from the solver's load exponents and the nodal curvatures that make it
    C3 (:func:`_c3_curvatures`); along U the cubic Hermite of three-point slopes
    (Catmull-Rom where the spacing is uniform), Catmull-Rom along SRR (both padded)."""
    u = f1
    u2 = u * u
    u3 = u2 * u
    hu0 = 2.0 * u3 - 3.0 * u2 + 1.0
    hu1 = u3 - 2.0 * u2 + u
    hu2 = -2.0 * u3 + 3.0 * u2
    hu3 = u3 - u2
    # the value rows of the stencil matrix are unit vectors: only the slope rows enter
    st = u_stencil[i1]
    bu = np.empty(4)
    bu[0] = hu1 * st[0, 0]
    bu[1] = hu0 + hu1 * st[0, 1] + hu3 * st[1, 1]
    bu[2] = hu1 * st[0, 2] + hu2 + hu3 * st[1, 2]
    bu[3] = hu3 * st[1, 3]
    t2 = f2 * f2
    t3 = t2 * f2
    ws = np.empty(4)  # Catmull-Rom along SRR (_catmull_rom)
    ws[0] = 0.5 * (-t3 + 2.0 * t2 - f2)
    ws[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0)
    ws[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + f2)
    ws[3] = 0.5 * (t3 - t2)
    # the cell's two M rows at this (U, SRR): value, slope, curvature of g, then of g_s,
    # from the 4 x 4 (U, SRR) stencil of each row (padded axes: the stencil starts at idx)
    rows = np.zeros((2, 6))
    for r in range(2):
        for j in range(4):
            for k in range(4):
                wt = bu[j] * ws[k]
                for m in range(6):
                    rows[r, m] += wt * hermite[i0 + r, i1 + j, i2 + k, m]
    width = m_width[i0]
    t = f0
    t2 = t * t
    t3 = t2 * t
    t4 = t3 * t
    t5 = t4 * t
    # the quintic's basis and its t-derivative
    e0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5
    e1 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5
    e2 = 0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5
    e3 = 0.5 * t3 - t4 + 0.5 * t5
    e4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5
    e5 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5
    d0 = -30.0 * t2 + 60.0 * t3 - 30.0 * t4
    d1 = 1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4
    d2 = t - 4.5 * t2 + 6.0 * t3 - 2.5 * t4
    d3 = 1.5 * t2 - 4.0 * t3 + 2.5 * t4
    d4 = -12.0 * t2 + 28.0 * t3 - 15.0 * t4
    ww = width * width
    out = np.empty(4)
    for q in range(2):
        j = 3 * q
        g0, s0, k0 = rows[0, j], rows[0, j + 1] * width, rows[0, j + 2] * ww
        g1, s1, k1 = rows[1, j], rows[1, j + 1] * width, rows[1, j + 2] * ww
        out[2 * q] = e0 * g0 + e1 * s0 + e2 * k0 + e3 * k1 + e4 * s1 + e5 * g1
        out[2 * q + 1] = (d0 * (g0 - g1) + d1 * s0 + d2 * k0 + d3 * k1 + d4 * s1) / width
    return out[0], out[1], out[2], out[3]


@numba.njit(cache=True, nogil=True)
def _evaluate(w, R, u, us, ep, eta0, G, srr_a, srr_b, srr_c, srr_k, srr_dt, lnm, lnu,
              n0, n1, n2, m_width, u_stencil, hermite, tri, p_cap):  # fmt: skip
    """The film at w [N/m] > 0, R [m], |u_e| [m/s] (floored), |u_s| [m/s] from the table's
    arrays: (h_c, h_s, h_min, p_max, traction coefficient, n_c, n_s, n_min, rigid, clamped)
    (FilmEvaluator.evaluate says what each means)."""
    U = eta0 * u / (ep * R)
    M = w / (ep * R) / math.sqrt(2.0 * U)
    L = G * (2.0 * U) ** 0.25
    srr = us / u
    top = srr_c / math.sqrt(srr_a + (U * srr_b) ** 2)  # FilmEvaluator.srr_top
    slide_clamped = srr > top
    if slide_clamped:
        srr = top
    cm = _coordinate(math.log(M), lnm)
    rigid = cm < 0.0
    M_eval = math.exp(lnm[0]) if rigid else M
    i0, i1, i2, f0, f1, f2, o0, o1, o2 = _cells(
        max(cm, 0.0), _coordinate(math.log(U), lnu), math.log1p(srr_k * srr / top) / srr_dt,
        n0, n1, n2,
    )  # fmt: skip
    g, dg, gs, dgs = _hermite_g(hermite, u_stencil, m_width, i0, i1, i2, f0, f1, f2)
    lmin, lpmax, mu, n_min = _trilinear(tri, n1 * n2, n2, i0, i1, i2, f0, f1, f2)
    p_h = math.sqrt(w * ep / (2.0 * math.pi * R))  # Hertz (reference.hertz_line_contact)
    clamped = (o0 and cm > 0.0) or o1 or o2 or slide_clamped or p_h > p_cap
    # h_c = R sqrt(2U) H_Moes(M, L) exp(g), h_s likewise with g_s
    H, dlnH = moes_dimensionless_film_slope(M_eval, L)
    h_moes = R * math.sqrt(2.0 * U) * H
    hc = h_moes * math.exp(g)
    hs = h_moes * math.exp(gs)
    if rigid:
        hc *= M_eval / M
        hs *= M_eval / M
        n_c = n_s = n_min = 1.0
    else:
        n_c = -(dlnH + (0.0 if o0 else dg))
        n_s = -(dlnH + (0.0 if o0 else dgs))
    return (hc, hs, hc * math.exp(lmin), p_h * math.exp(lpmax), mu, n_c, n_s, n_min, rigid,
            clamped)  # fmt: skip


def _catmull_rom(t):
    """Catmull-Rom weights of the four stencil values at t in [0, 1], and their t-derivatives."""
    t2 = t * t
    t3 = t2 * t
    return (
        (
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ),
        (
            0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
            0.5 * (9.0 * t2 - 10.0 * t),
            0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
            0.5 * (3.0 * t2 - 2.0 * t),
        ),
    )


def _quadratic_next(f0, f1, f2):
    """The value one step beyond f0 of the quadratic through f0, f1, f2 (equal steps, going
    away from f2): 3 f0 - 3 f1 + f2."""
    return 3.0 * f0 - 3.0 * f1 + f2


def _pad(a, axes, even_low=()):
    """The array with one quadratically extrapolated layer on both faces of each of ``axes``
    (f_-1 = 3 f_0 - 3 f_1 + f_2): Catmull-Rom slopes at the edges become second-order
    one-sided. On the low face of the axes in ``even_low`` (a field even about its first
    node) the layer mirrors the second node (f_-1 = f_1): the Catmull-Rom slope there is
    zero."""
    for axis in axes:
        a = np.moveaxis(a, axis, 0)
        lo = a[1] if axis in even_low else _quadratic_next(a[0], a[1], a[2])
        hi = _quadratic_next(a[-1], a[-2], a[-3])
        a = np.moveaxis(np.concatenate([lo[None], a, hi[None]]), 0, axis)
    return a


def _lub_from_dict(d):
    d = dict(d)
    d["tau0"] = math.inf if d["tau0"] is None else d["tau0"]
    return d


def axis_nodes(ax, key):
    """The nodes of table axis ``key`` ("M" or "U") of axes ``ax`` (the header's "axes"):
    ``ax[key + " nodes"]`` if given; else uniform in the log, with the cells between the two
    nodes of ``ax[key + " refine"]`` (if given) divided into its count, and the nodes of
    ``ax[key + " drop"]`` (if given) left out."""
    given = ax.get(f"{key} nodes")
    if given is not None:
        a = np.asarray(given, dtype=float)
        if a.ndim != 1 or a.size < 3 or not np.all(a > 0.0) or not np.all(np.diff(a) > 0.0):
            raise ValueError(f"{key} nodes must be at least 3 ascending positive values")
        return a
    nodes = _refined_nodes(ax, key)
    drop = ax.get(f"{key} drop") or ()
    keep = np.ones(nodes.size, bool)
    for v in drop:
        hit = np.isclose(nodes, v, rtol=1e-6, atol=0.0)
        if not hit.any() or hit[0] or hit[-1]:
            raise ValueError(f"{key} drop {v!r} must name an inner node of the {key} axis")
        keep &= ~hit
    return nodes[keep]


def _refined_nodes(ax, key):
    """Nodes uniform in the log over ``ax[key]``, the cells between the two nodes of
    ``ax[key + " refine"]`` (if given) divided into its count."""
    lo, hi, n = ax[key]
    c = np.linspace(math.log(lo), math.log(hi), int(n))
    ref = ax.get(f"{key} refine")
    if ref is None:
        return np.exp(c)
    ia, ib = (int(np.argmin(np.abs(c - math.log(v)))) for v in ref[:2])
    k = int(ref[2])
    if not (0 <= ia < ib < c.size and k >= 1) or not all(
        math.isclose(math.exp(c[i]), v, rel_tol=1e-6) for i, v in ((ia, ref[0]), (ib, ref[1]))
    ):
        raise ValueError(
            f"{key} refine {ref} must name two nodes of the {key} axis {ax[key]} (ascending) "
            "and a count >= 1"
        )
    mid = np.linspace(c[ia], c[ib], (ib - ia) * k + 1)
    return np.exp(np.concatenate([c[:ia], mid, c[ib + 1 :]]))


def srr_top(U, ax):
    """The top of the SRR axis of table axes ``ax`` at speed number ``U`` (``SRR_CLUSTER``'s
    comment): the header's SRR maximum if it sets no sliding bound."""
    top = ax["SRR"][1]
    slide = ax.get("sliding number U SRR max")
    if slide is None:
        return float(top)
    return math.sqrt(2.0) / math.hypot(1.0 / top, U / slide)


def srr_nodes(U, ax):
    """The SRR nodes of the table line at speed number ``U``: uniform in
    ln(1 + k SRR / S_top(U)), k the axes' "SRR cluster"."""
    k = ax["SRR cluster"]
    t = np.linspace(0.0, math.log1p(k), int(ax["SRR"][2]))
    return np.expm1(t) * (srr_top(U, ax) / k)


def srr_coordinate(U, srr, ax):
    """The fractional SRR node index of ``srr`` on the table line at speed number ``U``
    (:func:`srr_nodes` at the integers)."""
    k = ax["SRR cluster"]
    return math.log1p(k * srr / srr_top(U, ax)) / math.log1p(k) * (int(ax["SRR"][2]) - 1)


def m_nodes(ax):
    """The M nodes of table axes ``ax`` (:func:`axis_nodes`)."""
    return axis_nodes(ax, "M")


def _refine_end(ln_nodes, ax, key):
    """Index of the node that ends the refined segment of axis ``key`` (the last node if
    there is none)."""
    ref = ax.get(f"{key} refine")
    if ref is None:
        return ln_nodes.size - 1
    return int(np.argmin(np.abs(ln_nodes - math.log(ref[1]))))


def _slope_difference_weights(ln_nodes):
    """Per node i of an axis, the (node, weight) pairs of the derivative of a nodal field
    there: the three-point difference, exact for quadratics (central, non-uniform; one-sided
    at the two end nodes)."""
    x = np.asarray(ln_nodes, dtype=float)
    last = x.size - 1
    out = []
    for i in range(x.size):
        if i == 0 or i == last:
            j = (0, 1, 2) if i == 0 else (last, last - 1, last - 2)
            h1, h2 = x[j[1]] - x[i], x[j[2]] - x[i]
            w = (-(h1 + h2) / (h1 * h2), h2 / (h1 * (h2 - h1)), -h1 / (h2 * (h2 - h1)))
            out.append(tuple(sorted(zip(j, w, strict=True))))
            continue
        a, c = x[i] - x[i - 1], x[i + 1] - x[i]
        out.append(
            (
                (i - 1, -c / (a * (a + c))),
                (i, (c - a) / (a * c)),
                (i + 1, a / (c * (a + c))),
            )
        )
    return out


def _three_point_curvatures(slope, ln_nodes):
    """Nodal derivatives along axis 0 of ``slope`` by :func:`_slope_difference_weights`."""
    curv = np.zeros_like(slope)
    for i, pairs in enumerate(_slope_difference_weights(ln_nodes)):
        for j, c in pairs:
            curv[i] += c * slope[j]
    return curv


def _fit_to_slopes(g, slope, ln_nodes, first, sigma_g=FIT_SIGMA_G, sigma_n=FIT_SIGMA_N):
    """Nodal g (axis 0 along ln M) with the nodes after ``first`` refitted: weighted least
    squares of the departures from the cells' g (standard deviation ``sigma_g``) and of the
    differences of successive nodes from the integral of the slope over the cell
    (``sigma_n`` times the cell width), where the slope is the cubic Hermite of the nodal
    slopes and of their three-point curvatures (the C3 curvatures of the evaluator's quintic
    depend on the fitted g themselves), whose integral over a cell of
    width h is h (s_0 + s_1)/2 + h^2 (c_0 - c_1)/12. Node ``first`` and those before it are
    held. g that is consistent with its slopes (a quintic's own nodal data) is returned
    unchanged."""
    from scipy.linalg import solve_banded

    g = np.asarray(g, dtype=float)
    x = np.asarray(ln_nodes, dtype=float)
    last = x.size - 1
    if first >= last:
        return g.copy()
    curv = _three_point_curvatures(slope, x)
    k = np.arange(first, last)  # the cells of the fit
    h = (x[k + 1] - x[k])[:, None, None]
    integral = h * (slope[k] + slope[k + 1]) / 2 + h * h * (curv[k] - curv[k + 1]) / 12
    m = last - first + 1  # unknowns: nodes first..last, the first held by a large weight
    wg = np.full(m, sigma_g**-2)
    wg[0] = 1e12 * sigma_g**-2
    wd = (sigma_n * h[:, 0, 0]) ** -2
    ab = np.zeros((3, m))
    ab[1] = wg
    ab[1, :-1] += wd
    ab[1, 1:] += wd
    ab[0, 1:] = -wd
    ab[2, :-1] = -wd
    rhs = wg[:, None, None] * g[first:]
    rhs[:-1] -= wd[:, None, None] * integral
    rhs[1:] += wd[:, None, None] * integral
    out = g.copy()
    fit = solve_banded((1, 1), ab, rhs.reshape(m, -1)).reshape(rhs.shape)
    ok = np.isfinite(fit).all(axis=0)  # a line with a missing cell is left as it is
    out[first:][:, ok] = fit[:, ok]
    out[first] = g[first]
    return out


def _c3_curvatures(g, slope, ln_nodes):
    """Nodal second derivatives along axis 0 (ln M) of the piecewise quintic Hermite of
    nodal values ``g`` and slopes ``slope`` that make it C3: at each interior node the third
    derivatives of its two cells agree (a tridiagonal system, diagonally dominant by a factor
    of three: a node's data move its neighbours' curvatures by 0.41 of its own, and the
    influence falls by 3 - 2 sqrt(2), about sixfold, per further node). The end nodes take
    the three-point difference of the slopes. Exact for the data of a cubic g (whose
    curvature the end differences give exactly); where the load exponent turns within a few
    cells (the deep piezoviscous-rigid transition) it follows the turn better than the
    three-point curvatures (docs/numerics.md)."""
    from scipy.linalg import solve_banded

    x = np.asarray(ln_nodes, dtype=float)
    g = np.asarray(g, dtype=float)
    s = np.asarray(slope, dtype=float)
    n = x.size
    if n < 3:
        raise ValueError(f"{n} nodes along M: the C3 curvatures need at least 3")
    three = _three_point_curvatures(s, x)
    ends = three[[0, -1]]
    h = np.diff(x)
    hl, hr = h[:-1, None, None], h[1:, None, None]
    # the cell's third derivative at its ends, from (g0, g1, s0, s1, q0, q1) on width h:
    # at t = 0: (60 (g1 - g0) - h (36 s0 + 24 s1) - h^2 (9 q0 - 3 q1)) / h^3,
    # at t = 1: (60 (g1 - g0) - h (24 s0 + 36 s1) - h^2 (3 q0 - 9 q1)) / h^3
    rhs = (60.0 * (g[2:] - g[1:-1]) - hr * (36.0 * s[1:-1] + 24.0 * s[2:])) / hr**3 - (
        60.0 * (g[1:-1] - g[:-2]) - hl * (24.0 * s[:-2] + 36.0 * s[1:-1])
    ) / hl**3
    ab = np.zeros((3, n))
    ab[1, 0] = ab[1, -1] = 1.0
    ab[1, 1:-1] = 9.0 / h[:-1] + 9.0 / h[1:]
    ab[0, 2:] = -3.0 / h[1:]  # q_(i+1) in row i
    ab[2, :-2] = -3.0 / h[:-1]  # q_(i-1) in row i
    full = np.concatenate([ends[:1], rhs, ends[1:]])
    flat = full.reshape(n, -1)
    out = np.full_like(flat, np.nan)
    ok = np.isfinite(flat).all(axis=0)  # a line with a missing cell: its own differences
    out[:, ok] = solve_banded((1, 1), ab, flat[:, ok])
    if not ok.all():
        out[:, ~ok] = three.reshape(n, -1)[:, ~ok]
    return out.reshape(full.shape)


def _stencil_weights(ln_nodes):
    """Per cell j of a (possibly non-uniform) axis, the 4 x 4 matrix that maps the stencil
    values f_(j-1..j+2) to (f_j, h m_j, f_(j+1), h m_(j+1)) of the cubic Hermite on the cell
    (width h), with the slopes m of the three-point (non-uniform central) difference, exact
    for quadratics; on a uniform axis this is Catmull-Rom. The stencil at the faces uses the
    padding layer of :func:`_pad`, placed one end-cell width beyond the last node."""
    x = np.asarray(ln_nodes, dtype=float)
    x = np.concatenate([[2 * x[0] - x[1]], x, [2 * x[-1] - x[-2]]])
    out = []
    for j in range(1, x.size - 2):
        a, c, d = x[j] - x[j - 1], x[j + 1] - x[j], x[j + 2] - x[j + 1]
        out.append(
            (
                (0.0, 1.0, 0.0, 0.0),
                (-c * c / a / (a + c), (c * c / a - a) / (a + c), a / (a + c), 0.0),
                (0.0, 0.0, 1.0, 0.0),
                (0.0, -d / (c + d), (d - c * c / d) / (c + d), c * c / d / (c + d)),
            )
        )
    return out


def film_evaluator(
    lubricant=None, e_prime=None, path=None, build=False, entrainment_floor=0.05
) -> FilmEvaluator:
    """The fast film evaluator for ``lubricant`` and ``e_prime`` [Pa] (default: the default
    case's, ``vtlib.load_case()``: its oil and its cam and tappet materials' E').

    Loads the committed table (``data/ehl_film_table.npz``) if it was made for this oil and
    E' (relative tolerance 1e-9); otherwise raises ValueError saying how to rebuild, or,
    with ``build=True``, builds a table in memory (two processes, with a progress bar; the
    build time of the committed table is in its header, ``build_seconds``).
    """
    lub, ep = _oil_and_modulus(lubricant, e_prime)
    path = Path(path) if path is not None else data_path(TABLE_FILE)
    if path.is_file():
        table, header = load_table(path)
        hl = _lub_from_dict(header["lubricant"])
        want = asdict(lub)
        same = all(
            (want[k] == v)
            if isinstance(v, str)
            else (math.isclose(float(want[k]), float(v), rel_tol=1e-9))
            for k, v in hl.items()
            if k != "name"
        ) and math.isclose(header["e_prime"], ep, rel_tol=1e-9)
        if same:
            header = dict(header, lubricant=hl)
            return FilmEvaluator(table, header, entrainment_floor)
    if not build:
        raise ValueError(
            f"no film table for this oil and E' = {ep:.4g} Pa in {path}: build one with "
            "film_evaluator(lubricant, e_prime, build=True) or, for the default case, "
            "`python -m vtlib.ehl.evaluator build`"
        )
    from vtlib.ehl.evaluator.build import build_table

    table, header = build_table(lub, ep, progress=True)
    header = dict(header, lubricant=_lub_from_dict(header["lubricant"]))
    return FilmEvaluator(table, header, entrainment_floor)


REBUILD = "rebuild it with `python -m vtlib.ehl.evaluator build`"
HEADER_KEYS = ("fields", "axes", "lubricant", "e_prime", "cells sha256")


def cells_sha256(table):
    """SHA-256 of the table's cells as little-endian float64 in C order (the header's
    ``cells sha256``)."""
    return hashlib.sha256(np.ascontiguousarray(table, dtype="<f8").tobytes()).hexdigest()


def load_table(path):
    """(table, header) of a film table file, checked: read without pickles, the header's
    fields, axes and cells checksum, the cells' shape against the axes, every cell finite.

    Raises ValueError naming the file and how to rebuild it where anything does not hold
    (a truncated, garbled or edited file, a NaN cell, a header without its checksum).
    """
    path = Path(path)
    where = f"the film table {path}"
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in ("table", "header") if k not in z.files]
            if missing:
                raise ValueError(f"{where} has no {' or '.join(missing)} array; {REBUILD}")
            header = json.loads(str(z["header"]))
            table = np.array(z["table"])
    except ValueError as e:
        if str(e).startswith(where):
            raise
        raise ValueError(f"{where} is not a readable table ({type(e).__name__}); {REBUILD}") from e
    except (OSError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as e:
        raise ValueError(f"{where} is not a readable table ({type(e).__name__}); {REBUILD}") from e
    if not isinstance(header, dict) or any(k not in header for k in HEADER_KEYS):
        keys = sorted(header) if isinstance(header, dict) else type(header).__name__
        raise ValueError(f"{where}: its header lacks one of {HEADER_KEYS} (has {keys}); {REBUILD}")
    if list(header["fields"]) != list(FIELDS):
        raise ValueError(
            f"{where}: its fields {header['fields']} are not this evaluator's {list(FIELDS)}; "
            f"{REBUILD}"
        )
    try:
        ax = header["axes"]
        counts = []
        for key in ("M", "U"):
            nodes = axis_nodes(ax, key)
            if not (np.all(np.isfinite(nodes)) and nodes[0] > 0.0 and np.all(np.diff(nodes) > 0)):
                raise ValueError(f"its {key} nodes are not positive and ascending")
            counts.append(nodes.size)
        lo, hi, n = ax["SRR"]
        if not (lo == 0.0 and hi > 0.0 and int(n) == n >= 3):
            raise ValueError(f"its SRR axis {ax['SRR']} is not [0, top > 0, count >= 3]")
        counts.append(int(n))
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"{where}: its header's axes do not hold ({e}); {REBUILD}") from e
    want = (len(FIELDS), *counts)
    if table.dtype != np.float64 or table.shape != want:
        raise ValueError(
            f"{where}: cells of shape {table.shape} and type {table.dtype}, its header's axes "
            f"ask for float64 {want}; {REBUILD}"
        )
    bad = ~np.isfinite(table)
    if bad.any():
        k, i, j, m = np.argwhere(bad)[0]
        raise ValueError(
            f"{where}: {int(bad.sum())} cells are not finite (the first: field "
            f"{FIELDS[k]!r} at M node {i}, U node {j}, SRR node {m}); {REBUILD}"
        )
    if cells_sha256(table) != header["cells sha256"]:
        raise ValueError(
            f"{where}: its cells do not match the checksum in its header (edited or "
            f"corrupted); {REBUILD}"
        )
    return table, header


def _oil_and_modulus(lubricant, e_prime):
    """``lubricant`` and ``e_prime`` [Pa], each defaulting to the default case's."""
    if lubricant is None or e_prime is None:
        from vtlib.case import load_case

        case = load_case()
        lubricant = case.lubricant if lubricant is None else lubricant
        e_prime = case.train.cam_tappet.e_prime if e_prime is None else e_prime
    return lubricant, V.positive("e_prime", e_prime, "Pa")
