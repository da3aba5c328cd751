"""Figures of the coupled dynamics (notebook 05, docs/model.md section 6): vtlib.dynamics
simulates, these draw."""

from __future__ import annotations

import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from vtlib import dynamics
from vtlib.plots._common import scalars_frame
from vtlib.plots.readable import number

PANELS = ("contact force", "valve lift", "DTE", "film thickness", "pushrod stress")

JUMP_SEARCH = {
    "low_rpm": 1000.0,
    "high_rpm": 3000.0,
    "tolerance_rpm": 25.0,
    "cam_step_deg": 0.2,
    "max_cycles": 4,
}
"""The bisection for the jump speed (``vtlib.dynamics.jump_speed``) of notebook 05's figures:
between 1000 and 3000 r/min to 25 r/min, a 0.2 deg cam step, at most four cycles per run."""


def search_jump_speed(
    case, tolerance_rpm=JUMP_SEARCH["tolerance_rpm"], cam_step_deg=JUMP_SEARCH["cam_step_deg"]
):
    """The train's jump speed [r/min] by ``JUMP_SEARCH`` (its tolerance and step may be
    coarsened)."""
    search = JUMP_SEARCH | {"tolerance_rpm": tolerance_rpm, "cam_step_deg": cam_step_deg}
    speed, _ = dynamics.jump_speed(dynamics=dynamics.prepare(case), **search)
    return speed


# ---------------------------------------------------------------- panels

REGIME_SHADES = {
    "mixed": ("tab:orange", 0.10),
    "boundary": ("tab:red", 0.18),
    "reversal": ("tab:purple", 0.28),
    "separated": ("0.55", 0.10),
}
"""Colour and opacity of each lubrication regime (the frame's ``regime`` column) shaded on a
cycle plot; full film and dry are left clear."""

STIFF_FILM_STRIP = ("tab:green", 0.5, 0.05)
"""Colour, opacity and height (a fraction of the panel, at its top) of the strip that marks the
frame's ``stiff film`` angles (K_fa above 10 K_d: the film much stiffer than the dry contact,
its stiffness not informative). A strip, not a shade: the flag holds over most of the loaded
event and overlaps the regimes."""
STIFF_FILM_LABEL = "stiff film (top strip)"


def regime_handles(frame, regimes=tuple(REGIME_SHADES), prefix="", stiff_film=True):
    """Legend patches of the shaded regimes (``REGIME_SHADES``) that ``frame`` holds, each
    labelled ``prefix`` + its name, and of the stiff-film strip where it has one."""
    if "regime" not in frame.columns:
        return []
    reg = set(frame["regime"].to_numpy())
    handles = [
        plt.Rectangle(
            (0, 0), 1, 1, color=REGIME_SHADES[n][0], alpha=REGIME_SHADES[n][1], label=prefix + n
        )
        for n in regimes
        if n in reg
    ]
    if stiff_film and _stiff_film(frame).any():
        colour, alpha, _ = STIFF_FILM_STRIP
        handles.append(
            plt.Rectangle((0, 0), 1, 1, color=colour, alpha=alpha, label=prefix + STIFF_FILM_LABEL)
        )
    return handles


def _stiff_film(frame):
    """The frame's ``stiff film`` flags as a bool array (all False where it has none)."""
    if "stiff film" not in frame.columns:
        return np.zeros(len(frame), bool)
    return frame["stiff film"].fillna(False).to_numpy(dtype=bool)


def _spans(x, on):
    """(start, stop) cam angles of the runs of ``on`` over the grid ``x``, each widened by
    half a step."""
    half = 0.5 * (x[1] - x[0]) if x.size > 1 else 0.0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
    return [(x[a] - half, x[b - 1] + half) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _cam_angles(frame):
    """A frame's cam angles [deg]: its ``cam_angle [deg]`` column, else its index."""
    if "cam_angle [deg]" in frame.columns:
        return frame["cam_angle [deg]"].to_numpy(dtype=float)
    return frame.index.to_numpy(dtype=float)


BAND_OPACITY = 3.0
"""How much more opaque a regime is in :func:`draw_regime_bands` than shaded over a panel."""


def _band_patch(x, y, width, name=None, label=None):
    """One rectangle of a regime band: ``name``'s colour (``REGIME_SHADES``), or an outline."""
    if name is None:
        return plt.Rectangle((x, y), width, 0.8, fill=False, ec="0.4", lw=0.6, label=label)
    colour, alpha = REGIME_SHADES[name]
    return plt.Rectangle(
        (x, y), width, 0.8, color=colour, alpha=min(1.0, BAND_OPACITY * alpha), lw=0, label=label
    )


def draw_regime_bands(ax, frames, regimes=tuple(REGIME_SHADES)):
    """The regime of several frames (dict label -> frame with a ``regime`` column) as one band
    per label over the cam angle, top to bottom, in the colours of ``REGIME_SHADES`` (more
    opaque); full film is left clear. For figures that overlay several frames' curves, where
    one panel cannot be shaded for all of them.

    Returns the Axes, with a key of the regimes present (full film included).
    """
    present = set()
    for k, frame in enumerate(frames.values()):
        x = _cam_angles(frame)
        reg = frame["regime"].to_numpy()
        present |= set(reg)
        half = 0.5 * (x[1] - x[0]) if x.size > 1 else 0.5
        ax.add_patch(_band_patch(x[0] - half, k - 0.4, x[-1] - x[0] + 2 * half))
        for name in regimes:
            for a, b in _spans(x, reg == name):
                ax.add_patch(_band_patch(a, k - 0.4, b - a, name))
    ax.set_yticks(range(len(frames)), list(frames), fontsize=8)
    ax.set_ylim(len(frames) - 0.5, -0.5)
    ax.tick_params(axis="y", length=0)
    handles = [_band_patch(0, 0, 1, n, label=n) for n in regimes if n in present]
    if "full film" in present:
        handles.append(_band_patch(0, 0, 1, label="full film"))
    ax.legend(
        handles=handles,
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.0, 1.0),
        title="regime",
        title_fontsize=7,
    )
    return ax


def draw_regimes(ax, frame, regimes=tuple(REGIME_SHADES), legend=False, stiff_film=True):
    """Shade the cam angles of each regime (``REGIME_SHADES``) of a frame with a ``regime``
    column (a simulation's, indexed by cam angle, or one with a ``cam_angle [deg]`` column:
    ``vtlib.ehl.cycle``, ``vtlib.contact.stiffness_over_cycle``), and mark its ``stiff film``
    angles with a strip at the panel's top (``STIFF_FILM_STRIP``).

    Returns the Axes; with ``legend`` a small legend of the shaded regimes present.
    """
    if "regime" not in frame.columns:
        return ax
    x = _cam_angles(frame)
    reg = frame["regime"].to_numpy()
    for name in regimes:
        colour, alpha = REGIME_SHADES[name]
        for a, b in _spans(x, reg == name):
            ax.axvspan(a, b, color=colour, alpha=alpha, lw=0)
    colour, alpha, height = STIFF_FILM_STRIP
    for a, b in _spans(x, _stiff_film(frame) if stiff_film else np.zeros(x.size, bool)):
        ax.axvspan(a, b, ymin=1.0 - height, ymax=1.0, color=colour, alpha=alpha, lw=0)
    handles = regime_handles(frame, regimes, stiff_film=stiff_film)
    if legend and handles:
        ax.legend(handles=handles, fontsize=7, loc="upper left", title="regime",
                  title_fontsize=7)  # fmt: skip
    return ax


def draw_response(results, labels=None, xlim=(90.0, 270.0), rigid_force=None, axes=None):
    """Contact force, valve lift, DTE, film thickness and pushrod stress over cam angle, one
    stacked panel each.

    Parameters
    ----------
    results : SimulationResult or sequence of them
    labels : sequence of str or None  legend entries (default: speed and film setting)
    xlim : (float, float)  cam-angle range [deg]
    rigid_force : sequence of arrays or None  quasi-static rigid-train force per result [N],
        drawn dashed on the contact-force panel
    axes : five Axes or None

    Returns
    -------
    the five Axes
    """
    if not isinstance(results, list | tuple):
        results = [results]
    if labels is None:
        labels = [
            f"{r.settings.cam_speed_rpm:.0f} r/min, {'oil film' if r.settings.oil_film else 'dry'}"
            for r in results
        ]
    if axes is None:
        _, axes = plt.subplots(len(PANELS), 1, figsize=(8, 9), sharex=True)
    for k, (r, label) in enumerate(zip(results, labels, strict=True)):
        f = r.frame
        x = f.index.values
        colour = f"C{k}"
        axes[0].plot(x, f["contact force [N]"], color=colour, lw=1, label=label)
        if rigid_force is not None:
            axes[0].plot(x, rigid_force[k], color=colour, lw=0.8, ls="--")
        jump = f["jump"].values
        if jump.any():
            axes[0].plot(x[jump], np.zeros(jump.sum()), "x", color=colour, ms=3)
        axes[1].plot(x, 1e3 * f["valve lift [m]"], color=colour, lw=1)
        axes[1].plot(x, 1e3 * f["kinematic valve lift [m]"], color="k", lw=0.6, ls=":")
        axes[2].plot(x, 1e6 * f["DTE [m]"], color=colour, lw=1)
        axes[3].plot(x, 1e6 * f["h_c [m]"], color=colour, lw=1)
        axes[3].plot(x, 1e6 * f["h_min [m]"], color=colour, lw=0.6, ls="--")
        axes[4].plot(x, 1e-6 * f["pushrod stress (compression +) [Pa]"], color=colour, lw=1)
        if k == 0:
            for ax in axes:
                draw_regimes(ax, f)
    if all(not np.isfinite(r.frame["h_c [m]"].to_numpy()).any() for r in results):
        axes[3].set_ylim(0.0, 1.0)  # dry runs only: an empty panel says why
        axes[3].text(0.5, 0.5, "dry contact: no oil film", ha="center", va="center",
                     transform=axes[3].transAxes, fontsize=9, color="0.4")  # fmt: skip
    axes[0].set_ylabel("contact force [N]")
    axes[1].set_ylabel("valve lift [mm]\n(dotted: kinematic)")
    axes[2].set_ylabel("DTE [µm]")
    axes[3].set_ylabel("film [µm]\n(h_c, h_min dashed)")
    axes[4].set_ylabel("pushrod stress [MPa]\n(compression +)")
    axes[-1].set_xlabel("cam angle [deg]")
    axes[0].legend(fontsize=8, loc="upper right")
    for ax in axes:
        ax.set_xlim(*xlim)
        ax.grid(alpha=0.3)
    return axes


# ---------------------------------------------------------------- the figures of notebook 05


def response_figure(case, cam_speed_rpm=1500.0, cam_step_deg=0.1):
    """Contact force, valve lift, DTE, film and pushrod stress at one speed, with the oil film
    and with the dry contact alone; dashed, the rigid train's quasi-static force
    (``vtlib.dynamics.rigid_train_force``).

    Returns
    -------
    (Figure, DataFrame of both results' frames, outer index ``run``: ``oil film``, ``dry``)
    """
    prepared = dynamics.prepare(case)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the step check: the notebook prints it
        runs = [
            dynamics.simulate(
                dynamics=prepared,
                cam_speed_rpm=cam_speed_rpm,
                cam_step_deg=cam_step_deg,
                oil_film=film,
            )
            for film in (True, False)
        ]
    theta = np.radians(runs[0].frame.index.to_numpy(dtype=float))
    rigid = dynamics.rigid_train_force(case, theta, cam_speed_rpm, prepared)
    fig, axes = plt.subplots(len(PANELS), 1, figsize=(8, 9), sharex=True)
    draw_response(runs, rigid_force=[rigid, rigid], axes=axes)
    # the runs and the key to the shading (the oil film run's regimes) above the panels, clear
    # of the curves
    handles, _ = axes[0].get_legend_handles_labels()
    axes[0].legend(
        handles=handles + regime_handles(runs[0].frame, prefix="shaded: "),
        fontsize=8,
        loc="lower center",
        bbox_to_anchor=(0.5, 1.02),
        ncols=3,
        borderaxespad=0.0,
        frameon=False,
    )
    fig.tight_layout()
    data = pd.concat(
        {("oil film" if r.settings.oil_film else "dry"): r.frame for r in runs}, names=["run"]
    )
    return fig, data


def spring_force_figure(case, cam_speed_rpm=1500.0, cam_step_deg=0.1, xlim=(90.0, 290.0)):
    """The valve spring's internal force at its retainer and at its seat over the event, and
    the closing impact (notebook 05; docs/model.md sections 1, 6).

    Top: the coil's force in its element at the retainer and in its element at the seat,
    beside the static spring's ``F_0 + k x`` at the valve's lift (with the spring in several
    elements the two ends differ by the coil's inertia: surge). Bottom: the valve lift and its
    velocity around the closing, the closing impact (the first seat closure after the maximum
    lift) marked with its seating velocity, and the bounces after it. Both panels shade the
    cam contact's regimes (:func:`draw_regimes`).

    Returns
    -------
    (Figure, DataFrame: the frame's columns drawn, with the closing impact's angle [deg],
    seating velocity [m/s], bounce count and height [m] in ``attrs``)
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the step check: the notebook prints it
        r = dynamics.simulate(case, cam_speed_rpm=cam_speed_rpm, cam_step_deg=cam_step_deg)
    f = r.frame
    train = case.train
    retainer = f["valve spring force, retainer (compression +) [N]"]
    seat = f["valve spring force, seat (compression +) [N]"]
    static = train.spring_preload + train.spring_rate * f["valve lift [m]"]
    vs = f["valve seating velocity [m/s]"].dropna()
    closing = float(vs.index[0]) if len(vs) else float("nan")
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax1.plot(f.index, retainer, label="at the retainer")
    ax1.plot(f.index, seat, label="at the seat")
    ax1.plot(f.index, static, "k--", lw=0.8, label="static spring F0 + k x")
    ax1.set_ylabel("spring force [N]")
    for ax in (ax1, ax2):  # the cam contact's regimes, as on every cycle plot
        draw_regimes(ax, f)
    handles, _ = ax1.get_legend_handles_labels()
    ax1.legend(handles=handles + regime_handles(f, prefix="shaded: "), fontsize=7, ncols=2,
               loc="lower center", bbox_to_anchor=(0.42, 0.0))  # fmt: skip
    ax1.set_title(
        f"Valve spring in {train.spring.element_count} elements, {cam_speed_rpm:.0f} r/min",
        fontsize=9,
    )
    ax2.plot(f.index, 1e3 * f["valve lift [m]"], label="valve lift [mm]")
    ax2.plot(f.index, f["valve velocity [m/s]"], label="valve velocity [m/s]")
    if np.isfinite(closing):
        ax2.axvline(closing, color="k", lw=0.8, ls=":")
        ax2.annotate(
            f"closing impact {r.seating_velocity:.3f} m/s; {r.bounce_count} bounce(s), "
            f"{1e6 * r.bounce_height:.1f} µm",
            (closing, 0.0),
            xytext=(-5, 20),
            textcoords="offset points",
            fontsize=7,
            ha="right",
        )
    ax2.set_xlim(*xlim)
    ax2.set_xlabel("cam angle [deg]")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    columns = [
        "valve spring force, retainer (compression +) [N]",
        "valve spring force, seat (compression +) [N]",
        "valve lift [m]",
        "valve velocity [m/s]",
        "valve seating velocity [m/s]",
    ]
    data = f[columns].copy()
    data.attrs.update(
        {
            "closing impact [deg]": closing,
            "seating velocity [m/s]": r.seating_velocity,
            "bounce count [-]": r.bounce_count,
            "bounce height [m]": r.bounce_height,
        }
    )
    return fig, data


def speed_figure(
    case,
    cam_speeds_rpm=(1000.0, 1500.0, 2000.0, 2500.0, 3000.0, 3500.0),
    cam_step_deg=0.2,
    jump_speed_rpm=None,
    jump_tolerance_rpm=JUMP_SEARCH["tolerance_rpm"],
    max_cycles=None,
):
    """Peak and lowest contact force over the main event (kinematic lift above 10 % of its
    maximum) against cam speed, with the jump speed marked, and the whole cycle's peak (the
    flank's acceleration pulse below the jump; the landings' impacts above it).

    Parameters
    ----------
    jump_speed_rpm : float or None  [r/min]  None: found by ``JUMP_SEARCH`` at this figure's
        cam step and ``jump_tolerance_rpm``
    max_cycles : int or None  the runs' cycle limit (None: the simulation's)

    Returns
    -------
    (Figure, DataFrame indexed by ``cam_speed [rpm]``: the main event's peak and lowest force,
    the whole cycle's peak [N], the jump speed)
    """
    if jump_speed_rpm is None:
        jump_speed_rpm = search_jump_speed(case, jump_tolerance_rpm, cam_step_deg)
    prepared = dynamics.prepare(case)
    speeds = np.asarray(cam_speeds_rpm, dtype=float)
    peaks, lows, cycle_peaks = [], [], []
    for rpm in speeds:
        limit = {} if max_cycles is None else {"max_cycles": max_cycles}
        f = dynamics.simulate(
            dynamics=prepared, cam_speed_rpm=rpm, cam_step_deg=cam_step_deg, warn=False, **limit
        ).frame
        kin = f["kinematic valve lift [m]"]
        event = kin > 0.1 * kin.max()
        peaks.append(f.loc[event, "contact force [N]"].max())
        lows.append(f.loc[event, "contact force [N]"].min())
        cycle_peaks.append(f["contact force [N]"].max())
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(speeds, peaks, "o-", label="peak over the main event")
    ax.plot(speeds, lows, "s-", label="lowest over the main event")
    # the cycle's peak can be a landing's impact many times the event's: marked off the scale
    top = 1.3 * max(max(peaks), 1.0)
    shown = np.minimum(cycle_peaks, top)
    ax.plot(speeds, shown, "^:", color="0.45", label="peak over the cycle (impacts too)")
    for x, y in zip(speeds, cycle_peaks, strict=True):
        if y > top:
            label = f"{y / 1e3:.3g} kN, off the scale"
            ax.annotate(label, (x, top), xytext=(-4, -14), textcoords="offset points",
                        ha="right", fontsize=7, color="0.35")  # fmt: skip
    ax.set_ylim(0.0, 1.05 * top)
    ax.axvline(jump_speed_rpm, color="k", ls=":", label=f"jump {jump_speed_rpm:.0f} r/min")
    ax.set_xlabel("cam speed [r/min]")
    ax.set_ylabel("contact force [N]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    data = pd.DataFrame(
        {
            "peak event contact force [N]": peaks,
            "lowest event contact force [N]": lows,
            "peak cycle contact force [N]": cycle_peaks,
        },
        index=pd.Index(speeds, name="cam_speed [rpm]"),
    )
    data["jump speed of the train [rpm]"] = jump_speed_rpm
    return fig, data


def step_convergence_figure(
    case,
    cam_steps_deg=(0.2, 0.1, 0.05),
    speed_over_jump=1.15,
    jump_speed_rpm=None,
    jump_tolerance_rpm=JUMP_SEARCH["tolerance_rpm"],
    jump_cam_step_deg=JUMP_SEARCH["cam_step_deg"],
):
    """The contact force above the jump speed (``speed_over_jump`` times it) for runs that
    differ only in the cam step (at most four cycles each).

    Returns
    -------
    (Figure, DataFrame indexed by cam angle: the contact force [N] of each step)
    """
    if jump_speed_rpm is None:
        jump_speed_rpm = search_jump_speed(case, jump_tolerance_rpm, jump_cam_step_deg)
    prepared = dynamics.prepare(case)
    speed = speed_over_jump * jump_speed_rpm
    runs = [
        dynamics.simulate(
            dynamics=prepared, cam_speed_rpm=speed, cam_step_deg=step, warn=False, max_cycles=4
        )
        for step in cam_steps_deg
    ]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for r in runs:
        f = r.frame
        ax.plot(
            f.index, f["contact force [N]"], lw=0.9, label=f"step {r.settings.cam_step_deg:g} deg"
        )
    draw_regimes(ax, runs[-1].frame)
    ax.set_xlim(90.0, 270.0)
    ax.set_xlabel("cam angle [deg]")
    ax.set_ylabel("contact force [N]")
    ax.set_title(f"{speed:.0f} r/min ({speed_over_jump:g} times the jump speed)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    data = pd.concat(
        {f"step {r.settings.cam_step_deg:g} deg": r.frame["contact force [N]"] for r in runs},
        axis=1,
    )
    return fig, data


SLIDER_BISECTION = 3
"""Halvings of a step where a contact switches in the slider view of notebook 05."""


def response_summary_figure(
    case,
    cam_speed_rpm=2000.0,
    valve_lash_mm=None,
    spring_preload_N=None,
    damping_ratio=None,
    viscosity_mPa_s=None,
    oil_film=True,
    cam_step_deg=0.5,
):
    """The response of a changed train, compact: contact force, valve lift, DTE, film and
    pushrod stress beside a panel of its numbers (the slider view of notebook 05,
    ``vtlib.widgets.response_view``; at most four cycles).

    Parameters
    ----------
    cam_speed_rpm : float  [r/min]
    valve_lash_mm : float or None  [mm]  None: the case's
    spring_preload_N : float or None  [N]  None: the case's
    damping_ratio : float or None  [-]  None: the case's
    viscosity_mPa_s : float or None  ambient oil viscosity [mPa s]; None: the case's
    oil_film : bool
    cam_step_deg : float  [deg]  coarser than the simulation's default, so that a slider
        answers within a few seconds

    Returns
    -------
    (Figure, DataFrame of its numbers: one column ``value`` indexed by ``quantity``: cam speed,
    oil film, peak contact force, contact force at the nose (180 deg), peak pushrod stress,
    DTE range, jump, bounce, periodicity error, in SI)
    """
    changes = {
        "valve_lash": None if valve_lash_mm is None else 1e-3 * valve_lash_mm,
        "spring_preload": spring_preload_N,
        "damping_ratio": damping_ratio,
        "viscosity": None if viscosity_mPa_s is None else 1e-3 * viscosity_mPa_s,
    }
    changed = dynamics.case_with(case, **{k: v for k, v in changes.items() if v is not None})
    # contact switches located to 1/8 of the step (3 halvings, not the default 6): at 0.5 deg
    # the figures move by 0.7 % at most and the run takes half the time (benchmarks/sliders.py)
    result = dynamics.simulate(
        changed, cam_speed_rpm, cam_step_deg, oil_film=oil_film, max_cycles=4,
        max_bisection=SLIDER_BISECTION, warn=False,
    )  # fmt: skip
    f = result.frame
    nose = float(f["contact force [N]"].iloc[int(np.abs(f.index - 180.0).argmin())])
    values = {
        "cam speed [rpm]": result.settings.cam_speed_rpm,
        "oil film": result.settings.oil_film,
        "peak contact force [N]": float(f["contact force [N]"].max()),
        "contact force at the nose [N]": nose,
        "peak pushrod stress [Pa]": float(f["pushrod stress (compression +) [Pa]"].max()),
        "DTE range [m]": float(np.ptp(f["DTE [m]"])),
        "jump": bool(result.jumped),
        "bounce": bool(result.bounced),
        "periodicity error": float(result.periodicity_error),
    }
    fig = plt.figure(figsize=(10.5, 5.2))
    grid = fig.add_gridspec(2, 3)
    axes = [fig.add_subplot(grid[i, j]) for i, j in ((0, 0), (0, 1), (0, 2), (1, 0), (1, 1))]
    draw_response(result, axes=axes)
    for ax in axes:
        ax.set_xlabel("cam angle [deg]")
    text = fig.add_subplot(grid[1, 2])
    text.axis("off")
    lines = [
        f"{cam_speed_rpm:.0f} r/min, {'oil film' if oil_film else 'dry contact'}, "
        f"cam step {cam_step_deg:g} deg",
        f"lash {1e3 * changed.train.valve_lash:.2f} mm, "
        f"preload {changed.train.spring_preload:.0f} N",
        f"damping ratio {changed.train.damping_ratio:.2f}, "
        f"eta0 {1e3 * changed.lubricant.eta0:.1f} mPa s",
        "",
        f"peak contact force {number(values['peak contact force [N]'])} N",
        f"at the nose {number(nose)} N",
        f"peak pushrod stress {number(1e-6 * values['peak pushrod stress [Pa]'])} MPa",
        f"DTE range {number(1e6 * values['DTE range [m]'])} µm",
        f"jump: {'yes' if values['jump'] else 'no'}, bounce: {'yes' if values['bounce'] else 'no'}",
    ]
    text.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", fontsize=9, transform=text.transAxes)
    handles = regime_handles(f)
    if handles:  # the key to the panels' shading
        text.legend(handles=handles, loc="lower left", fontsize=8, ncols=2, frameon=False,
                    title="shaded: the regime", title_fontsize=8, alignment="left")  # fmt: skip
    # a fixed layout (its labels are fixed): tight_layout would cost a tenth of a second a move
    fig.subplots_adjust(left=0.07, right=0.99, bottom=0.09, top=0.98, wspace=0.35, hspace=0.32)
    return fig, scalars_frame(values)


# ---------------------------------------------------------------- the cam-tappet law


def _one_run(case, cam_speed_rpm, cam_step_deg, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the step check: the notebook prints it
        return dynamics.simulate(
            case, cam_speed_rpm=cam_speed_rpm, cam_step_deg=cam_step_deg, **options
        )


def mixed_lubrication_figure(case, cam_speed_rpm=2000.0, cam_step_deg=0.1, xlim=(95.0, 265.0)):
    """The cam-tappet law over one simulated cycle (docs/model.md sections 5.1-5.4): lambda and
    the asperities' load share; the film's separation h_s beside h_c and h_min; the film's and
    the asperities' stiffness beside the dry contact's; the camshaft friction torque, film and
    asperities, and the tappet's bore friction. The regimes shaded (``REGIME_SHADES``).

    Returns
    -------
    (Figure, DataFrame: the simulation's frame)
    """
    r = _one_run(case, cam_speed_rpm, cam_step_deg)
    f = r.frame
    x = f.index.to_numpy(dtype=float)
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    ax = axes[0]
    ax.semilogy(x, f["lambda [-]"], color="C0", lw=1, label="lambda = h_min / sigma")
    ax.axhline(3.0, color="C0", lw=0.5, ls=":")
    ax.set_ylabel("lambda [-]")
    share = ax.twinx()
    share.plot(x, 100 * f["asperity load share [-]"], color="C3", lw=1)
    share.set_ylabel("asperity load share [%]", color="C3")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[1]
    for column, style in (("h_s [m]", "-"), ("h_c [m]", "--"), ("h_min [m]", ":")):
        if f[column].notna().any():
            ax.semilogy(x, 1e6 * f[column], ls=style, lw=1, label=column.split(" ")[0])
    ax.set_ylabel("film [µm]")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[2]
    for column in ("K_oil [N/m]", "K_asp [N/m]", "K_fa [N/m]", "K_d [N/m]", "K_c [N/m]"):
        values = f[column].where(f[column] > 0)
        ax.semilogy(x, 1e-6 * values, lw=1, label=column.split(" ")[0])
    ax.set_ylabel("stiffness [MN/m]")
    ax.legend(fontsize=7, loc="upper right", ncol=3)
    ax = axes[3]
    ax.plot(x, f["camshaft friction torque, film [N m]"], lw=1, label="torque, film")
    ax.plot(x, f["camshaft friction torque, asperities [N m]"], lw=1, label="torque, asperities")
    ax.set_ylabel("camshaft friction\ntorque [N m]")
    bore = ax.twinx()
    bore.plot(x, f["bore friction [N]"], color="C4", lw=0.8, ls="--")
    bore.set_ylabel("bore friction [N]\n(dashed, + up)", color="C4")
    ax.legend(fontsize=7, loc="upper right")
    for k, a in enumerate(axes):
        draw_regimes(a, f, legend=k == 1)
        a.grid(alpha=0.3)
        a.set_xlim(*xlim)
    axes[-1].set_xlabel("cam angle [deg]")
    axes[0].set_title(
        f"{cam_speed_rpm:.0f} r/min, film definition {r.settings.film_definition!r}", fontsize=9
    )
    fig.tight_layout()
    return fig, f


def reversal_figure(case, cam_speed_rpm=2000.0, cam_step_deg=0.1, half_window_deg=8.0):
    """The entrainment reversal (docs/model.md section 5.3): the film and the contact force
    around each change of sign of u_e, with the reversal's film (the rigid squeeze film, or
    the wedge's where thicker) and with the quasi-steady film at the evaluator's floor
    (``reversal=False``).

    Returns
    -------
    (Figure, DataFrame of both runs' frames around the crossings, outer index ``run``)
    """
    runs = {
        "reversal": _one_run(case, cam_speed_rpm, cam_step_deg),
        "floored quasi-steady": _one_run(case, cam_speed_rpm, cam_step_deg, reversal=False),
    }
    f = runs["reversal"].frame
    x = f.index.to_numpy(dtype=float)
    ue = f["u_e [m/s]"].to_numpy()
    loaded = ~f["unloaded"].to_numpy()
    sign = np.flatnonzero((np.sign(ue[1:]) != np.sign(ue[:-1])) & loaded[1:])
    crossings = x[1:][sign]
    fig, axes = plt.subplots(2, max(len(crossings), 1), figsize=(9, 5), squeeze=False)
    parts = []
    for j, c in enumerate(crossings):
        window = (x > c - half_window_deg) & (x < c + half_window_deg)
        for k, (name, r) in enumerate(runs.items()):
            g = r.frame[window]
            axes[0, j].plot(g.index, 1e9 * g["h_c [m]"], color=f"C{k}", lw=1, label=name)
            axes[1, j].plot(g.index, g["contact force [N]"], color=f"C{k}", lw=1)
            parts.append(g.assign(crossing=c).set_index("crossing", append=True))
        for a in axes[:, j]:
            draw_regimes(a, f[window], regimes=("reversal",), stiff_film=False)
            a.grid(alpha=0.3)
        axes[0, j].set_title(f"u_e changes sign at {c:.1f} deg", fontsize=9)
        axes[1, j].set_xlabel("cam angle [deg]")
    axes[0, 0].set_ylabel("h_c [nm]")
    axes[1, 0].set_ylabel("contact force [N]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{cam_speed_rpm:.0f} r/min; shaded: the reversal window", fontsize=9)
    fig.tight_layout()
    n = len(parts) // 2 if parts else 0
    data = pd.concat(
        {name: pd.concat(parts[k::2]) for k, name in enumerate(runs)} if n else {},
        names=["run"],
    )
    return fig, data
