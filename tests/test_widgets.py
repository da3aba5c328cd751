"""vtlib.widgets: every slider view driven without a browser (set a control, read w.result).

Each view is driven through the panel its notebook shows (``<topic>_sliders``), so the
labels, the status line and the callback are those a reader uses.
"""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from ipywidgets import fixed, interactive  # noqa: E402

from vtlib import beams, contact, modal, widgets  # noqa: E402


@pytest.fixture(scope="module")
def response_panel(case):
    return widgets.response_sliders(case)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_every_label_carries_its_unit_and_is_never_cut(case, response_panel):
    panels = [
        widgets.slenderness_sliders(),
        widgets.modes_sliders(case),
        widgets.film_sliders(case),
        widgets.dry_stiffness_sliders(case),
        response_panel,
    ]
    for panel in panels:
        for w in panel.kwargs_widgets:
            if not isinstance(w, fixed) and not isinstance(w.value, bool):
                assert w.description.endswith("]") or w.description == "mode drawn", (
                    f"label {w.description!r} names no unit"
                )
                assert w.style.description_width == "initial", (
                    f"label {w.description!r} has a fixed width and can be cut"
                )


def test_status_line_reads_computing_while_the_view_runs():
    seen, holder = [], {}

    def view(x=1.0):
        if "panel" in holder:
            seen.append(holder["panel"].status.value)
        return x

    holder["panel"] = panel = widgets.SliderPanel(view, x=(0.0, 2.0))
    widgets.control(panel, "x").value = 1.5
    assert seen == [widgets.COMPUTING], "the status line must say computing during the view"
    assert panel.result == 1.5 and panel.status.value == "", (
        "the status line must be cleared after the view"
    )
    assert panel.children.index(panel.status) == len(panel.children) - 2, (
        "the status line sits between the controls and the output"
    )


def test_panels_are_interactive_over_their_view():
    panel = widgets.slenderness_sliders()
    assert isinstance(panel, interactive)
    with pytest.raises(ValueError, match="no control"):
        widgets.control(panel, "radius_mm")


# ---------------------------------------------------------------- notebook 01


def test_slenderness_slider_updates_the_ratios():
    w = widgets.slenderness_sliders()
    stubby = w.result
    widgets.control(w, "slenderness").value = 100.0
    slender = w.result
    # rotary inertia and shear matter less as the beam gets slender; shear more than rotation
    for table in (stubby, slender):
        assert np.all(
            table["Timoshenko closed form / EB [-]"] < table["Rayleigh closed form / EB [-]"]
        ), "shear lowers a frequency more than rotary inertia"
        assert np.all(table["Rayleigh closed form / EB [-]"] < 1.0)
    mode1 = slender["Rayleigh closed form / EB [-]"].iloc[0]
    # Rayleigh's closed form at L/r = 100: 1/sqrt(1 + (pi r/L)^2), to rounding
    assert mode1 == pytest.approx(1 / np.sqrt(1 + (np.pi / 100) ** 2), rel=1e-9)
    assert stubby["Timoshenko closed form / EB [-]"].iloc[0] < 0.9 < mode1
    widgets.control(w, "n_modes").value = 4
    assert len(w.result) == 4
    assert w.result.equals(beams.slenderness_study(100.0, n_modes=4)), (
        "the view returns vtlib.beams.slenderness_study at the slider values"
    )


# ---------------------------------------------------------------- notebook 02


@pytest.mark.parametrize(
    "name, low, high",
    [
        ("cam_contact_stiffness_MN_per_m", 100.0, 2000.0),
        ("pivot_stiffness_MN_per_m", 50.0, 800.0),
        ("pushrod_outer_diameter_mm", 7.0, 10.0),
    ],
)
def test_modes_sliders_stiffen_the_train(case, name, low, high):
    w = widgets.modes_sliders(case)
    default = w.result["frequency [Hz]"].iloc[0]
    assert default == pytest.approx(
        modal.natural_frequencies(case.train).frequencies[0], rel=1e-12
    ), "at its defaults the view gives the case's first mode (same eigenproblem)"
    widgets.control(w, name).value = low
    f_low = w.result["frequency [Hz]"].iloc[0]
    widgets.control(w, name).value = high
    f_high = w.result["frequency [Hz]"].iloc[0]
    # a stiffer contact, bearing or a thicker pushrod raises the first mode (Rayleigh)
    assert f_high > f_low, f"{name}: the first mode must rise from {low} to {high}"


def test_modes_view_is_the_plain_function(case):
    w = widgets.modes_sliders(case)
    widgets.control(w, "pivot_stiffness_MN_per_m").value = 120.0
    values = {n: widgets.control(w, n).value for n in ("cam_contact_stiffness_MN_per_m",
              "pivot_stiffness_MN_per_m", "pushrod_outer_diameter_mm", "mode")}  # fmt: skip
    direct = widgets.modes_view(case, **values)
    np.testing.assert_allclose(w.result["frequency [Hz]"], direct["frequency [Hz]"], rtol=1e-12)


# ---------------------------------------------------------------- notebook 03


def test_film_sliders_move_the_film(case):
    w = widgets.film_sliders(case)
    base = w.result
    widgets.control(w, "contact_force_N").value = 2000.0
    # more load, thinner minimum film (h_c barely moves on this piezoviscous-rigid flank)
    assert w.result["h_min [m]"] < base["h_min [m]"], "more load must thin the minimum film"
    # the film's share of the approach falls with load: the default K_oil is a positive spring
    assert w.result["h_s [m]"] < base["h_s [m]"] and base["K_oil [N/m]"] > 0.0
    widgets.control(w, "cam_speed_rpm").value = 3500.0
    thin = w.result["h_c [m]"]
    widgets.control(w, "viscosity_factor").value = 2.0
    assert w.result["h_c [m]"] > thin, "a thicker oil must give a thicker film"


def test_slow_sliders_update_on_release(case):
    for panel in (widgets.film_sliders(case), widgets.response_sliders(case)):
        sliders = [w for w in panel.kwargs_widgets if hasattr(w, "continuous_update")]
        assert sliders and not any(w.continuous_update for w in sliders), (
            "a view that solves must run when the slider is released, not while it is dragged"
        )


# ---------------------------------------------------------------- notebook 04


def test_dry_stiffness_slider_follows_the_table(case):
    table = contact.dry_contact_table(contact.contact_geometry(case))
    width = case.train.cam_tappet.cam_width
    w = widgets.dry_stiffness_sliders(case)
    light = w.result
    # the slider starts at the static preload force through the rocker ratio, base circle
    force = case.train.spring_preload * case.train.rocker_ratio
    expected = table.approach(force, case.train.cam_tappet.base_radius, width)
    assert light["K_d [N/m]"] == pytest.approx(expected[1], rel=1e-12), "the table's K_d"
    assert light["in table"]
    widgets.control(w, "contact_force_N").value = 5000.0
    heavy = w.result
    assert heavy["K_d [N/m]"] > light["K_d [N/m]"], "K_d grows with load"
    widgets.control(w, "contact_force_N").value = 2.0  # below the table: analytic continuation
    assert not w.result["in table"]
    assert 0.0 < w.result["K_d [N/m]"] < light["K_d [N/m]"]


# ---------------------------------------------------------------- notebook 05


def test_speed_slider_reruns(response_panel):
    w = response_panel
    base = w.result
    assert base["cam speed [rpm]"] == 2000.0
    widgets.control(w, "cam_speed_rpm").value = 1000.0
    r = w.result
    assert r["cam speed [rpm]"] == 1000.0
    # inertia falls with the speed squared: the peak force falls with it
    assert r["peak contact force [N]"] < base["peak contact force [N]"]


def test_preload_slider_raises_the_nose_force(case, response_panel):
    w = response_panel
    widgets.control(w, "cam_speed_rpm").value = 1000.0
    low = w.result["contact force at the nose [N]"]
    widgets.control(w, "spring_preload_N").value = 350.0
    high = w.result["contact force at the nose [N]"]
    widgets.control(w, "spring_preload_N").value = 250.0
    # 100 N more preload at the valve is 100 r more at the tappet, with the train unchanged;
    # 10 % for the train's vibration at the nose
    ratio = case.train.rocker_ratio
    assert high - low == pytest.approx(100.0 * ratio, rel=0.1)


def test_film_checkbox_switches_the_film_off(response_panel):
    w = response_panel
    widgets.control(w, "oil_film").value = False
    assert w.result["oil film"] is False
    widgets.control(w, "oil_film").value = True
    assert w.result["oil film"] is True


@pytest.mark.parametrize(
    "name, value",
    [("valve_lash_mm", 0.35), ("damping_ratio", 0.1), ("viscosity_mPa_s", 30.0)],
)
def test_other_sliders_reach_the_simulation(response_panel, name, value):
    w = response_panel
    before = w.result["DTE range [m]"]
    old = widgets.control(w, name).value
    widgets.control(w, name).value = value
    after = w.result["DTE range [m]"]
    widgets.control(w, name).value = old
    assert after != before, f"{name} must change the simulated response"


# ---------------------------------------------------------------- notebook 07


def test_cycle_slider_returns_the_chosen_speed():
    from test_studies import CASE, SPEEDS, standin_simulate

    from vtlib import studies

    sweep = studies.speed_sweep(
        CASE, SPEEDS, simulate=standin_simulate, max_workers=1, progress=False, cam_step_deg=2.0
    )
    w = widgets.cycle_sliders(sweep, cam_speed_rpm=1500.0)
    widgets.control(w, "cam_speed_rpm").value = 3500.0
    peak = standin_simulate(cam_speed_rpm=3500.0, cam_step_deg=2.0).frame["contact force [N]"]
    assert w.result.loc[True, "peak contact force [N]"] == peak.max(), "the sweep's own run"
    assert set(w.result.index) == {True, False}
    widgets.control(w, "quantity").value = "dte"
    assert w.result.loc[False, "cam_speed [rpm]"] == 3500.0
