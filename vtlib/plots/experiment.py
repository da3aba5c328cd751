"""Figures of the pushrod stress against a measurement (notebook 06): vtlib.experiment
computes, these draw. Anything drawn from a synthetic record says SYNTHETIC in its title,
legend and column names."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from vtlib import experiment


def measurement_figure(average, simulated=None, *, comparison=None, simulated_label="simulated"):
    """A cycle-averaged pushrod stress (its cycles, mean and spread) and, optionally, the
    simulation; anything drawn from a synthetic record says SYNTHETIC.

    Parameters
    ----------
    average : vtlib.experiment.CycleAverage
    simulated : ndarray, optional  [Pa]
        On the average's grid, already aligned.
    comparison : vtlib.experiment.Comparison, optional
        Its metrics go into the title.

    Returns
    -------
    (Figure, DataFrame indexed by ``cam_angle [deg]``: the mean and std [MPa], and the
    simulated stress [MPa] if given; column names say SYNTHETIC for a synthetic record)
    """
    theta = np.rad2deg(average.cam_angle)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for k, cyc in enumerate(average.cycles):
        ax.plot(theta, cyc / 1e6, color="0.7", lw=0.5, label="single cycles" if k == 0 else None)
    ax.fill_between(
        theta,
        (average.mean - average.std) / 1e6,
        (average.mean + average.std) / 1e6,
        color="C0",
        alpha=0.25,
        lw=0,
        label="mean +- 1 std",
    )
    ax.plot(
        theta,
        average.mean / 1e6,
        color="C0",
        lw=1.5,
        label=f"{average.label}: mean of {average.n_cycles} cycles",
    )
    if simulated is not None:
        ax.plot(
            theta, np.asarray(simulated) / 1e6, color="C3", lw=1.5, ls="--", label=simulated_label
        )
    ax.set_xlabel("cam angle [deg]")
    ax.set_ylabel("pushrod stress, compression positive [MPa]")
    title = "Pushrod dynamic stress"
    if average.synthetic:
        title = "SYNTHETIC example (model + noise, not a measurement): " + title.lower()
    if comparison is not None:
        title += (
            f"\npeak error {100 * comparison.peak_error_relative:+.1f}%, RMS error "
            f"{comparison.rms_error / 1e6:.2g} MPa, correlation {comparison.correlation:.3f}"
        )
    ax.set_title(title, fontsize="medium")
    ax.legend(fontsize="x-small", loc="upper left", framealpha=0.9)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    data = average.to_frame()
    if simulated is not None:
        data["simulated, aligned [MPa]"] = np.asarray(simulated) / 1e6
    if average.synthetic:
        data = data.rename(columns=lambda c: c if c.startswith("simulated") else f"SYNTHETIC {c}")
    return fig, data


def identification_figure(identification, *, truth=None, synthetic=False):
    """Parameter estimates with their standard uncertainties, and their correlation matrix.

    ``truth``, optional mapping name -> value (for a synthetic example, where it is known).

    Returns
    -------
    (Figure, DataFrame of ``identification.table()``)
    """
    names = list(identification.names)
    fig, (ax_e, ax_c) = plt.subplots(1, 2, figsize=(9, 3.6))
    est = identification.values
    sd = identification.standard_uncertainty
    ref = np.array([truth.get(n, math.nan) if truth else math.nan for n in names])
    scale = np.where(np.isfinite(ref) & (ref != 0), ref, np.where(est != 0, est, 1.0))
    y = np.arange(len(names))
    ax_e.errorbar(
        est / scale,
        y,
        xerr=2 * sd / np.abs(scale),
        fmt="o",
        capsize=4,
        label="estimate +- 2 std. unc.",
    )
    if truth:
        ax_e.axvline(1.0, color="k", lw=1, ls=":", label="truth")
    ax_e.set_yticks(y, names)
    ax_e.set_xlabel("estimate / truth [-]" if truth else "estimate / itself [-]")
    ax_e.legend(fontsize="small")
    ax_e.grid(True, alpha=0.3)
    im = ax_c.imshow(identification.correlation, vmin=-1, vmax=1, cmap="RdBu_r")
    ax_c.set_xticks(y, names, rotation=30, ha="right")
    ax_c.set_yticks(y, names)
    for i in range(len(names)):
        for j in range(len(names)):
            ax_c.text(
                j,
                i,
                f"{identification.correlation[i, j]:.2f}",
                ha="center",
                va="center",
                fontsize="small",
            )
    fig.colorbar(im, ax=ax_c, label="correlation [-]")
    ax_c.set_title("Parameter correlation")
    prefix = "SYNTHETIC example: " if synthetic else ""
    ax_e.set_title(prefix + "least-squares estimates", fontsize="medium")
    fig.tight_layout()
    return fig, identification.table()


def pushrod_stress_figure(
    case,
    measurement_path=None,
    cam_speed_rpm=None,
    youngs_modulus=None,
    cam_step_deg=experiment.SYNTHETIC_CAM_STEP_DEG,
    n_points=360,
    cutoff_order=40.0,
):
    """A pushrod stress record against the simulation at the case's parameters: the record's
    cycles, mean and spread, and the simulated stress filtered alike and aligned
    (``vtlib.experiment.compare_with_simulation``), the comparison's metrics in the title.

    Parameters
    ----------
    case : vtlib.case.Case
    measurement_path : str, Path or None
        A record in the user format (data/measurements/README.md); None: the SYNTHETIC
        example, ``vtlib.experiment.synthetic_record(case, ...)`` at ``SYNTHETIC_SPEED_RPM``.
    cam_speed_rpm : float, optional  [r/min]  for a record whose header does not state it
    youngs_modulus : float, optional  [Pa]  for a strain record without it in its header
    cam_step_deg : float  [deg]  the simulation's step (of the synthetic record too)
    n_points : int  grid points per revolution of the cycle average
    cutoff_order : float  [1/rev]  the low-pass filter's cut-off

    Returns
    -------
    (Figure, DataFrame indexed by ``cam_angle [deg]``: the record's mean and std, its filtered
    mean and the aligned simulation [MPa])
    """
    with tempfile.TemporaryDirectory() as tmp:
        path = measurement_path
        if path is None:
            path = experiment.synthetic_record(
                case, tmp, cam_step_deg=cam_step_deg, n_points=n_points
            )
        measurement = experiment.load_measurement(
            Path(path),
            cam_speed_rpm=cam_speed_rpm if measurement_path is not None else None,
            youngs_modulus=youngs_modulus,
        )
    match = experiment.compare_with_simulation(
        measurement,
        case,
        cam_speed_rpm=cam_speed_rpm,
        cam_step_deg=cam_step_deg,
        n_points=n_points,
        cutoff_order=cutoff_order,
    )
    return match_figure(match)


def match_figure(match):
    """A record against the simulation as ``vtlib.experiment.compare_with_simulation``
    matched them: the record's cycles, mean and spread, and the simulated stress filtered
    alike and aligned, the comparison's metrics in the title.

    Returns
    -------
    (Figure, DataFrame indexed by ``cam_angle [deg]``: the record's mean and std, its filtered
    mean and the aligned simulation [MPa])
    """
    label = f"simulated, {match.cam_speed_rpm:.0f} r/min, data-file parameters (aligned)"
    fig, data = measurement_figure(
        match.average, match.simulated, comparison=match.comparison, simulated_label=label
    )
    prefix = "SYNTHETIC " if match.average.synthetic else ""
    data.insert(2, f"{prefix}filtered mean [MPa]", match.filtered / 1e6)
    return fig, data
