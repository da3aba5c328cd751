"""vtlib.plots: figure functions return (Figure, DataFrame of what they draw), computed by the
vtlib functions they call; numbers for people in engineering units."""

import matplotlib
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from vtlib import beams, dynamics, plots  # noqa: E402
from vtlib.plots import readable  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_the_package_names_its_modules():
    assert set(dir(plots)) >= {"elements", "modes", "ehl", "contact", "dynamics", "studies"}
    with pytest.raises(AttributeError, match="no attribute"):
        plots.plot_everything  # noqa: B018


def test_a_figure_returns_the_frame_of_the_vtlib_function_it_draws():
    fig, frame = plots.elements.convergence_figure()
    assert isinstance(fig, Figure)
    pd.testing.assert_frame_equal(frame, beams.cantilever_convergence())


def test_series_stiffness_figure_is_two_springs_in_series():
    _, frame = plots.contact.series_stiffness_figure()
    r = frame["K_oil / K_d [-]"].to_numpy()
    # K_c = K_oil K_d / (K_oil + K_d): K_c / K_d = r / (1 + r), exact to rounding
    np.testing.assert_allclose(frame["K_c / K_d [-]"], r / (1 + r), rtol=1e-12)


def test_stiffness_over_cycle_takes_the_one_rigid_train_force(case):
    _, frame = plots.contact.stiffness_over_cycle_figure(case, cam_speeds_rpm=(1000.0,))
    f = frame.loc["1000 r/min"]
    loaded = ~f["unloaded"].to_numpy()
    theta = np.radians(f["cam_angle [deg]"].to_numpy())
    rigid = dynamics.rigid_train_force(case, theta, 1000.0)
    # the figure's force is vtlib.dynamics.rigid_train_force (the train's kinetic-energy mass)
    np.testing.assert_allclose(f["force [N]"].to_numpy()[loaded], rigid[loaded], rtol=1e-12)


def test_surge_figure_draws_the_modal_functions_it_names(case):
    from vtlib import modal

    fig, data = plots.modes.surge_figure(case)
    assert isinstance(fig, Figure)
    fe = data[data["group"] == "spring alone, FE"]["frequency [Hz]"].to_numpy()
    np.testing.assert_array_equal(fe, modal.spring_surge_modes(case.train)["FE [Hz]"].to_numpy())
    lateral = data[data["group"] == "pushrod lateral, unloaded"]["frequency [Hz]"].iloc[0]
    assert lateral == modal.pushrod_column(case.train).lateral_frequency_hz


def test_spring_force_figure_marks_the_closing_impact(case):
    fig, data = plots.dynamics.spring_force_figure(case, cam_speed_rpm=1000.0, cam_step_deg=0.5)
    assert isinstance(fig, Figure)
    seat = data["valve seating velocity [m/s]"].dropna()
    assert len(seat) == 1 and seat.iloc[0] == data.attrs["seating velocity [m/s]"]
    assert seat.index[0] == data.attrs["closing impact [deg]"]


def test_number_keeps_three_significant_digits():
    assert readable.number(59300000.0) == "5.93e+07"
    assert readable.number(41312.3) == "41300"
    assert readable.number(0.095731) == "0.0957"
    assert readable.number(1.0) == "1"
    assert readable.round_significant(1.23456e-7, 3) == 1.23e-7


def test_engineering_units_of_named_quantities():
    shown = readable.engineering(
        {
            "peak pushrod stress [Pa]": 59301127.8,
            "K_d [N/m]": 476729387.8,
            "DTE range [m]": 2.7562e-4,
            "lift [m]": 6.0e-3,
            "cam speed [rpm]": 2000.0,
            "jump": True,
        },
        digits=4,
    )
    assert shown == {
        "peak pushrod stress [MPa]": 59.3,
        "K_d [MN/m]": 476.7,
        "DTE range [µm]": 275.6,
        "lift [mm]": 6.0,
        "cam speed [r/min]": 2000.0,
        "jump": True,
    }


def test_engineering_units_of_a_table():
    frame = pd.DataFrame({"h_min [m]": [3.5e-8, 9.57e-8], "oil_film": [True, False]})
    shown = readable.engineering(frame, digits=3)
    assert list(shown.columns) == ["h_min [nm]", "oil_film"]
    assert shown["h_min [nm]"].tolist() == [35.0, 95.7]
    html = readable.styled(frame).to_html()
    assert "95.7" in html and "h_min [nm]" in html
    # a count keeps every digit; a measured number its significant ones
    counts = pd.DataFrame({"angles": [115, 89], "error [%]": [0.2411, 2.271]})
    html = readable.styled(counts, digits=2).to_html()
    assert ">115<" in html and ">0.24<" in html and ">2.3<" in html and ">120<" not in html


def test_the_shaded_regimes_have_a_key_and_a_dry_film_panel_says_why(case):
    """Notebook 05's slider view: every regime shaded on its panels is named in the key of its
    text panel, and nothing else; a dry run's film panel says there is no film."""
    fig, _ = plots.dynamics.response_summary_figure(case, 2000.0, oil_film=True, cam_step_deg=0.5)
    text = fig.axes[-1]
    named = {t.get_text() for t in text.get_legend().get_texts()}
    frame = dynamics.simulate(
        case, 2000.0, 0.5, max_cycles=4, max_bisection=plots.dynamics.SLIDER_BISECTION, warn=False
    ).frame
    shaded = set(frame["regime"]) & set(plots.dynamics.REGIME_SHADES)
    if frame["stiff film"].any():  # marked by a strip at the panels' top, keyed as well
        shaded.add(plots.dynamics.STIFF_FILM_LABEL)
    assert shaded and named == shaded, f"the key {named} names the shaded regimes {shaded}"
    strip = plots.dynamics.STIFF_FILM_STRIP
    force_panel = fig.axes[0]
    tops = [
        p
        for p in force_panel.patches
        if p.get_facecolor()[:3] == matplotlib.colors.to_rgb(strip[0])
    ]
    assert frame["stiff film"].any() and tops, "the stiff film's angles marked on the panels"
    fig, _ = plots.dynamics.response_summary_figure(case, 2000.0, oil_film=False, cam_step_deg=0.5)
    film_panel = fig.axes[3]
    assert any("no oil film" in t.get_text() for t in film_panel.texts), "the dry film panel"


def test_speed_figure_draws_the_main_events_peak_and_the_cycles_apart(case):
    """Notebook 05's speed figure: the peak over the main event (kinematic lift above 10 % of
    its maximum), as its docstring says, and the whole cycle's peak beside it."""
    _, data = plots.dynamics.speed_figure(
        case, cam_speeds_rpm=(3500.0,), cam_step_deg=0.5, jump_speed_rpm=2190.0, max_cycles=2
    )
    run = dynamics.simulate(case, 3500.0, 0.5, max_cycles=2, warn=False).frame
    kin = run["kinematic valve lift [m]"]
    event = run.loc[kin > 0.1 * kin.max(), "contact force [N]"]
    row = data.loc[3500.0]
    assert row["peak event contact force [N]"] == pytest.approx(event.max(), rel=1e-12)
    assert row["peak cycle contact force [N]"] == pytest.approx(
        run["contact force [N]"].max(), rel=1e-12
    )
    assert row["peak cycle contact force [N]"] > 2.0 * row["peak event contact force [N]"], (
        "above the jump the landings' impacts exceed the event's peak"
    )


def _shade_colours(ax):
    """The RGB colours of an Axes' patches (its shades and bands)."""
    return {tuple(np.round(p.get_facecolor()[:3], 6)) for p in ax.patches if p.get_fill()}


def _rgb(colour):
    return tuple(np.round(matplotlib.colors.to_rgb(colour), 6))


def test_the_ehl_cycle_plots_shade_the_regimes_they_key(case):
    """Notebooks 03 and 04: a cycle plot of one frame shades its regimes and keys them; a plot
    overlaying several frames draws a band per frame, its key naming the regimes present."""
    from vtlib import ehl

    g = case.train.cam_tappet
    fig, frame = plots.contact.stiffness_over_cycle_figure(case, cam_speeds_rpm=(2000.0,))
    ax = fig.axes[0]
    present = set(frame["regime"]) & set(plots.dynamics.REGIME_SHADES)
    assert {"mixed", "reversal", "separated"} <= present, "the default cam's regimes at 2000"
    shades = _shade_colours(ax)
    for name in present:
        assert _rgb(plots.dynamics.REGIME_SHADES[name][0]) in shades, f"{name} shaded"
    assert frame["stiff film"].any()
    assert _rgb(plots.dynamics.STIFF_FILM_STRIP[0]) in shades, "the stiff-film strip"
    keyed = {t.get_text() for t in ax.get_legend().get_texts()}
    assert {f"shaded: {n}" for n in present} | {
        f"shaded: {plots.dynamics.STIFF_FILM_LABEL}"
    } <= keyed
    a = plots.ehl._cycle(case, 2000.0, 1.0, evaluator=ehl.film_evaluator(case.lubricant, g.e_prime))
    frames = {"a": a, "b": a.assign(regime="full film")}  # b: a frame of another regime
    _, bands = plt.subplots()
    plots.dynamics.draw_regime_bands(bands, frames)
    keyed = {t.get_text() for t in bands.get_legend().get_texts()}
    assert keyed == set(frames["a"]["regime"]) | {"full film"}
    assert [t.get_text() for t in bands.get_yticklabels()] == ["a", "b"]
    colours = _shade_colours(bands)
    for name in set(frames["a"]["regime"]) & set(plots.dynamics.REGIME_SHADES):
        assert _rgb(plots.dynamics.REGIME_SHADES[name][0]) in colours, f"{name} in a band"


def test_a_film_quantity_of_the_dry_run_is_said_in_its_panel_not_keyed(case):
    """Notebook 07's cycle figures: the dry run has no K_oil; its panel says so, and the key
    names only what is drawn (an entry for an empty line reads as a missing curve) and all of
    it."""
    from vtlib import studies

    sweep = studies.speed_sweep(
        case, [2000.0], max_workers=1, progress=False, step_warning=False, cam_step_deg=1.0,
        max_cycles=2,
    )  # fmt: skip
    for quantity, dry_keyed in (("K_oil", False), ("contact_force", True)):
        fig, _ = plots.studies.cycle_figure(sweep, 2000.0, quantities=(quantity,))
        ax = fig.axes[0]
        keyed = {t.get_text() for t in ax.get_legend().get_texts()}
        assert "with oil film" in keyed and ("dry contact only" in keyed) == dry_keyed, keyed
        said = any("no oil film" in t.get_text() for t in ax.texts)
        assert said != dry_keyed, f"{quantity}: the panel says the dry run has no film"
        lines = [ln for ln in ax.get_lines() if np.isfinite(ln.get_ydata()).any()]
        assert len(lines) >= 1 + dry_keyed
    # the four panels share one key: every panel's entries, the stiffness panel's ticks too
    fig, _ = plots.studies.cycle_figure(sweep, 2000.0)
    keyed = {t.get_text() for t in fig.axes[0].get_legend().get_texts()}
    assert {"with oil film", "dry contact only"} <= keyed
    assert any(k.startswith("ticks: K < 0") for k in keyed), keyed


def test_plain_warnings_give_one_line_without_the_source():
    import warnings

    saved = warnings.formatwarning
    try:
        readable.plain_warnings()
        text = warnings.formatwarning("the step check", UserWarning, "/tmp/ipykernel_1/2.py", 6)
    finally:
        warnings.formatwarning = saved
    assert text == "UserWarning: the step check\n"
