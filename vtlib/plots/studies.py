"""Figures of the speed studies (notebook 07): vtlib.studies computes, these draw.

Each figure takes the sweep (``vtlib.studies.speed_sweep``, computed once for all of them)
and returns (Figure, DataFrame of what it draws).
"""

from __future__ import annotations

import textwrap

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import pandas as pd

from vtlib import studies
from vtlib.plots.dynamics import draw_regimes, regime_handles
from vtlib.plots.modes import draw_compliance_budget
from vtlib.plots.readable import styled

_FILM_STYLE = {
    True: dict(color="C0", ls="-", label="with oil film"),
    False: dict(color="C3", ls="--", label="dry contact only"),
}


def _mark_critical(ax, critical, label=False):
    """Shade the upturn bracket; a dotted line at the first separated speed."""
    if critical is None:
        return
    if critical.upturn is not None:
        ax.axvspan(
            *critical.upturn,
            color="orange",
            alpha=0.25,
            lw=0,
            label="force upturn" if label else None,
        )
    if critical.separation is not None:
        ax.axvline(
            critical.separation[1],
            color="k",
            ls=":",
            lw=1,
            label=f"first {critical.separation_column.split(' [')[0]}" if label else None,
        )


def speed_study_figure(sweep, *, films=None):
    """K_oil, peak contact force, minimum film thickness and DTE against cam speed.

    Four panels over the sweep's speeds, with and without the oil film; film statistics over
    the EHL regime (docs/model.md section 8); the critical-speed bracket (with film) shaded.

    Parameters
    ----------
    sweep : vtlib.studies.SpeedSweep
    films : tuple of bool, optional
        Which oil-film settings to draw (default: those in the sweep).

    Returns
    -------
    (Figure, DataFrame ``sweep.summary``)
    """
    films = films or tuple(sweep.critical)
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    (ax_k, ax_f), (ax_h, ax_d) = axes
    crit = sweep.critical.get(True, next(iter(sweep.critical.values())))
    for film in films:
        s = sweep.summary_for(film)
        n = s.index.to_numpy(dtype=float)
        style = _FILM_STYLE[film]
        ax_f.plot(n, s["peak contact force [N]"], marker="o", ms=3, **style)
        ax_f.plot(n, s["peak contact force, main event [N]"], ls=":", lw=0.8, color=style["color"])
        ax_d.plot(n, s["DTE peak [m]"] * 1e6, marker="o", ms=3, **style)
        ax_d.plot(
            n,
            s["DTE RMS (valve event) [m]"] * 1e6,
            marker=".",
            ms=3,
            alpha=0.6,
            color=style["color"],
            ls=":",
        )
        if film:
            for col, fmt, colour, label in (
                ("K_oil median (EHL regime) [N/m]", "o-", "C0", "median"),
                (
                    "K_oil harmonic mean (EHL regime) [N/m]",
                    "s--",
                    "C1",
                    "harmonic mean (mean compliance)",
                ),
                ("K_oil at peak force [N/m]", "^:", "C2", "at the peak force"),
            ):
                k = s[col].to_numpy(dtype=float)
                ax_k.plot(n, np.where(k > 0, k, np.nan) / 1e6, fmt, ms=3, color=colour, label=label)
            h_min = s["h_min min (EHL regime) [m]"].to_numpy(dtype=float)
            ax_h.plot(n, h_min * 1e6, "o-", ms=3, color="C0", label="min h_min")
            # lambda = h_min / sigma is the same curve: a second scale, not a second line
            ratio = s["lambda min (EHL regime) [-]"].to_numpy(dtype=float) / h_min
            per_um = float(np.nanmedian(ratio)) * 1e-6  # lambda per micron
            if np.isfinite(per_um) and per_um > 0:
                ax_l = ax_h.secondary_yaxis(
                    "right", functions=(lambda h, k=per_um: h * k, lambda lam, k=per_um: lam / k)
                )
                ax_l.set_ylabel("lambda = h_min / sigma [-]")
    for k, ax in enumerate(axes.ravel()):
        _mark_critical(ax, crit, label=(k == 1))
        ax.grid(True, alpha=0.3)
    ax_k.set_yscale("log")
    ax_k.set_ylabel("K_oil, EHL regime [MN/m]")
    ax_k.set_title("Oil film stiffness (values > 0 shown)")
    ax_k.legend(fontsize="small")
    ax_f.set_ylabel("peak contact force [N]\n(dotted: main event only)")
    ax_f.set_title("Cam-tappet contact force")
    ax_f.legend(fontsize="small")
    ax_h.set_ylabel("min h_min, EHL regime [µm]")
    ax_h.set_title("Minimum film thickness")
    ax_d.set_ylabel("DTE [µm]: peak |.|, RMS (dotted)")
    ax_d.set_title("Dynamic transmission error")
    ax_d.legend(fontsize="small")
    for ax in axes[1]:
        ax.set_xlabel("cam speed [r/min]")
    if crit is not None:
        fig.suptitle(f"Critical speed (with film): {crit.describe()}", fontsize="medium")
    fig.tight_layout()
    return fig, sweep.summary


CRITICAL_COLUMNS = (
    "cam_speed [rpm]",
    "oil_film",
    "peak contact force, main event [N]",
    "peak contact force [N]",
    "separated [deg]",
    "jump [deg]",
)
"""The summary columns the critical-speed figure draws from."""


def critical_speed_figure(sweep):
    """Peak contact force against cam speed on log-log axes, with the rule's slope guides.

    A rigid train's force, spring plus inertia, grows at most as n^2; the critical-speed rule
    (vtlib.studies.detect_critical_speed) looks for growth faster than n^max_log_slope.

    Returns
    -------
    (Figure, DataFrame of the summary's ``CRITICAL_COLUMNS``)
    """
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for film, crit in sweep.critical.items():
        s = sweep.summary_for(film)
        n = s.index.to_numpy(dtype=float)
        f = s["peak contact force [N]"].to_numpy(dtype=float)
        ax.loglog(n, f, marker="o", ms=3, **_FILM_STYLE[film])
        sep = s[crit.separation_column].to_numpy(dtype=float) > crit.min_separated_deg
        if np.any(sep):
            ax.loglog(
                n[sep],
                f[sep],
                "x",
                color=_FILM_STYLE[film]["color"],
                ms=8,
                label=f"{crit.separation_column.split(' [')[0]} ({_FILM_STYLE[film]['label']})",
            )
        _mark_critical(ax, crit, label=film)
    s = sweep.summary_for(next(iter(sweep.critical)))
    n = s.index.to_numpy(dtype=float)
    f0 = float(s["peak contact force [N]"].iloc[len(n) // 2])
    n0 = float(n[len(n) // 2])
    p = next(iter(sweep.critical.values())).max_log_slope
    ax.loglog(n, f0 * (n / n0) ** 2, "k:", lw=1, label="slope 2 (inertia)")
    ax.loglog(n, f0 * (n / n0) ** p, "k-.", lw=1, label=f"slope {p:g} (rule)")
    ax.set_ylim(0.5 * np.nanmin(s["peak contact force [N]"]), None)
    ax.set_xlabel("cam speed [r/min]")
    ax.set_ylabel("peak contact force [N]")
    ax.set_title("Critical speed: sharp upturn or separation")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig, sweep.summary[list(CRITICAL_COLUMNS)]


_CYCLE_QUANTITIES = {
    "contact_force": ("contact force [N]", 1.0),
    "K_oil": ("K_oil [MN/m]", 1e-6),
    "K_c": ("K_c [MN/m]", 1e-6),
    "h_min": ("h_min [µm]", 1e6),
    "h_c": ("h_c [µm]", 1e6),
    "lambda": ("lambda [-]", 1.0),
    "dte": ("DTE [µm]", 1e6),
    "valve_lift": ("valve lift [mm]", 1e3),
    "pushrod_stress": ("pushrod stress [MPa]", 1e-6),
}
"""Quantities the cycle views can draw: axis label and factor from SI."""


def _rows(sweep, speeds_rpm, films):
    """The sweep's frame at the given speeds and oil-film settings (what a figure drew)."""
    f = sweep.frame
    keep = f["cam_speed [rpm]"].isin([float(n) for n in speeds_rpm]) & f["oil_film"].isin(films)
    return f[keep]


def draw_stiffness_curves(ax, curves, cut_percentile=90.0):
    """Stiffness curves on a linear axis [MN/m], cut at 1.5 times a high percentile of their
    positive values.

    Where the film's load exponent crosses zero, K_oil = -L dw/dh_c runs through +-infinity
    within a degree; drawn as lines, those few angles would hide the rest. They are marked
    instead by ticks on the axis' top edge (above the cut) or bottom edge (K_oil < 0), and the
    lines break there.

    Parameters
    ----------
    curves : sequence of (angles [deg], values [MN/m], line keyword arguments)
    """
    v = np.concatenate([np.ravel(np.asarray(y, dtype=float)) for _, y, _ in curves])
    v = v[np.isfinite(v) & (v > 0)]
    top = 1.5 * float(np.percentile(v, cut_percentile)) if v.size else 1.0
    for x, y, kw in curves:
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        inside = (y >= 0) & (y <= top)
        ax.plot(x, np.where(inside, y, np.nan), **kw)
        colour = ax.lines[-1].get_color()
        for mask, level in ((y > top, 0.985 * top), (y < 0, 0.0)):
            if np.any(mask):
                ax.plot(x[mask], np.full(int(mask.sum()), level), "|", color=colour, ms=7)
    ax.set_ylim(-0.02 * top, top)
    ax.yaxis.set_major_formatter(
        matplotlib.ticker.FuncFormatter(lambda value, _: f"{value:,.0f}".replace(",", " "))
    )
    ax.plot([], [], "|", color="0.3", ms=7, label="ticks: K < 0 (bottom),\nbeyond the axis (top)")
    return ax


def cycle_figure(
    sweep,
    cam_speed_rpm,
    *,
    quantities=("contact_force", "K_oil", "h_min", "dte"),
    films=None,
    window_deg=(90.0, 270.0),
):
    """Quantities over cam angle at one speed of the sweep, with and without the oil film.

    Parameters
    ----------
    sweep : vtlib.studies.SpeedSweep
    cam_speed_rpm : float  [r/min]
        One of the sweep's speeds.
    quantities : sequence of str
        Keys of ``_CYCLE_QUANTITIES``; K_oil and K_c on a linear axis in MN/m, cut above (see
        ``speeds_overlay_figure``).
    films : tuple of bool, optional  default both settings of the sweep
    window_deg : (float, float)  [deg]
        Cam-angle range drawn (default the valve event around the nose at 180 deg).

    Returns
    -------
    (Figure, DataFrame of the sweep's rows at that speed)
    """
    films = films or tuple(sweep.critical)
    fig, axes = plt.subplots(
        len(quantities), 1, figsize=(9.5, 1.6 * len(quantities) + 0.8), sharex=True, squeeze=False
    )
    stiffness = {q: [] for q in quantities}
    for film in films:
        frame = sweep.cycle(cam_speed_rpm, film)
        theta = frame.index.to_numpy(dtype=float)
        for ax, q in zip(axes[:, 0], quantities, strict=True):
            label, factor = _CYCLE_QUANTITIES[q]
            ax.set_ylabel(label)
            y = studies.column_si(frame, q, required=False)
            if y is None or not np.isfinite(np.asarray(y, dtype=float)).any():
                # a film quantity of the dry run: said in the panel, not an empty key entry
                if not film:
                    ax.text(0.99, 0.95, "dry contact: no oil film", ha="right", va="top",
                            fontsize="small", color=_FILM_STYLE[film]["color"],
                            transform=ax.transAxes)  # fmt: skip
                continue
            y = np.asarray(y, dtype=float) * factor
            if q in ("K_oil", "K_c"):
                stiffness[q].append((theta, y, {"lw": 1.2, **_FILM_STYLE[film]}))
            else:
                ax.plot(theta, y, lw=1.2, **_FILM_STYLE[film])
    shaded = sweep.cycle(cam_speed_rpm, films[0])  # the regimes of the first setting
    for ax, q in zip(axes[:, 0], quantities, strict=True):
        if stiffness[q]:
            draw_stiffness_curves(ax, stiffness[q])
        draw_regimes(ax, shaded)
        ax.grid(True, alpha=0.3)
        ax.set_xlim(*window_deg)
    # beside the panels, not over the curves; the key to the shading below the lines' entries
    # every panel's entries once (the lines, the stiffness panels' ticks), then the shading
    keyed = {}
    for ax in axes[:, 0]:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            keyed.setdefault(label, handle)
    handles = list(keyed.values())
    axes[0, 0].legend(
        handles=handles + regime_handles(shaded, prefix="shaded: "),
        fontsize="small",
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        borderaxespad=0.0,
    )
    axes[0, 0].set_title(f"One cycle at {cam_speed_rpm:.0f} r/min")
    axes[-1, 0].set_xlabel("cam angle [deg] (nose at 180)")
    fig.tight_layout()
    return fig, _rows(sweep, [cam_speed_rpm], films)


def speeds_overlay_figure(
    sweep,
    quantity="K_oil",
    *,
    speeds_rpm=None,
    n_speeds=4,
    oil_film=True,
    window_deg=(90.0, 270.0),
    ehl_only=True,
):
    """One quantity over cam angle at a few speeds of the sweep (one line per speed).

    With ``ehl_only`` the film quantities are drawn over the EHL regime only (gaps elsewhere),
    the angles where the scalar summaries are taken. K_oil and K_c are drawn by
    :func:`draw_stiffness_curves`: a linear axis in MN/m, the angles where K_oil leaves it
    (light loads) or is negative (the central film's load exponent crossing zero) marked on
    its edges.

    Parameters
    ----------
    speeds_rpm : sequence of float, optional  [r/min]  default ``n_speeds`` spread over the
        sweep's speeds

    Returns
    -------
    (Figure, DataFrame of the sweep's rows at the drawn speeds)
    """
    speeds = sweep.summary_for(oil_film).index.to_numpy(dtype=float)
    if speeds_rpm is None:
        count = min(n_speeds, speeds.size)
        speeds_rpm = speeds[np.linspace(0, speeds.size - 1, count).round().astype(int)]
    label, factor = _CYCLE_QUANTITIES[quantity]
    fig, ax = plt.subplots(figsize=(7, 3.8))
    cmap = plt.get_cmap("viridis")
    curves = []
    for i, n in enumerate(speeds_rpm):
        frame = sweep.cycle(n, oil_film)
        y = np.asarray(studies.column_si(frame, quantity), dtype=float) * factor
        if ehl_only:
            y = np.where(studies.ehl_regime(frame), y, np.nan)
        colour = cmap(0.9 * i / max(1, len(speeds_rpm) - 1))
        curves.append((frame.index, y, {"color": colour, "lw": 1.2, "label": f"{n:.0f} r/min"}))
    if quantity in ("K_oil", "K_c"):
        draw_stiffness_curves(ax, curves)
    else:
        for x, y, kw in curves:
            ax.plot(x, y, **kw)
    ax.set_xlim(*window_deg)
    ax.set_xlabel("cam angle [deg] (nose at 180)")
    ax.set_ylabel(label)
    film = "with oil film" if oil_film else "dry contact only"
    where = ", EHL regime only" if ehl_only else ""
    ax.set_title(f"{label.split(' [')[0]} over the cam event ({film}{where})", fontsize="medium")
    ax.legend(fontsize="small", ncol=2)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig, _rows(sweep, speeds_rpm, [oil_film])


def draw_conclusions(table, ax=None, fontsize=9.5):
    """The conclusions table (``vtlib.studies.paper_conclusions``) as wrapped text in rows:
    conclusion, the paper's claim, what the model gives, whether it holds."""
    if ax is None:
        _, ax = plt.subplots(figsize=(10, 5))
    ax.axis("off")
    columns = ((0.0, None), (0.05, 34), (0.38, 56), (0.94, None))
    heading = ("", "claim (paper)", "what the model gives", "holds")
    rows = [heading] + [
        (c, row["claim"], row["what the model gives"], row["holds"]) for c, row in table.iterrows()
    ]
    wrapped = [
        [
            textwrap.fill(str(text), width) if width else str(text)
            for text, (_, width) in zip(row, columns, strict=True)
        ]
        for row in rows
    ]
    n_lines = [max(cell.count("\n") + 1 for cell in row) for row in wrapped]
    step = 1.0 / (sum(n_lines) + 0.9 * len(rows))
    y = 1.0
    for k, (row, lines) in enumerate(zip(wrapped, n_lines, strict=True)):
        for (x, _), cell in zip(columns, row, strict=True):
            ax.text(
                x,
                y - 0.3 * step,
                cell,
                va="top",
                ha="left",
                fontsize=fontsize,
                fontweight="bold" if k == 0 else "normal",
                transform=ax.transAxes,
                linespacing=1.25,
            )
        y -= (lines + 0.9) * step
        ax.axhline(y + 0.3 * step, color="0.6" if k else "0.2", lw=0.6)
    ax.set_title(
        "The paper's conclusions against the model (the rules in the CSV)",
        fontsize="medium",
        loc="left",
    )
    return ax


def conclusions_figure(sweep, case, cam_speed_rpm=2000.0):
    """The paper's conclusions C1-C4 against the model (``vtlib.studies.paper_conclusions``)
    as a table, and the compliance budget with the film and dry stiffnesses the sweep found at
    one speed (``vtlib.studies.compliance_budget``) that explains the verdicts.

    Returns
    -------
    (Figure, DataFrame: the conclusions, indexed C1..C4, then the budget's shares [%])
    """
    table = studies.paper_conclusions(sweep)
    budget = studies.compliance_budget(case, sweep, cam_speed_rpm)
    fig = plt.figure(figsize=(10, 7.4))
    draw_conclusions(table, ax=fig.add_axes((0.02, 0.42, 0.96, 0.54)))
    axb = fig.add_axes((0.3, 0.07, 0.66, 0.27))
    draw_compliance_budget(
        budget,
        ax=axb,
        title=f"Compliance budget at {cam_speed_rpm:.0f} r/min (EHL-regime median K_oil, K_d)",
    )
    data = table.copy()
    data = pd.concat([data, budget[["share [%]"]].rename_axis("conclusion")])
    return fig, data


SUMMARY_COLUMNS = (
    "cam_speed [rpm]",
    "oil_film",
    "peak contact force, main event [N]",
    "K_oil median (EHL regime) [N/m]",
    "h_min min (EHL regime) [m]",
    "DTE RMS (valve event) [m]",
    "jump [deg]",
)
"""The summary columns notebook 07's story needs (``sweep.summary`` holds them all)."""


def summary_table(sweep, columns=SUMMARY_COLUMNS, oil_film=None):
    """A compact styled table of the sweep's summary: the few ``columns`` the story needs, in
    engineering units (MN/m, µm, r/min) with three significant digits, with the film first.

    Parameters
    ----------
    oil_film : bool, optional  one setting only (default both)

    Returns
    -------
    pandas Styler (``sweep.summary`` is the full frame)
    """
    s = sweep.summary
    if oil_film is not None:
        s = s[s["oil_film"] == bool(oil_film)]
    s = s.sort_values(["oil_film", "cam_speed [rpm]"], ascending=[False, True])
    table = s[list(columns)].reset_index(drop=True)
    table["oil_film"] = table["oil_film"].map({True: "film", False: "dry"})
    table = table.rename(
        columns={
            "cam_speed [rpm]": "cam speed [rpm]",
            "oil_film": "contact",
            "K_oil median (EHL regime) [N/m]": "K_oil median [N/m]",
            "h_min min (EHL regime) [m]": "min h_min [m]",
            "peak contact force, main event [N]": "peak force, main event [N]",
        }
    )
    return styled(table, digits=3)


def surge_comparison_figure(
    case, sweep=None, speeds_rpm=None, cam_step_deg=None, max_workers=None, progress=False
):
    """How the valve spring's surge changes the jump, the peak contact force and C1-C4: a
    sweep of the case (the spring in its N elements) beside the same sweep with the spring as
    one element (the paper's layout), both with and without the film (notebook 07).

    Parameters
    ----------
    case : vtlib.case.Case
    sweep : SpeedSweep, optional  the case's sweep, if already run (its speeds and step are
        used for the other); else run here at ``speeds_rpm`` and ``cam_step_deg``
    speeds_rpm, cam_step_deg : the grid when ``sweep`` is not given (default: notebook 07's
        eleven speeds at 0.5 deg)

    Returns
    -------
    (Figure, DataFrame: one row per figure compared, columns for the two layouts)
    """
    from vtlib.dynamics import case_with

    if sweep is None:
        speeds_rpm = speeds_rpm or (300, 800, 1300, 1800, 2300, 2600, 2900, 3200, 3500, 3800, 4000)
        sweep = studies.speed_sweep(
            case,
            speeds_rpm,
            cam_step_deg=cam_step_deg or 0.5,
            progress=progress,
            max_workers=max_workers,
        )
    grid = sweep.settings["speeds_rpm"]
    kwargs = dict(sweep.settings["simulate_kwargs"])
    paper = studies.speed_sweep(
        case_with(case, spring_elements=1),
        grid,
        progress=progress,
        max_workers=max_workers,
        step_warning=sweep.settings.get("step_warning", True),  # as the given sweep's
        **kwargs,
    )
    count = case.train.spring.element_count
    names = (f"spring in {count} elements", "spring as one element (the paper's layout)")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    rows = {}
    for style, name, sw in (("-", names[0], sweep), ("--", names[1], paper)):
        for film, color in ((True, "C0"), (False, "C1")):
            s = sw.summary_for(film)
            ax.plot(s.index, s["peak contact force, main event [N]"], style, color=color,
                    label=f"{name}, {'film' if film else 'dry'}")  # fmt: skip
            crit = sw.critical[film]
            rows.setdefault(f"critical speed, {'film' if film else 'dry'}", {})[name] = (
                crit.describe()
            )
            peak = s["peak contact force, main event [N]"]
            label = "film" if film else "dry"
            if crit.low_rpm is not None:
                rows.setdefault(f"main-event peak below the critical speed, {label}", {})[name] = (
                    f"{peak.loc[crit.low_rpm]:.0f} N at {crit.low_rpm:.0f} r/min"
                )
            top = peak.idxmax()
            rows.setdefault(f"largest main-event peak, {label}", {})[name] = (
                f"{peak.loc[top]:.0f} N at {top:.0f} r/min"
            )
        table = studies.paper_conclusions(sw)
        for c in table.index:
            rows.setdefault(f"{c} holds (beyond the spread)", {})[name] = (
                f"{table.loc[c, 'holds']} ({table.loc[c, 'beyond the spread']})"
            )
    ax.set_xlabel("cam speed [r/min]")
    ax.set_ylabel("peak contact force, main event [N]")
    ax.set_title("With and without spring surge", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    data = pd.DataFrame(rows).T[list(names)]
    data.index.name = "figure"
    return fig, data


# ---------------------------------------------------------------- the cam-tappet law's pieces


def friction_speed_figure(sweep):
    """Camshaft friction against cam speed from the sweep's summary (docs/model.md section
    5.4): the mean friction torque and the energy lost per cycle, split film/asperities, with
    the film and with the dry contact alone, and the energy the tappet's bore friction takes.

    Returns
    -------
    (Figure, DataFrame: the summary's friction columns per speed and contact)
    """
    columns = list(studies.FRICTION_COLUMNS)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    rows = []
    for film in sorted(set(sweep.summary["oil_film"]), reverse=True):
        s = sweep.summary_for(film)
        n = s.index.to_numpy(dtype=float)
        style = {k: v for k, v in _FILM_STYLE[film].items() if k != "label"}
        name = "film" if film else "dry"
        axes[0].plot(n, s[columns[0]], label=f"{name}: mean torque", **style)
        axes[1].plot(n, s[columns[1]], label=f"{name}: mean power", **style)
        if film:
            axes[2].plot(n, s[columns[3]], "o-", ms=3, label="film shear")
            axes[2].plot(n, s[columns[4]], "s-", ms=3, label="boundary (asperities)")
        axes[2].plot(n, s[columns[5]], marker="^", ls=style["ls"], ms=3, color="C4",
                     label=f"{name}: tappet bore")  # fmt: skip
        rows.append(s[columns].assign(contact=name).set_index("contact", append=True))
    axes[0].set_ylabel("camshaft friction torque [N m]")
    axes[1].set_ylabel("camshaft friction power [W]")
    axes[2].set_ylabel("energy per cycle [J]")
    for ax in axes:
        ax.set_xlabel("cam speed [r/min]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig, pd.concat(rows)


def laws_conclusions_figure(sweeps, case, cam_speed_rpm=2000.0):
    """C1-C4 under the cam-tappet law of docs/model.md sections 5.1-5.4 and under the
    central-film law of the first design (``vtlib.studies.conclusions_under_both_laws``), and
    the compliance budget of the new law at one speed with the film and the asperities beside
    the dry contact (``vtlib.studies.compliance_budget``).

    Parameters
    ----------
    sweeps : dict  law name -> SpeedSweep (``vtlib.studies.LAWS``)

    Returns
    -------
    (Figure, DataFrame: the side-by-side verdicts, then the budget's shares [%])
    """
    table = studies.conclusions_under_both_laws(sweeps)
    names = list(sweeps)
    budget = studies.compliance_budget(case, sweeps[names[0]], cam_speed_rpm)
    fig = plt.figure(figsize=(11, 9.5))
    height = 0.62 / len(names)
    for k, name in enumerate(names):
        sub = table[["claim", f"{name}: what the model gives", f"{name}: holds"]].rename(
            columns={f"{name}: what the model gives": "what the model gives",
                     f"{name}: holds": "holds"}
        )  # fmt: skip
        ax = fig.add_axes((0.02, 0.97 - (k + 1) * height, 0.96, height - 0.02))
        draw_conclusions(sub, ax=ax, fontsize=8)
        ax.set_title(f"law: {name}", fontsize="medium", loc="left")
    axb = fig.add_axes((0.3, 0.05, 0.66, 0.25))
    draw_compliance_budget(
        budget,
        ax=axb,
        title=f"Compliance budget at {cam_speed_rpm:.0f} r/min, law {names[0]!r} "
        "(EHL-regime medians: K_d, film, asperities)",
    )
    data = pd.concat([table, budget[["share [%]"]].rename_axis("conclusion")])
    return fig, data
