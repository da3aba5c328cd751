"""Figures of the EHL film (notebook 03): vtlib.cam and vtlib.ehl compute, these draw.

The contact force of these figures is the rigid train's quasi-static force
(``vtlib.dynamics.rigid_train_force``: the case's spring, rocker ratio, lash and the train's
kinetic-energy mass at the tappet); notebook 05 replaces it by the dynamics.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from vtlib import cam, dynamics, ehl
from vtlib.ehl.cycle import quasi_steady_films
from vtlib.plots._common import scalars_frame
from vtlib.plots.dynamics import draw_regime_bands, draw_regimes, regime_handles

EVENT_DEG = (100.0, 260.0)
"""Cam angles of the valve event drawn [deg] (lash taken up on the ramps at about 105 and
255 deg; nose at 180)."""


def event_angles_deg(cam_step_deg):
    """The event's cam angles [deg], ``EVENT_DEG`` every ``cam_step_deg``."""
    return np.arange(EVENT_DEG[0], EVENT_DEG[1] + 1.0, cam_step_deg)


# ---------------------------------------------------------------- panels


def draw_contact(result, ax=None, title=None):
    """Pressure and film profile of one EHL solution with the Hertz pressure overlaid."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3.2))
    b, ph = result.hertz_half_width, result.hertz_pressure
    X = result.x / b
    sel = (X > -4) & (X < 2)
    ax.plot(X[sel], result.p[sel] / 1e9, "C0", label="pressure (EHL)")
    xh = np.linspace(-1, 1, 201)
    ax.plot(xh, ph * np.sqrt(1 - xh**2) / 1e9, "k--", lw=0.8, label="Hertz")
    ax.set_xlabel("x / b (Hertz half-width)")
    ax.set_ylabel("p [GPa]")
    ax2 = ax.twinx()
    ax2.plot(X[sel], result.h[sel] * 1e6, "C3", label="film")
    ax2.set_ylabel("h [µm]", color="C3")
    ax2.set_ylim(0, 3 * result.h_c * 1e6)
    ax.legend(loc="upper left", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def draw_cycle(frames, quantity, ax=None, scale=1.0, ylabel=None, regime_only=True):
    """One column of :func:`vtlib.ehl.cycle` frames against cam angle, one line per label.

    ``frames``: dict label -> DataFrame; ``regime_only`` leaves out the angles outside the
    EHL regime. The lubrication regimes are drawn apart (:func:`cycle_axes`).
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3))
    for label, df in frames.items():
        y = df[quantity].to_numpy() * scale
        if regime_only:
            y = np.where(df["EHL regime"].to_numpy(), y, np.nan)
        ax.plot(df["cam_angle [deg]"], y, label=label)
    ax.set_xlabel("cam angle [deg]")
    ax.set_ylabel(ylabel or quantity)
    ax.legend(fontsize=8)
    return ax


def cycle_axes(n_panels, frames, width=12.0, height=3.2):
    """A figure of ``n_panels`` cycle panels side by side, each over a band panel of the
    lubrication regime of every frame (``frames``: dict label -> :func:`vtlib.ehl.cycle`
    frame; ``vtlib.plots.dynamics.draw_regime_bands``), the x axis shared down each column.

    Returns (Figure, the cycle panels' Axes, the band panels' Axes).
    """
    band_height = 0.3 + 0.22 * len(frames)
    fig, axs = plt.subplots(
        2,
        n_panels,
        figsize=(width, height + band_height),
        sharex="col",
        squeeze=False,
        gridspec_kw={"height_ratios": [height, band_height]},
    )
    for k, ax in enumerate(axs[1]):
        draw_regime_bands(ax, frames)
        ax.set_xlabel("cam angle [deg]")
        if k < n_panels - 1:
            ax.get_legend().remove()
    for ax in axs[0]:
        ax.tick_params(labelbottom=False)
    return fig, axs[0], axs[1]


def draw_reference_comparison(loads, ours, refs, ax=None, ylabel="film [µm]"):
    """Solver film against reference formulas over load: ``refs`` label -> (values, style)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3.2))
    for label, (vals, style) in refs.items():
        ax.loglog(loads, np.asarray(vals) * 1e6, style, label=label)
    for label, vals in ours.items():
        ax.loglog(loads, np.asarray(vals) * 1e6, "o", ms=4, label=label)
    ax.set_xlabel("load per length w [N/m]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    return ax


# ---------------------------------------------------------------- the figures of notebook 03


def _rigid_force(case, cam_speed_rpm):
    """The rigid-train force [N] as a function of the cam angle [rad], at one speed."""
    prepared = dynamics.prepare(case)
    return lambda theta: dynamics.rigid_train_force(case, theta, cam_speed_rpm, prepared)


def _cycle(case, cam_speed_rpm, cam_step_deg, evaluator=None):
    """``vtlib.ehl.cycle`` over the event under the rigid-train force."""
    g = case.train.cam_tappet
    event = event_angles_deg(cam_step_deg)
    force = _rigid_force(case, cam_speed_rpm)(np.radians(event))
    return ehl.cycle(
        case.cam,
        case.lubricant,
        force,
        cam_speed_rpm,
        g.base_radius,
        g.cam_width,
        g.e_prime,
        cam_angles_deg=event,
        roughness=g.composite_roughness,
        evaluator=evaluator,
    )


def cam_kinematics_figure(case, cam_speed_rpm=2000.0, cam_step_deg=0.1):
    """Lift, radius of curvature and surface velocities of the flat-tappet cam (three panels).

    Returns
    -------
    (Figure, DataFrame: one row per cam angle, lift, radius of curvature, contact offset,
    u_e and u_s)
    """
    g = case.train.cam_tappet
    theta_deg = np.arange(0.0, 360.0, cam_step_deg)
    kin = cam.flat_tappet_kinematics(
        case.cam, g.base_radius, cam_speed_rpm * np.pi / 30, np.radians(theta_deg)
    )
    fig, axes = plt.subplots(1, 3, figsize=(11, 2.8))
    axes[0].plot(theta_deg, kin.lift * 1e3)
    axes[0].set_ylabel("lift [mm]")
    axes[1].plot(theta_deg, kin.radius_of_curvature * 1e3)
    axes[1].set_ylabel("R [mm]")
    axes[2].plot(theta_deg, kin.entrainment_velocity, label="u_e")
    axes[2].plot(theta_deg, kin.sliding_velocity, label="u_s")
    axes[2].set_ylabel(f"[m/s] at {cam_speed_rpm:.0f} r/min")
    axes[2].legend(fontsize=8)
    for a in axes:
        a.set_xlabel("cam angle [deg]")
    fig.tight_layout()
    data = pd.DataFrame(
        {
            "cam_angle [deg]": theta_deg,
            "lift [m]": kin.lift,
            "radius of curvature [m]": kin.radius_of_curvature,
            "u_e [m/s]": kin.entrainment_velocity,
            "u_s [m/s]": kin.sliding_velocity,
            "contact offset [m]": kin.contact_offset,
        }
    )
    return fig, data


def contacts_figure(case, cam_speed_rpm=2000.0, cam_angles_deg=(118.0, 132.0, 160.0, 180.0)):
    """Pressure and film profiles at four cam angles under the rigid-train force, each with
    the Hertz pressure (direct solves, ``vtlib.ehl.solve_line_contact``).

    Returns
    -------
    (Figure, DataFrame indexed by ``cam_angle [deg]``: the profiles ``x [m]``, ``p [Pa]``,
    ``h [m]``, and per angle the solve's ``force [N]``, ``radius [m]``, ``u_e [m/s]``,
    ``h_c [m]``, ``h_min [m]``, ``p_max [Pa]``, ``M [-]``)
    """
    g = case.train.cam_tappet
    omega = cam_speed_rpm * 2 * math.pi / 60
    force_at = _rigid_force(case, cam_speed_rpm)
    fig, axs = plt.subplots(2, 2, figsize=(11, 5.6))
    rows = []
    for a_deg, ax in zip(cam_angles_deg, axs.ravel(), strict=True):
        k = cam.flat_tappet_kinematics(case.cam, g.base_radius, omega, math.radians(a_deg))
        f = float(force_at(math.radians(a_deg)))
        R = float(np.ravel(k.radius_of_curvature)[0])
        u_e = float(np.ravel(k.entrainment_velocity)[0])
        r = ehl.solve_line_contact(
            f / g.cam_width,
            R,
            g.e_prime,
            u_e,
            float(np.ravel(k.sliding_velocity)[0]),
            case.lubricant,
            roughness=g.composite_roughness,
        )
        draw_contact(
            r,
            ax=ax,
            title=f"{a_deg:.0f} deg: F = {f:.0f} N, R = {R * 1e3:.1f} mm, u_e = {u_e:.2f} m/s",
        )
        rows.append(
            pd.DataFrame(
                {
                    "cam_angle [deg]": a_deg,
                    "x [m]": r.x,
                    "p [Pa]": r.p,
                    "h [m]": r.h,
                    "force [N]": f,
                    "radius [m]": R,
                    "u_e [m/s]": u_e,
                    "h_c [m]": r.h_c,
                    "h_min [m]": r.h_min,
                    "p_max [Pa]": r.p_max,
                    "M [-]": r.moes_M,
                }
            )
        )
    fig.tight_layout()
    return fig, pd.concat(rows, ignore_index=True).set_index("cam_angle [deg]")


def cycle_figure(case, cam_speeds_rpm=(500.0, 2000.0, 3500.0), cam_step_deg=1.0, max_workers=1):
    """h_s (the film's share of the approach), h_min and K_oil = -L dw/dh_s over the event at
    several speeds (direct solves at every angle, EHL-regime angles drawn), over bands of
    each speed's lubrication regime (the frame's ``regime``: by lambda, the film here smooth).

    Parameters
    ----------
    cam_step_deg : float  [deg]  between the event's angles
    max_workers : int or None  processes for the speeds (1: in this process; None: one per
        core); the speeds are independent

    Returns
    -------
    (Figure, DataFrame of the ``vtlib.ehl.cycle`` frames, outer index ``cam speed``)
    """
    if max_workers == 1:
        frames = {f"{s:.0f} r/min": _cycle(case, s, cam_step_deg) for s in cam_speeds_rpm}
    else:
        import os
        from concurrent.futures import ProcessPoolExecutor

        workers = min(len(cam_speeds_rpm), max_workers or os.cpu_count() or 1)
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(_cycle, case, s, cam_step_deg) for s in cam_speeds_rpm]
            frames = {
                f"{s:.0f} r/min": f.result() for s, f in zip(cam_speeds_rpm, futures, strict=True)
            }
    fig, axs, _ = cycle_axes(3, frames)
    draw_cycle(frames, "h_s [m]", ax=axs[0], scale=1e6, ylabel="h_s [µm]")
    draw_cycle(frames, "h_min [m]", ax=axs[1], scale=1e6, ylabel="h_min [µm]")
    draw_cycle(
        frames, "K_oil_separation [N/m]", ax=axs[2], scale=1e-6, ylabel="K_oil(h_s) [MN/m] (log)"
    )
    axs[2].set_yscale("log")
    for ax in axs:
        ax.set_xlabel("")
    fig.tight_layout()
    return fig, pd.concat(frames, names=["cam speed"])


def film_definitions_figure(case, cam_speed_rpm=2000.0, cam_step_deg=1.0):
    """The three film definitions side by side over the event (direct solves, rigid-train
    force): the film's share of the approach h_s, the central film h_c and the minimum film
    h_min, and the oil film stiffness -L dw/dh of each (absolute values on a log axis,
    crosses where negative: the central film's in the piezoviscous-rigid transition). Shaded:
    the lubrication regimes (the frame's ``regime``), among them the entrainment reversal,
    where the film is a squeeze film (docs/model.md section 5.3).

    Returns
    -------
    (Figure, DataFrame: the ``vtlib.ehl.cycle`` frame)
    """
    frame = _cycle(case, cam_speed_rpm, cam_step_deg)
    deg = frame["cam_angle [deg]"].to_numpy()
    loaded = ~frame["unloaded"].to_numpy()
    fig, axs = plt.subplots(1, 2, figsize=(12, 3.4))
    for col, label, style in (
        ("h_s [m]", "h_s (separation, default)", "C0-"),
        ("h_c [m]", "h_c (central)", "C1--"),
        ("h_min [m]", "h_min (minimum)", "C2:"),
    ):
        axs[0].semilogy(deg, np.where(loaded, frame[col] * 1e6, np.nan), style, label=label)
    axs[0].set_ylabel(f"film [µm] at {cam_speed_rpm:.0f} r/min")
    for col, label, color in (
        ("K_oil_separation [N/m]", "-L dw/dh_s", "C0"),
        ("K_oil_central [N/m]", "-L dw/dh_c", "C1"),
        ("K_oil_min [N/m]", "-L dw/dh_min", "C2"),
    ):
        k = np.where(loaded, frame[col].to_numpy(), np.nan) / 1e6
        axs[1].semilogy(deg, np.where(k > 0, k, np.nan), "-", color=color, label=label)
        neg = k < 0
        if neg.any():
            axs[1].semilogy(deg[neg], -k[neg], "x", ms=4, color=color, label=f"-({label}) < 0")
    axs[1].set_ylabel("K_oil [MN/m]")
    for ax in axs:
        draw_regimes(ax, frame)
        ax.set_xlabel("cam angle [deg]")
        ax.legend(fontsize=7)
    axs[0].legend(
        handles=axs[0].get_legend_handles_labels()[0] + regime_handles(frame, prefix="shaded: "),
        fontsize=7,
    )
    fig.tight_layout()
    return fig, frame


def central_film_probe_figure(case, cam_speed_rpm=1000.0, cam_angle_deg=124.0, load_step=0.2):
    """Why K_oil(h_c) turns negative: the film profile at one flank state (the rigid-train
    force) and at loads (1 +- ``load_step``) times it (direct solves). In the
    piezoviscous-rigid transition x = 0 still lies on the inlet slope while the pressure peak
    sweeps across it, so the film there rises with load, while the bodies' separation h_s
    (the film's share of the approach) falls.

    Returns
    -------
    (Figure, DataFrame indexed by ``load factor [-]``: the profiles ``x [m]``, ``p [Pa]``,
    ``h [m]`` and per load ``h_c [m]``, ``h_s [m]``, ``n_c [-]``, ``n_s [-]``, ``M [-]``)
    """
    g = case.train.cam_tappet
    th = math.radians(cam_angle_deg)
    k = cam.flat_tappet_kinematics(case.cam, g.base_radius, cam_speed_rpm * math.pi / 30, th)
    w0 = float(_rigid_force(case, cam_speed_rpm)(th)) / g.cam_width
    R = float(np.ravel(k.radius_of_curvature)[0])
    u_e, u_s = float(np.ravel(k.entrainment_velocity)[0]), float(np.ravel(k.sliding_velocity)[0])
    fig, axs = plt.subplots(1, 2, figsize=(12, 3.4))
    rows = []
    for f, style in ((1.0 - load_step, "C0--"), (1.0, "k-"), (1.0 + load_step, "C3--")):
        r = ehl.solve_line_contact(w0 * f, R, g.e_prime, u_e, u_s, case.lubricant)
        n_c = -r.dh_c_dw * r.load_per_length / r.h_c
        n_s = -r.dh_s_dw * r.load_per_length / r.h_s
        label = f"w x {f:.2g}: h_c {r.h_c * 1e6:.3g} µm, h_s {r.h_s * 1e6:.3g} µm"
        sel = (r.x > -2.5e-4) & (r.x < 2.5e-4)
        axs[0].plot(r.x[sel] * 1e3, r.p[sel] / 1e9, style, label=f"w x {f:.2g}")
        axs[1].plot(r.x[sel] * 1e3, r.h[sel] * 1e6, style, label=label)
        rows.append(
            pd.DataFrame(
                {
                    "load factor [-]": f,
                    "x [m]": r.x,
                    "p [Pa]": r.p,
                    "h [m]": r.h,
                    "h_c [m]": r.h_c,
                    "h_s [m]": r.h_s,
                    "n_c [-]": n_c,
                    "n_s [-]": n_s,
                    "M [-]": r.moes_M,
                }
            )
        )
    for ax in axs:
        ax.axvline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("x [mm] (inlet on the left)")
        ax.legend(fontsize=7)
    axs[0].set_ylabel("p [GPa]")
    axs[1].set_ylabel("h [µm]")
    axs[0].set_title(
        f"{cam_angle_deg:.0f} deg at {cam_speed_rpm:.0f} r/min: M {rows[1]['M [-]'].iloc[0]:.2g}",
        fontsize=9,
    )
    fig.tight_layout()
    return fig, pd.concat(rows, ignore_index=True).set_index("load factor [-]")


def reversal_figure(case, cam_speed_rpm=2000.0, cam_angles_deg=None):
    """The entrainment reversal at the opening side of the nose: the film's share of the
    approach h_s from the squeeze film marched under the rigid-train force (direct solves with
    the squeeze term, docs/model.md section 5.3) against the quasi-steady films, the direct
    solve without squeeze at the actual u_e and the fast evaluator's (at its entrainment
    floor below 0.05 m/s), and the squeeze film's approach velocity. Shaded: the direct
    march's lubrication regimes (its ``regime``).

    Returns
    -------
    (Figure, DataFrame indexed by ``cam_angle [deg]``: u_e, the squeeze film's ``h_s [m]``,
    ``h_c [m]`` and ``squeeze velocity [m/s]``, the quasi-steady ``h_s quasi-steady [m]`` and
    ``h_s evaluator [m]``, ``flag``)
    """
    g = case.train.cam_tappet
    deg = np.arange(151.0, 160.1, 0.5) if cam_angles_deg is None else np.asarray(cam_angles_deg)
    force = _rigid_force(case, cam_speed_rpm)(np.radians(deg))
    args = (case.cam, case.lubricant, force, cam_speed_rpm, g.base_radius, g.cam_width)
    march = ehl.cycle(*args, g.e_prime, cam_angles_deg=deg)
    fast = ehl.cycle(
        *args,
        g.e_prime,
        cam_angles_deg=deg,
        evaluator=ehl.film_evaluator(case.lubricant, g.e_prime),
    )
    quasi = [
        np.nan if r is None else r.h_s for r in quasi_steady_films(march, g.e_prime, case.lubricant)
    ]
    data = pd.DataFrame(
        {
            "cam_angle [deg]": deg,
            "u_e [m/s]": march["u_e [m/s]"].to_numpy(),
            "h_s [m]": march["h_s [m]"].to_numpy(),
            "h_c [m]": march["h_c [m]"].to_numpy(),
            "squeeze velocity [m/s]": march["squeeze velocity [m/s]"].to_numpy(),
            "h_s quasi-steady [m]": np.asarray(quasi),
            "h_s evaluator [m]": fast["h_s [m]"].to_numpy(),
            "flag": march["flag"].to_numpy(),
        }
    ).set_index("cam_angle [deg]")
    fig, axs = plt.subplots(1, 2, figsize=(12, 3.4))
    axs[0].semilogy(deg, data["h_s [m]"] * 1e9, "C0o-", ms=3, label="h_s, squeeze film (direct)")
    axs[0].semilogy(deg, data["h_s quasi-steady [m]"] * 1e9, "k--", label="h_s, quasi-steady")
    axs[0].semilogy(deg, data["h_s evaluator [m]"] * 1e9, "C1:", label="h_s, evaluator")
    axs[0].set_ylabel(f"h_s [nm] at {cam_speed_rpm:.0f} r/min")
    axs[1].plot(deg, data["u_e [m/s]"], "k-", label="u_e [m/s]")
    axs[1].axhline(0.0, color="0.6", lw=0.8)
    ax2 = axs[1].twinx()
    ax2.plot(deg, data["squeeze velocity [m/s]"] * 1e3, "C3o", ms=3)
    ax2.set_ylabel("approach velocity V [mm/s]", color="C3")
    axs[1].set_ylabel("u_e [m/s]")
    for ax in axs:
        draw_regimes(ax, march)
        ax.set_xlabel("cam angle [deg]")
    axs[0].legend(
        handles=axs[0].get_legend_handles_labels()[0] + regime_handles(march, prefix="shaded: "),
        fontsize=7,
    )
    fig.tight_layout()
    return fig, data


def film_formulas_figure(case, n_loads=7, radius_m=0.02, entrainment_velocity_m_per_s=3.0):
    """The solver's films against Moes (Barus, incompressible) and Pan-Hamrock and
    Dowson-Higginson (Roelands, Dowson-Higginson density), each formula under its own
    conditions: Newtonian, pure rolling, loads 10 to 300 kN/m.

    Returns
    -------
    (Figure, DataFrame indexed by ``load per length [N/m]``: the solver's and the formulas'
    films [m])
    """
    g = case.train.cam_tappet
    lub = case.lubricant
    loads = np.geomspace(1e4, 3e5, n_loads)
    R, u = radius_m, entrainment_velocity_m_per_s
    moes_oil = lub.with_changes(
        viscosity_model="barus", density_model="incompressible", tau0=math.inf
    )
    newt_oil = lub.with_changes(tau0=math.inf)
    ours_moes = [ehl.solve_line_contact(w, R, g.e_prime, u, 0.0, moes_oil).h_c for w in loads]
    ours_pan = [ehl.solve_line_contact(w, R, g.e_prime, u, 0.0, newt_oil).h_min for w in loads]
    args = (R, g.e_prime, u, lub.eta0, lub.alpha)
    moes = [ehl.moes_central_film(w, *args) for w in loads]
    pan = [ehl.pan_hamrock_min_film(w, *args) for w in loads]
    dh = [ehl.dowson_higginson_min_film(w, *args) for w in loads]
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.2))
    draw_reference_comparison(
        loads,
        {"solver h_c (Barus, incompressible)": ours_moes},
        {"Moes h_c": (moes, "k-")},
        ax=axs[0],
        ylabel="h_c [µm]",
    )
    draw_reference_comparison(
        loads,
        {"solver h_min (Roelands, D-H)": ours_pan},
        {"Pan-Hamrock h_min": (pan, "k-"), "Dowson-Higginson h_min": (dh, "k--")},
        ax=axs[1],
        ylabel="h_min [µm]",
    )
    fig.tight_layout()
    data = pd.DataFrame(
        {
            "solver h_c, Barus incompressible [m]": ours_moes,
            "Moes h_c [m]": moes,
            "solver h_min, Roelands D-H [m]": ours_pan,
            "Pan-Hamrock h_min [m]": pan,
            "Dowson-Higginson h_min [m]": dh,
        },
        index=pd.Index(loads, name="load per length [N/m]"),
    )
    return fig, data


def evaluator_figure(case, cam_speed_rpm=2000.0, cam_step_deg=1.0):
    """h_s (the default film definition) over the event from the fast film evaluator
    (``vtlib.ehl.film_evaluator``, what the dynamics uses) against direct solves, under the
    rigid-train force, over bands of each one's lubrication regime.

    Returns
    -------
    (Figure, DataFrame of both ``vtlib.ehl.cycle`` frames, outer index ``solver``:
    ``direct``, ``evaluator``)
    """
    g = case.train.cam_tappet
    direct = _cycle(case, cam_speed_rpm, cam_step_deg)
    fast = _cycle(case, cam_speed_rpm, cam_step_deg, ehl.film_evaluator(case.lubricant, g.e_prime))
    frames = {"direct": direct, "evaluator": fast}
    fig, (ax,), _ = cycle_axes(1, frames, width=7.5, height=3.0)
    draw_cycle(frames, "h_s [m]", ax=ax, scale=1e6, ylabel=f"h_s [µm] at {cam_speed_rpm:.0f} r/min")
    ax.set_xlabel("")
    fig.tight_layout()
    return fig, pd.concat({"direct": direct, "evaluator": fast}, names=["solver"])


def single_contact_figure(
    case,
    cam_speed_rpm=2000.0,
    viscosity_factor=1.0,
    eyring_stress_MPa=10.0,
    contact_force_N=800.0,
    cam_angle_deg=130.0,
):
    """One contact on the flank, solved and drawn (the slider view of notebook 03,
    ``vtlib.widgets.film_view``): the case's cam and geometry at ``cam_angle_deg``, its oil
    with the viscosity scaled and the Eyring stress set, the contact force given.

    Returns
    -------
    (Figure, DataFrame of the film's numbers: one column ``value`` indexed by ``quantity``,
    ``h_s [m]`` (the film's share of the approach), ``h_c [m]``, ``h_min [m]``, ``p_max [Pa]``,
    ``K_oil [N/m]`` (-L dw/dh_s, the default definition), ``lambda [-]``, ``M [-]``)
    """
    g = case.train.cam_tappet
    base = case.lubricant
    lub = base.with_changes(eta0=base.eta0 * viscosity_factor, tau0=eyring_stress_MPa * 1e6)
    omega = cam_speed_rpm * 2 * math.pi / 60
    k = cam.flat_tappet_kinematics(case.cam, g.base_radius, omega, math.radians(cam_angle_deg))
    R = float(k.radius_of_curvature[0])
    ue, us = float(k.entrainment_velocity[0]), float(k.sliding_velocity[0])
    w = contact_force_N / g.cam_width
    r = ehl.solve_line_contact(w, R, g.e_prime, ue, us, lub, roughness=g.composite_roughness)
    k_oil = r.k_oil(g.cam_width)  # -L dw/dh_s, the default film definition
    fig, ax = plt.subplots(figsize=(7, 3.4))
    draw_contact(
        r,
        ax=ax,
        title=f"{cam_angle_deg:.0f} deg, {cam_speed_rpm:.0f} r/min, "
        f"{contact_force_N:.0f} N, R = {R * 1e3:.1f} mm, u_e = {ue:.2f} m/s\n"
        f"h_s {r.h_s * 1e6:.3g} µm, h_c {r.h_c * 1e6:.3g} µm, h_min {r.h_min * 1e6:.3g} µm, "
        f"p_max {r.p_max / 1e9:.3g} GPa, K_oil(h_s) {k_oil / 1e6:.3g} MN/m, "
        f"lambda {r.lambda_ratio:.3g}",
    )
    fig.tight_layout()
    values = {
        "h_s [m]": r.h_s,
        "h_c [m]": r.h_c,
        "h_min [m]": r.h_min,
        "p_max [Pa]": r.p_max,
        "K_oil [N/m]": k_oil,
        "lambda [-]": r.lambda_ratio,
        "M [-]": r.moes_M,
    }
    return fig, scalars_frame(values)
