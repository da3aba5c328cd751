"""Figures of the dry contact (notebook 04): vtlib.contact computes, these draw."""

from __future__ import annotations

import dataclasses
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from vtlib import cam, contact
from vtlib.plots._common import scalars_frame
from vtlib.plots.dynamics import draw_regimes, regime_handles


def _axes(ax, **kw):
    if ax is None:
        _, ax = plt.subplots(**kw)
    return ax


# ---------------------------------------------------------------- panels


def draw_contact_mesh(model, axes=None, zoom=3.0):
    """The two FE bodies of a :class:`vtlib.contact.ContactModel`, whole and near the contact.

    The cam is drawn above the contact, the tappet below; the left panel shows the symmetric
    half-models as computed, the right one mirrored about the axis of symmetry, spanning
    +- ``zoom`` x the candidate zone.
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    zone = model.x[-1] + model.h
    for ax, lim in zip(axes, (None, zoom * zone), strict=True):
        for body, sign, colour in ((model.cam, -1.0, "tab:blue"), (model.tappet, 1.0, "tab:red")):
            p, t = body.mesh.points, body.mesh.triangles
            for mirror in (1.0,) if lim is None else (1.0, -1.0):
                ax.triplot(mirror * p[0] * 1e3, sign * p[1] * 1e3, t.T, color=colour, lw=0.3)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("z [mm]")
        if lim is not None:
            ax.set_xlim(-lim * 1e3, lim * 1e3)
            ax.set_ylim(-lim * 1e3, lim * 1e3)
            ax.set_title(f"near the contact (h = {model.h * 1e6:.3g} um)")
        else:
            ax.set_title("half-models: cam (blue) on tappet (red)")
    return axes


def draw_pressure(result, ax=None):
    """FE contact pressure against the Hertz ellipse (Johnson 1985, §4.2)."""
    ax = _axes(ax, figsize=(6, 3.6))
    x = np.concatenate([-result.x[:0:-1], result.x])
    p = np.concatenate([result.pressure[:0:-1], result.pressure])
    b, p0 = result.hertz_half_width, result.hertz_peak_pressure
    xs = np.linspace(-b, b, 301)
    hertz = p0 * np.sqrt(np.clip(1.0 - (xs / b) ** 2, 0.0, None))
    ax.plot(xs / b, hertz / 1e6, "k-", label="Hertz")
    ax.plot(x / b, p / 1e6, "o", ms=3, color="tab:red", label="FE contact (nodes)")
    ax.axvline(result.half_width / b, color="tab:red", lw=0.8, ls=":")
    ax.axvline(-result.half_width / b, color="tab:red", lw=0.8, ls=":", label="FE half-width")
    ax.set_xlabel("x / b_Hertz [-]")
    ax.set_ylabel("pressure [MPa]")
    ax.set_title(f"w = {result.load_per_length:.3g} N/m, R = {result.radius * 1e3:.3g} mm")
    ax.legend(fontsize=8)
    return ax


def draw_table_stiffness(table, width, axes=None, n_curves=5):
    """K_d from the FE table: over force for several radii, and over radius for several forces.

    Parameters
    ----------
    table : vtlib.contact.DryContactTable
    width : float  [m]  cam width (K_d = width x k, force = width x w)
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    w = np.exp(table.ln_load)
    r = np.exp(table.ln_radius)
    k = 1.0 / np.asarray(table.tangent)  # [radius][load]
    for j in np.linspace(0, r.size - 1, n_curves).round().astype(int):
        axes[0].semilogx(w * width, k[j] * width / 1e6, label=f"R = {r[j] * 1e3:.3g} mm")
    for i in np.linspace(0, w.size - 1, n_curves).round().astype(int):
        axes[1].semilogx(r * 1e3, k[:, i] * width / 1e6, label=f"F = {w[i] * width:.3g} N")
    axes[0].set_xlabel("contact force F [N]")
    axes[1].set_xlabel("cam radius of curvature R [mm]")
    for ax in axes:
        ax.set_ylabel(f"K_d [MN/m] on {width * 1e3:.3g} mm")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", lw=0.3)
    return axes


def draw_stiffness_over_cycle(frames, axes=None, angle_range_deg=(90.0, 270.0)):
    """K_oil, K_d and K_c [MN/m] on a log axis over the cam angle, one panel per speed.

    Parameters
    ----------
    frames : dict  speed [r/min] -> DataFrame of :func:`vtlib.contact.stiffness_over_cycle`
    axes : sequence of Axes or None
    angle_range_deg : (float, float)  [deg]  shown cam angles

    Shaded: the lubrication regimes of the frame's ``regime`` (``vtlib.plots.dynamics.
    REGIME_SHADES``; separated: unloaded, no film), and a strip at the top where the film is
    much stiffer than the dry contact (``stiff film``). Dotted lines: the entrainment floor
    (u_e near 0). Crosses: -K_oil where K_oil < 0 (the film thickens with load there; no K_c).
    """
    if axes is None:
        _, axes = plt.subplots(len(frames), 1, figsize=(7, 3.2 * len(frames)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, (rpm, f) in zip(axes, frames.items(), strict=True):
        deg = f["cam_angle [deg]"].to_numpy()
        k_oil = f["K_oil [N/m]"].to_numpy() / 1e6
        draw_regimes(ax, f)
        for a in deg[f["flag"].str.contains("entrainment floor").to_numpy()]:
            ax.axvline(a, color="tab:purple", ls=":", lw=0.8)
        ax.semilogy(deg, np.where(k_oil > 0, k_oil, np.nan), "-", color="tab:blue", label="K_oil")
        neg = k_oil < 0
        if np.any(neg):
            ax.semilogy(
                deg[neg], -k_oil[neg], "x", ms=3, color="tab:blue", label="-K_oil (K_oil < 0)"
            )
        ax.semilogy(deg, f["K_d [N/m]"] / 1e6, "-", color="tab:orange", label="K_d")
        ax.semilogy(deg, f["K_c [N/m]"] / 1e6, "--", color="k", label="K_c")
        ax.set_xlim(*angle_range_deg)
        ax.set_xlabel("cam angle [deg]")
        ax.set_ylabel("stiffness [MN/m]")
        ax.set_title(f"{rpm:g} r/min", fontsize=9)
        ax.grid(True, which="both", lw=0.3)
        handles = ax.get_legend_handles_labels()[0] + regime_handles(f, prefix="shaded: ")
        ax.legend(handles=handles, fontsize=7, ncol=2, loc="lower center")
    return axes


# ---------------------------------------------------------------- the figures of notebook 04


def nose_radius(case, cam_step_deg=0.25):
    """The cam's smallest radius of curvature R = r_b + s + s'' [m] (at the nose)."""
    g = case.train.cam_tappet
    theta = np.radians(np.arange(0.0, 360.0, cam_step_deg))
    return float(
        cam.flat_tappet_kinematics(case.cam, g.base_radius, 1.0, theta).radius_of_curvature.min()
    )


def _nose_model(case, contact_force_N):
    """The FE contact model meshed for ``contact_force_N`` at the nose radius (element size
    at the contact the default fraction of the Hertz half-width); with the geometry, the nose
    radius and the load per length."""
    geom = contact.contact_geometry(case)
    r_nose = nose_radius(case)
    w = contact_force_N / geom.cam_width
    b, _ = contact.hertz_line_contact(w, r_nose, geom.e_prime)
    model = contact.contact_model(
        contact.DEFAULT_MESH_FRACTION * float(b), contact.CANDIDATE_ZONE * float(b), geom
    )
    return geom, r_nose, w, model


def contact_mesh_figure(case, contact_force_N=10.0e3):
    """The two FE bodies, meshed for ``contact_force_N`` at the nose radius: whole, and the
    graded zone around the contact.

    Returns
    -------
    (Figure, DataFrame of the mesh nodes ``x [m]``, ``z [m]`` indexed by ``body``)
    """
    _, _, _, model = _nose_model(case, contact_force_N)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    draw_contact_mesh(model, axes=axes)
    fig.tight_layout()
    nodes = [
        (name, i, *body.mesh.points[:, i])
        for name, body in (("cam", model.cam), ("tappet", model.tappet))
        for i in range(body.mesh.points.shape[1])
    ]
    data = pd.DataFrame(nodes, columns=["body", "node", "x [m]", "z [m]"]).set_index("body")
    return fig, data


def contact_pressure_figure(case, contact_force_N=10.0e3):
    """FE contact pressure against the Hertz ellipse at ``contact_force_N`` and the nose
    radius.

    Returns
    -------
    (Figure, DataFrame: ``x [m]``, ``FE pressure [Pa]``, ``Hertz pressure [Pa]``)
    """
    _, r_nose, w, model = _nose_model(case, contact_force_N)
    result = model.solve(w, r_nose)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    draw_pressure(result, ax=ax)
    fig.tight_layout()
    b, p0 = result.hertz_half_width, result.hertz_peak_pressure
    x = np.asarray(result.x)
    data = pd.DataFrame(
        {
            "x [m]": result.x,
            "FE pressure [Pa]": result.pressure,
            "Hertz pressure [Pa]": p0 * np.sqrt(np.clip(1.0 - (x / b) ** 2, 0, None)),
        }
    )
    return fig, data


def dry_stiffness_table_figure(case):
    """K_d from the committed FE table: over force for several radii, over radius for several
    forces.

    Returns
    -------
    (Figure, DataFrame of K_d [N/m] on the cam width: rows radius, one column per force)
    """
    geom = contact.contact_geometry(case)
    table = contact.dry_contact_table(geom)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    draw_table_stiffness(table, geom.cam_width, axes=axes)
    fig.tight_layout()
    w = np.exp(table.ln_load)
    r = np.exp(table.ln_radius)
    k = 1.0 / np.asarray(table.tangent)
    data = pd.DataFrame(
        k * geom.cam_width,
        index=pd.Index(r, name="radius [m]"),
        columns=[f"K_d [N/m] at F = {f:.6g} N" for f in w * geom.cam_width],
    )
    return fig, data


REFERENCE_CHOICES = (
    "cam axis at r_b (table)",
    "cam axis at r_b + s_max",
    "cylinder of radius R",
    "tappet back face at 10 mm",
)
"""Where the approach is measured: the table's choice first."""


def reference_points_figure(case, contact_forces_N=(30.0, 300.0, 3000.0, 10000.0)):
    """K_d over force at the nose radius for several choices of the reference points: the cam
    axis at r_b (the table's), at r_b + s_max, the centre of a cylinder of the local radius,
    and a tappet twice as deep (FE solves, ``vtlib.contact.fe_line_contact``).

    Returns
    -------
    (Figure, DataFrame indexed by ``contact force [N]``, one ``K_d [N/m], <choice>`` column
    per choice)
    """
    geom = contact.contact_geometry(case)
    r_nose = nose_radius(case)
    forces = np.asarray(contact_forces_N, dtype=float)
    deep_tappet = dataclasses.replace(geom, tappet_thickness=2 * geom.tappet_thickness)
    options = (
        {},
        {"cam_reference_depth": geom.base_radius + case.cam.max_lift},
        {"cam_reference_depth": r_nose},
        {"geometry": deep_tappet},
    )
    curves = {
        label: np.array(
            [
                contact.fe_line_contact(F / geom.cam_width, r_nose, **kw).stiffness_per_length
                * geom.cam_width
                for F in forces
            ]
        )
        for label, kw in zip(REFERENCE_CHOICES, options, strict=True)
    }
    fig, ax = plt.subplots(figsize=(6, 3.8))
    for label, k in curves.items():
        ax.semilogx(forces, k / 1e6, "o-", ms=3, label=label)
    ax.set_xlabel("contact force F [N]")
    ax.set_ylabel("K_d [MN/m]")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    data = pd.DataFrame(
        {f"K_d [N/m], {k}": v for k, v in curves.items()},
        index=pd.Index(forces, name="contact force [N]"),
    )
    return fig, data


def dry_stiffness_over_cycle_figure(case):
    """Force, radius of curvature and K_d over the cam event under the quasi-static,
    inertia-free force, K_d with the cam axis at r_b and at r_b + s
    (``vtlib.contact.dry_stiffness_over_cycle``).

    Returns
    -------
    (Figure, DataFrame of ``dry_stiffness_over_cycle``)
    """
    frame = contact.dry_stiffness_over_cycle(case)
    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    deg = frame["cam_angle [deg]"]
    axes[0].plot(deg, frame["force [N]"])
    axes[0].set_ylabel("F [N]")
    axes[1].plot(deg, frame["radius [m]"] * 1e3)
    axes[1].set_ylabel("R [mm]")
    axes[2].plot(deg, frame["K_d, axis at r_b [N/m]"] / 1e6, label="cam axis at r_b (table)")
    axes[2].plot(
        deg, frame["K_d, axis at r_b + s [N/m]"] / 1e6, "--", label="cam axis at r_b + s (lift=)"
    )
    axes[2].legend(fontsize=8)
    axes[2].set_ylabel("K_d [MN/m]")
    axes[2].set_xlabel("cam angle [deg]")
    axes[0].set_title("Dry contact stiffness over the event (quasi-static force)")
    fig.tight_layout()
    return fig, frame


def series_stiffness_figure():
    """K_c / K_d over K_oil / K_d for springs in series (``vtlib.contact.combined_stiffness``).

    Returns
    -------
    (Figure, DataFrame: ``K_oil / K_d [-]``, ``K_c / K_d [-]``)
    """
    ratio = np.logspace(-2, 2, 200)
    kc = contact.combined_stiffness(ratio, 1.0)
    fig, ax = plt.subplots(figsize=(5, 3.4))
    ax.semilogx(ratio, kc, "k-")
    ax.set_xlabel("K_oil / K_d [-]")
    ax.set_ylabel("K_c / K_d [-]")
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    return fig, pd.DataFrame({"K_oil / K_d [-]": ratio, "K_c / K_d [-]": kc})


def stiffness_over_cycle_figure(case, cam_speeds_rpm=(1000.0, 3000.0)):
    """K_oil, K_d and K_c over the cam cycle under the rigid-train force, one panel per speed
    (``vtlib.contact.stiffness_over_cycle`` with the train's kinetic-energy mass at the
    tappet, as ``vtlib.dynamics.rigid_train_force``).

    Returns
    -------
    (Figure, DataFrame of the ``stiffness_over_cycle`` frames, outer index ``cam speed``)
    """
    frames = {n: contact.stiffness_over_cycle(case, n) for n in cam_speeds_rpm}
    fig, axes = plt.subplots(1, len(frames), figsize=(10, 4), squeeze=False)
    draw_stiffness_over_cycle(frames, axes=axes[0])
    fig.suptitle(
        "shaded: lubrication regime (separated: unloaded), top strip: stiff film, "
        "dotted: entrainment floor",
        fontsize=9,
    )
    fig.tight_layout()
    data = pd.concat({f"{n:.0f} r/min": f for n, f in frames.items()}, names=["cam speed"])
    return fig, data


def dry_stiffness_lookup_figure(case, contact_force_N=375.0, radius_mm=19.0):
    """K_d over force at one cam radius from the FE table (dashed: the analytic continuation
    beyond it), one force marked (the slider view of notebook 04,
    ``vtlib.widgets.dry_stiffness_view``).

    Returns
    -------
    (Figure, DataFrame of the marked point: one column ``value`` indexed by ``quantity``,
    ``delta_d [m]``, ``K_d [N/m]``, ``in table``)
    """
    geom = contact.contact_geometry(case)
    table = contact.dry_contact_table(geom)
    width = geom.cam_width
    radius = radius_mm * 1e-3
    lo, hi = (v * width for v in table.load_range)
    forces = np.logspace(np.log10(lo) - 1.0, np.log10(hi) + 0.3, 120)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", contact.TableRangeWarning)
        k = np.array([table.approach(f, radius, width)[1] for f in forces])
        delta, k_mark = table.approach(contact_force_N, radius, width)
    inside = table.compliances(contact_force_N / width, radius)[2]
    inner = (forces >= lo) & (forces <= hi)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.semilogx(forces[inner], k[inner] / 1e6, "k-", label="FE table")
    ax.semilogx(np.where(inner, np.nan, forces), k / 1e6, "k--", label="analytic continuation")
    ax.plot([contact_force_N], [k_mark / 1e6], "o", color="tab:red")
    ax.set_xlabel("contact force F [N]")
    ax.set_ylabel(f"K_d [MN/m] on {width * 1e3:.3g} mm")
    ax.set_title(
        f"R = {radius_mm:.3g} mm: K_d = {k_mark / 1e6:.3g} MN/m, "
        f"delta_d = {delta * 1e6:.3g} µm at {contact_force_N:.3g} N"
        + ("" if inside else " (beyond the table)"),
        fontsize=9,
    )
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig, scalars_frame({"delta_d [m]": delta, "K_d [N/m]": k_mark, "in table": inside})


# ---------------------------------------------------------------- mixed lubrication


STRIBECK_FLOOR = 1e-6
"""The EHL evaluator's entrainment floor [m/s] in the Stribeck figure: below the film image's
speed u_e/gamma_1^2 at its slowest point (about 1e-4 m/s at 3 mm/s with 81 % of the load on
the asperities), so the curve's film follows the speed and is not frozen at a floor."""

OUTSIDE_TABLE_FLAGS = ("clamped", "entrainment floor")
"""The evaluator's flags of a film taken from outside its table: held or continued at an edge
(``clamped``), or frozen at its entrainment floor."""


def outside_table(flags):
    """Where a flag column says the film comes from outside the evaluator's table (bool)."""
    flags = pd.Series(flags).astype(str)
    return np.array([any(f in text for f in OUTSIDE_TABLE_FLAGS) for text in flags], dtype=bool)


def stribeck_figure(
    case,
    entrainment_speeds=None,
    slide_to_roll=2.0,
    nose_speed_rpm=300.0,
):
    """Friction coefficient and asperity load share against entrainment speed for the default
    contact (``vtlib.ehl.mixed.stribeck_curve``; docs/model.md section 5.2): at the nose (its
    radius, the rigid train's force there at ``nose_speed_rpm``) and on the base circle (the
    preload through the rocker ratio), and, as the contrast, a light load (the asperities'
    pressure at zero separation, K' E' F_5/2(0), over the Hertz width: the load they can hold
    above the mean planes). Outside its speed range the EHL evaluator continues with Moes's
    formula (flagged clamped); its entrainment floor is set to ``STRIBECK_FLOOR``, below the
    speeds the load sharing's film image runs at (u_e/gamma_1^2), so no film is frozen at a
    floor. Crosses mark the speeds where the film comes from outside the evaluator's table
    (``OUTSIDE_TABLE_FLAGS``: there the curve is the continuation, not a solved film). The
    curves are steady: the evaluator's reversal flag below 0.1 m/s, meant for the cam's
    passing u_e, does not apply to them.

    Returns
    -------
    (Figure, DataFrame of the three curves, outer index ``contact``)
    """
    from vtlib import dynamics, ehl
    from vtlib.ehl.mixed import LoadSharing, stribeck_curve

    g = case.train.cam_tappet
    rough = g.roughness
    if rough is None:
        raise ValueError("stribeck_figure needs the case's asperity data (cam tappet surfaces)")
    if entrainment_speeds is None:
        entrainment_speeds = np.geomspace(3e-3, 20.0, 40)
    film = ehl.film_evaluator(case.lubricant, g.e_prime, entrainment_floor=STRIBECK_FLOOR).evaluate
    sharing = LoadSharing(film, g.e_prime, rough, "central")
    r_nose = nose_radius(case)
    f_nose = float(dynamics.rigid_train_force(case, np.pi, nose_speed_rpm))
    f_base = float(case.train.spring_preload * case.train.rocker_ratio)
    # the load 2 b K' E' F_5/2(0) = w, b = sqrt(8 w R/(pi E')): w = 32 R (K' E' F52(0))^2/(pi E')
    p0 = rough.gt_group * g.e_prime * float(ehl.mixed.gt_integral(0.0))
    w_light = 32.0 * g.base_radius * p0**2 / (np.pi * g.e_prime)
    contacts = {
        f"nose, R = {1e3 * r_nose:.1f} mm, {f_nose:.0f} N": (f_nose / g.cam_width, r_nose),
        f"base circle, R = {1e3 * g.base_radius:.0f} mm, {f_base:.0f} N": (
            f_base / g.cam_width,
            g.base_radius,
        ),
        f"light load, R = {1e3 * g.base_radius:.0f} mm, {w_light * g.cam_width:.1f} N "
        "(asperities hold it at h = 0)": (w_light, g.base_radius),
    }
    curves = {
        name: stribeck_curve(sharing, w, R, entrainment_speeds, slide_to_roll)
        for name, (w, R) in contacts.items()
    }
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    lam_ax = axes[1].twinx()
    for k, (name, c) in enumerate(curves.items()):
        u = c.index.to_numpy()
        axes[0].semilogx(u, c["friction coefficient [-]"], color=f"C{k}", label=name)
        axes[0].semilogx(u, c["friction coefficient, asperities [-]"], color=f"C{k}", ls=":")
        axes[1].semilogx(u, c["asperity load share [-]"], color=f"C{k}")
        lam_ax.loglog(u, c["lambda [-]"], color=f"C{k}", ls="--", lw=0.8)
        outside = outside_table(c["flag"])
        for ax, col in (
            (axes[0], "friction coefficient [-]"),
            (axes[1], "asperity load share [-]"),
        ):
            ax.plot(u[outside], c[col].to_numpy()[outside], "x", color=f"C{k}", ms=4)
    if any(outside_table(c["flag"]).any() for c in curves.values()):
        axes[0].plot([], [], "kx", ms=4, label="film from outside the EHL table (continued)")
    axes[0].axhline(rough.boundary_friction, color="k", lw=0.6, ls="-.")
    axes[0].set_ylabel("friction coefficient [-]\n(dotted: the asperities' part)")
    axes[1].set_ylabel("asperity load share [-]")
    lam_ax.set_ylabel("lambda = h_min / sigma (dashed)")
    for ax in axes:
        ax.set_xlabel("entrainment speed u_e [m/s]")
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[0].set_title(
        f"SRR {slide_to_roll:g}; dash-dot: boundary coefficient {rough.boundary_friction:g}",
        fontsize=8,
    )
    fig.tight_layout()
    return fig, pd.concat(curves, names=["contact"])
