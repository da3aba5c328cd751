"""Studies over cam speed: the speed sweep, the critical speed, and the paper's conclusions.

:func:`speed_sweep` runs the coupled simulation (``vtlib.dynamics.simulate``) at many cam
speeds, with and without the oil film, in parallel through any ``concurrent.futures.Executor``,
and returns a tidy table per speed and cam angle plus a summary per speed.
:func:`detect_critical_speed` finds where the peak contact force turns sharply upward or the
cam and tappet separate; :func:`paper_conclusions` evaluates the paper's conclusions C1-C4
(docs/model.md section 7) on a sweep, as a table of claim, what the model gives, and whether it
holds. Nothing here tunes a parameter: the verdicts are what the model gives.

Running on a cluster: a ``dask.distributed`` client's executor is a
``concurrent.futures.Executor``, so ``speed_sweep(case, executor=client.get_executor())`` runs
the sweep on the cluster unchanged (the case and the simulate function are pickled to the
workers; they need vtlib installed).

EHL regime (docs/model.md section 8): scalar summaries of film quantities (K_oil, h_min, lambda) are
taken over the cam angles where the contact force exceeds 5% of its cycle maximum and the
entrainment speed |u_e| exceeds 5% of its cycle maximum; elsewhere the film is either unloaded
or collapsing at a u_e reversal, where the quasi-steady film law does not hold.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from vtlib import _validate as v

DEFAULT_SPEEDS_RPM = tuple(range(300, 4001, 100))
"""Camshaft speeds of the default sweep [r/min]: docs/model.md section 8, every 100 r/min."""

EHL_FORCE_FRACTION = 0.05
"""EHL regime: contact force above this fraction of its cycle maximum (docs/model.md section 8)."""

EHL_SPEED_FRACTION = 0.05
"""EHL regime: |u_e| above this fraction of its cycle maximum (docs/model.md section 8)."""

CENTRAL_FILM_LAW = {
    "film_definition": "central",
    "mixed_lubrication": False,
    "reversal": False,
    "bore_friction": False,
}
"""``simulate`` keywords of the first design's cam-tappet law, kept as a named comparison: the
central film h_c in the total law, smooth surfaces, the quasi-steady film with u_e floored at
the reversal, no friction (docs/model.md section 5). The default law (no keywords) is the
film's share of the approach h_s with load sharing, the reversal's squeeze film and the
tappet's bore friction (sections 5.1-5.4)."""

LAWS = {"separation": {}, "central": CENTRAL_FILM_LAW}
"""The two cam-tappet laws C1-C4 are evaluated with (:func:`conclusions_under_both_laws`)."""

MAIN_EVENT_FRACTION = 0.10
"""The main event: kinematic valve lift above this fraction of its maximum (the ramps, where
the lash is taken up, left out); the simulation's ``jump`` flag uses the same definition."""

# quantity -> regular expression matched (case-insensitively) against the part of a simulation
# column's name before its unit in brackets
COLUMN_PATTERNS = {
    "contact_force": r"^(cam[-_ ]tappet )?contact force",
    "K_oil": r"^K_oil",
    "K_fa": r"^K_fa",
    "K_asp": r"^K_asp",
    "asperity_share": r"^asperity load share",
    "regime": r"^regime$",
    "friction_torque": r"^camshaft friction torque$",
    "friction_torque_film": r"^camshaft friction torque, film",
    "friction_torque_asperities": r"^camshaft friction torque, asperities",
    "friction_power": r"^camshaft friction power",
    "bore_friction": r"^bore friction$",
    "cam_lift": r"^cam lift",
    "time": r"^time$",
    "K_d": r"^K_d",
    "K_c": r"^K_c",
    "h_c": r"^h_c",
    "h_min": r"^h_min",
    "lambda": r"^lambda",
    "u_e": r"^(u_e|entrainment)",
    "dte": r"^(DTE|dynamic transmission error)",
    "valve_lift": r"^(dynamic )?valve lift",
    "kinematic_lift": r"^kinematic (valve )?lift",
    "separation": r"separat",
    "jump": r"^jump$",
    "seating_velocity": r"seating velocity",
    "bounce": r"^bounce$",
    "bounce_starts": r"^bounce starts",
    "pushrod_stress": r"^pushrod.*stress",
    "buckling_margin": r"^pushrod buckling margin",
}

_UNIT_FACTORS = {
    "": 1.0,
    "-": 1.0,
    "m": 1.0,
    "mm": 1e-3,
    "um": 1e-6,
    "µm": 1e-6,
    "μm": 1e-6,
    "n": 1.0,
    "kn": 1e3,
    "n/m": 1.0,
    "kn/mm": 1e6,
    "n/mm": 1e3,
    "n/um": 1e6,
    "mn/m": 1e6,
    "gn/m": 1e9,
    "m/s": 1.0,
    "mm/s": 1e-3,
    "pa": 1.0,
    "mpa": 1e6,
    "gpa": 1e9,
    "bool": 1.0,
    "s": 1.0,
    "ms": 1e-3,
    "n m": 1.0,  # torque (kept apart from a nanometre: the key keeps this space)
    "w": 1.0,
    "j": 1.0,
}


def _stem_and_unit(column: str) -> tuple[str, str]:
    m = re.match(r"^(.*?)\s*\[([^\]]*)\]\s*$", str(column))
    if m:
        return m.group(1).strip(), m.group(2).strip()
    return str(column).strip(), ""


def find_column(frame: pd.DataFrame, quantity: str, *, required=True) -> str | None:
    """The column of a simulation frame holding ``quantity`` (a key of COLUMN_PATTERNS)."""
    pattern = COLUMN_PATTERNS[quantity]
    for column in frame.columns:
        stem, _ = _stem_and_unit(column)
        if re.search(pattern, stem, flags=re.IGNORECASE):
            return column
    if required:
        raise ValueError(
            f"simulation frame has no column for {quantity!r} (pattern {pattern!r}); "
            f"columns: {list(frame.columns)}"
        )
    return None


def column_si(frame: pd.DataFrame, quantity: str, *, required=True) -> np.ndarray | None:
    """The values of ``quantity`` in SI, converted from the unit in the column's name."""
    column = find_column(frame, quantity, required=required)
    if column is None:
        return None
    _, unit = _stem_and_unit(column)
    key = "n m" if unit.strip() == "N m" else unit.lower().replace(" ", "")
    if key not in _UNIT_FACTORS:
        raise ValueError(f"column {column!r}: unit {unit!r} is not one vtlib converts to SI")
    values = frame[column]
    if values.dtype == bool or not pd.api.types.is_numeric_dtype(values):
        return values.to_numpy()
    return values.to_numpy(dtype=float) * _UNIT_FACTORS[key]


def ehl_regime(
    frame: pd.DataFrame, *, force_fraction=EHL_FORCE_FRACTION, speed_fraction=EHL_SPEED_FRACTION
) -> np.ndarray:
    """Boolean mask of the cam angles in the EHL regime (docs/model.md sections 7, 8).

    Contact force above ``force_fraction`` of its cycle maximum and |u_e| above
    ``speed_fraction`` of its cycle maximum, and, where the frame has a ``regime`` column,
    outside the reversal (the film from squeeze there: the quasi-steady law does not hold).
    """
    force = column_si(frame, "contact_force")
    u_e = np.abs(column_si(frame, "u_e"))
    f_max = np.nanmax(force) if force.size else 0.0
    u_max = np.nanmax(u_e) if u_e.size else 0.0
    with np.errstate(invalid="ignore"):
        mask = (force > force_fraction * f_max) & (u_e > speed_fraction * u_max)
    regime = column_si(frame, "regime", required=False)
    if regime is not None:
        mask &= np.asarray(regime) != "reversal"
    return mask


def _as_bool(values) -> np.ndarray:
    arr = np.asarray(values)
    if arr.dtype == bool:
        return arr
    if arr.dtype == object:
        return np.array([bool(x) and x == x for x in arr])
    return np.nan_to_num(arr.astype(float)) != 0.0


def summarise_frame(
    frame: pd.DataFrame, *, force_fraction=EHL_FORCE_FRACTION, speed_fraction=EHL_SPEED_FRACTION
) -> dict:
    """Scalar summary of one simulated cycle (a row of the sweep's summary).

    Peak contact force over the whole cycle and over the main event (kinematic lift above
    ``MAIN_EVENT_FRACTION`` of its maximum). Film statistics over the EHL regime
    (:func:`ehl_regime`): K_oil mean, median, harmonic mean (the inverse of the mean film
    compliance), minimum, maximum, the extent where it is negative, and its value at the peak
    force (NaN when that angle lies outside the regime); K_d mean, median and harmonic mean,
    K_c mean; smallest h_min and lambda. DTE: largest magnitude, and RMS over the cam angles
    where the kinematic valve lift is positive (the valve event). The pushrod's smallest
    buckling margin (critical load over compression). Seating velocity: the closing
    impact's (:func:`seating_velocity`, the simulation's one definition). Separation, jump and
    bounce: any angle flagged, and the flagged extent [deg]; bounce count (times the valve left
    its seat again after the closing impact) and height (largest valve lift while off it).
    """
    theta_deg = frame.index.to_numpy(dtype=float)
    step = float(np.median(np.diff(theta_deg))) if theta_deg.size > 1 else 0.0
    force = column_si(frame, "contact_force")
    regime = ehl_regime(frame, force_fraction=force_fraction, speed_fraction=speed_fraction)
    out = {"peak contact force [N]": float(np.nanmax(force))}
    # the main event (kinematic lift above 10% of its maximum), without the ramps, where the
    # lash is taken up with an impact of its own
    kin = column_si(frame, "kinematic_lift", required=False)
    main = kin > MAIN_EVENT_FRACTION * np.nanmax(kin) if kin is not None else np.isfinite(force)
    out["peak contact force, main event [N]"] = float(np.nanmax(np.where(main, force, np.nan)))

    def regime_stat(quantity, fn):
        values = column_si(frame, quantity, required=False)
        if values is None:
            return math.nan
        values = np.asarray(values, dtype=float)[regime]
        values = values[np.isfinite(values)]
        return float(fn(values)) if values.size else math.nan

    out["K_oil mean (EHL regime) [N/m]"] = regime_stat("K_oil", np.mean)
    out["K_oil median (EHL regime) [N/m]"] = regime_stat("K_oil", np.median)
    # the film's mean compliance, inverted (what adds in series); where K_oil changes sign
    # within the regime both this and the plain mean are dominated by a few angles
    out["K_oil harmonic mean (EHL regime) [N/m]"] = regime_stat(
        "K_oil", lambda k: 1.0 / np.mean(1.0 / k)
    )
    out["K_oil min (EHL regime) [N/m]"] = regime_stat("K_oil", np.min)
    out["K_oil max (EHL regime) [N/m]"] = regime_stat("K_oil", np.max)
    out["K_oil < 0 (EHL regime) [deg]"] = regime_stat("K_oil", lambda k: np.sum(k < 0) * step)
    k_oil = column_si(frame, "K_oil", required=False)
    i_peak = int(np.nanargmax(force))
    out["K_oil at peak force [N/m]"] = (
        float(k_oil[i_peak]) if k_oil is not None and regime[i_peak] else math.nan
    )
    out["K_d mean (EHL regime) [N/m]"] = regime_stat("K_d", np.mean)
    out["K_d median (EHL regime) [N/m]"] = regime_stat("K_d", np.median)
    out["K_d harmonic mean (EHL regime) [N/m]"] = regime_stat(
        "K_d", lambda k: 1.0 / np.mean(1.0 / k)
    )
    out["K_c mean (EHL regime) [N/m]"] = regime_stat("K_c", np.mean)
    out["K_fa median (EHL regime) [N/m]"] = regime_stat("K_fa", np.median)
    out["K_asp median (EHL regime) [N/m]"] = regime_stat("K_asp", np.median)
    out["asperity share max (EHL regime) [-]"] = regime_stat("asperity_share", np.max)
    out["h_min min (EHL regime) [m]"] = regime_stat("h_min", np.min)
    out["lambda min (EHL regime) [-]"] = regime_stat("lambda", np.min)
    out["EHL regime [deg]"] = float(np.count_nonzero(regime) * step)
    regimes = column_si(frame, "regime", required=False)
    for name in ("mixed", "boundary", "reversal"):
        out[f"{name} [deg]"] = (
            float(np.count_nonzero(np.asarray(regimes) == name) * step)
            if regimes is not None
            else math.nan
        )
    out.update(friction_summary(frame))

    dte = column_si(frame, "dte")
    out["DTE peak [m]"] = float(np.nanmax(np.abs(dte)))
    event = (kin > 0.0) if kin is not None else np.ones(dte.shape, dtype=bool)
    out["DTE RMS (valve event) [m]"] = (
        float(np.sqrt(np.nanmean(dte[event] ** 2))) if np.any(event) else math.nan
    )
    sep = column_si(frame, "separation", required=False)
    sep = _as_bool(sep) if sep is not None else np.zeros(force.shape, dtype=bool)
    out["separation"] = bool(np.any(sep))
    out["separated [deg]"] = float(np.count_nonzero(sep) * step)
    # the simulation's own jump flag (separation over the main event, the ramps' lash take-up
    # impacts aside), where it gives one
    jump = column_si(frame, "jump", required=False)
    out["jump [deg]"] = (
        float(np.count_nonzero(_as_bool(jump)) * step) if jump is not None else math.nan
    )
    margin = column_si(frame, "buckling_margin", required=False)
    out["pushrod buckling margin min [-]"] = (
        float(np.nanmin(np.asarray(margin, dtype=float))) if margin is not None else math.nan
    )
    out["seating velocity [m/s]"] = seating_velocity(frame)
    bounce = column_si(frame, "bounce", required=False)
    bounce = _as_bool(bounce) if bounce is not None else np.zeros(force.shape, dtype=bool)
    out["bounce"] = bool(np.any(bounce))
    starts = column_si(frame, "bounce_starts", required=False)
    out["bounce count [-]"] = (
        int(np.nansum(np.asarray(starts, dtype=float)))
        if starts is not None
        else int(np.count_nonzero(bounce[1:] & ~bounce[:-1]) + bounce[0])
    )
    lift = column_si(frame, "valve_lift", required=False)
    out["bounce height [m]"] = (
        float(np.max(lift[bounce])) if lift is not None and np.any(bounce) else 0.0
    )
    return out


def seating_velocity(frame: pd.DataFrame) -> float:
    """The valve's closing speed at the closing impact [m/s], NaN if it did not seat.

    The one definition (docs/model.md section 6): the first seat closure after the maximum
    valve lift, the impact that ends the valve event (closures before it are opening-side
    chatter, after it bounces). The simulation frame's ``valve seating velocity`` column holds
    it at that step alone; a frame that gives it at several steps is read at the first after
    the maximum lift.
    """
    vs = column_si(frame, "seating_velocity", required=False)
    if vs is None:
        return math.nan
    vs = np.abs(np.asarray(vs, dtype=float))
    lift = column_si(frame, "valve_lift", required=False)
    after = np.arange(vs.size) > (int(np.nanargmax(lift)) if lift is not None else -1)
    hits = np.flatnonzero(np.isfinite(vs) & after)
    return float(vs[hits[0]]) if hits.size else math.nan


FRICTION_COLUMNS = (
    "camshaft friction torque mean [N m]",
    "camshaft friction power mean [W]",
    "camshaft friction energy per cycle [J]",
    "camshaft friction energy per cycle, film [J]",
    "camshaft friction energy per cycle, asperities [J]",
    "bore friction energy per cycle [J]",
)
"""The summary's friction columns (:func:`friction_summary`)."""


def friction_summary(frame: pd.DataFrame) -> dict:
    """Friction over one cycle (docs/model.md section 5.4): the mean camshaft friction
    torque [N m] and power [W], the energy per cycle [J] (the power's integral over the cycle's
    time) split film/asperities, and the energy the tappet's bore friction takes, the
    integral of |bore friction x tappet velocity| (the velocity as the cam's lift rate).
    NaN where the frame has no such column."""
    out = dict.fromkeys(FRICTION_COLUMNS, math.nan)
    t = column_si(frame, "time", required=False)
    torque = column_si(frame, "friction_torque", required=False)
    if t is None or torque is None or t.size < 2:
        return out
    period = float(t[-1] - t[0])

    def integral(y):
        return float(np.trapezoid(np.nan_to_num(np.asarray(y, float)), t))

    power = column_si(frame, "friction_power")
    out["camshaft friction torque mean [N m]"] = integral(torque) / period
    out["camshaft friction power mean [W]"] = integral(power) / period
    out["camshaft friction energy per cycle [J]"] = integral(power)
    for part, key in (
        ("film", "friction_torque_film"),
        ("asperities", "friction_torque_asperities"),
    ):
        tq = column_si(frame, key, required=False)
        ratio = (
            np.divide(tq, torque, out=np.zeros_like(torque), where=torque > 0)
            if tq is not None
            else None
        )
        out[f"camshaft friction energy per cycle, {part} [J]"] = (
            integral(np.nan_to_num(ratio) * np.nan_to_num(power)) if ratio is not None else math.nan
        )
    bore = column_si(frame, "bore_friction", required=False)
    lift = column_si(frame, "cam_lift", required=False)
    if bore is not None and lift is not None:
        v = np.gradient(np.asarray(lift, float), t)
        out["bore friction energy per cycle [J]"] = integral(np.abs(np.nan_to_num(bore) * v))
    return out


# --------------------------------------------------------------------------------------------
# the sweep
# --------------------------------------------------------------------------------------------


def _default_simulate():
    from vtlib.dynamics import simulate

    return simulate


def _run_point(simulate, case, cam_speed_rpm, oil_film, kwargs, summary_options=None):
    """One simulation, returning only what the sweep keeps (small to pickle back): its last
    frame and the spread of its summary figures over its last cycles.

    Its warnings are recorded and returned rather than printed: from a process pool they would
    otherwise appear out of order, one per run."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(case, cam_speed_rpm=cam_speed_rpm, oil_film=oil_film, **kwargs)
    messages = tuple(dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught))
    frames = tuple(getattr(result, "cycle_frames", ())) or (result.frame,)
    return {
        "frame": result.frame,
        "periodicity_error": float(getattr(result, "periodicity_error", math.nan)),
        "converged": bool(getattr(result, "converged", True)),
        "warnings": messages,
        "step message": (
            f"UserWarning: {result.step_warning}" if getattr(result, "step_warning", None) else None
        ),
        "spread": cycle_spread(frames, **(summary_options or {})),
        "step": _step_entry(result),
    }


def _step_entry(result):
    """The run's step resolution for one note per sweep (``vtlib.dynamics.step_entry``)."""
    if not getattr(result, "step_warning", None):
        return None
    from vtlib.dynamics import step_entry

    return step_entry(result)


def cycle_spread(frames, **summary_options) -> dict:
    """Cycle-to-cycle spread of every numeric summary figure: the largest minus the smallest
    of :func:`summarise_frame` over the frames of a run's last cycles
    (``SimulationResult.cycle_frames``), in the figure's unit; NaN where a figure is missing
    in some cycle. A periodic run's spread is that of its last two cycles (below its
    periodicity tolerance); a run that does not repeat is read to within it."""
    rows = [summarise_frame(f, **summary_options) for f in frames]
    out = {}
    for key, value in rows[-1].items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        values = np.array([float(r[key]) for r in rows])
        out[key] = (
            float(values.max() - values.min())
            if np.all(np.isfinite(values))
            else (0.0 if np.all(np.isnan(values)) else math.nan)
        )
    return out


@dataclass(frozen=True)
class CriticalSpeed:
    """Where the response over cam speed changes character (see :func:`detect_critical_speed`).

    The critical speed lies in (``low_rpm``, ``high_rpm``]: ``low_rpm`` is the last speed of the
    grid before the change, ``high_rpm`` the first that shows it. ``rule`` says which sign was
    found first: ``"upturn"`` (peak contact force rising faster than n^max_log_slope),
    ``"separation"`` (the cam and tappet separate over more than ``min_separated_deg``), or
    None (neither within the range). ``upturn`` and ``separation`` hold each sign's bracket
    (or None); ``first_unloading_rpm`` is the first speed with any separated angle at all.
    """

    low_rpm: float | None
    high_rpm: float | None
    rule: str | None
    upturn: tuple | None
    separation: tuple | None
    max_log_slope: float
    min_separated_deg: float = 0.0
    first_unloading_rpm: float | None = None
    separation_column: str = "separated [deg]"

    @property
    def found(self) -> bool:
        return self.rule is not None

    def describe(self) -> str:
        if not self.found:
            return (
                "no critical speed in the range (peak force never grows faster than "
                f"n^{self.max_log_slope:g}, no separation)"
            )
        what = {
            "upturn": f"peak contact force grows faster than n^{self.max_log_slope:g}",
            "separation": (
                "the follower jumps: it separates over the main event"
                if self.separation_column == "jump [deg]"
                else f"cam and tappet separate over more than {self.min_separated_deg:g} deg of cam"
            ),
        }[self.rule]
        if self.low_rpm is None:
            return f"at or below {self.high_rpm:.0f} r/min, the lowest speed run ({what})"
        return f"between {self.low_rpm:.0f} and {self.high_rpm:.0f} r/min ({what})"


def detect_critical_speed(
    speeds_rpm, peak_force, separation=None, *, max_log_slope=3.0, min_separated_deg=5.0
):
    """Critical speed of a sweep: the peak contact force turns sharply upward, or separation.

    Rule (stated, not tuned to a result): on a rigid train the contact force is a spring force
    plus an inertia force proportional to n^2, F = a + b n^2 with a, b >= 0, whose local log-log
    slope d ln F / d ln n stays below 2 (and is negative where the peak sits at the nose, where
    inertia unloads the contact). The force "turns sharply upward" over the first interval of
    the speed grid where ln(F_i+1 / F_i) / ln(n_i+1 / n_i) exceeds ``max_log_slope``
    (default 3: faster than any inertia force). Separation begins at the first speed whose
    cycle is separated over more than ``min_separated_deg`` of cam (default 5 degrees): a
    step or two of unloading where the valve seats slightly before the kinematic lift ends
    (the train's static deflection) is not the cam-follower jump. The critical speed is the
    lower of the two.

    Parameters
    ----------
    speeds_rpm : array_like  [r/min]
        Increasing.
    peak_force : array_like  [N]
        Peak contact force at each speed.
    separation : array_like, optional
        Separated extent of each speed's cycle [deg of cam], or booleans (True: separated over
        an unknown extent, counted as separated).
    max_log_slope : float
        Threshold on the log-log slope.
    min_separated_deg : float  [deg]
        Separated extent above which a cycle counts as separated.

    Returns
    -------
    CriticalSpeed
    """
    n = v.positive_array("speeds_rpm", speeds_rpm, "r/min")
    F = v.positive_array("peak_force", peak_force, "N")
    if n.shape != F.shape or n.ndim != 1:
        raise ValueError(
            f"speeds_rpm and peak_force must be 1-D of one length: {n.shape}, {F.shape}"
        )
    if np.any(np.diff(n) <= 0):
        raise ValueError("speeds_rpm must increase")
    p = v.positive("max_log_slope", max_log_slope, "-")
    min_sep = v.non_negative("min_separated_deg", min_separated_deg, "deg")
    upturn = None
    if n.size >= 2:
        slopes = np.log(F[1:] / F[:-1]) / np.log(n[1:] / n[:-1])
        sharp = np.flatnonzero(slopes > p)
        if sharp.size:
            i = int(sharp[0])
            upturn = (float(n[i]), float(n[i + 1]))
    sep = None
    first_unloading = None
    if separation is not None:
        raw = np.asarray(separation)
        if raw.shape != n.shape:
            raise ValueError(f"separation must have the shape of speeds_rpm, got {raw.shape}")
        extent = np.where(raw, np.inf, 0.0) if raw.dtype == bool else raw.astype(float)
        extent = np.nan_to_num(extent)
        any_ = np.flatnonzero(extent > 0.0)
        first_unloading = float(n[any_[0]]) if any_.size else None
        first = np.flatnonzero(extent > min_sep)
        if first.size:
            j = int(first[0])
            sep = (float(n[j - 1]) if j > 0 else None, float(n[j]))
    candidates = [(c[1], name, c) for name, c in (("upturn", upturn), ("separation", sep)) if c]
    if not candidates:
        return CriticalSpeed(None, None, None, upturn, sep, p, min_sep, first_unloading)
    _, rule, (low, high) = min(candidates, key=lambda t: (t[0], t[1] != "upturn"))
    return CriticalSpeed(low, high, rule, upturn, sep, p, min_sep, first_unloading)


@dataclass(frozen=True)
class SpeedSweep:
    """What :func:`speed_sweep` computed.

    Attributes
    ----------
    frame : DataFrame
        Tidy: one row per (cam speed, oil film, cam angle); columns ``cam_speed [rpm]``,
        ``oil_film``, ``cam_angle [deg]`` and the simulation's columns.
    summary : DataFrame
        One row per (cam speed, oil film): :func:`summarise_frame` plus ``converged`` and
        ``periodicity error [-]``.
    critical : dict
        oil_film (bool) -> CriticalSpeed.
    settings : dict
        What was run (speeds, simulate keyword arguments, EHL-regime thresholds).
    warnings : dict
        (cam speed, oil_film) -> the warnings that run gave (the summary's ``warnings`` column
        counts them; the sweep emits one warning saying how many runs gave any).
    spread : DataFrame
        One row per (cam speed, oil film): the cycle-to-cycle spread of each numeric summary
        figure (:func:`cycle_spread`, same column names and units): how far a figure of a run
        that does not repeat can be read.
    """

    frame: pd.DataFrame
    summary: pd.DataFrame
    critical: dict
    settings: dict = field(default_factory=dict)
    warnings: dict = field(default_factory=dict)
    spread: pd.DataFrame = field(default_factory=pd.DataFrame)

    def cycle(self, cam_speed_rpm, oil_film=True) -> pd.DataFrame:
        """The simulated cycle at one speed of the sweep, indexed by ``cam_angle [deg]``."""
        f = self.frame
        film = v.boolean("oil_film", oil_film)
        sel = f[(f["cam_speed [rpm]"] == cam_speed_rpm) & (f["oil_film"] == film)]
        if sel.empty:
            speeds = sorted(set(f["cam_speed [rpm]"]))
            raise ValueError(
                f"cam_speed_rpm {cam_speed_rpm!r} r/min with oil_film={oil_film} is not in the "
                f"sweep; its speeds: {speeds}"
            )
        return sel.drop(columns=["cam_speed [rpm]", "oil_film"]).set_index("cam_angle [deg]")

    def summary_for(self, oil_film=True) -> pd.DataFrame:
        """Summary rows of one oil-film setting, indexed by ``cam_speed [rpm]``."""
        s = self.summary
        return s[s["oil_film"] == v.boolean("oil_film", oil_film)].set_index("cam_speed [rpm]")

    def step_note(self) -> str | None:
        """One note on the sweep's step resolution (``vtlib.dynamics.step_note``), None if
        every run's step resolves the train's modes below the cut-off."""
        from vtlib.dynamics import step_note

        return step_note(self.settings.get("step entries", ()))

    def spread_for(self, oil_film=True) -> pd.DataFrame:
        """Spread rows of one oil-film setting, indexed by ``cam_speed [rpm]`` (zeros where
        the sweep has none)."""
        s = self.spread
        if s.empty:
            return pd.DataFrame(0.0, index=self.summary_for(oil_film).index, columns=[])
        return s[s["oil_film"] == bool(oil_film)].set_index("cam_speed [rpm]")


def speed_sweep(
    case=None,
    speeds_rpm: Sequence[float] = DEFAULT_SPEEDS_RPM,
    executor: Executor | None = None,
    progress: bool = True,
    *,
    oil_film=(True, False),
    max_workers: int | None = None,
    simulate: Callable | None = None,
    force_fraction=EHL_FORCE_FRACTION,
    speed_fraction=EHL_SPEED_FRACTION,
    max_log_slope=3.0,
    min_separated_deg=None,
    step_warning=True,
    **simulate_kwargs,
) -> SpeedSweep:
    """Simulate the train over a range of cam speeds, with and without the oil film.

    Parameters
    ----------
    case : vtlib.case.Case, optional
        Default: ``vtlib.load_case()``.
    speeds_rpm : sequence of float  [r/min]
        Camshaft speeds (default 300 to 4000 every 100).
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Runs the simulations. Default: a process pool of ``max_workers`` (all cores) made and
        shut down here; ``max_workers=1`` runs them one after the other in this process. A
        dask.distributed ``Client`` runs them on its cluster (through its
        ``get_executor()``), with the same results as the serial sweep.
    progress : bool
        Show a progress bar (tqdm, on stderr).
    oil_film : bool or tuple of bool
        Which oil-film settings to run (default both: the paper's comparison).
    max_workers : int, optional
        Size of the default process pool.
    simulate : callable, optional
        ``simulate(case, cam_speed_rpm=..., oil_film=..., **simulate_kwargs)`` returning an
        object with ``.frame`` (indexed by ``cam_angle [deg]``), ``.periodicity_error`` and
        ``.converged``. Default ``vtlib.dynamics.simulate``. It must be picklable (a
        module-level function) for a process pool.
    force_fraction, speed_fraction : float
        EHL-regime thresholds (docs/model.md section 8 defaults).
    max_log_slope, min_separated_deg : float
        Critical-speed thresholds, see :func:`detect_critical_speed` (applied to the peak
        contact force of the whole cycle: the impacts after a jump count). Separation is read
        from the simulation's ``jump`` column where it has one (separation over the main
        event; the ramps' lash take-up impacts are not a jump), else from its ``separation``
        column.
        Default ``min_separated_deg``: 0 (any angle) for a jump, 5 degrees for a separation.
    step_warning : bool
        Whether the runs' step-check warnings enter the one warning the sweep gives (default
        True). False where the caller states :meth:`SpeedSweep.step_note` instead, as the
        notebooks do: their other warnings are still given; all stay in ``SpeedSweep.warnings``.
    **simulate_kwargs
        Passed to every simulation (e.g. ``cam_step_deg=0.2``).

    Returns
    -------
    SpeedSweep
    """
    speeds = v.positive_array("speeds_rpm", speeds_rpm, "r/min")
    if speeds.ndim != 1 or speeds.size == 0:
        raise ValueError(f"speeds_rpm must be a non-empty 1-D sequence, got shape {speeds.shape}")
    speeds = np.unique(speeds)
    films = (oil_film,) if isinstance(oil_film, (bool, np.bool_)) else oil_film
    if not isinstance(films, (tuple, list)) or not films:
        raise ValueError(f"oil_film must be True, False or a tuple of them, got {oil_film!r}")
    films = tuple(v.boolean("oil_film", x) for x in films)
    v.in_range("force_fraction", force_fraction, 0.0, 1.0, "-")
    v.in_range("speed_fraction", speed_fraction, 0.0, 1.0, "-")
    v.positive("max_log_slope", max_log_slope, "-")
    if min_separated_deg is not None:
        v.non_negative("min_separated_deg", min_separated_deg, "deg")
    v.boolean("progress", progress)
    v.boolean("step_warning", step_warning)
    if max_workers is not None:
        v.integer("max_workers", max_workers, 1)
    if simulate is not None and not callable(simulate):
        raise ValueError(f"simulate must be a callable or None, got {simulate!r}")
    from vtlib.case import as_case

    if simulate is None or case is None:  # a stand-in simulate may take its own kind of case
        case = as_case(case)
    if simulate is None:
        simulate = _default_simulate()
    tasks = [(float(n), film) for film in films for n in speeds]
    summary_options = {"force_fraction": force_fraction, "speed_fraction": speed_fraction}

    from tqdm import tqdm

    bar = tqdm(total=len(tasks), desc="speed sweep", disable=not progress, file=sys.stderr)
    results = {}
    try:
        if executor is None and max_workers == 1:
            for n, film in tasks:
                try:
                    results[(n, film)] = _run_point(
                        simulate, case, n, film, simulate_kwargs, summary_options
                    )
                except Exception as exc:
                    exc.add_note(f"speed_sweep: at cam_speed_rpm={n:g}, oil_film={film}")
                    raise
                bar.update()
        else:
            if hasattr(executor, "get_executor") and not isinstance(executor, Executor):
                executor = executor.get_executor()  # a dask.distributed Client
            if executor is not None and not isinstance(executor, Executor):
                raise ValueError(
                    "executor must be a concurrent.futures.Executor or a dask.distributed "
                    f"Client, got {type(executor).__name__}"
                )
            own = executor is None
            pool = executor or ProcessPoolExecutor(max_workers=max_workers or os.cpu_count())
            try:
                futures = {
                    pool.submit(
                        _run_point, simulate, case, n, film, simulate_kwargs, summary_options
                    ): (n, film)
                    for n, film in tasks
                }
                for future in as_completed(futures):
                    key = futures[future]
                    try:
                        results[key] = future.result()
                    except Exception as exc:
                        exc.add_note(f"speed_sweep: at cam_speed_rpm={key[0]:g}, oil_film={key[1]}")
                        raise
                    bar.update()
            finally:
                if own:
                    pool.shutdown(cancel_futures=True)
    finally:
        bar.close()

    frames, rows, spreads = [], [], []
    for n, film in tasks:
        r = results[(n, film)]
        f = r["frame"].reset_index()
        f.insert(0, "oil_film", film)
        f.insert(0, "cam_speed [rpm]", n)
        frames.append(f)
        row = {"cam_speed [rpm]": n, "oil_film": film}
        row.update(
            summarise_frame(
                r["frame"], force_fraction=force_fraction, speed_fraction=speed_fraction
            )
        )
        row["converged"] = r["converged"]
        row["periodicity error [-]"] = r["periodicity_error"]
        row["warnings"] = len(r["warnings"])
        rows.append(row)
        spreads.append({"cam_speed [rpm]": n, "oil_film": film, **r["spread"]})
    caught = {key: r["warnings"] for key, r in results.items() if r["warnings"]}
    given = {  # without the step checks where the caller states the step note instead
        key: shown
        for key, r in results.items()
        if (shown := tuple(m for m in r["warnings"] if step_warning or m != r["step message"]))
    }
    if given:
        (n0, f0), first = next((k, v) for k, v in sorted(given.items()))
        warnings.warn(
            f"speed_sweep: {len(given)} of {len(tasks)} runs gave warnings (all in "
            f"SpeedSweep.warnings); at {n0:g} r/min, oil_film={f0}: {first[0]}",
            UserWarning,
            stacklevel=2,
        )
    tidy = pd.concat(frames, ignore_index=True)
    summary = pd.DataFrame(rows)
    spread = pd.DataFrame(spreads)
    critical = {}
    for film in films:
        s = summary[summary["oil_film"] == film]
        has_jump = bool(s["jump [deg]"].notna().all())
        threshold = min_separated_deg
        if threshold is None:
            threshold = 0.0 if has_jump else 5.0
        column = "jump [deg]" if has_jump else "separated [deg]"
        critical[film] = dataclasses.replace(
            detect_critical_speed(
                s["cam_speed [rpm]"],
                s["peak contact force [N]"],
                s[column],
                max_log_slope=max_log_slope,
                min_separated_deg=threshold,
            ),
            separation_column=column,
            first_unloading_rpm=next(
                (
                    float(n)
                    for n, d in zip(s["cam_speed [rpm]"], s["separated [deg]"], strict=True)
                    if d > 0
                ),
                None,
            ),
        )
    settings = {
        "speeds_rpm": tuple(float(x) for x in speeds),
        "oil_film": films,
        "simulate": getattr(simulate, "__module__", "") + "." + getattr(simulate, "__name__", ""),
        "simulate_kwargs": dict(simulate_kwargs),
        "step_warning": step_warning,
        "force_fraction": force_fraction,
        "speed_fraction": speed_fraction,
        "max_log_slope": max_log_slope,
        "min_separated_deg": min_separated_deg,
        "step entries": tuple(results[t].get("step") for t in tasks),
    }
    return SpeedSweep(
        frame=tidy,
        summary=summary,
        critical=critical,
        settings=settings,
        warnings={k: caught[k] for k in sorted(caught)},
        spread=spread,
    )


# --------------------------------------------------------------------------------------------
# the paper's conclusions
# --------------------------------------------------------------------------------------------

CLAIMS = {
    "C1": "K_oil decreases as cam speed rises, within a certain range.",
    "C2": "Above a critical speed the contact force rises sharply and K_oil rises with it.",
    "C3": "The variation of K_oil changes the contact force only slightly.",
    "C4": "The same variation changes the dynamic transmission error significantly.",
}
"""The paper's conclusions as docs/model.md section 7 states them."""


def _longest_decreasing_run(x, y, ripple):
    """Longest run of consecutive points over which y falls, rises below ``ripple`` (relative)
    forgiven; returns (i_start, i_end) inclusive."""
    best, start = (0, 0), 0
    for i in range(1, len(y)):
        if y[i] > y[i - 1] * (1.0 + ripple) or not np.isfinite(y[i]):
            start = i
            continue
        if i - start > best[1] - best[0]:
            best = (start, i)
    return best


def _relative_change(wet, dry, speeds, column, wet_spread=None, dry_spread=None):
    """|with - without| / without of a summary column at the given speeds, both values, and
    the smallest and largest the change can be with each value moved within its
    cycle-to-cycle spread (the spreads' summary rows; zero where absent)."""
    w = wet.loc[speeds, column].to_numpy(dtype=float)
    d = dry.loc[speeds, column].to_numpy(dtype=float)
    sw, sd = (_spread_values(sp, speeds, column) for sp in (wet_spread, dry_spread))
    diff = np.abs(w - d)
    low = np.maximum(diff - sw - sd, 0.0) / (d + sd)
    with np.errstate(divide="ignore"):
        high = (diff + sw + sd) / np.where(d - sd > 0.0, d - sd, 0.0)
    return diff / d, w, d, low, high


def _spread_values(spread, speeds, column):
    """A spread column at the given speeds (zeros where the sweep has no spread for it)."""
    if spread is None or column not in getattr(spread, "columns", ()):
        return np.zeros(len(speeds))
    return np.nan_to_num(spread.reindex(speeds)[column].to_numpy(dtype=float))


def paper_conclusions(
    sweep: SpeedSweep,
    *,
    c1_min_drop=0.10,
    c1_min_points=3,
    ripple=0.01,
    c2_min_rise=0.10,
    c3_max_change=0.05,
    c4_min_change=0.10,
) -> pd.DataFrame:
    """The paper's conclusions C1-C4 evaluated on a sweep with and without the oil film.

    Rules (thresholds are arguments, stated in the table; none is fitted to a result):

    "Below the upturn" means the speeds of the grid below the first one past the sharp upturn of
    the peak contact force with the film (the whole range if there is none): where the force
    still grows like an inertia force. Separation before the upturn does not end that range.

    - C1 holds if, below the upturn, the median K_oil over the EHL regime falls over at least
      ``c1_min_points`` consecutive speeds (rises smaller than ``ripple`` forgiven) by at least
      ``c1_min_drop`` in all. The median, not the mean: where dh_c/dw passes through zero,
      K_oil passes through +-infinity, and those few angles dominate a mean.
    - C2 holds if a critical speed is found by the upturn rule (the peak force rising faster
      than n^3) and the median K_oil over the EHL regime, at some speed above it, exceeds its
      value at the last speed below it by at least ``c2_min_rise`` (the paper: the sharply
      increased force enlarges K_oil). Separation alone does not make the force rise
      "sharply", so it gives "no" with the reason.
    - C3 holds if, at every speed below the upturn, the peak contact force with and without
      the oil film differ by less than ``c3_max_change`` (relative). The same over the main
      event alone (kinematic lift above 10% of its maximum: the ramps' lash take-up impacts
      left out) is reported beside it.
    - C4 holds if, at some speed below the upturn, the RMS dynamic transmission error
      over the valve event with and without the oil film differ by more than ``c4_min_change``
      (relative).

    Where separation begins below the upturn, C3 and C4 also state the largest change below
    the separation onset (information; the verdict keeps the rule above).

    Runs that do not repeat from cycle to cycle are read with the spread of their figures
    over their last cycles (``SpeedSweep.spread``): ``beyond the spread`` says whether the
    verdict stays the same with every figure it reads moved within its spread the way that
    would change it ("no": the spread could turn it).

    Returns
    -------
    DataFrame
        Index C1..C4; columns ``claim``, ``what the model gives``, ``holds``,
        ``beyond the spread``, ``rule``.
    """
    if not ({True, False} <= set(sweep.critical)):
        raise ValueError("paper_conclusions needs a sweep run with oil_film=(True, False)")
    wet = sweep.summary_for(True)
    dry = sweep.summary_for(False)
    wet_sp = sweep.spread_for(True)
    dry_sp = sweep.spread_for(False)
    crit = sweep.critical[True]
    speeds = wet.index.to_numpy(dtype=float)
    limit = crit.upturn[1] if crit.upturn is not None else math.inf
    below = speeds < limit
    rows = {}

    # C1
    k_mean = wet["K_oil median (EHL regime) [N/m]"].to_numpy(dtype=float)
    xs, ks = speeds[below], k_mean[below]
    i0, i1 = _longest_decreasing_run(xs, ks, ripple) if xs.size else (0, 0)
    n_points = i1 - i0 + 1 if xs.size else 0
    drop = 1.0 - ks[i1] / ks[i0] if xs.size and ks[i0] > 0 else math.nan
    holds1 = bool(n_points >= c1_min_points and drop >= c1_min_drop)
    band1 = True
    if xs.size and n_points >= 2:
        sk = _spread_values(wet_sp, list(xs), "K_oil median (EHL regime) [N/m]")
        worst = 1.0 - (ks[i1] + sk[i1]) / (ks[i0] - sk[i0]) if ks[i0] > sk[i0] else -math.inf
        best = 1.0 - max(ks[i1] - sk[i1], 0.0) / (ks[i0] + sk[i0])
        ok = n_points >= c1_min_points
        band1 = (ok and worst >= c1_min_drop) if holds1 else not (ok and best >= c1_min_drop)
    if xs.size and n_points >= 2:
        gives1 = (
            f"median K_oil (EHL regime) falls {100 * drop:.0f}% from {ks[i0] / 1e6:.3g} MN/m at "
            f"{xs[i0]:.0f} r/min to {ks[i1] / 1e6:.3g} MN/m at {xs[i1]:.0f} r/min"
        )
    else:
        trend = "rises" if xs.size >= 2 and ks[-1] > ks[0] else "shows no falling run"
        gives1 = f"median K_oil (EHL regime) {trend} below the upturn"
    rows["C1"] = (
        gives1,
        holds1,
        band1,
        f"falls >= {100 * c1_min_drop:.0f}% over >= {c1_min_points} consecutive speeds "
        f"below the upturn (ripple < {100 * ripple:.0f}% forgiven)",
    )

    # C2
    k_max = k_mean  # the median over the EHL regime, as for C1
    if crit.upturn is not None:
        low, high = crit.upturn
        base = k_max[speeds == low][0]
        above = k_max[speeds >= high]
        above = above[np.isfinite(above)]
        rise = np.max(above) / base - 1.0 if above.size and base > 0 else math.nan
        holds2 = bool(rise >= c2_min_rise)
        sk = _spread_values(wet_sp, list(speeds), "K_oil median (EHL regime) [N/m]")
        s_base = sk[speeds == low][0]
        ka, sa = k_max[speeds >= high], sk[speeds >= high]
        fin = np.isfinite(ka)
        if fin.any() and base > 0:
            worst = np.max(ka[fin] - sa[fin]) / (base + s_base) - 1.0
            best = np.max(ka[fin] + sa[fin]) / max(base - s_base, 1e-300) - 1.0
            band2 = bool(worst >= c2_min_rise) if holds2 else bool(best < c2_min_rise)
        else:
            band2 = True
        if holds2 and band2:
            # the upturn itself beyond the spread: its slope with the two peak forces moved
            # towards each other within their spreads (the landing impacts above the jump)
            col = "peak contact force [N]"
            f_lo, f_hi = (float(wet.loc[n, col]) for n in (low, high))
            s_lo, s_hi = _spread_values(wet_sp, [low, high], col)
            if f_hi - s_hi > 0.0:
                slope = math.log((f_hi - s_hi) / (f_lo + s_lo)) / math.log(high / low)
                band2 = bool(slope > crit.max_log_slope)
            else:
                band2 = False
        gives2 = (
            f"peak force turns sharply upward between {low:.0f} and {high:.0f} r/min; "
            f"median K_oil above it at most {'+' if rise >= 0 else ''}{100 * rise:.0f}% "
            f"against {base / 1e6:.3g} MN/m at {low:.0f} r/min"
        )
    else:
        holds2 = False
        band2 = True
        gives2 = "the peak contact force never turns sharply upward in the range" + (
            f"; separation begins at {crit.separation[1]:.0f} r/min" if crit.separation else ""
        )
    rows["C2"] = (
        gives2,
        holds2,
        band2,
        f"upturn rule (peak force faster than n^{crit.max_log_slope:g}) and median "
        f"K_oil rises >= {100 * c2_min_rise:.0f}% above it",
    )

    # C3, C4: with against without the film, below the upturn
    common = wet.index.intersection(dry.index)
    sel = [n for n in common if n < limit]
    if sel:
        df, fw, fd, lo3, hi3 = _relative_change(
            wet, dry, sel, "peak contact force [N]", wet_sp, dry_sp
        )
        j = int(np.argmax(df))
        holds3 = bool(np.max(df) < c3_max_change)
        band3 = bool(np.max(hi3) < c3_max_change) if holds3 else bool(np.max(lo3) >= c3_max_change)
        gives3 = (
            f"peak contact force changes by at most {100 * df[j]:.2g}% with the film "
            f"(at {sel[j]:.0f} r/min: {fw[j]:.0f} N against {fd[j]:.0f} N without)"
        )
        dm, *_ = _relative_change(wet, dry, sel, "peak contact force, main event [N]")
        jm = int(np.argmax(dm))
        gives3 += (
            f"; over the main event alone (the ramps' lash take-up impacts left out) at most "
            f"{100 * dm[jm]:.2g}% (at {sel[jm]:.0f} r/min)"
        )
        sep_at = crit.separation[1] if crit.separation is not None else math.inf
        calm = np.array(sel) < sep_at
        if sep_at < limit and np.any(calm):
            gives3 += (
                f"; below the separation onset ({sep_at:.0f} r/min) at most "
                f"{100 * np.max(df[calm]):.2g}%"
            )
        dd_rel, dw, dd, lo4, hi4 = _relative_change(
            wet, dry, sel, "DTE RMS (valve event) [m]", wet_sp, dry_sp
        )
        k = int(np.argmax(dd_rel))
        holds4 = bool(np.max(dd_rel) > c4_min_change)
        band4 = bool(np.max(lo4) > c4_min_change) if holds4 else bool(np.max(hi4) <= c4_min_change)
        gives4 = (
            f"RMS DTE changes by at most {100 * dd_rel[k]:.2g}% with the film "
            f"(at {sel[k]:.0f} r/min: {dw[k] * 1e6:.3g} um against {dd[k] * 1e6:.3g} um without)"
        )
        if sep_at < limit and np.any(calm):
            gives4 += (
                f"; below the separation onset ({sep_at:.0f} r/min) at most "
                f"{100 * np.max(dd_rel[calm]):.2g}%"
            )
    else:
        holds3 = holds4 = False
        band3 = band4 = True
        gives3 = gives4 = "no speed below the upturn with both runs"
    rows["C3"] = (
        gives3,
        holds3,
        band3,
        f"< {100 * c3_max_change:.0f}% at every speed below the upturn",
    )
    rows["C4"] = (
        gives4,
        holds4,
        band4,
        f"> {100 * c4_min_change:.0f}% at some speed below the upturn",
    )

    table = pd.DataFrame(
        {
            "claim": [CLAIMS[c] for c in rows],
            "what the model gives": [r[0] for r in rows.values()],
            "holds": ["yes" if r[1] else "no" for r in rows.values()],
            "beyond the spread": ["yes" if r[2] else "no" for r in rows.values()],
            "rule": [r[3] for r in rows.values()],
        },
        index=pd.Index(list(rows), name="conclusion"),
    )
    return table


def compliance_budget(case, sweep: SpeedSweep, cam_speed_rpm) -> pd.DataFrame:
    """The train's compliance budget with the cam-tappet stiffnesses the sweep found.

    ``vtlib.modal.static_response`` with K_d and the film-and-asperity pair K_fa the medians
    over the EHL regime at ``cam_speed_rpm`` (with the oil film). Not the means: with the
    central film K_oil changes sign within the regime, passes through +-infinity and a few
    angles dominate a mean. The pair's compliance is split between the film and the
    asperities as their strain energies are, in proportion to their stiffnesses (parallel
    springs share one deflection): the film ``K_oil/(K_oil + K_asp)`` of it, the asperities
    the rest, with the EHL-regime medians. Each part's share of the flexibility the cam sees;
    it explains C3 and C4: a part with a small share cannot move the contact force or the
    valve motion much.

    Returns
    -------
    DataFrame
        ``vtlib.modal.static_response(...).budget`` (``compliance [m/N]``, ``share [%]``, ...)
        with the rows ``cam–tappet oil film`` and ``cam–tappet asperities``, the stiffnesses
        used in ``.attrs`` (``k_dry [N/m]``, ``k_oil [N/m]``, ``k_asp [N/m]``,
        ``k_fa [N/m]``, ``cam_speed [rpm]``).
    """
    from vtlib.modal import static_response

    row = sweep.summary_for(True).loc[float(cam_speed_rpm)]
    k_dry = float(row["K_d median (EHL regime) [N/m]"])
    k_oil = float(row["K_oil median (EHL regime) [N/m]"])
    k_asp = float(row.get("K_asp median (EHL regime) [N/m]", math.nan))
    k_fa = float(row.get("K_fa median (EHL regime) [N/m]", math.nan))
    k_asp = 0.0 if not math.isfinite(k_asp) else max(k_asp, 0.0)
    k_fa = k_oil + k_asp if not math.isfinite(k_fa) else k_fa
    budget = static_response(case.train, k_dry=k_dry, k_oil=k_fa).budget.copy()
    film = "cam–tappet oil film"
    asp_fraction = k_asp / (k_oil + k_asp) if k_oil + k_asp > 0 else 0.0
    pair = budget.loc[film].copy()
    budget.loc[film, ["compliance [m/N]", "share [%]"]] = pair[
        ["compliance [m/N]", "share [%]"]
    ].to_numpy() * (1.0 - asp_fraction)
    budget.loc["cam–tappet asperities", ["compliance [m/N]", "share [%]"]] = (
        pair[["compliance [m/N]", "share [%]"]].to_numpy() * asp_fraction
    )
    budget["stiffness at the cam [N/m]"] = 1.0 / budget["compliance [m/N]"]
    budget.attrs.update(
        {"k_dry [N/m]": k_dry, "k_oil [N/m]": k_oil, "k_asp [N/m]": k_asp, "k_fa [N/m]": k_fa,
         "cam_speed [rpm]": float(cam_speed_rpm)}
    )  # fmt: skip
    return budget


def conclusions_under_both_laws(sweeps: dict, **rules) -> pd.DataFrame:
    """C1-C4 (:func:`paper_conclusions`) under each cam-tappet law, side by side.

    Parameters
    ----------
    sweeps : dict  law name (``LAWS``) -> SpeedSweep run with that law's ``simulate``
        keywords, with and without the film
    rules : the thresholds of :func:`paper_conclusions`

    Returns
    -------
    DataFrame indexed C1..C4: ``claim``, then per law ``<law>: holds``, ``<law>: beyond the
    spread`` (the verdict holds beyond the runs' cycle-to-cycle spread) and
    ``<law>: what the model gives``, and ``verdict`` ("same under both laws" or "changed").
    """
    if not sweeps:
        raise ValueError("conclusions_under_both_laws needs at least one sweep")
    tables = {name: paper_conclusions(s, **rules) for name, s in sweeps.items()}
    first = next(iter(tables.values()))
    out = pd.DataFrame({"claim": first["claim"]})
    for name, t in tables.items():
        out[f"{name}: holds"] = t["holds"]
        out[f"{name}: beyond the spread"] = t["beyond the spread"]
        out[f"{name}: what the model gives"] = t["what the model gives"]
    holds = pd.DataFrame({name: t["holds"] for name, t in tables.items()})
    out["verdict"] = np.where(holds.nunique(axis=1) == 1, "same under both laws", "changed")
    return out


__all__ = [
    "compliance_budget",
    "DEFAULT_SPEEDS_RPM",
    "EHL_FORCE_FRACTION",
    "EHL_SPEED_FRACTION",
    "MAIN_EVENT_FRACTION",
    "COLUMN_PATTERNS",
    "CLAIMS",
    "CriticalSpeed",
    "SpeedSweep",
    "find_column",
    "column_si",
    "ehl_regime",
    "summarise_frame",
    "seating_velocity",
    "friction_summary",
    "FRICTION_COLUMNS",
    "conclusions_under_both_laws",
    "CENTRAL_FILM_LAW",
    "LAWS",
    "detect_critical_speed",
    "speed_sweep",
    "paper_conclusions",
]
