"""The cam-tappet force law inside a Newmark step (docs/model.md sections 5 and 5.1-5.4).

The surfaces' rigid approach ``delta = s(theta) - z_1`` is taken up by the bulk (dry)
contact and given back by the lubricated separation of the bodies:

    delta = delta_d(F) - h(F, theta),

``h`` the film definition's thickness: ``"separation"`` (default) the film's share of the
approach ``h_s``, the separation of points remote from the contact that the film adds over
the dry contact at the same load (section 5.1); ``"central"`` the central film ``h_c`` (the
first design, kept as a named alternative). With rough surfaces (``roughness``) the load is
shared between the film and the asperities at one separation (``vtlib.ehl.mixed``, section
5.2): ``h`` is that common separation and ``K_fa = -dF/dh`` along the sharing solution is the
film and the asperities together, a parallel pair. The tangent of the law is the series
stiffness ``K_c = [1/K_d + 1/K_fa]^-1``, ``K_d = dF/d delta_d``; without asperities
``K_fa = K_oil``. Without the film (DryLaw) the law is ``delta = delta_d(F)`` for
``delta > 0`` and ``F = 0`` otherwise.

Inside a step the Newmark condensation gives the approach as an affine function of the force
on the tappet, ``delta = a - w F_tappet`` and ``delta' = d0 + (2/dt) delta``; the contact force
is the static law's force plus a dashpot ``c delta'`` (``c = beta K_c`` of the previous step)
and never pulls: ``F = max(0, F_e + c delta')``. The force on the tappet is the contact force
less the bore friction, ``F_tappet = (1 - kappa tanh(v/v_s)) F`` (``vtlib.dynamics.friction``,
``kappa`` from the previous step's traction coefficient and this step's contact offset, ``v``
the tappet's velocity taken as the cam's lift rate: they differ by the approach rate, of order
mm/s, while in contact, and out of contact the bore carries no friction); so the step solves
the law with ``w (1 - kappa tanh(v/v_s))`` in place of ``w``. The law is solved for ``F_e`` by
Newton's method on

    r(F_e) = delta(F_e) (1 + 2 w c/dt) + w F_e + w c d0 - a = 0,

with ``dr/dF_e = (1 + 2 w c/dt)/K_c + w`` (the paper's iteration contact force -> EHL ->
K_oil -> K_c -> contact force), bracketed so that it cannot diverge; converged when the
Newton correction is below ``rtol * max(F_e, force_scale)``. With the film the unknown is
``ln F_e`` (the film carries some load at any gap, so F_e > 0).

The film per step. The film state (and the load sharing) is solved at the first force the
step's Newton iteration tries and carried to the next iterations by its local power law,
``h(F) = h_0 (F/F_0)^-n_0`` with ``n_0 = -F_0 h'(F_0)/h_0`` (exact for a power law, as the
rigid-isoviscous film's ``n = 1``), its tangent ``-n_0 h/F``, the tractions as coefficients
of the load; it is solved again wherever the force moves by more than ``expand_rtol`` (1e-3)
from ``F_0``, and on every new step. Measured over the 2000 r/min cycle against the law solved
exactly at every iteration (docs/numerics.md): ``h`` within 5e-7, ``K_c`` within 7e-4, the
approach as a force within 4e-6 of the force, far below the film's own accuracy; it halves
the film evaluations per step.

Squeeze-film damping. The quasi-steady film has no squeeze term: at light load it is a soft
spring (rigid-isoviscous h ~ 1/w) without damping. The law adds the squeeze dashpot of a
rigid cylinder approaching a plane through an isoviscous film
(``vtlib.ehl.reference.rigid_squeeze_film_damping``),

    c_sq = L 3 sqrt(2) pi eta0 R^(3/2) / h_c^(3/2) * K_d / (K_d + K_fa),

with h_c, K_fa, K_d of the step's own film: FilmLaw.solve iterates the coefficient, starting
from the previous step's, to ``squeeze_rtol`` = 1e-3 of the total dashpot in at most
``squeeze_max_iterations`` = 20 solves, and flags the step unconverged otherwise. It acts on
the rate of the rigid approach delta' only while the surfaces approach (delta' > 0: the
film thins); a separating film cavitates and the dashpot does not pull. The separation's
rate is taken as its share of the approach rate, ``-h' = delta' K_d/(K_d + K_fa)`` (the
series split of the tangent compliances). The change of the quasi-steady film with the cam
angle at constant load is not counted as squeeze. The sign of delta' at the solution does not
depend on c (at delta' = 0 the dashpots carry nothing), so the law is solved with the dashpot
of the last step's side and again with the other one if the surfaces turn out to be on the
other side.

The entrainment reversal (section 5.3). The quasi-steady film needs the oil to cross the
contact, in the transit time ``b/|u_e|``, faster than the entrainment itself changes, in
``|u_e / (du_e/dt)|``; where ``u_e^2 < reversal_transit b |du_e/dt|`` (``REVERSAL_TRANSIT`` = 1;
``b`` the Hertz half-width, ``du_e/dt`` from the cam's kinematics) it does not, and the film
comes from squeeze alone. The window so defined spans the same cam angles at any cam speed
(``u_e`` and ``sqrt(b du_e/dt)`` both scale with it). There the film's thickness follows the
rigid squeeze film of the dashpot above, the load it carries
``w_f = 3 sqrt(2) pi eta0 R^(3/2) V / h^(3/2)`` at its own rate of thinning ``V = -dh/dt``,
which over a step of constant load integrates exactly to
``h^(-1/2) = h_0^(-1/2) + w_f dt / (2 * 3 sqrt(2) pi eta0 R^(3/2))`` from the previous step's
separation ``h_0`` (the approach velocity the dynamics knows, not a direct EHL solve per
step); the asperities carry the rest at that separation. A separating film (a load the
asperities alone can hold) carries nothing. Where the wedge's quasi-steady film at the actual
``|u_e|`` (not floored: the evaluator's floor is ``REVERSAL_FLOOR`` with the reversal on) is
the thicker, it holds the bodies apart instead: the film grows back as ``u_e`` does, and is
continuous at both edges of the window. The squeeze dashpot is off there (its physics is
in that film), the angles are flagged ``reversal``, and the film is rigid and isoviscous: a
lower bound (the piezoviscous squeeze of the direct solver carries far more, docs/model.md
section 5.3).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from vtlib.dynamics.newmark import CamSolution
from vtlib.ehl.mixed import (
    FILM_DEFINITIONS,
    NEGLIGIBLE_SHARE,
    LoadSharing,
    film_regime,
)
from vtlib.ehl.reference import SQUEEZE_CYLINDER_COEFFICIENT

REVERSAL_TRANSIT = 1.0
"""The reversal: where the film's transit time b/|u_e| exceeds this multiple of the time
|u_e / (du_e/dt)| over which u_e changes by itself, i.e. u_e^2 < REVERSAL_TRANSIT b |du_e/dt|
(module docstring)."""

REVERSAL_FLOOR = 1e-3
"""The EHL evaluator's entrainment floor [m/s] with the reversal on: the window's wedge film
is the quasi-steady film at the actual |u_e| (below the table's speed range the evaluator
continues with Moes's formula, flagged clamped), floored only within 1 mm/s of zero."""

EXPAND_RTOL = 1e-3
"""Relative force change over which the step's film state is carried by its tangent."""

SLOPE_REFRESH = 16
"""Load-sharing solves between two evaluations of the film image's slope in gamma_1."""


class FilmInfo(NamedTuple):
    """The film state of one step (SI; per step in ``SimulationResult``'s frame).

    The first seven fields keep the order the integrator's callers index by.
    """

    h_c: float  # central film of the (shared) state [m]
    h_min: float  # minimum film [m]
    p_max: float  # largest film pressure [Pa]
    traction_per_length: float  # film shear + boundary friction [N/m], signed with u_s
    K_oil: float  # the film's part of K_fa: -L dw_film/dh along the solution [N/m]
    K_d: float  # bulk (dry) stiffness dF/d delta_d [N/m]
    flag: str
    h: float = math.nan  # the law's film thickness (the definition's; the common separation)
    K_fa: float = math.nan  # film and asperities together, -dF/dh [N/m]
    K_asp: float = 0.0  # the asperities' part of K_fa [N/m]
    asperity_share: float = 0.0  # W_a / w [-]
    film_traction_per_length: float = 0.0  # [N/m]
    asperity_traction_per_length: float = 0.0  # [N/m]
    reversal: bool = False  # the film from squeeze alone (|u_e| below the reversal speed)
    x: float = 0.0  # ln gamma_1 of the sharing (a warm start for the next step)
    slope: float | None = None  # d ln h/d ln gamma_1 at fixed film load (likewise)
    contact_force: float = math.nan  # set by solve: the contact force [N]
    bore_friction: float = 0.0  # set by solve: axial bore friction on the tappet [N]
    bore_reaction: float = 0.0  # set by solve: |N_1| + |N_2| [N]


def _with(sol, iterations, converged):
    """``sol`` with the iteration count and convergence of the whole squeeze iteration."""
    return CamSolution(sol.force, sol.elastic_force, sol.approach, sol.stiffness, sol.mode,
                       iterations, converged, sol.info)  # fmt: skip


def _bore_factor(bore, info, kin, width):
    """(1 - kappa tanh(v/v_s), kappa) of the step: kin = (R, u_e, u_s, e, v), info the
    previous step's film state (its traction coefficient)."""
    if bore is None or len(kin) < 5 or info is None:
        return 1.0, 0.0
    force = info.contact_force if isinstance(info, FilmInfo) else math.nan
    if not force > 0.0:
        return 1.0, 0.0
    mu_t = abs(info.traction_per_length) * width / force
    kappa = bore.factor(mu_t, kin[3])
    return 1.0 - kappa * math.tanh(kin[4] / bore.smoothing_velocity), kappa


def _finish(sol, info, bore, factor, kappa):
    """The step's solution with the force on the tappet and the recorded friction: the
    tractions are the state's coefficients times the contact force (the dashpots' share of
    the force included)."""
    applied = sol.force
    if info is not None:
        reaction = kappa / bore.friction_coefficient * applied if kappa > 0.0 else 0.0
        k = applied / sol.elastic_force if sol.elastic_force > 0.0 else 1.0
        info = info._replace(
            contact_force=applied,
            bore_friction=(factor - 1.0) * applied,
            bore_reaction=reaction,
            traction_per_length=k * info.traction_per_length,
            film_traction_per_length=k * info.film_traction_per_length,
            asperity_traction_per_length=k * info.asperity_traction_per_length,
        )
    return CamSolution(factor * applied, sol.elastic_force, sol.approach, sol.stiffness,
                       sol.mode, sol.iterations, sol.converged, info)  # fmt: skip


class DryLaw:
    """Dry cam-tappet contact: ``delta = delta_d(F)`` for delta > 0, else no force.

    Parameters
    ----------
    approach : callable (force [N], radius [m], width [m]) -> (delta_d [m], K_d [N/m])
        The dry contact law (``vtlib.contact.dry_contact_table(...).approach``).
    width : float
        Cam width [m].
    rtol : float
        Relative tolerance on the force.
    force_scale : float
        Force [N] below which the tolerance is absolute (``rtol * force_scale``).
    max_iterations : int
    traction_coefficient : float
        Friction coefficient of the dry contact [-] (the surfaces' boundary friction): its
        traction enters the bore friction and the camshaft torque. 0: frictionless.
    bore : vtlib.dynamics.friction.TappetBore or None
        The tappet's bore friction (None: off).
    """

    oil_film = False

    def __init__(self, approach, width, rtol=1e-7, force_scale=1.0, max_iterations=60,
                 traction_coefficient=0.0, bore=None):  # fmt: skip
        self.approach = approach
        self.width = float(width)
        self.rtol = float(rtol)
        self.force_scale = float(force_scale)
        self.max_iterations = int(max_iterations)
        self.traction_coefficient = float(traction_coefficient)
        self.bore = bore
        self._prev_info = None

    def squeeze_damping(self, info, kin):
        """No squeeze film: 0. Keeps the previous step's state for the bore friction."""
        self._prev_info = info
        return 0.0

    def solve(self, a, w, d0, dt, c, guess, kin, c_squeeze=0.0):
        factor, kappa = _bore_factor(self.bore, self._prev_info, kin, self.width)
        sol = self._solve(a, w * factor, d0, dt, c, guess, kin)
        info = None
        if sol.mode in ("closed", "pinned", "clipped"):
            F = sol.elastic_force if sol.elastic_force > 0.0 else sol.force
            tr = self.traction_coefficient * F / self.width  # per elastic force (_finish)
            info = FilmInfo(
                math.nan, math.nan, math.nan, tr, math.nan, sol.stiffness, "dry", K_fa=math.inf,
                asperity_share=1.0, asperity_traction_per_length=tr,
            )  # fmt: skip
        return _finish(sol, info, self.bore, factor, kappa)

    def _solve(self, a, w, d0, dt, c, guess, kin):
        radius = kin[0]
        if a <= 0.0:
            return CamSolution(0.0, 0.0, a, 0.0, "open", 0, True, None)
        q = 1.0 + 2.0 * w * c / dt
        r0 = w * c * d0 - a
        if r0 >= 0.0:
            # the closing dashpot alone would push the tappet back past contact: held at delta = 0
            return CamSolution(a / w, 0.0, 0.0, 0.0, "pinned", 0, True, None)
        lo, hi = 0.0, (a - w * c * d0) / w
        F = min(max(guess, 0.0), hi)
        if F <= 0.0:
            F = 0.5 * hi
        tol = self.rtol * self.force_scale
        converged = False
        it = 0
        K = 0.0
        delta = 0.0
        for it in range(1, self.max_iterations + 1):  # noqa: B007
            delta, K = self.approach(F, radius, self.width)
            r = delta * q + w * F + r0
            if r > 0.0:
                hi = F
            else:
                lo = F
            dr = q / K + w
            step = -r / dr
            if abs(step) <= max(tol, self.rtol * F):
                converged = True  # F, delta and K stay those of the last evaluation
                break
            F_new = F + step
            if not (lo <= F_new <= hi):
                F_new = 0.5 * (lo + hi)
            F = max(F_new, 1e-12 * hi)
        applied = F + c * (d0 + 2.0 * delta / dt)
        if applied < 0.0:
            return CamSolution(0.0, F, a, K, "clipped", it, converged, None)
        return CamSolution(applied, F, a - w * applied, K, "closed", it, converged, None)


class _Part(NamedTuple):
    """The film part of the law at one force: the state and its tangent (per force)."""

    kin: tuple
    force: float
    h: float
    dh_dF: float
    info: FilmInfo


class FilmLaw:
    """Lubricated cam-tappet contact: ``delta = delta_d(F) - h(F, theta)`` (module docstring).

    Parameters
    ----------
    approach : callable (force [N], radius [m], width [m]) -> (delta_d [m], K_d [N/m])
    film : callable (load_per_length [N/m], radius [m], u_e [m/s], u_s [m/s]) -> film state
        The EHL evaluator (``vtlib.ehl.film_evaluator(...).evaluate``) or a direct solver with
        the same return fields (h_c, dh_c_dw, h_min, p_max, traction_per_length, flag, and
        h_s, dh_s_dw for the "separation" definition).
    width : float
        Cam width [m].
    rtol, force_scale, max_iterations : as for DryLaw.
    min_force : float
        Smallest elastic force [N] tried; at larger gaps the film's force is taken as this.
    eta0 : float or None
        Oil viscosity [Pa s] of the squeeze film (dashpot and reversal); None: no squeeze
        (the quasi-steady film alone, the reversal off).
    definition : {"separation", "central", "minimum"}
        The film thickness of the law (``vtlib.ehl.stiffness.FILM_THICKNESS``).
    roughness : vtlib.ehl.mixed.Roughness or None
        The surfaces for the load sharing (None: the smooth-film law).
    e_prime : float or None
        Reduced modulus [Pa] of the film function (needed with ``roughness``).
    reversal_transit : float or None
        The reversal criterion's ratio (module docstring; None: the quasi-steady film
        everywhere, the evaluator's floor flagged). Needs ``e_prime`` and a kinematics tuple
        with du_e/dt (``kin[5]``).
    bore : vtlib.dynamics.friction.TappetBore or None
        The tappet's bore friction (None: off).
    expand_rtol : float
        Relative force change over which the step's film state is carried by its tangent.
    """

    oil_film = True

    def __init__(
        self,
        approach,
        film,
        width,
        rtol=1e-7,
        force_scale=1.0,
        max_iterations=60,
        min_force=1e-6,
        eta0=None,
        squeeze_rtol=1e-3,
        squeeze_max_iterations=20,
        *,
        definition="separation",
        roughness=None,
        e_prime=None,
        reversal_transit=REVERSAL_TRANSIT,
        bore=None,
        expand_rtol=EXPAND_RTOL,
    ):
        if definition not in FILM_DEFINITIONS:
            raise ValueError(
                f"film definition must be one of {sorted(FILM_DEFINITIONS)}, got {definition!r}"
            )
        self.approach = approach
        self.eta0 = None if eta0 is None else float(eta0)
        self._separating = False  # side of the last step (which dashpot to try first)
        self._squeeze_factor = (
            0.0 if eta0 is None else SQUEEZE_CYLINDER_COEFFICIENT * float(eta0) * float(width)
        )
        self.film = film
        self.width = float(width)
        self.rtol = float(rtol)
        self.force_scale = float(force_scale)
        self.max_iterations = int(max_iterations)
        self.min_force = float(min_force)
        self.squeeze_rtol = float(squeeze_rtol)
        self.squeeze_max_iterations = int(squeeze_max_iterations)
        self.definition = definition
        self._attr, self._dattr = FILM_DEFINITIONS[definition]
        self.roughness = roughness
        self.sharing = None
        if roughness is not None:
            if e_prime is None:
                raise ValueError("FilmLaw with roughness needs e_prime [Pa] of the film")
            self.sharing = LoadSharing(film, e_prime, roughness, definition)
        self.e_prime = None if e_prime is None else float(e_prime)
        self.reversal_transit = (
            None
            if reversal_transit is None or eta0 is None or e_prime is None
            else float(reversal_transit)
        )
        self.bore = bore
        self.expand_rtol = float(expand_rtol)
        self._part = None  # the step's film state (module docstring)
        # (ln gamma_1 of the last and the step before, slope, its age in solves, last kin)
        self._warm = (0.0, 0.0, None, 0, None)
        self._prev_info = None  # the previous step's film state
        self._dt = None  # the step's length [s] (the reversal's squeeze film)
        self._step_reversal = None  # the step in the reversal window (decided once per step)

    # ------------------------------------------------------------ the film part
    def _film_part(self, F, kin):
        """The film part at force F [N] (exact): its separation, tangent and state."""
        reversal = self._step_reversal
        if reversal is None:
            reversal = self._in_reversal(F, kin)
        if not reversal:
            return self._quasi_steady_part(F, kin)
        squeezed = self._reversal_part(F, kin)
        if squeezed is None:
            return self._quasi_steady_part(F, kin)
        # the wedge rebuilds the film as u_e grows again: where its quasi-steady film (not
        # floored) is the thicker, it holds the bodies apart, and the film is continuous at
        # the window's exit
        wedge = self._quasi_steady_part(F, kin)
        if "entrainment floor" in wedge.info.flag or wedge.h < squeezed.h:
            return squeezed
        flag = "; ".join(
            f for f in ("reversal: the wedge's film, above the squeeze film", wedge.info.flag) if f
        )
        return wedge._replace(info=wedge.info._replace(reversal=True, flag=flag))

    def _quasi_steady_part(self, F, kin):
        """The quasi-steady film part at force F [N]: the film, or the load sharing."""
        L = self.width
        w = F / L
        R, u_e, u_s = kin[0], kin[1], kin[2]
        if self.sharing is None:
            fs = self.film(w, R, u_e, u_s)
            h = getattr(fs, self._attr)
            dh_dw = getattr(fs, self._dattr)
            K_fa = -L / dh_dw if dh_dw != 0.0 else math.inf
            tr = fs.traction_per_length
            info = FilmInfo(
                fs.h_c, fs.h_min, fs.p_max, tr, K_fa, math.nan, fs.flag, h, K_fa, 0.0, 0.0,
                tr, 0.0,
            )  # fmt: skip
            return _Part(kin, F, h, dh_dw / L, info)
        # warm start: ln gamma_1 extrapolated from the last two steps' solutions, the slope of
        # the film image in gamma kept from the last solve and refreshed every
        # SLOPE_REFRESH solves (and on a cold start)
        x1, x2, slope0, age, kin1 = self._warm
        x0 = (2.0 * x1 - x2 if x2 > 0.0 else x1) if kin != kin1 else x1
        refresh = slope0 is None or age >= SLOPE_REFRESH or not x0 > 0.0
        st = self.sharing.solve(w, R, u_e, u_s, x0, slope0, refresh)
        K_fa = -L / st.dh_dw if st.dh_dw != 0.0 else math.inf
        K_asp = -L * st.dwa_dh
        share = st.asperity_share
        tr = st.film_traction + st.asperity_traction
        info = FilmInfo(
            st.h_c, st.h_min, st.p_max, tr, K_fa - K_asp, math.nan, st.flag, st.h, K_fa, K_asp,
            share, st.film_traction, st.asperity_traction, False, math.log(st.gamma),
            st.slope_gamma,
        )  # fmt: skip
        x = math.log(st.gamma)
        if x > 0.0 and st.asperity_share > NEGLIGIBLE_SHARE:
            age = 0 if refresh else age + 1
            self._warm = (x, x1 if kin != kin1 else x2, st.slope_gamma, age, kin)
        else:
            self._warm = (0.0, 0.0, None, 0, kin)  # full film: the next solve starts cold
        return _Part(kin, F, st.h, st.dh_dw / L, info)

    def _edge_speed(self, F, kin):
        """sqrt(reversal_transit b |du_e/dt|) [m/s]: |u_e| at the reversal window's edge."""
        b = math.sqrt(8.0 * F / self.width * kin[0] / (math.pi * self.e_prime))
        return math.sqrt(self.reversal_transit * b * abs(kin[5]))

    def _in_reversal(self, F, kin):
        """Whether the step lies in the reversal window (module docstring)."""
        if self.reversal_transit is None or len(kin) < 6 or not F > 0.0:
            return False
        return abs(kin[1]) < self._edge_speed(F, kin)

    def _reversal_part(self, F, kin):
        """The squeeze film of the reversal (module docstring), or None without a history."""
        prev, dt = self._prev_info, self._dt
        if prev is None or dt is None or not prev.h > 0.0:
            return None
        L = self.width
        w = F / L
        R = kin[0]
        k_sq = self._squeeze_factor / L * R**1.5  # w_f = k_sq V / h^1.5 [N/m]
        h0 = prev.h
        sharing = self.sharing
        b = math.sqrt(8.0 * w * R / (math.pi * sharing.e_prime)) if sharing is not None else 0.0

        def asperities(h):
            return sharing._asperities(h, b) if sharing is not None else (0.0, 0.0)

        w_a0, _ = asperities(h0)
        if w_a0 >= w:
            # the asperities alone hold the load at or above the film's separation: the film
            # cavitates and carries nothing; the separation is the rough contact's
            h = h0
            for _ in range(60):
                w_a, dwa = asperities(h)
                step = (w_a - w) / dwa
                h -= step
                if abs(step) <= 1e-12 * max(abs(h), sharing.roughness.sigma):
                    break
            w_a, dwa = asperities(h)
            dh_dw = (1.0 - w_a / (2.0 * w)) / dwa
            w_f = 0.0
        else:
            # h^-1/2 = h0^-1/2 + (w - W_a(h)) dt/(2 k_sq), solved for h in (0, h0)
            g0 = h0**-0.5
            lo, hi = 0.0, h0
            h = h0
            for _ in range(80):
                w_a, dwa = asperities(h)
                q = g0 + (w - w_a) * dt / (2.0 * k_sq)
                r = h - q**-2
                if r > 0.0:
                    hi = h
                else:
                    lo = h
                dr = 1.0 - 2.0 * q**-3 * dwa * dt / (2.0 * k_sq)
                step = -r / dr
                h_new = h + step
                if not (lo < h_new < hi):
                    h_new = 0.5 * (lo + hi)
                if abs(h_new - h) <= 1e-13 * h0:
                    h = h_new
                    break
                h = h_new
            w_a, dwa = asperities(h)
            q = g0 + (w - w_a) * dt / (2.0 * k_sq)
            # g(h, w) = h - q^-2 = 0: dh/dw = (dg/dw) / -(dg/dh)
            dq_dw = (1.0 - w_a / (2.0 * w)) * dt / (2.0 * k_sq)
            dq_dh = -dwa * dt / (2.0 * k_sq)
            dh_dw = (-2.0 * q**-3 * dq_dw) / (1.0 - 2.0 * q**-3 * dq_dh)
            w_f = w - w_a
        K_fa = -L / dh_dw if dh_dw != 0.0 else math.inf
        dwa_dh = dwa + (w_a / (2.0 * w)) / dh_dw if dh_dw != 0.0 else dwa
        K_asp = -L * dwa_dh
        mu_b = sharing.roughness.boundary_friction if sharing is not None else 0.0
        # the film's shear: the quasi-steady traction coefficient at the window's edge speed
        u_edge = math.copysign(self._edge_speed(F, kin), kin[1])
        fs = self.film(max(w_f, 1e-9 * w), R, u_edge, kin[2])
        mu_f = abs(fs.traction_per_length) / max(w_f, 1e-9 * w)
        sign = 1.0 if kin[2] >= 0.0 else -1.0
        tr_f = sign * mu_f * w_f
        tr_a = sign * mu_b * w_a
        info = FilmInfo(
            h, h, math.nan, tr_f + tr_a, K_fa - K_asp, math.nan,
            "reversal: squeeze film (u_e^2 < b |du_e/dt|)", h, K_fa, K_asp,
            w_a / w, tr_f, tr_a, True,
        )  # fmt: skip
        return _Part(kin, F, h, dh_dw / L, info)

    def _part_at(self, F, kin):
        """The step's film part, solved again where F leaves its expansion range."""
        p = self._part
        if (
            p is None
            or p.kin != kin
            or abs(F - p.force) > self.expand_rtol * p.force
            or (self._step_reversal is not None and p.info.reversal != self._step_reversal)
        ):
            p = self._part = self._film_part(F, kin)
        return p

    def law(self, F, kin):
        """Approach [m], tangent K_c [N/m] and recorded film state at elastic force F [N]."""
        delta, K_c, p, K_d, h, K_fa = self._law(F, kin)
        return delta, K_c, self._info(F, p, K_d, h, K_fa)

    def _law(self, F, kin):
        """(approach, K_c, film part, K_d, h, K_fa) at F: the Newton iteration's evaluation,
        the film state recorded only for its last (``_info``)."""
        p = self._part_at(F, kin)
        delta_d, K_d = self.approach(F, kin[0], self.width)
        if F == p.force:
            h, K_fa = p.h, p.info.K_fa
        else:
            # the film's local power law h0 (F/F0)^-n0 about the step's film state (exact in
            # the rigid-isoviscous limit, n0 = 1), its tangent -n0 h/F
            n0 = -p.force * p.dh_dF / p.h
            h = p.h * (F / p.force) ** -n0
            K_fa = F / (n0 * h) if n0 != 0.0 else math.inf
        compliance = 1.0 / K_d + 1.0 / K_fa
        if not compliance > 0.0:
            # a film that thickens with load faster than the dry contact gives: the law is not
            # monotonic there; Newton falls back on the dry tangent (the bracket keeps it safe)
            compliance = 1.0 / K_d
        return delta_d - h, 1.0 / compliance, p, K_d, h, K_fa

    @staticmethod
    def _info(F, p, K_d, h, K_fa):
        """The film state at F from the step's film part (the tractions as coefficients of
        the state's load)."""
        info = p.info
        if F == p.force:
            return info._replace(K_d=K_d)
        k = F / p.force
        return info._replace(
            K_d=K_d, h=h, K_fa=K_fa, K_oil=K_fa - info.K_asp,
            traction_per_length=k * info.traction_per_length,
            film_traction_per_length=k * info.film_traction_per_length,
            asperity_traction_per_length=k * info.asperity_traction_per_length,
        )  # fmt: skip

    def squeeze_damping(self, info, kin):
        """Squeeze-film dashpot [N s/m] of the film state ``info`` (module docstring):
        ``L 3 sqrt(2) pi eta0 R^1.5 / h_c^1.5`` times the separation's share
        ``K_d/(K_d + K_fa)`` of the approach; 0 without a viscosity or a film state, and at
        the reversal (the squeeze is in the film there). The integrator calls it once per
        step with the previous step's state, which the law keeps (the reversal's history)."""
        self._prev_info = info if isinstance(info, FilmInfo) else None
        if self._squeeze_factor == 0.0 or info is None:
            return 0.0
        if self.reversal_transit is not None and len(kin) > 5 and isinstance(info, FilmInfo):
            if info.reversal or self._in_reversal(info.contact_force, kin):
                return 0.0
        h_c, K_d = info[0], info[5]
        K_fa = info[8] if len(info) > 8 else info[4]
        if not (h_c > 0.0 and K_d > 0.0):
            return 0.0
        if not (0.0 < K_fa < math.inf):
            # a film that thickens with load (K_fa <= 0): the law takes it as rigid there (its
            # tangent falls back on K_d), so it takes no share of the approach
            return 0.0
        share = K_d / (K_d + K_fa)
        return self._squeeze_factor * (kin[0] / h_c) ** 1.5 * share

    # ------------------------------------------------------------ the step
    def _elastic(self, a, w, d0, dt, c, guess, kin):
        """Newton on the static law with dashpot c: (F_e, delta, K_c, info, it, converged)."""
        q = 1.0 + 2.0 * w * c / dt
        r0 = w * c * d0 - a
        F_min = self.min_force
        x = math.log(max(guess, F_min))
        x_lo, x_hi = -math.inf, math.inf
        tol = self.rtol * self.force_scale
        converged = False
        it = 0
        for it in range(1, self.max_iterations + 1):  # noqa: B007
            F = math.exp(x)
            delta, K_c, *state = self._law(F, kin)
            r = delta * q + w * F + r0
            if r > 0.0:
                x_hi = x
            else:
                x_lo = x
                if F <= F_min:
                    converged = True  # gap beyond the smallest force tried
                    break
            dr_dx = F * (q / K_c + w)
            step = -r / dr_dx
            if abs(step) * F <= max(tol, self.rtol * F):
                converged = True  # F and the film state stay those of the last evaluation
                break
            step = max(-3.0, min(3.0, step))
            x_new = x + step
            if not (x_lo <= x_new <= x_hi):
                if math.isfinite(x_lo) and math.isfinite(x_hi):
                    x_new = 0.5 * (x_lo + x_hi)
                elif math.isfinite(x_lo):
                    x_new = x_lo + 3.0
                else:
                    x_new = x_hi - 3.0
            x = max(x_new, math.log(F_min))
        return F, delta, K_c, self._info(F, *state), it, converged

    def solve(self, a, w, d0, dt, c, guess, kin, c_squeeze=0.0):
        """Solve the step with the squeeze dashpot of the step's own film (module docstring).

        ``c_squeeze`` [N s/m] (the previous step's dashpot) is the first estimate. The
        consistent dashpot is the root of ``phi(c) - c``, with ``phi(c)`` the dashpot of the
        film solved with dashpot ``c``; ``phi`` falls as ``c`` grows (a stiffer dashpot leaves
        a thicker film), so each evaluation brackets the root between ``c`` and ``phi(c)``.
        Secant steps on ``ln c`` inside the bracket (bisection where they leave it), at most
        ``squeeze_max_iterations`` solves, converged when ``|phi(c) - c| <= squeeze_rtol *
        max(c, phi(c))``; otherwise the solution is returned with ``converged`` False (counted
        in ``SimulationResult.unconverged_steps``). Separating surfaces carry no squeeze force:
        nothing to iterate. The returned force is the force on the tappet (the contact force
        less the bore friction); the contact force is ``info.contact_force``.
        """
        if self.reversal_transit is not None and dt != self._dt:
            self._part = None  # the reversal's squeeze film depends on the step's length
        self._dt = dt
        # the window is decided once per step, at the force the step starts from (its edge
        # moves with the load: a law switching inside the Newton iteration would not converge)
        self._step_reversal = self._in_reversal(max(guess, self.min_force), kin)
        factor, kappa = _bore_factor(self.bore, self._prev_info, kin, self.width)
        try:
            sol = self._solve_squeeze(a, w * factor, d0, dt, c, guess, kin, c_squeeze)
        finally:
            self._step_reversal = None
        return _finish(sol, sol.info, self.bore, factor, kappa)

    def _solve_squeeze(self, a, w, d0, dt, c, guess, kin, c_squeeze):
        if self._squeeze_factor == 0.0:
            return self._solve_at(a, w, d0, dt, c, guess, kin, 0.0)
        c_k = max(float(c_squeeze), 0.0)
        lo, hi = 0.0, math.inf  # the root lies in [lo, hi] (signs of phi(c) - c seen)
        prev = None  # (ln c, ln phi - ln c) of the last evaluation with c, phi > 0
        it_total = 0
        sol = None
        for _ in range(self.squeeze_max_iterations):
            sol = self._solve_at(a, w, d0, dt, c, guess, kin, c_k)
            it_total += sol.iterations
            guess = sol.elastic_force
            if self._separating:
                return _with(sol, it_total, sol.converged)
            phi = self.squeeze_damping_of(sol.info, kin)
            tol = self.squeeze_rtol * (c + max(c_k, phi))  # on the total dashpot
            if abs(phi - c_k) <= tol:
                return _with(sol, it_total, sol.converged)
            if phi > c_k:
                lo = c_k
            else:
                hi = c_k
            if hi - lo <= tol:
                # phi jumps across c (the film's K_fa changes sign there): c is the limit
                return _with(sol, it_total, sol.converged)
            c_next = phi  # fixed-point step
            if c_k > 0.0 and phi > 0.0:
                g = math.log(phi / c_k)
                if prev is not None and g != prev[1]:
                    u = math.log(c_k)
                    u_next = u - g * (u - prev[0]) / (g - prev[1])
                    c_next = math.exp(max(-700.0, min(700.0, u_next)))
                prev = (math.log(c_k), g)
            if not (lo < c_next < hi) and not (c_next == 0.0 == lo):
                c_next = (math.sqrt(lo * hi) if lo > 0.0 else 0.5 * hi) if hi < math.inf else phi
            c_k = c_next
        return _with(sol, it_total, False)

    def squeeze_damping_of(self, info, kin):
        """The dashpot of a film state within the step (``squeeze_damping`` without keeping
        the state as the step's history)."""
        keep = self._prev_info
        try:
            return self.squeeze_damping(info, kin)
        finally:
            self._prev_info = keep

    def _solve_at(self, a, w, d0, dt, c, guess, kin, c_squeeze=0.0):
        """The step with a given squeeze dashpot c_squeeze [N s/m] (on approach only)."""
        # the side (approach or separation) of the last step is tried first: it rarely changes,
        # and either order gives the same solution (the sign of delta' does not depend on c)
        first = c if (self._separating and c_squeeze > 0.0) else c + c_squeeze
        F, delta, K_c, info, it, converged = self._elastic(a, w, d0, dt, first, guess, kin)
        rate = d0 + 2.0 * delta / dt
        c_total = first
        if c_squeeze > 0.0 and (rate < 0.0) != (first == c):
            # wrong side: approaching with the squeeze dashpot, or the film cavitates (none)
            c_total = c if rate < 0.0 else c + c_squeeze
            F, delta, K_c, info, it2, converged = self._elastic(a, w, d0, dt, c_total, F, kin)
            it += it2
            rate = d0 + 2.0 * delta / dt
        self._separating = rate < 0.0
        applied = F + c_total * rate
        if applied < 0.0:
            return CamSolution(0.0, F, a, K_c, "clipped", it, converged, info)
        return CamSolution(applied, F, a - w * applied, K_c, "closed", it, converged, info)


# ---------------------------------------------------------------- the frame's columns

STIFF_FILM_RATIO = 10.0
"""K_fa above this multiple of K_d: the film is much stiffer than the dry contact, K_c within
9 % of K_d, and its stiffness is not informative ('stiff film')."""


def stiff_film(k_fa, k_d):
    """The ``stiff film`` flag: K_fa above ``STIFF_FILM_RATIO`` K_d (arrays [N/m]); False where
    either is missing."""
    import numpy as np

    k_fa, k_d = np.asarray(k_fa, dtype=float), np.asarray(k_d, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.isfinite(k_fa) & np.isfinite(k_d) & (k_fa > STIFF_FILM_RATIO * k_d)


REGIMES = ("separated", "dry", "reversal", "boundary", "mixed", "full film")
"""The values of the frame's ``regime`` column, in the order they are decided."""


def regime(info, unloaded, oil, smooth, sigma):
    """The lubrication regime of one step (``REGIMES``): separated (unloaded), dry (no film),
    then :func:`vtlib.ehl.mixed.film_regime` (reversal, then by the asperities' load share or,
    for the smooth-film law, by lambda)."""
    if unloaded:
        return "separated"
    if not oil:
        return "dry"
    if info is None:
        return "separated"
    if smooth:
        lam = info.h_min / sigma if sigma else math.inf
        return film_regime(info.reversal, lam=lam)
    return film_regime(info.reversal, share=info.asperity_share)


def frame_columns(law, infos, tappet_force, threshold, lift, base_radius, omega, sigma):
    """The contact's columns of the simulation frame from the steps' film states.

    Returns (contact force [N], unloaded mask, dict of columns): film quantities NaN where
    the contact is unloaded (or, for the film alone, dry), the ``film flag`` saying why.
    The contact force is the law's (``info.contact_force``); ``tappet_force`` (the force on
    the tappet, the contact force less the bore friction) stands in where no state is kept.
    """
    import numpy as np

    oil = bool(getattr(law, "oil_film", True))
    smooth = getattr(law, "sharing", None) is None
    separation = getattr(law, "definition", None) == "separation"
    width = law.width
    n = len(infos)
    nan = math.nan
    force = np.array(
        [
            i.contact_force if isinstance(i, FilmInfo) and i.contact_force == i.contact_force
            else f
            for i, f in zip(infos, tappet_force, strict=True)
        ],
        dtype=float,
    )  # fmt: skip
    unloaded = force < threshold
    cols = {k: np.full(n, nan) for k in (
        "K_oil", "K_asp", "K_fa", "K_d", "h_s", "h_c", "h_min", "share", "p_max", "tr_f",
        "tr_a", "bore", "reaction")}  # fmt: skip
    flags = np.empty(n, dtype=object)
    regimes = np.empty(n, dtype=object)
    note = "smooth-film law (no roughness data)" if smooth and oil else ""
    for k, info in enumerate(infos):
        regimes[k] = regime(info if isinstance(info, FilmInfo) else None, unloaded[k], oil,
                            smooth, sigma)  # fmt: skip
        if unloaded[k]:
            flags[k] = f"unloaded: contact force below the separation threshold {threshold:.3g} N"
            continue
        if not isinstance(info, FilmInfo):
            flags[k] = "dry: oil_film=False" if not oil else "no film state"
            continue
        cols["K_d"][k] = info.K_d
        cols["tr_f"][k] = info.film_traction_per_length
        cols["tr_a"][k] = info.asperity_traction_per_length
        cols["bore"][k] = info.bore_friction
        cols["reaction"][k] = info.bore_reaction
        if not oil:
            flags[k] = "dry: oil_film=False"
            continue
        cols["K_oil"][k] = info.K_oil
        cols["K_asp"][k] = info.K_asp
        cols["K_fa"][k] = info.K_fa
        cols["h_s"][k] = info.h if separation else nan
        cols["h_c"][k] = info.h_c
        cols["h_min"][k] = info.h_min
        cols["share"][k] = nan if smooth else info.asperity_share
        cols["p_max"][k] = info.p_max
        flags[k] = "; ".join(f for f in (str(info.flag), note) if f)
    lam = cols["h_min"] / sigma if sigma else np.full(n, nan)
    stiff = stiff_film(cols["K_fa"], cols["K_d"])
    tr_f = np.abs(cols["tr_f"]) * width
    tr_a = np.abs(cols["tr_a"]) * width
    traction = tr_f + tr_a
    arm = base_radius + np.asarray(lift, float)
    out = {
        "K_oil [N/m]": cols["K_oil"],
        "K_asp [N/m]": cols["K_asp"],
        "K_fa [N/m]": cols["K_fa"],
        "K_d [N/m]": cols["K_d"],
        "h_s [m]": cols["h_s"],
        "h_c [m]": cols["h_c"],
        "h_min [m]": cols["h_min"],
        "lambda [-]": lam,
        "asperity load share [-]": cols["share"],
        "regime": regimes,
        "stiff film": stiff,
        "mixed lubrication": np.isin(regimes, ("mixed", "boundary")),
        "p_max [Pa]": cols["p_max"],
        "traction [N]": traction,
        "film traction [N]": tr_f,
        "asperity traction [N]": tr_a,
        "camshaft friction torque [N m]": traction * arm,
        "camshaft friction torque, film [N m]": tr_f * arm,
        "camshaft friction torque, asperities [N m]": tr_a * arm,
        "camshaft friction power [W]": traction * arm * omega,
        "bore friction [N]": cols["bore"],
        "bore reactions [N]": cols["reaction"],
        "film flag": flags,
    }
    return force, unloaded, out
