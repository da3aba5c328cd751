"""Mixed lubrication of the cam-tappet line contact: asperity contact and load sharing.

docs/model.md section 5.2. The asperities of the two rough surfaces touch where the film is
thin; their nominal pressure at the mean-plane separation ``h`` is Greenwood & Tripp's
(Proc. Inst. Mech. Eng. 185 (1970) 625-633)

    p_a(h) = K' E' F_5/2(h / sigma),   K' = (16 sqrt(2) pi / 15) (eta_s beta_s sigma)^2
                                            sqrt(sigma / beta_s),

with ``sigma`` the composite rms roughness, ``eta_s`` the asperity density, ``beta_s`` the
asperity tip radius and ``F_5/2(lambda) = int_lambda^inf (s - lambda)^(5/2) phi(s) ds`` the
Gaussian integral (``phi`` the standard normal density). ``F_5/2`` has the closed form
``Gamma(7/2) exp(-lambda^2/4) D_-7/2(lambda) / sqrt(2 pi)`` in the parabolic cylinder function
``D`` (``gt_integral``); the common fit ``4.4086e-5 (4 - lambda)^6.804`` (``gt_fit``) is off by
-11 % at lambda = 0, -3.5 % at 1, -9 % at 2, -35 % at 2.5, -74 % at 3 and zero from 4 on, so
the law uses the closed form, interpolated (``_GT``, cubic Hermite with the exact slopes
``dF_n/dlambda = -n F_n-1``, within 1e-7 relative on lambda -12 to 3, 1e-6 to 6, 5e-6 to 10
where F_5/2 is 1e-25).

Load sharing (Johnson, Greenwood & Poon, Wear 19 (1972) 91-108; Gelinck & Schipper, Tribol.
Int. 33 (2000) 175-181): the load per length ``w`` is the film's ``w/gamma_1`` plus the
asperities' ``w/gamma_2``, ``1/gamma_1 + 1/gamma_2 = 1``. The film part is the EHL film of load
``w/gamma_1`` on bodies of reduced modulus ``E'/gamma_1`` (the Hertz half-width ``b`` unchanged);
the asperities carry ``2 b p_a(h)``, their pressure uniform over the Hertz width of the total
load, at the film part's separation ``h``: both parts hold the bodies at one separation. With
``gamma = gamma_1`` the film part is an exact similarity image of a film of the evaluator's own
``E'`` (the steady Reynolds-Eyring problem with the same oil, ``x`` unscaled, pressures
unchanged):

    h(w/gamma, E'/gamma; R, u_e, u_s) = gamma h(w/gamma, E'; gamma R, u_e/gamma^2, u_s/gamma),

and its traction is that of the image (the shear stress and the contact width are unchanged),
so one film function built for ``E'`` serves every share. The share is solved at each load by
a safeguarded Newton iteration on ``ln gamma``; the separation's derivative along the
solution, which gives ``K_fa = -L dw/dh`` (film and asperities together), needs the image's
change with ``gamma`` at fixed film load, taken from two film evaluations (``_slope_gamma``).
In Moes's limits that log-slope is 0 (rigid-isoviscous and piezoviscous-rigid: a rigid film
does not see ``E'``), 0.4 (elastic-isoviscous) and -0.125 (elastic-piezoviscous).

Limits (tests/test_mixed.py): with the asperities' load below ``NEGLIGIBLE_SHARE`` of ``w`` the
state is the full film; without any film (``film_load`` zero) the asperities carry ``w`` at
the separation of the rough dry contact, ``2 b p_a(h) = w``, which for the default surfaces
lies below the mean planes (``lambda`` about -2 at the nose's load): the default cam never
reaches that boundary limit while a film exists (a film's separation is positive).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from vtlib import _validate as V
from vtlib.ehl.stiffness import FILM_THICKNESS

GT_FIT = (4.4086e-5, 6.804)
"""The fit F_5/2(lambda) = 4.4086e-5 (4 - lambda)^6.804 for lambda < 4 (zero above)."""

GT_PREFACTOR = 16.0 * math.sqrt(2.0) * math.pi / 15.0
"""K' = GT_PREFACTOR (eta_s beta_s sigma)^2 sqrt(sigma/beta_s) (Greenwood & Tripp 1970)."""

NEGLIGIBLE_SHARE = 1e-6
"""Asperity load below this fraction of the load at the smooth film's separation: full film."""

LINEAR_STEP = 3e-5
"""A Newton step in ln gamma_1 below this is taken on the film image's tangent (no further
film evaluation): the separation then errs by about (n + c) LINEAR_STEP^2 of itself."""

FILM_DEFINITIONS = FILM_THICKNESS
"""The film thickness each film definition puts into the law and its load derivative (per
unit length), as fields of the film state (``vtlib.ehl.stiffness.FILM_THICKNESS``): the
film's share of the approach h_s ("separation", the default), the central film h_c
("central", the first design) or the minimum film h_min ("minimum"), named alternatives."""


def gt_integral(lam, order=2.5):
    """Gaussian integral ``F_n(lambda) = int_lambda^inf (s - lambda)^n phi(s) ds`` [-].

    Closed form ``Gamma(n + 1) exp(-lambda^2/4) D_-(n+1)(lambda) / sqrt(2 pi)`` with ``D``
    the parabolic cylinder function (``scipy.special.pbdv``); ``order`` 5/2 is Greenwood &
    Tripp's. Floats give a float, arrays an array.
    """
    from scipy.special import pbdv

    x = np.asarray(V.finite_array("lambda", lam, "-"))
    d, _ = pbdv(-(order + 1.0), x)
    out = math.gamma(order + 1.0) * np.exp(-0.25 * x * x) * d / math.sqrt(2.0 * math.pi)
    return float(out) if out.ndim == 0 else out


def gt_fit(lam):
    """The fit ``4.4086e-5 (4 - lambda)^6.804`` of ``F_5/2`` (zero for lambda >= 4) [-]."""
    x = np.asarray(V.finite_array("lambda", lam, "-"))
    out = GT_FIT[0] * np.clip(4.0 - x, 0.0, None) ** GT_FIT[1]
    return float(out) if out.ndim == 0 else out


class _GTTable:
    """``F_5/2`` and ``F_3/2`` on lambda -12..10 by cubic Hermite with the exact slopes
    (``dF_n/dlambda = -n F_n-1``); zero above 10 (F_5/2(10) = 7e-26), the closed form below
    -12. Scalar, pure Python: the load-sharing iteration calls it a few times per step."""

    LOW, HIGH, STEP = -12.0, 10.0, 0.02

    def __init__(self):
        n = int(round((self.HIGH - self.LOW) / self.STEP)) + 1
        lam = self.LOW + self.STEP * np.arange(n)
        self._f = [gt_integral(lam, k).tolist() for k in (2.5, 1.5, 0.5)]
        self._n = n

    def __call__(self, lam):
        """(F_5/2, F_3/2) at lambda."""
        if lam >= self.HIGH:
            return 0.0, 0.0
        if lam < self.LOW:
            return gt_integral(lam, 2.5), gt_integral(lam, 1.5)
        x = (lam - self.LOW) / self.STEP
        i = min(int(x), self._n - 2)
        t = x - i
        t2 = t * t
        t3 = t2 * t
        h00 = 2.0 * t3 - 3.0 * t2 + 1.0
        h10 = (t3 - 2.0 * t2 + t) * self.STEP
        h01 = -2.0 * t3 + 3.0 * t2
        h11 = (t3 - t2) * self.STEP
        f52, f32, f12 = self._f
        a = h00 * f52[i] + h01 * f52[i + 1] - 2.5 * (h10 * f32[i] + h11 * f32[i + 1])
        b = h00 * f32[i] + h01 * f32[i + 1] - 1.5 * (h10 * f12[i] + h11 * f12[i + 1])
        return a, b


_GT = None


def _gt():
    global _GT  # noqa: PLW0603 - one table per process, built on first use (0.02 s)
    if _GT is None:
        _GT = _GTTable()
    return _GT


@dataclass(frozen=True)
class Roughness:
    """The cam and tappet surfaces for the asperity contact (Greenwood & Tripp 1970).

    Attributes
    ----------
    sigma : float  [m]  composite rms roughness sqrt(Rq1^2 + Rq2^2)
    gt_group : float  [-]  K' = (16 sqrt(2) pi/15) (eta_s beta_s sigma)^2 sqrt(sigma/beta_s)
    boundary_friction : float  [-]  friction coefficient of the asperity contacts
    asperity_density : float or None  [1/m^2]  eta_s, where the group was made from it
    tip_radius : float or None  [m]  beta_s, likewise
    source : str
    """

    sigma: float
    gt_group: float
    boundary_friction: float
    asperity_density: float | None = None
    tip_radius: float | None = None
    source: str = ""

    def __post_init__(self):
        V.positive("composite roughness sigma", self.sigma, "m")
        V.positive("Greenwood-Tripp group K'", self.gt_group, "-")
        if not V.positive("boundary friction coefficient", self.boundary_friction, "-") < 1.0:
            raise ValueError(
                f"boundary friction coefficient must be < 1 [-], got {self.boundary_friction!r}"
            )

    @classmethod
    def from_asperities(cls, sigma, asperity_density, tip_radius, boundary_friction, source=""):
        """Surfaces from sigma [m], eta_s [1/m^2] and beta_s [m]; each checked > 0."""
        s = V.positive("composite roughness sigma", sigma, "m")
        eta = V.positive("asperity density", asperity_density, "1/m^2")
        beta = V.positive("asperity tip radius", tip_radius, "m")
        group = GT_PREFACTOR * (eta * beta * s) ** 2 * math.sqrt(s / beta)
        return cls(s, group, boundary_friction, eta, beta, source)

    @property
    def roughness_parameter(self):
        """eta_s beta_s sigma [-] (None where the group was given directly)."""
        if self.asperity_density is None:
            return None
        return self.asperity_density * self.tip_radius * self.sigma

    def asperity_pressure(self, separation, e_prime):
        """Nominal asperity pressure ``K' E' F_5/2(h/sigma)`` [Pa] at mean-plane separation
        h [m] (floats or arrays; the closed form of ``gt_integral``)."""
        return self.gt_group * e_prime * gt_integral(np.asarray(separation) / self.sigma)


@dataclass(frozen=True)
class SharedState:
    """The load-sharing solution at one load per length (SI, per unit length).

    Attributes
    ----------
    h : float  [m]  the common separation (the film definition's thickness of the film part)
    dh_dw : float  [m^2/N]  its derivative along the solution (film and asperities)
    dwa_dh : float  [N/m^2]  the asperities' load change along the solution, dW_a/dh
    h_c, h_min, p_max : float  [m], [m], [Pa]  the film part's central and minimum film and
        largest pressure
    film_load, asperity_load : float  [N/m]  w/gamma_1 and w/gamma_2
    gamma : float  [-]  gamma_1
    film_traction, asperity_traction : float  [N/m]  Eyring shear of the film part and
        boundary friction of the asperities, signed with the sliding velocity
    flag : str  the film state's flag, with "film share" where gamma_1 > 1
    slope_gamma : float  [-]  d ln h/d ln gamma at fixed film load (for a warm start)
    """

    h: float
    dh_dw: float
    dwa_dh: float
    h_c: float
    h_min: float
    p_max: float
    film_load: float
    asperity_load: float
    gamma: float
    film_traction: float
    asperity_traction: float
    flag: str
    slope_gamma: float = 0.0

    @property
    def asperity_share(self):
        """W_a / w [-]."""
        total = self.film_load + self.asperity_load
        return self.asperity_load / total if total > 0.0 else math.nan


class LoadSharing:
    """The load-sharing solution of a film function and rough surfaces (module docstring).

    Parameters
    ----------
    film : callable (w [N/m], R [m], u_e [m/s], u_s [m/s]) -> film state
        The EHL film for the case's E' (``vtlib.ehl.film_evaluator(...).evaluate``).
    e_prime : float  [Pa]
    roughness : Roughness
    definition : {"separation", "central", "minimum"}
        The film thickness of the law (``FILM_DEFINITIONS``).
    tol : float
        Convergence of ln gamma_1 [-]: the separation to about 3e-8 of itself, which moves
        the contact force by micronewtons.
    max_iterations : int
    """

    def __init__(self, film, e_prime, roughness, definition="separation", tol=1e-7,
                 max_iterations=40):  # fmt: skip
        V.choice("film definition", definition, tuple(FILM_DEFINITIONS))
        self.film = film
        self.e_prime = V.positive("e_prime", e_prime, "Pa")
        self.roughness = roughness
        self.definition = definition
        self._attr, self._dattr = FILM_DEFINITIONS[definition]
        self.tol = float(tol)
        self.max_iterations = int(max_iterations)
        self._gt = _gt()
        self._a = roughness.gt_group * self.e_prime
        self._mu_b = roughness.boundary_friction
        self._sigma = roughness.sigma

    def _image(self, w_f, gamma, R, u_e, u_s):
        """Film part of load w_f at share gamma: (state, h, n) with n = -d ln h/d ln w_f."""
        if gamma == 1.0:
            fs = self.film(w_f, R, u_e, u_s)
        else:
            fs = self.film(w_f, gamma * R, u_e / (gamma * gamma), u_s / gamma)
        h = getattr(fs, self._attr)
        return fs, gamma * h, -w_f * getattr(fs, self._dattr) / h

    def _asperities(self, h, b):
        """Asperity load per length 2 b p_a(h) [N/m] and its derivative in h [N/m^2]."""
        f52, f32 = self._gt(h / self._sigma)
        c = 2.0 * b * self._a
        return c * f52, -2.5 * c * f32 / self._sigma

    def _state(self, fs, w, w_f, gamma, h, dh_dw, dwa_dh, w_a, flag, slope):
        tr = fs.traction_per_length
        sign = math.copysign(1.0, tr) if tr != 0.0 else 1.0
        return SharedState(
            h=h,
            dh_dw=dh_dw,
            dwa_dh=dwa_dh,
            h_c=gamma * fs.h_c,
            h_min=gamma * fs.h_min,
            p_max=fs.p_max,
            film_load=w_f,
            asperity_load=w_a,
            gamma=gamma,
            film_traction=tr,
            asperity_traction=sign * self._mu_b * w_a,
            flag=flag,
            slope_gamma=slope,
        )

    def solve(self, w, R, u_e, u_s, x0=None, slope0=None, refresh=True):
        """The shared state at load per length w [N/m] (module docstring).

        ``x0`` (ln gamma_1 > 0) and ``slope0`` (``slope_gamma``) warm-start the iteration
        from a nearby shared state (the previous step's); without ``x0`` the smooth film is
        evaluated first and a negligible asperity load returns it. ``refresh``: take
        ``slope_gamma`` from a difference of two film evaluations at the solution (else from
        the iteration's own secant where its two last iterates are 1e-8 to 0.05 apart in
        ln gamma_1, or ``slope0``). The solution does not depend on the warm start (to
        ``tol``); its derivative ``dh_dw`` depends on ``slope_gamma`` only through the
        asperities' share (``refresh=True`` is exact to the difference's 1e-4).
        """
        b = math.sqrt(8.0 * w * R / (math.pi * self.e_prime))
        c = 0.2 if slope0 is None else slope0  # d ln h/d ln gamma at fixed w_f: 0 to 0.4
        if x0 is None or not x0 > 0.0:
            fs0, h0, n0 = self._image(w, 1.0, R, u_e, u_s)
            w_a0, _ = self._asperities(h0, b)
            if w_a0 <= NEGLIGIBLE_SHARE * w:
                return self._state(fs0, w, w, 1.0, h0, -n0 * h0 / w, 0.0, 0.0, fs0.flag, 0.0)
            x = w_a0 / w  # ln gamma_1 ~ the share where it is small
        else:
            x = x0
        lo, hi = 0.0, math.inf  # bracket on x: r(lo) > 0 > r(hi)
        prev = None
        secant = False
        for _ in range(self.max_iterations):
            gamma = math.exp(x)
            w_f = w / gamma
            fs, h, n = self._image(w_f, gamma, R, u_e, u_s)
            w_a, dwa = self._asperities(h, b)
            r = w_a - (w - w_f)
            if prev is not None and 1e-8 < abs(x - prev[0]) < 0.05:
                # the log-slope of the image in gamma at fixed total load is c + n
                c = (math.log(h / prev[1]) / (x - prev[0])) - 0.5 * (n + prev[2])
                secant = True
            prev = (x, h, n, fs, w_a, dwa)
            if r > 0.0:
                lo = x
            else:
                hi = x
            dr = dwa * h * (c + n) - w_f
            step = -r / dr if dr < 0.0 else r / w_f
            if abs(step) <= self.tol:
                break
            if abs(step) <= LINEAR_STEP and dr < 0.0:
                # the last Newton step taken on the image's tangent (its error is quadratic in
                # the step: below 1e-8 of h), without another film evaluation
                x += step
                h *= math.exp((c + n) * step)
                w_a, dwa = self._asperities(h, b)
                prev = (x, h, n, fs, w_a, dwa)
                break
            x_new = x + step
            if not (lo < x_new < hi):
                x_new = 0.5 * (lo + hi) if hi < math.inf else max(2.0 * x, lo + 1.0)
            x = x_new
        x, h, n, fs, w_a, dwa = prev
        gamma = math.exp(x)
        w_f = w / gamma
        if refresh or (not secant and slope0 is None):
            c = self._slope_gamma(w_f, gamma, R, u_e, u_s, h)
        # along the solution (module docstring): w_f + W_a(h, w) = w, h = image(w_f, w/w_f)
        ww = w_a / (2.0 * w)  # dW_a/dw at fixed h (b ~ sqrt(w))
        num = c / w - (n + c) * (1.0 - ww) / w_f
        den = 1.0 / h - (n + c) * dwa / w_f
        dh_dw = num / den
        dwa_dh = dwa + ww / dh_dw if dh_dw != 0.0 else dwa
        flag = "film share" + (f"; {fs.flag}" if fs.flag else "")
        return self._state(fs, w, w_f, gamma, h, dh_dw, dwa_dh, w_a, flag, c)

    def _slope_gamma(self, w_f, gamma, R, u_e, u_s, h):
        """d ln h/d ln gamma at fixed film load w_f, by a one-sided difference of 1e-4 in
        ln gamma (the image is smooth in gamma: its speed and sliding numbers move)."""
        e = 1e-4
        g2 = gamma * math.exp(e)
        _, h2, _ = self._image(w_f, g2, R, u_e, u_s)
        return math.log(h2 / h) / e


def stribeck_curve(sharing, load_per_length, radius, entrainment_speeds, slide_to_roll=2.0):
    """The load-sharing contact's friction against entrainment speed at one load (a
    Stribeck curve, as Gelinck & Schipper (2000) draw them for line contacts).

    Parameters
    ----------
    sharing : LoadSharing
    load_per_length : float  [N/m]
    radius : float  [m]
    entrainment_speeds : array  |u_e| [m/s]
    slide_to_roll : float  u_s/u_e [-] (2: one surface at rest, the flat tappet's face)

    Returns
    -------
    DataFrame indexed by ``u_e [m/s]``: ``friction coefficient [-]`` (film shear plus boundary
    friction over the load), its ``film`` and ``asperities`` parts, ``asperity load share
    [-]``, ``lambda [-]`` (h_min/sigma), ``h [m]`` (the common separation) and ``flag``.
    """
    w = V.positive("load_per_length", load_per_length, "N/m")
    R = V.positive("radius", radius, "m")
    speeds = V.positive_array("entrainment_speeds", entrainment_speeds, "m/s")
    rows = []
    for u in speeds:
        st = sharing.solve(w, R, float(u), slide_to_roll * float(u))
        mu_f, mu_a = abs(st.film_traction) / w, abs(st.asperity_traction) / w
        rows.append((mu_f + mu_a, mu_f, mu_a, st.asperity_share,
                     st.h_min / sharing.roughness.sigma, st.h, st.flag))  # fmt: skip
    columns = ["friction coefficient [-]", "friction coefficient, film [-]",
               "friction coefficient, asperities [-]", "asperity load share [-]", "lambda [-]",
               "h [m]", "flag"]  # fmt: skip
    return pd.DataFrame(rows, columns=columns, index=pd.Index(speeds, name="u_e [m/s]"))


__all__ = [
    "stribeck_curve",
    "FILM_DEFINITIONS",
    "GT_FIT",
    "GT_PREFACTOR",
    "NEGLIGIBLE_SHARE",
    "LoadSharing",
    "Roughness",
    "SharedState",
    "gt_fit",
    "gt_integral",
]


# ---------------------------------------------------------------- regimes

FULL_FILM_SHARE = 0.01
"""Asperity load share below which an angle is 'full film' (load-sharing law)."""

BOUNDARY_SHARE = 0.9
"""Asperity load share from which an angle is 'boundary' (load-sharing law)."""

SMOOTH_MIXED_LAMBDA = 3.0
"""lambda = h_min/sigma below which the smooth-film law calls an angle 'mixed'."""


def film_regime(reversal, lam=None, share=None):
    """The lubrication regime of a loaded, lubricated contact: 'reversal' (the film from
    squeeze alone: the quasi-steady law is invalid), then by the asperities' load ``share``
    (boundary >= ``BOUNDARY_SHARE``, mixed >= ``FULL_FILM_SHARE``, else full film) or, without
    a load-sharing state, by ``lam`` = h_min/sigma (mixed below ``SMOOTH_MIXED_LAMBDA``)."""
    if reversal:
        return "reversal"
    if share is not None:
        if share >= BOUNDARY_SHARE:
            return "boundary"
        return "mixed" if share >= FULL_FILM_SHARE else "full film"
    return "mixed" if lam < SMOOTH_MIXED_LAMBDA else "full film"
