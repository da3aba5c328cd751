"""Figures of the valve train's modes (notebook 02): vtlib.modal computes, these draw.

``<what>_figure(case, ...)`` returns (Figure, DataFrame); ``draw_<what>(..., ax=None)`` draws
one panel and returns its Axes.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from vtlib import modal

_PART_COLOURS = {
    "tappet": "tab:blue",
    "pushrod": "tab:orange",
    "rocker arm": "tab:green",
    "valve": "tab:red",
    "valve spring": "tab:purple",
}


def _axes(ax, figsize=(5, 6)):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def _node_displacements(train, shape):
    """(x, z, theta) displacement of every node from a global DOF vector (0 where absent)."""
    out = {}
    for node in train.nodes:
        d = []
        for direction in ("x", "z", "theta"):
            d.append(shape[train.dof_index(node.id, direction)] if direction in node.dofs else 0.0)
        out[node.id] = np.array(d)
    return out


def _element_curve(train, element, disp, scale, n=21):
    """Points of an element, deformed by ``scale * disp``; frames bend with Hermite cubics."""
    a, b = (train.node(i) for i in element.nodes)
    pa, pb = np.array([a.x, a.z]), np.array([b.x, b.z])
    if element.type != "frame":
        da, db = disp[a.id][:2], disp[b.id][:2]
        return np.array([pa + scale * da, pb + scale * db])
    c, s = np.cos(element.angle), np.sin(element.angle)
    L = element.length
    t_axis, n_axis = np.array([c, s]), np.array([-s, c])
    da, db = disp[a.id], disp[b.id]
    # local axial (u) and transverse (w) displacements and rotations at the ends
    ua, wa, ta = da[:2] @ t_axis, da[:2] @ n_axis, da[2]
    ub, wb, tb = db[:2] @ t_axis, db[:2] @ n_axis, db[2]
    xi = np.linspace(0.0, 1.0, n)
    h1 = 1 - 3 * xi**2 + 2 * xi**3
    h2 = L * (xi - 2 * xi**2 + xi**3)
    h3 = 3 * xi**2 - 2 * xi**3
    h4 = L * (-(xi**2) + xi**3)
    w = h1 * wa + h2 * ta + h3 * wb + h4 * tb
    u = (1 - xi) * ua + xi * ub
    base = pa[None, :] + (xi * L)[:, None] * t_axis[None, :]
    return base + scale * (u[:, None] * t_axis[None, :] + w[:, None] * n_axis[None, :])


def draw_train_outline(train, ax=None, shape=None, scale=1.0, **line_kw):
    """Draw the train in the XOZ plane [mm], optionally displaced by ``scale * shape``."""
    ax = _axes(ax)
    disp = _node_displacements(train, np.zeros(train.n_dof) if shape is None else shape)
    for e in train.elements:
        pts = 1e3 * _element_curve(train, e, disp, scale)
        kw = {"color": _PART_COLOURS.get(e.part, "k"), "lw": 2.5} | line_kw
        if e.type == "spring_bar":  # the coil spring around the stem: wide and faint
            kw = kw | {"lw": 7, "alpha": 0.35, "solid_capstyle": "butt"}
        ax.plot(pts[:, 0], pts[:, 1], **kw)
    return ax


def draw_mode_shape(train, result, mode=1, scale=None, ax=None):
    """A mode shape of the train in the XOZ plane: undeformed (grey) and deformed (colours).

    Parameters
    ----------
    train : ValveTrain  the train the modes belong to
    result : vtlib.modal.ModalResult
    mode : int  1-based mode number
    scale : float, optional  displacement magnification; default: largest node displacement
        drawn as 12% of the train's height
    ax : matplotlib Axes, optional

    Returns
    -------
    Axes (title: mode number and frequency [Hz])
    """
    n = result.modes.shape[1]
    if not (isinstance(mode, (int, np.integer)) and 1 <= mode <= n):
        raise ValueError(f"mode must be an integer in 1..{n}, got {mode!r}")
    ax = _axes(ax)
    shape = result.modes[:, mode - 1]
    disp = _node_displacements(train, shape)
    if scale is None:
        zs = [nd.z for nd in train.nodes]
        xs = [nd.x for nd in train.nodes]
        size = max(max(zs) - min(zs), max(xs) - min(xs))
        biggest = max(np.hypot(*d[:2]) for d in disp.values())
        scale = 0.12 * size / biggest if biggest > 0 else 1.0
    draw_train_outline(train, ax=ax, color="0.75", lw=1.5, ls="--")
    draw_train_outline(train, ax=ax, shape=shape, scale=scale)
    grounded = {c.nodes[0] for c in train.connections if len(c.nodes) == 1}
    grounded |= {nd.id for nd in train.nodes if nd.fixed}
    for nid in sorted(grounded):
        nd = train.node(nid)
        ax.plot(1e3 * nd.x, 1e3 * nd.z, marker="^", color="k", ms=7, ls="none")
    cam = train.node(train.roles["cam contact node"])
    ax.plot(1e3 * cam.x, 1e3 * cam.z, marker="o", color="k", ms=9, mfc="none", ls="none")
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, lw=2.5, label=p) for p, c in _PART_COLOURS.items()]
    handles.append(Line2D([], [], color="0.75", lw=1.5, ls="--", label="undeformed"))
    ax.legend(handles=handles, fontsize=7, loc="lower right")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [mm]")
    ax.set_ylabel("Z [mm]")
    ax.set_title(f"mode {mode}: {result.frequencies[mode - 1]:.0f} Hz")
    return ax


def draw_frequency_bars(result, n_modes=6, ax=None):
    """The first natural frequencies [Hz] as bars."""
    ax = _axes(ax, figsize=(5, 3.5))
    f = result.frequencies[:n_modes]
    modes = np.arange(1, len(f) + 1)
    ax.bar(modes, f, color="tab:blue")
    for m, fi in zip(modes, f, strict=True):
        ax.annotate(f"{fi:.0f}", (m, fi), ha="center", va="bottom", fontsize=8)
    ax.set_xticks(modes)
    ax.set_xlabel("mode")
    ax.set_ylabel("natural frequency [Hz]")
    return ax


def draw_compliance_budget(budget, title=None, ax=None):
    """Each part's share of the compliance the cam sees [%], as horizontal bars.

    Parameters
    ----------
    budget : DataFrame  with a ``share [%]`` column, one row per part
        (``vtlib.modal.static_response(...).budget`` or ``vtlib.studies.compliance_budget``)
    title : str, optional
    """
    ax = _axes(ax, figsize=(6, 4))
    b = budget.sort_values("share [%]")
    ax.barh(list(b.index), b["share [%]"], color="tab:blue")
    for y, v in enumerate(b["share [%]"]):
        ax.annotate(f"{v:.1f}", (v, y), va="center", fontsize=8, xytext=(3, 0),
                    textcoords="offset points")  # fmt: skip
    ax.set_xlabel("share of the compliance seen by the cam [%]")
    ax.grid(True, axis="x", alpha=0.3)
    if title:
        ax.set_title(title, fontsize="medium")
    return ax


def draw_cam_orders(
    frequencies,
    orders,
    speed_range_rpm=(0.0, 4000.0),
    crossings=None,
    harmonics=None,
    label_every=5,
    ax=None,
    labels=None,
):
    """Cam harmonic orders against natural frequencies over cam speed (a Campbell diagram).

    Parameters
    ----------
    frequencies : array_like  [Hz]  the modes drawn as horizontal lines
    orders : array_like of int  order n drawn as f = n N / 60
    speed_range_rpm : (float, float)  [r/min]
    crossings : DataFrame, optional  from ``vtlib.modal.order_crossings``, marked with dots
    harmonics : DataFrame, optional  from ``vtlib.modal.cam_harmonics``: each order's line is
        drawn darker and wider in proportion to its acceleration amplitude
    label_every : int  orders that are multiples of it are labelled
    labels : sequence of str, optional  the frequencies' names (default "mode i")
    """
    ax = _axes(ax, figsize=(7, 4.5))
    speeds = np.linspace(*speed_range_rpm, 2)
    fmax = 1.15 * max(frequencies)
    weight = {}
    if harmonics is not None:
        acc = harmonics["acceleration amplitude [m/rad^2]"]
        weight = (acc / acc.max()).to_dict()
    for n in orders:
        w = weight.get(n, 0.5)
        ax.plot(speeds, n * speeds / 60.0, color=str(0.85 - 0.65 * w), lw=0.4 + 1.6 * w)
        if n % label_every == 0:
            end = min(speeds[-1], 60.0 * fmax / n)
            ax.annotate(str(n), (end, n * end / 60.0), fontsize=7, color="0.3",
                        xytext=(2, 0), textcoords="offset points")  # fmt: skip
    for i, f in enumerate(frequencies):
        name = labels[i] if labels is not None else f"mode {i + 1}"
        ax.axhline(f, color=f"C{i}", lw=1.5, label=f"{name}: {f:.0f} Hz")
    if crossings is not None and len(crossings):
        ax.plot(crossings["cam speed [r/min]"], crossings["frequency [Hz]"], "ko", ms=3)
    ax.set_xlim(*speed_range_rpm)
    ax.set_ylim(0.0, fmax)
    ax.set_xlabel("cam speed [r/min]")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(fontsize=7, loc="upper left")
    return ax


# ---------------------------------------------------------------- the figures of notebook 02


def train_outline_figure(case):
    """The train in the XOZ plane, its nodes numbered.

    Returns
    -------
    (Figure, DataFrame of the node coordinates ``x [m]``, ``z [m]`` indexed by node)
    """
    train = case.train
    fig, ax = plt.subplots(figsize=(4, 6))
    draw_train_outline(train, ax=ax)
    for node in train.nodes:
        ax.annotate(node.id, (1e3 * node.x, 1e3 * node.z), fontsize=7, xytext=(4, 2),
                    textcoords="offset points")  # fmt: skip
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [mm]")
    ax.set_ylabel("Z [mm]")
    ax.set_title("the train in the XOZ plane")
    data = pd.DataFrame(
        {"x [m]": [n.x for n in train.nodes], "z [m]": [n.z for n in train.nodes]},
        index=pd.Index([n.id for n in train.nodes], name="node"),
    )
    return fig, data


def mode_shapes_figure(case, n_modes=4):
    """The first ``n_modes`` mode shapes of the train in full contact, side by side.

    Returns
    -------
    (Figure, DataFrame of the mass-normalised shapes: rows DOFs, one column per mode)
    """
    train = case.train
    result = modal.natural_frequencies(train)
    fig, axes = plt.subplots(1, n_modes, figsize=(3.25 * n_modes, 5.5), squeeze=False)
    for mode, ax in enumerate(axes[0], start=1):
        draw_mode_shape(train, result, mode=mode, ax=ax)
        if mode > 1 and ax.get_legend() is not None:
            ax.get_legend().remove()
    fig.tight_layout()
    data = pd.DataFrame(
        np.asarray(result.modes)[:, :n_modes],
        index=pd.Index(list(result.dof_labels), name="dof"),
        columns=[
            f"mode {k + 1}, {f:.1f} Hz [mass-normalised]"
            for k, f in enumerate(result.frequencies[:n_modes])
        ],
    )
    return fig, data


def compliance_budget_figure(case):
    """Each part's share of the compliance at the cam, contacts at the data file's reference
    stiffnesses (``vtlib.modal.static_response``).

    Returns
    -------
    (Figure, DataFrame of the budget: one row per part)
    """
    static = modal.static_response(case.train)
    fig, ax = plt.subplots(figsize=(6, 4))
    draw_compliance_budget(
        static.budget,
        title=f"train stiffness at the cam {static.cam_stiffness / 1e6:.1f} MN/m",
        ax=ax,
    )
    fig.tight_layout()
    return fig, static.budget


def cam_orders_figure(case, n_orders=60, n_modes=2, cam_speed_range_rpm=(0.0, 4000.0)):
    """Cam harmonic orders against the first natural frequencies over cam speed (Campbell),
    each order drawn darker and wider in proportion to its acceleration harmonic.

    Returns
    -------
    (Figure, DataFrame of ``vtlib.modal.order_crossings`` with each order's harmonic
    amplitudes)
    """
    result = modal.natural_frequencies(case.train)
    harmonics = modal.cam_harmonics(case.cam.lift, n_orders=n_orders)
    first = result.frequencies[:n_modes]
    crossings = modal.order_crossings(first, harmonics.index, cam_speed_range_rpm)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    draw_cam_orders(
        first, harmonics.index, cam_speed_range_rpm, crossings=crossings, harmonics=harmonics, ax=ax
    )
    fig.tight_layout()
    data = crossings.merge(harmonics, left_on="order", right_index=True, how="left")
    return fig, data


def mode_figure(
    case,
    cam_contact_stiffness_MN_per_m=None,
    pivot_stiffness_MN_per_m=None,
    pushrod_outer_diameter_mm=None,
    mode=1,
):
    """One mode shape and the first six frequencies of the train with changed stiffnesses
    (the slider view of notebook 02, ``vtlib.widgets.modes_view``).

    Parameters
    ----------
    case : vtlib.case.Case
    cam_contact_stiffness_MN_per_m : float, optional  [MN/m]  default: the reference stiffness
    pivot_stiffness_MN_per_m : float, optional  [MN/m]  both directions; default unchanged
    pushrod_outer_diameter_mm : float, optional  [mm]  wall thickness kept; default unchanged
    mode : int  1-based mode drawn

    Returns
    -------
    (Figure, DataFrame ``ModalResult.frame`` of the changed train: one row per mode)
    """
    changes = {}
    if pivot_stiffness_MN_per_m is not None:
        changes["pivot_stiffness"] = 1e6 * pivot_stiffness_MN_per_m
    if pushrod_outer_diameter_mm is not None:
        changes["pushrod_outer_diameter"] = 1e-3 * pushrod_outer_diameter_mm
    train = case.train.with_changes(**changes) if changes else case.train
    k_c = None if cam_contact_stiffness_MN_per_m is None else 1e6 * cam_contact_stiffness_MN_per_m
    result = modal.natural_frequencies(train, k_c)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8, 4.6), width_ratios=(1.2, 1))
    draw_mode_shape(train, result, mode=mode, ax=ax1)
    draw_frequency_bars(result, n_modes=6, ax=ax2)
    fig.tight_layout()
    return fig, result.frame


def surge_figure(case, n_modes=6, n_orders=40, cam_speed_range_rpm=(0.0, 4000.0)):
    """The valve spring's surge modes beside the train's modes and the pushrod's lateral
    mode, and the cam orders that reach them (notebook 02; docs/model.md sections 1, 6).

    Left: the first modes of the train (the spring in its case's N elements, and as one
    element, the paper's layout), the spring's surge modes alone (FE and the closed form
    (n/2) sqrt(k/m)) and the pushrod's first lateral mode (computed beside the train: unloaded
    and under the static load of the preload through the rocker ratio). Right: the cam
    orders that meet the first surge mode and the lateral mode over the speed range.

    Returns
    -------
    (Figure, DataFrame: one row per frequency drawn: ``group``, ``mode``, ``frequency [Hz]``)
    """
    train = case.train
    count = train.spring.element_count
    divided = train if count > 1 else train.with_changes(spring_elements=8)
    paper = train.with_changes(spring_elements=1)
    surge = modal.spring_surge_modes(divided, n_modes=3)
    column = modal.pushrod_column(train)
    static = train.spring_preload * train.rocker_ratio
    rows = [
        *(
            (f"train, spring in {divided.spring.element_count} elements", i + 1, f)
            for i, f in enumerate(modal.natural_frequencies(divided).frequencies[:n_modes])
        ),
        *(
            ("train, spring as one element (the paper's layout)", i + 1, f)
            for i, f in enumerate(modal.natural_frequencies(paper).frequencies[:n_modes])
        ),
        *(("spring alone, FE", n, f) for n, f in surge["FE [Hz]"].items()),
        *(
            ("spring alone, (n/2) sqrt(k/m)", n, f)
            for n, f in surge["(n/2) sqrt(k/m) [Hz]"].items()
        ),
        ("pushrod lateral, unloaded", 1, column.lateral_frequency_hz),
        (
            f"pushrod lateral, {static:.0f} N",
            1,
            column.loaded_lateral_frequency_hz(static),
        ),
    ]
    data = pd.DataFrame(rows, columns=["group", "mode", "frequency [Hz]"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5), width_ratios=(1, 1.3))
    groups = list(dict.fromkeys(data["group"]))
    for y, group in enumerate(groups):
        sel = data[data["group"] == group]
        ax1.plot(sel["frequency [Hz]"], [y] * len(sel), "o", color=f"C{y}")
        for _, row in sel.iterrows():
            f = row["frequency [Hz]"]
            ax1.annotate(f"{f:.0f}", (f, y), xytext=(0, 5), textcoords="offset points",
                         fontsize=6, ha="center")  # fmt: skip
    ax1.set_yticks(range(len(groups)), groups, fontsize=7)
    ax1.set_xscale("log")
    ax1.set_xlabel("frequency [Hz]")
    ax1.set_title("Surge, the train's modes and the pushrod's lateral mode", fontsize=9)
    ax1.invert_yaxis()
    marked = [surge["FE [Hz]"].iloc[0], column.lateral_frequency_hz]
    harmonics = modal.cam_harmonics(case.cam.lift, n_orders=n_orders)
    crossings = modal.order_crossings(marked, harmonics.index, cam_speed_range_rpm)
    names = ("surge mode 1", "pushrod lateral")
    draw_cam_orders(marked, harmonics.index, cam_speed_range_rpm, crossings=crossings,
                    harmonics=harmonics, ax=ax2, labels=names)  # fmt: skip
    ax2.set_title("Cam orders that reach them", fontsize=9)
    fig.tight_layout()
    data.attrs["crossings"] = crossings
    return fig, data
