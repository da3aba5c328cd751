"""EHL of the cam-tappet contact over one cam revolution (quasi-steady, warm-started), with
the squeeze film of the entrainment reversal.

At every cam angle: flat-tappet kinematics (R, u_e, u_s), the contact force from the given
function (e.g. :func:`vtlib.dynamics.rigid_train_force`), and a direct solve of the
line-contact EHL problem (or the fast evaluator), warm-started from the previous angle. The
warm start only speeds the solve up: the previous angle's grid is kept only where it is the
grid a cold solve builds (``reuse_grid=False``), so each angle's answer is that of a cold
solve.

The film's three definitions are columns side by side (docs/model.md sections 4 and 5.1):
the film's share of the approach ``h_s`` with ``K_oil_separation = -L dw/dh_s`` (the
default), the central film ``h_c`` with ``K_oil_central = -L dw/dh_c`` and the minimum film
with ``K_oil_min = -L dw/dh_min``; ``K_oil`` is the one ``definition`` names.

Rules, each flagged in the ``flag`` column and never raising mid-cycle:

- ``unloaded``: force below ``unloaded_force`` (default 1 % of the cycle's largest force);
  film quantities are missing (NaN);
- ``reversal: quasi-steady invalid``: |u_e| below ``reversal_speed`` (docs/model.md section
  5.3; default ``vtlib.ehl.evaluator.lookup.REVERSAL_SPEED``, 0.1 m/s). With direct solves
  the film there is a squeeze film marched in time under the given force: from the film's
  share of the approach h_s at the last angle before the window, at each angle the solver
  runs with its actual u_e (no floor) and the squeeze term dh/dt = -V, the approach velocity
  V found so that the bodies' separation falls by V dt over the step,
  h_s(angle) = h_s(previous angle) - V dt; V is the ``squeeze velocity [m/s]`` column. With
  the evaluator the film is its quasi-steady table's (at its entrainment floor where |u_e|
  is below it, flagged ``entrainment floor`` too), which the contact law's squeeze film
  replaces in the dynamics;
- ``reversal: no entry film``: a reversal angle without a film before it (the window starts
  unloaded or after a failed solve); NaN;
- ``h_s load-independent within resolution``: |d ln h_s/d ln w| below
  ``vtlib.ehl.stiffness.SEPARATION_EXPONENT_RESOLUTION`` (the sign of K_oil_separation is
  not resolved; its magnitude is then over 50 w L/h_s, far stiffer than the dry contact);
- ``no convergence``: the solver failed (after a cold restart); NaN.

The ``regime`` column is the lubrication regime of each angle, as in the dynamics' frame
(:func:`vtlib.ehl.mixed.film_regime`; the film here is the smooth film, so by lambda):
``separated`` (unloaded), ``reversal``, ``mixed`` (lambda below 3), ``full film``, and
``unsolved`` where no film was found (``no convergence``, NaN film).

The ``EHL regime`` column marks the angles used for scalar summaries (docs/model.md section 8):
force above 5 % of its cycle maximum and |u_e| above 5 % of its cycle maximum.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vtlib import _validate as V
from vtlib.cam import flat_tappet_kinematics
from vtlib.ehl.evaluator.lookup import REVERSAL_SPEED
from vtlib.ehl.mixed import film_regime
from vtlib.ehl.reference import hertz_half_width, rigid_squeeze_film_load
from vtlib.ehl.solver import (
    MIN_AUTO_NODES,
    EHLConvergenceError,
    nodes_needed,
    solve_line_contact,
)
from vtlib.ehl.stiffness import FILM_THICKNESS, SEPARATION_EXPONENT_RESOLUTION

REVERSAL_FLAG = "reversal: quasi-steady invalid"
# the squeeze march's tolerance on the separation, relative
SQUEEZE_RTOL = 1e-3
# the first approach velocity [m/s] tried at a window's entry: the low end of what the
# dynamics sees near the default cam's nose (1e-5 to 1e-4 m/s)
SQUEEZE_START = 1e-5
# the column of each film definition's stiffness
K_COLUMNS = {
    "separation": "K_oil_separation [N/m]",
    "central": "K_oil_central [N/m]",
    "minimum": "K_oil_min [N/m]",
}


def squeeze_step(h_previous, dt, solve, velocity_guess, rtol=SQUEEZE_RTOL, max_solves=30):
    """The squeeze film one step on: the approach velocity V > 0 [m/s] at which a solve with
    the squeeze term dh/dt = -V gives the film's share of the approach
    h_s = ``h_previous`` - V ``dt`` (the bodies' separation falls at the rate V).

    ``solve(V)`` returns the EHLResult at that approach velocity (or raises
    EHLConvergenceError, taken as a V too fast to carry the load on a film that thin); h_s
    grows with V (a faster approach needs a thicker film to carry the load) and the target
    falls with it, so the root is unique in (0, h_previous/dt). Steps of a factor e in V from
    ``velocity_guess`` until the root is bracketed, then regula falsi in ln V (bisection
    where an end failed or the secant stalls), to |ln(h_s/target)| < ``rtol``. Returns
    (V, result); raises EHLConvergenceError if it does not converge."""
    v_top = h_previous / dt  # the film would vanish within the step
    x_top = math.log(v_top * (1.0 - 1e-6))

    def f(x):
        v = math.exp(x)
        try:
            r = solve(v)
        except EHLConvergenceError:
            return None, None
        return math.log(r.h_s / (h_previous - v * dt)), r

    lo = hi = None  # (ln V, f) with f < 0; (ln V, f or None: failed) with f > 0
    x = math.log(min(max(velocity_guess, 1e-12), 0.5 * v_top))
    fx = math.nan
    for _ in range(max_solves):
        fx, r = f(x)
        if fx is not None and abs(fx) < rtol:
            return math.exp(x), r
        if fx is not None and fx < 0.0:
            lo = (x, fx)
        else:
            hi = (x, fx)
        if lo is not None and hi is not None:
            if hi[1] is None:
                x = 0.5 * (lo[0] + hi[0])
            else:
                # regula falsi, bisection if it would land within 1 % of the bracket's ends
                xn = lo[0] - lo[1] * (hi[0] - lo[0]) / (hi[1] - lo[1])
                span = hi[0] - lo[0]
                t = (xn - lo[0]) / span
                x = xn if 0.01 < t < 0.99 else lo[0] + 0.5 * span
        elif lo is not None:
            x = min(x + 1.0, x_top)  # h_s too thin: a faster approach
        else:
            x = x - 1.0  # too thick, or the solve failed: a slower one
    raise EHLConvergenceError("squeeze film: no approach velocity found", math.nan)


def cycle(
    cam,
    lubricant,
    contact_force_by_angle,
    cam_speed_rpm,
    base_radius,
    cam_width,
    e_prime,
    cam_angles_deg=None,
    roughness=0.2e-6,
    n_nodes="auto",
    reversal_speed=REVERSAL_SPEED,
    unloaded_force=None,
    evaluator=None,
    definition="separation",
) -> pd.DataFrame:
    """EHL at every cam angle as a DataFrame (one row per angle, units in column names).

    Parameters
    ----------
    cam : vtlib.cam.CamProfile
    lubricant : vtlib.ehl.Lubricant
    contact_force_by_angle : callable or array
        Contact force [N] as a function of the cam angle [rad] (vectorised), or values at
        ``cam_angles_deg``.
    cam_speed_rpm : float
        Camshaft speed [r/min] (> 0).
    base_radius, cam_width : float
        Base circle radius r_b [m] and cam width L [m].
    e_prime : float
        Reduced modulus [Pa].
    cam_angles_deg : array, optional
        Cam angles [deg], ascending; default 720 angles, 0.5 deg apart.
    roughness : float
        Composite roughness [m] for the lambda ratio.
    n_nodes : int or "auto"
        Solver grid (default: the solver's choice per angle; a given count is raised to
        :func:`vtlib.ehl.nodes_needed` where the regime needs more).
    reversal_speed : float
        |u_e| [m/s] below which the quasi-steady film is invalid (module docstring).
    unloaded_force : float, optional
        Force below which the contact counts as unloaded [N].
    evaluator : FilmEvaluator, optional
        Use the fast table instead of direct solves.
    definition : {"separation", "central", "minimum"}
        The film definition of the ``K_oil [N/m]`` column.

    Returns
    -------
    pandas.DataFrame
        Columns: ``cam_angle [deg]``, ``force [N]``, ``load_per_length [N/m]``,
        ``radius [m]``, ``u_e [m/s]``, ``u_s [m/s]``, ``h_s [m]``, ``h_c [m]``,
        ``h_min [m]``, ``p_max [Pa]``, ``p_hertz [Pa]``, ``K_oil_separation [N/m]``
        (-L dw/dh_s), ``K_oil_central [N/m]`` (-L dw/dh_c), ``K_oil_min [N/m]``
        (-L dw/dh_min), ``K_oil [N/m]`` (``definition``'s), ``K_approach [N/m]`` (L dw/d delta,
        total approach: not to be put in series with K_d; direct solves only),
        ``squeeze velocity [m/s]`` (the reversal's approach velocity V; direct solves only),
        ``lambda [-]``, ``traction [N]``, ``M [-]``, ``regime`` (module docstring),
        ``EHL regime``, ``unloaded``, ``flag``.
    """
    n = V.positive("cam_speed_rpm", cam_speed_rpm, "r/min")
    L = V.positive("cam_width", cam_width, "m")
    ep = V.positive("e_prime", e_prime, "Pa")
    rev = V.non_negative("reversal_speed", reversal_speed, "m/s")
    V.choice("definition", definition, tuple(K_COLUMNS))
    V.positive("base_radius", base_radius, "m")
    roughness = V.positive("roughness", roughness, "m")
    if isinstance(n_nodes, str):
        V.choice("n_nodes", n_nodes, ("auto",))
    else:
        n_nodes = V.integer("n_nodes", n_nodes, 3)
    if unloaded_force is not None:
        unloaded_force = V.non_negative("unloaded_force", unloaded_force, "N")
    deg = np.arange(0.0, 360.0, 0.5) if cam_angles_deg is None else np.asarray(cam_angles_deg)
    deg = V.finite_array("cam_angles_deg", deg, "deg")
    if deg.ndim != 1 or deg.size == 0:
        raise ValueError(f"cam_angles_deg must be a non-empty 1-D array, got shape {deg.shape}")
    if deg.size > 1 and not np.all(np.diff(deg) > 0.0):
        raise ValueError("cam_angles_deg [deg] must ascend (the reversal's squeeze film marches)")
    th = np.radians(deg)
    omega = n * 2 * math.pi / 60
    kin = flat_tappet_kinematics(cam, base_radius, omega, th)
    if callable(contact_force_by_angle):
        force = np.asarray(contact_force_by_angle(th), dtype=float)
    else:
        force = np.asarray(contact_force_by_angle, dtype=float)
    if force.shape != th.shape:
        raise ValueError(
            f"contact_force_by_angle gives shape {force.shape}, cam angles have {th.shape}"
        )
    # a contact pushes: a negative or NaN force is an input error, not an unloaded contact
    V.finite_array("contact force", force, "N", at=("cam angle [deg]", deg), minimum=0.0)
    f_cut = 0.01 * float(np.max(force)) if unloaded_force is None else unloaded_force
    ue_all, us_all, R_all = kin.entrainment_velocity, kin.sliding_velocity, kin.radius_of_curvature
    names = ("h_s", "h_c", "h_min", "p_max", "p_h", "Ks", "Kc", "Kmin", "Kapp", "lam", "tr", "M")
    cols = {k: np.full(th.size, np.nan) for k in (*names, "V")}
    flags = [""] * th.size
    unloaded = force < f_cut
    prev = None  # the previous angle's direct solve (warm start and the squeeze's entry film)
    for i in range(th.size):
        if unloaded[i]:
            flags[i] = "unloaded"
            prev = None
            continue
        w = force[i] / L
        ue, us, R = float(ue_all[i]), float(us_all[i]), float(R_all[i])
        fl = []
        reversal = abs(ue) < rev
        if reversal:
            fl.append(REVERSAL_FLAG)
        cols["p_h"][i] = 2 * w / (math.pi * hertz_half_width(w, R, ep))
        if evaluator is not None:
            s = evaluator.evaluate(w, R, ue, us)
            for k, v in (("h_c", s.h_c), ("h_min", s.h_min), ("h_s", s.h_s), ("p_max", s.p_max)):
                cols[k][i] = v
            state = s
            cols["tr"][i] = s.traction_per_length * L
            if s.flag:
                fl += [f for f in s.flag.split(", ") if f not in fl]
        else:
            r = None
            if n_nodes == "auto":
                nn = "auto"
            else:
                nn = max(n_nodes, nodes_needed(w, R, ep, max(abs(ue), rev), lubricant))
                if nn > n_nodes:
                    fl.append(f"{nn} nodes")

            def solve(squeeze=None, previous=None, w=w, R=R, ue=ue, us=us, nn=nn):
                return solve_line_contact(
                    w,
                    R,
                    ep,
                    ue,
                    us,
                    lubricant,
                    n_nodes=nn,
                    previous=previous,
                    squeeze=squeeze,
                    roughness=roughness,
                    reuse_grid=False,
                )

            if reversal:
                if prev is None:
                    fl.append("reversal: no entry film")
                else:
                    dt = math.radians(deg[i] - deg[i - 1]) / omega
                    # the last step's approach velocity, or at the window's entry that of
                    # the rigid squeeze film carrying the load at the entry film (an upper
                    # bound: the EHL film is thicker at the same V), at most SQUEEZE_START
                    guess = cols["V"][i - 1]
                    if not math.isfinite(guess):
                        rigid = w / rigid_squeeze_film_load(R, prev.h_s, 1.0, lubricant.eta0)
                        guess = min(rigid, SQUEEZE_START)
                    last = {"r": prev}

                    def at(v, last=last, solve=solve):
                        for start in (last["r"], None):
                            try:
                                last["r"] = solve(-v, start)
                                return last["r"]
                            except EHLConvergenceError:
                                continue
                        raise EHLConvergenceError("squeeze film solve failed", math.nan)

                    try:
                        cols["V"][i], r = squeeze_step(prev.h_s, dt, at, guess)
                    except EHLConvergenceError:
                        r = None
                        fl.append("no convergence")
            else:
                for attempt in (prev, None):
                    try:
                        r = solve(None, attempt)
                        break
                    except EHLConvergenceError:
                        r = None
                if r is None:
                    fl.append("no convergence")
            prev = r
            if r is not None:
                if nn == "auto" and r.x.size > MIN_AUTO_NODES:
                    fl.append(f"{r.x.size} nodes")
                if r.flag:
                    fl.append(r.flag)
                for k in ("h_c", "h_min", "h_s", "p_max"):
                    cols[k][i] = getattr(r, k)
                cols["Kapp"][i] = L / r.d_approach_dw
                cols["tr"][i] = r.traction_per_length * L
                cols["M"][i] = r.moes_M
            state = r
        if state is not None and math.isfinite(state.h_s):
            for key, d in (("Ks", "separation"), ("Kc", "central"), ("Kmin", "minimum")):
                cols[key][i] = -L / getattr(state, FILM_THICKNESS[d][1])
            n_s = w * L / (cols["Ks"][i] * state.h_s)
            if abs(n_s) < SEPARATION_EXPONENT_RESOLUTION:
                fl.append("h_s load-independent within resolution")
        cols["lam"][i] = cols["h_min"][i] / roughness
        flags[i] = ", ".join(fl)
    lubrication = [
        _regime(u, f, lam) for u, f, lam in zip(unloaded, flags, cols["lam"], strict=True)
    ]
    regime = (force > 0.05 * np.max(force)) & (np.abs(ue_all) > 0.05 * np.max(np.abs(ue_all)))
    k_cols = {
        "K_oil_separation [N/m]": cols["Ks"],
        "K_oil_central [N/m]": cols["Kc"],
        "K_oil_min [N/m]": cols["Kmin"],
    }
    return pd.DataFrame(
        {
            "cam_angle [deg]": deg,
            "force [N]": force,
            "load_per_length [N/m]": force / L,
            "radius [m]": R_all,
            "u_e [m/s]": ue_all,
            "u_s [m/s]": us_all,
            "h_s [m]": cols["h_s"],
            "h_c [m]": cols["h_c"],
            "h_min [m]": cols["h_min"],
            "p_max [Pa]": cols["p_max"],
            "p_hertz [Pa]": cols["p_h"],
            **k_cols,
            "K_oil [N/m]": k_cols[K_COLUMNS[definition]],
            "K_approach [N/m]": cols["Kapp"],
            "squeeze velocity [m/s]": cols["V"],
            "lambda [-]": cols["lam"],
            "traction [N]": cols["tr"],
            "M [-]": cols["M"],
            "regime": lubrication,
            "EHL regime": regime & ~unloaded,
            "unloaded": unloaded,
            "flag": flags,
        }
    )


def _regime(unloaded, flag, lam):
    """The ``regime`` of one angle (module docstring)."""
    if unloaded:
        return "separated"
    if REVERSAL_FLAG in flag:
        return film_regime(True)
    if not math.isfinite(lam):
        return "unsolved"
    return film_regime(False, lam=lam)


def quasi_steady_films(frame, e_prime, lubricant):
    """The quasi-steady direct solve (no squeeze term) at each row of a :func:`cycle` frame:
    its load per length, radius and surface speeds (for the reversal's angles, what a
    quasi-steady law would give there). A list of EHLResult, None where the row is unloaded
    or the solve does not converge."""
    out = []
    for _, row in frame.iterrows():
        r = None
        if not row["unloaded"]:
            try:
                r = solve_line_contact(
                    row["load_per_length [N/m]"],
                    row["radius [m]"],
                    e_prime,
                    row["u_e [m/s]"],
                    row["u_s [m/s]"],
                    lubricant,
                )
            except EHLConvergenceError:
                r = None
        out.append(r)
    return out


def _film_column(definition):
    return f"{FILM_THICKNESS[definition][0]} [m]"


def load_exponent(frame, cam_width, definition="separation"):
    """The load exponent n = -d ln h / d ln w = w L / (K_oil h) [-] at every angle of a
    :func:`cycle` frame, for the film ``definition`` ("separation": h_s, "central": h_c,
    "minimum": h_min; K_oil = -L dw/dh its column). n crosses zero where that film stops
    thinning under load (h_c does in the piezoviscous-rigid transition), and K_oil passes
    through +-infinity there."""
    L = V.positive("cam_width", cam_width, "m")
    V.choice("definition", definition, tuple(K_COLUMNS))
    w = frame["load_per_length [N/m]"].to_numpy(dtype=float)
    k = frame[K_COLUMNS[definition]].to_numpy(dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return w * L / (k * frame[_film_column(definition)].to_numpy(dtype=float))


def compare_cycles(
    direct,
    fast,
    cam_width,
    dry_table=None,
    load_exponent_floors=(0.1, 0.3),
    definition="separation",
):
    """How far a :func:`cycle` of the fast evaluator is from the direct solves' cycle.

    Both at the same angles and forces; compared over the direct cycle's EHL-regime angles
    outside the entrainment reversal (where the direct film is a squeeze film and the
    evaluator's is not): the film of ``definition`` and h_c; its K_oil at every such angle and
    where the direct solve's load exponent |n| is at least each floor (K_oil's relative error
    is n's divided by n, so it grows without bound where n crosses zero, as the central film's
    does); and, with ``dry_table``, the series stiffness 1/(1/K_d + 1/K_oil) of film and dry
    contact that the dynamics sees, K_d from the table at each angle's force and radius.

    Parameters
    ----------
    direct, fast : DataFrame  :func:`cycle` frames (direct solves; ``evaluator=``)
    cam_width : float  [m]
    dry_table : vtlib.contact.DryContactTable, optional
    load_exponent_floors : sequence of float  [-]
    definition : {"separation", "central", "minimum"}

    Returns
    -------
    DataFrame indexed by ``compared``: ``angles``, ``median error [%]``, ``largest error [%]``
    """
    L = V.positive("cam_width", cam_width, "m")
    V.choice("definition", definition, tuple(K_COLUMNS))
    if not np.array_equal(direct["cam_angle [deg]"], fast["cam_angle [deg]"]):
        raise ValueError("direct and fast: the two cycles must be at the same cam angles [deg]")
    sel = direct["EHL regime"].to_numpy(dtype=bool).copy()
    if "flag" in direct:
        sel &= ~direct["flag"].astype(str).str.contains(REVERSAL_FLAG, regex=False).to_numpy()

    def row(name, mask, a, b):
        e = np.abs(a[mask] / b[mask] - 1.0) * 100.0
        if e.size == 0:
            return name, (0, np.nan, np.nan)
        return name, (int(mask.sum()), float(np.median(e)), float(e.max()))

    film = FILM_THICKNESS[definition][0]
    k_col = K_COLUMNS[definition]
    k_d, k_f = direct[k_col].to_numpy(), fast[k_col].to_numpy()
    n = load_exponent(direct, L, definition)
    rows = []
    for name in dict.fromkeys((film, "h_c")):
        col = _film_column("central" if name == "h_c" else definition)
        rows.append(row(name, sel, fast[col].to_numpy(), direct[col].to_numpy()))
    label = f"K_oil({film})"
    rows.append(row(label, sel, k_f, k_d))
    for floor in load_exponent_floors:
        rows.append(row(f"{label}, |n| >= {floor:g}", sel & (np.abs(n) >= floor), k_f, k_d))
    if dry_table is not None:
        force, radius = direct["force [N]"].to_numpy(), direct["radius [m]"].to_numpy()
        k_dry = np.full(sel.shape, np.nan)
        for i in np.flatnonzero(sel):
            k_dry[i] = dry_table.approach(float(force[i]), float(radius[i]), L)[1]
        # the tangent of the total law, 1/K_d + 1/K_oil, also where K_oil < 0 (where it is no
        # longer two springs in series and vtlib.contact.combined_stiffness refuses it)
        with np.errstate(divide="ignore"):
            series_f = 1.0 / (1.0 / k_dry + 1.0 / k_f)
            series_d = 1.0 / (1.0 / k_dry + 1.0 / k_d)
        rows.append(row("film and dry contact in series", sel, series_f, series_d))
    return pd.DataFrame(
        [values for _, values in rows],
        columns=["angles", "median error [%]", "largest error [%]"],
        index=pd.Index([name for name, _ in rows], name="compared"),
    )
