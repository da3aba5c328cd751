"""The workbook's slider views, one per notebook that has sliders.

Each view is a pure function ``<topic>_view(...)``: it draws its figure with the vtlib.plots
function that the notebook's static cell and ``python -m vtlib reproduce`` draw too, and
returns the figure's numbers (SI, units in the names), so that
``ipywidgets.interactive(<topic>_view, ...)`` is tested without a browser: set a control's
``.value``, read ``w.result``. ``<topic>_sliders(...)`` builds the panel a notebook shows: the
view's controls with their units in labels that are never cut, a status line that reads
"computing…" while the view runs, and its output. Slow views (a simulation, an EHL solve)
run when a slider is released, not while it is dragged.
"""

from __future__ import annotations

import io
import math

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display
from ipywidgets import (
    Checkbox,
    Dropdown,
    FloatLogSlider,
    FloatSlider,
    IntSlider,
    Label,
    Layout,
    SelectionSlider,
    fixed,
    interactive,
)

from vtlib import beams, contact, plots

COMPUTING = "computing…"
"""The status line's text while a view runs."""

_STYLE = {"description_width": "initial"}
_LAYOUT = {"width": "460px"}


class SliderPanel(interactive):
    """``ipywidgets.interactive`` with a status line that reads ``COMPUTING`` while the view
    runs (set before the call, cleared after; the kernel sends the change at once, so the page
    shows it during a slow update). With ``show_result`` the view's table is shown under its
    figure, rounded to three significant digits."""

    def __init__(self, view, show_result=False, **controls):
        self.status = Label(value="", layout=Layout(height="1.6em"))
        self.show_result = show_result
        super().__init__(view, **controls)
        self.children = (*self.children[:-1], self.status, self.children[-1])

    def update(self, *args):
        self.status.value = COMPUTING
        try:
            super().update(*args)
            if self.show_result and self.result is not None:
                with self.out:
                    display(plots.readable.styled(self.result, digits=3))
        finally:
            self.status.value = ""


def control(panel, name):
    """The control of a panel (or ``interactive``) for the view's keyword ``name``."""
    for widget in panel.kwargs_widgets:
        if getattr(widget, "_kwarg", None) == name:
            return widget
    names = [getattr(w, "_kwarg", None) for w in panel.kwargs_widgets]
    raise ValueError(f"name {name!r} is no control of this panel; its controls: {names}")


def _slider(cls, description, slow=False, **kw):
    """A slider whose label (with its unit) is never cut; a slow one updates on release."""
    return cls(
        description=description,
        style=_STYLE,
        layout=Layout(**_LAYOUT),
        continuous_update=not slow,
        **kw,
    )


def _shown(fig):
    """Show a view's figure as a PNG at its own size and free it.

    The inline backend's ``plt.show()`` crops to the tight bounding box, which draws the
    figure twice; the views lay their figures out themselves, so one draw is enough."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=fig.dpi)
    plt.close(fig)
    display(Image(data=buffer.getvalue(), format="png"))


def _draw(figure, arguments, column=None):
    """Draw ``figure(**arguments)`` and return its table (or one ``column`` of it)."""
    fig, frame = figure(**arguments)
    _shown(fig)
    return frame if column is None else frame[column]


# ---------------------------------------------------------------- notebook 01


def slenderness_view(slenderness=10.0, n_modes=3):
    """The slenderness figure with ``slenderness`` (L/r [-]) marked; returns the frequency
    ratios at that slenderness (``vtlib.beams.slenderness_study``)."""
    fig, _ = plots.elements.slenderness_figure(slenderness, n_modes=n_modes)
    _shown(fig)
    return beams.slenderness_study(slenderness, n_modes=n_modes)


def slenderness_sliders():
    """The panel of :func:`slenderness_view`: L/r on a log scale, the number of modes."""
    return SliderPanel(
        slenderness_view,
        slenderness=_slider(
            FloatLogSlider,
            "L/r [-]",
            value=10.0,
            base=10,
            min=math.log10(4),
            max=3,
            step=0.02,
            readout_format=".3g",
        ),
        n_modes=_slider(IntSlider, "modes [-]", value=3, min=1, max=4),
        show_result=True,
    )


# ---------------------------------------------------------------- notebook 02


def modes_view(
    case,
    cam_contact_stiffness_MN_per_m=None,
    pivot_stiffness_MN_per_m=None,
    pushrod_outer_diameter_mm=None,
    mode=1,
):
    """One mode shape and the first frequencies of the train with changed stiffnesses
    (``vtlib.plots.modes.mode_figure``); returns ``ModalResult.frame`` of the changed train
    (frequency [Hz] per mode)."""
    return _draw(plots.modes.mode_figure, locals())


def modes_sliders(case):
    """The panel of :func:`modes_view`, at the case's values: cam contact and pivot bearing
    stiffness on log scales [MN/m], pushrod outer diameter [mm], the mode drawn."""
    train = case.train
    return SliderPanel(
        modes_view,
        case=fixed(case),
        cam_contact_stiffness_MN_per_m=_slider(
            FloatLogSlider,
            "cam contact stiffness K_c [MN/m]",
            base=10,
            min=1.0,
            max=4.0,
            step=0.05,
            value=train.cam_tappet.reference_stiffness / 1e6,
            readout_format=".3g",
        ),
        pivot_stiffness_MN_per_m=_slider(
            FloatLogSlider,
            "pivot bearing stiffness [MN/m]",
            base=10,
            min=1.0,
            max=3.5,
            step=0.05,
            value=max(train.pivot_stiffness.values()) / 1e6,
            readout_format=".3g",
        ),
        pushrod_outer_diameter_mm=_slider(
            FloatSlider,
            "pushrod outer diameter [mm]",
            min=6.0,
            max=12.0,
            step=0.25,
            value=1e3 * train.pushrod_outer_diameter,
        ),
        mode=_slider(IntSlider, "mode drawn", value=1, min=1, max=6),
    )


# ---------------------------------------------------------------- notebook 03


def film_view(
    case,
    cam_speed_rpm=2000.0,
    viscosity_factor=1.0,
    eyring_stress_MPa=10.0,
    contact_force_N=800.0,
    cam_angle_deg=130.0,
):
    """One contact on the flank, solved and drawn (``vtlib.plots.ehl.single_contact_figure``);
    returns its numbers: ``h_c [m]``, ``h_min [m]``, ``p_max [Pa]``, ``K_oil [N/m]``,
    ``lambda [-]``, ``M [-]``."""
    return _draw(plots.ehl.single_contact_figure, locals(), "value")


def film_sliders(case):
    """The panel of :func:`film_view`: cam speed, viscosity factor, Eyring stress, contact
    force and cam angle (an EHL solve per change, on release)."""
    return SliderPanel(
        film_view,
        case=fixed(case),
        cam_speed_rpm=_slider(
            FloatSlider, "cam speed [r/min]", True, value=2000.0, min=300.0, max=4000.0, step=100.0
        ),
        viscosity_factor=_slider(
            FloatSlider, "viscosity / the oil's [-]", True, value=1.0, min=0.5, max=2.0, step=0.1
        ),
        eyring_stress_MPa=_slider(
            FloatSlider, "Eyring stress [MPa]", True, value=10.0, min=2.0, max=50.0, step=1.0
        ),
        contact_force_N=_slider(
            FloatSlider, "contact force [N]", True, value=800.0, min=50.0, max=3000.0, step=50.0
        ),
        cam_angle_deg=_slider(
            FloatSlider, "cam angle [deg]", True, value=130.0, min=105.0, max=255.0, step=1.0
        ),
    )


# ---------------------------------------------------------------- notebook 04


def dry_stiffness_view(case, contact_force_N=375.0, radius_mm=19.0):
    """K_d over force at one radius from the FE table, one force marked
    (``vtlib.plots.contact.dry_stiffness_lookup_figure``); returns ``delta_d [m]``,
    ``K_d [N/m]`` and ``in table`` at the marked point."""
    return _draw(plots.contact.dry_stiffness_lookup_figure, locals(), "value")


def dry_stiffness_sliders(case):
    """The panel of :func:`dry_stiffness_view`: contact force and cam radius of curvature, on
    log scales, from the static preload force on the base circle."""
    train = case.train
    geom = contact.contact_geometry(case)
    return SliderPanel(
        dry_stiffness_view,
        case=fixed(case),
        contact_force_N=_slider(
            FloatLogSlider,
            "contact force [N]",
            base=10,
            min=0,
            max=4.5,
            step=0.05,
            value=train.spring_preload * train.rocker_ratio,
            readout_format=".4g",
        ),
        radius_mm=_slider(
            FloatLogSlider,
            "cam radius of curvature [mm]",
            base=10,
            min=0.6,
            max=2,
            step=0.02,
            value=1e3 * geom.base_radius,
            readout_format=".3g",
        ),
    )


# ---------------------------------------------------------------- notebook 05


def response_view(
    case,
    cam_speed_rpm=2000.0,
    valve_lash_mm=None,
    spring_preload_N=None,
    damping_ratio=None,
    viscosity_mPa_s=None,
    oil_film=True,
    cam_step_deg=0.5,
):
    """Simulate the changed train and draw its response, compact
    (``vtlib.plots.dynamics.response_summary_figure``: a few seconds); returns its numbers:
    cam speed, oil film, peak contact force, contact force at the nose, peak pushrod stress,
    DTE range, jump, bounce, periodicity error (SI)."""
    return _draw(plots.dynamics.response_summary_figure, locals(), "value")


RESPONSE_STEPS_DEG = (1.0, 0.5, 0.2, 0.1)
"""The cam steps [deg] the response panel offers: 0.5 by default (1.2-1.7 s a change on two idle
cores, benchmarks/sliders.py), 0.1 the notebooks' own step."""


def response_sliders(case, cam_step_deg=0.5):
    """The panel of :func:`response_view`, at the case's values: cam speed, valve lash, spring
    preload, damping ratio, oil viscosity, the film on or off, and the cam step (coarse by
    default; the notebooks' 0.1 deg one click away). A simulation per change, on release."""
    if cam_step_deg not in RESPONSE_STEPS_DEG:
        raise ValueError(
            f"cam_step_deg must be one of {RESPONSE_STEPS_DEG} deg, got {cam_step_deg!r}"
        )
    train = case.train
    return SliderPanel(
        response_view,
        case=fixed(case),
        cam_speed_rpm=_slider(
            FloatSlider, "cam speed [r/min]", True, value=2000.0, min=300.0, max=4000.0, step=100.0
        ),
        valve_lash_mm=_slider(
            FloatSlider,
            "valve lash [mm]",
            True,
            min=0.0,
            max=0.5,
            step=0.05,
            value=1e3 * train.valve_lash,
        ),
        spring_preload_N=_slider(
            FloatSlider,
            "spring preload [N]",
            True,
            min=100.0,
            max=400.0,
            step=10.0,
            value=train.spring_preload,
        ),
        damping_ratio=_slider(
            FloatSlider,
            "damping ratio [-]",
            True,
            min=0.01,
            max=0.2,
            step=0.01,
            value=train.damping_ratio,
        ),
        viscosity_mPa_s=_slider(
            FloatSlider,
            "oil viscosity eta0 [mPa s]",
            True,
            min=3.0,
            max=50.0,
            step=1.0,
            value=1e3 * case.lubricant.eta0,
        ),
        oil_film=Checkbox(value=True, description="oil film", style=_STYLE),
        cam_step_deg=Dropdown(
            options=list(RESPONSE_STEPS_DEG),
            value=cam_step_deg,
            description="cam step [deg]",
            style=_STYLE,
        ),
    )


# ---------------------------------------------------------------- notebook 07

CYCLE_QUANTITIES = (
    "K_oil",
    "K_c",
    "contact_force",
    "h_min",
    "lambda",
    "dte",
    "valve_lift",
    "pushrod_stress",
)
"""What the cycle view can draw (keys of ``vtlib.plots.studies`` cycle quantities)."""


def cycle_view(sweep, cam_speed_rpm, quantity="K_oil", oil_film_only=False):
    """One quantity over the cam event at one speed of the sweep, with and without the oil
    film (``vtlib.plots.studies.cycle_figure``; nothing is recomputed); returns that speed's
    summary rows, indexed by ``oil_film``."""
    films = (True,) if oil_film_only else tuple(sweep.critical)
    fig, _ = plots.studies.cycle_figure(sweep, cam_speed_rpm, quantities=(quantity,), films=films)
    _shown(fig)
    s = sweep.summary
    return s[s["cam_speed [rpm]"] == float(cam_speed_rpm)].set_index("oil_film")


def cycle_sliders(sweep, cam_speed_rpm=None, quantity="K_oil"):
    """The panel of :func:`cycle_view` over the sweep's speeds and ``CYCLE_QUANTITIES``."""
    speeds = [float(n) for n in np.unique(sweep.summary["cam_speed [rpm]"])]
    start = speeds[len(speeds) // 2] if cam_speed_rpm is None else float(cam_speed_rpm)
    return SliderPanel(
        cycle_view,
        sweep=fixed(sweep),
        cam_speed_rpm=SelectionSlider(
            options=speeds,
            value=start,
            description="cam speed [r/min]",
            style=_STYLE,
            layout=Layout(**_LAYOUT),
        ),
        quantity=Dropdown(
            options=list(CYCLE_QUANTITIES), value=quantity, description="quantity", style=_STYLE
        ),
        oil_film_only=Checkbox(value=False, description="with the oil film only", style=_STYLE),
    )
