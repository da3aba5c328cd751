"""vtlib.studies: the speed sweep machinery, the critical-speed rule, the conclusions table.

The sweep is tested first with a stand-in for ``vtlib.dynamics.simulate``: a rigid train on a
cam-like lift pulse (spring force plus inertia, the contact opening where inertia wins), with a
film that follows Dowson-Toyoda-like scaling. It is cheap, deterministic and has closed-form
answers (the separation speed) to test the machinery against. A test against the real
simulate is at the end.
"""

import math
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pytest

from vtlib import studies

# --- the stand-in -------------------------------------------------------------------------

LIFT = 6e-3  # [m]
HALF = math.radians(60.0)  # event half-duration [rad]
RATIO = 1.5  # rocker ratio
PRELOAD = 250.0  # valve spring preload [N]
RATE = 30e3  # valve spring rate [N/m]
MASS = 0.30  # train mass at the tappet [kg]
K_TRAIN = 2e7  # train stiffness at the tappet [N/m]
BASE = 19e-3  # base radius [m]
WIDTH = 14e-3  # cam width [m]


def _lift(theta):
    x = np.clip((np.mod(theta, 2 * math.pi) - math.pi) / HALF, -1.0, 1.0)
    c = np.cos(0.5 * math.pi * x)
    return LIFT * c**4


def _lift_acceleration(theta):
    """d^2 s / d theta^2 of the cos^4 pulse [m/rad^2]."""
    x = (np.mod(theta, 2 * math.pi) - math.pi) / HALF
    inside = np.abs(x) < 1.0
    a = 0.5 * math.pi * x
    c, s = np.cos(a), np.sin(a)
    d2 = LIFT * (0.5 * math.pi / HALF) ** 2 * (12 * c**2 * s**2 - 4 * c**4)
    return np.where(inside, d2, 0.0)


def separation_speed_rpm():
    """Inertia at the nose equals the spring force: omega^2 m |s''| = ratio (P + k ratio s)."""
    d2_nose = abs(float(_lift_acceleration(math.pi)))
    omega = math.sqrt(RATIO * (PRELOAD + RATE * RATIO * LIFT) / (MASS * d2_nose))
    return omega * 60 / (2 * math.pi)


@dataclass(frozen=True)
class StandInResult:
    frame: pd.DataFrame
    periodicity_error: float
    converged: bool


def standin_simulate(case=None, cam_speed_rpm=1000.0, cam_step_deg=1.0, oil_film=True):
    """Rigid-train stand-in for vtlib.dynamics.simulate (same call, same kind of frame)."""
    theta = np.deg2rad(np.arange(0.0, 360.0, cam_step_deg))
    omega = cam_speed_rpm / 60 * 2 * math.pi
    s = _lift(theta)
    d2 = _lift_acceleration(theta)
    event = s > 1e-12  # cos(pi/2)**4 is not exactly zero
    spring = np.where(event, RATIO * (PRELOAD + RATE * RATIO * s), 0.0)
    force = spring + MASS * omega**2 * d2
    separated = event & (force <= 0.0)
    force = np.clip(force, 0.0, None)
    u_e = omega * (BASE + s + 2 * d2) / 2
    w = force / WIDTH
    loaded = force > 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        h_c = np.where(loaded, 1e-6 * np.abs(u_e) ** 0.7 * (w / 1e5) ** -0.1, np.nan)
        k_oil = np.where(loaded, w * WIDTH / (0.1 * h_c), np.nan)
    k_d = np.where(loaded, 5e8, np.nan)
    k_c = k_oil * k_d / (k_oil + k_d)
    if not oil_film:
        h_c = k_oil = np.full_like(theta, np.nan)
        k_c = k_d
    film = np.nan_to_num(h_c) if oil_film else 0.0
    kinematic = RATIO * s
    dte = RATIO * (film - force / K_TRAIN) * event
    seat = np.full_like(theta, np.nan)
    seat[np.argmin(np.abs(theta - (math.pi + HALF)))] = -RATIO * omega * 1e-3
    frame = pd.DataFrame(
        {
            "contact force [N]": force,
            "K_oil [N/m]": k_oil,
            "K_d [N/m]": k_d,
            "K_c [N/m]": k_c,
            "h_c [m]": h_c,
            "h_min [m]": 0.75 * h_c,
            "lambda [-]": 0.75 * h_c / 0.2e-6,
            "u_e [m/s]": u_e,
            "kinematic valve lift [m]": kinematic,
            "valve lift [m]": kinematic + dte,
            "DTE [m]": dte,
            "pushrod stress (compression positive) [Pa]": force / 2.56e-5,
            "valve seating velocity [m/s]": seat,
            "separation": separated,
            "bounce": np.zeros(theta.shape, dtype=bool),
        },
        index=pd.Index(np.rad2deg(theta), name="cam_angle [deg]"),
    )
    return StandInResult(frame, 0.0, True)


CASE = "stand-in case"  # the stand-in ignores its case
SPEEDS = (500.0, 1500.0, 2500.0, 3000.0, 3500.0, 4000.0)


# --- the critical-speed rule --------------------------------------------------------------


def test_inertia_curves_have_no_critical_speed():
    n = np.arange(300.0, 4001.0, 100.0)
    # spring plus inertia: log-log slope below 2 everywhere
    quadratic = 800.0 + 1.2e-4 * n**2
    assert not studies.detect_critical_speed(n, quadratic).found, (
        "F = a + b n^2 has a log-log slope below 2: no upturn faster than n^3"
    )
    # the peak moving from the nose (inertia unloads it) to the flank (inertia loads it)
    nose = 1500.0 - 4e-5 * n**2
    flank = 900.0 + 9e-5 * n**2
    assert not studies.detect_critical_speed(n, np.maximum(nose, flank)).found, (
        "the peak moving from nose to flank is no upturn"
    )


def test_a_sharp_upturn_is_found_within_one_grid_step():
    n = np.arange(300.0, 4001.0, 100.0)
    n_c = 2650.0
    impact = 4000.0 * np.clip((n - n_c) / 1000.0, 0.0, None) ** 1.5
    force = 800.0 + 1.2e-4 * n**2 + impact
    crit = studies.detect_critical_speed(n, force)
    assert crit.rule == "upturn"
    # the first grid interval beyond n_c in which the slope exceeds 3
    assert crit.low_rpm <= n_c + 100.0 and crit.high_rpm <= n_c + 200.0, (
        f"the upturn at {n_c} r/min found within one 100 r/min step of it: {crit.describe()}"
    )
    assert crit.high_rpm > n_c, "not before it"
    assert "faster than n^3" in crit.describe()


def test_separation_onset_is_a_critical_speed():
    n = np.array([1000.0, 2000.0, 3000.0, 4000.0])
    crit = studies.detect_critical_speed(n, 1000 + 1e-4 * n**2, [False, False, True, True])
    assert (crit.low_rpm, crit.high_rpm, crit.rule) == (2000.0, 3000.0, "separation")


def test_a_brief_unloading_is_not_yet_separation():
    n = np.array([500.0, 1000.0, 1500.0, 2000.0, 2500.0])
    extent = [0.0, 0.5, 3.0, 20.0, 60.0]  # [deg] separated per cycle
    crit = studies.detect_critical_speed(n, 800 + 1e-5 * n**2, extent)
    assert crit.separation == (1500.0, 2000.0) and crit.first_unloading_rpm == 1000.0
    crit = studies.detect_critical_speed(n, 800 + 1e-5 * n**2, extent, min_separated_deg=0.0)
    assert crit.separation == (500.0, 1000.0)
    # separated already at the lowest speed run
    crit = studies.detect_critical_speed(n, 800 + 1e-5 * n**2, [10.0] * 5)
    assert crit.separation == (None, 500.0) and "at or below 500" in crit.describe()


def test_critical_speed_rejects_bad_input():
    with pytest.raises(ValueError, match="increase"):
        studies.detect_critical_speed([2000, 1000], [1.0, 2.0])
    with pytest.raises(ValueError, match="peak_force"):
        studies.detect_critical_speed([1000, 2000], [1.0, -2.0])


# --- summaries ----------------------------------------------------------------------------


def test_ehl_regime_and_summary_follow_the_stated_thresholds():
    frame = standin_simulate(cam_speed_rpm=2000.0).frame
    force = frame["contact force [N]"].to_numpy()
    u_e = np.abs(frame["u_e [m/s]"].to_numpy())
    mask = studies.ehl_regime(frame)
    np.testing.assert_array_equal(mask, (force > 0.05 * force.max()) & (u_e > 0.05 * u_e.max()))
    row = studies.summarise_frame(frame)
    assert row["peak contact force [N]"] == force.max()
    main = frame["kinematic valve lift [m]"] > 0.1 * frame["kinematic valve lift [m]"].max()
    assert row["peak contact force, main event [N]"] == force[main.to_numpy()].max()
    k = frame["K_oil [N/m]"].to_numpy()[mask]
    assert row["K_oil mean (EHL regime) [N/m]"] == pytest.approx(np.mean(k), rel=1e-12), (
        "mean over the EHL regime (round-off)"
    )
    assert row["K_oil median (EHL regime) [N/m]"] == pytest.approx(np.median(k), rel=1e-12), (
        "median over the EHL regime"
    )
    harmonic = row["K_oil harmonic mean (EHL regime) [N/m]"]
    assert harmonic == pytest.approx(1 / np.mean(1 / k), rel=1e-12), "harmonic mean"
    assert np.min(k) <= harmonic <= np.mean(k), "the harmonic mean lies below the mean"
    i = int(np.argmax(force))
    assert row["K_oil at peak force [N/m]"] == frame["K_oil [N/m]"].iloc[i]
    assert row["K_oil < 0 (EHL regime) [deg]"] == 0.0
    assert row["EHL regime [deg]"] == pytest.approx(np.count_nonzero(mask) * 1.0), "1 deg steps"
    dte = frame["DTE [m]"].to_numpy()[frame["kinematic valve lift [m]"].to_numpy() > 0]
    assert row["DTE RMS (valve event) [m]"] == pytest.approx(np.sqrt(np.mean(dte**2))), (
        "RMS over the valve event"
    )
    assert row["seating velocity [m/s]"] == pytest.approx(1.5 * 2000 / 60 * 2 * math.pi * 1e-3), (
        "the stand-in's seating speed r omega 1 mm"
    )
    assert row["separation"] is False


def test_units_in_column_names_are_converted_to_si():
    frame = pd.DataFrame({"contact force [kN]": [1.5], "h_min [um]": [0.3], "K_oil [MN/m]": [2]})
    assert studies.column_si(frame, "contact_force")[0] == pytest.approx(1500.0), "kN -> N"
    assert studies.column_si(frame, "h_min")[0] == pytest.approx(0.3e-6), "um -> m"
    assert studies.column_si(frame, "K_oil")[0] == pytest.approx(2e6), "MN/m -> N/m"
    with pytest.raises(ValueError, match="dte"):
        studies.column_si(frame, "dte")


# --- the sweep ----------------------------------------------------------------------------


def test_parallel_sweep_equals_the_serial_runs():
    kw = dict(simulate=standin_simulate, cam_step_deg=2.0, progress=False)
    serial = studies.speed_sweep(CASE, SPEEDS, max_workers=1, **kw)
    with ProcessPoolExecutor(max_workers=2) as pool:
        parallel = studies.speed_sweep(CASE, SPEEDS, executor=pool, **kw)
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = studies.speed_sweep(CASE, SPEEDS[::-1], executor=pool, **kw)
    pd.testing.assert_frame_equal(serial.frame, parallel.frame)
    pd.testing.assert_frame_equal(serial.summary, parallel.summary)
    pd.testing.assert_frame_equal(serial.summary, threaded.summary)
    # and each row is the run made directly
    direct = standin_simulate(cam_speed_rpm=3000.0, cam_step_deg=2.0, oil_film=False).frame
    pd.testing.assert_frame_equal(serial.cycle(3000.0, oil_film=False), direct)
    assert len(serial.summary) == 2 * len(SPEEDS)


def test_sweep_finds_the_stand_ins_separation_speed():
    n_sep = separation_speed_rpm()
    speeds = np.arange(2000.0, 4001.0, 100.0)
    # any separated angle counts here, to compare with the closed form
    sweep = studies.speed_sweep(
        CASE,
        speeds,
        simulate=standin_simulate,
        max_workers=1,
        progress=False,
        oil_film=True,
        min_separated_deg=0.0,
    )
    crit = sweep.critical[True]
    assert crit.separation is not None
    low, high = crit.separation
    assert low < n_sep <= high, (
        f"the closed-form separation speed {n_sep:.0f} r/min bracketed by one grid step:"
        f" ({low:.0f}, {high:.0f}]"
    )
    with pytest.raises(ValueError, match="not in the sweep"):
        sweep.cycle(1234.0)


def _broken(case, cam_speed_rpm, oil_film):
    raise RuntimeError("diverged")


def test_a_failing_run_names_its_speed():
    with pytest.raises(RuntimeError, match="diverged") as info:
        studies.speed_sweep(CASE, [1000.0], simulate=_broken, max_workers=1, progress=False)
    assert "cam_speed_rpm=1000, oil_film=True" in info.value.__notes__[0]
    with ThreadPoolExecutor(1) as pool, pytest.raises(RuntimeError) as info:
        studies.speed_sweep(CASE, [1500.0], simulate=_broken, executor=pool, progress=False)
    assert "cam_speed_rpm=1500" in info.value.__notes__[0]


# --- the conclusions table ----------------------------------------------------------------


def _crafted_sweep(k_mean, force_wet, force_dry, dte_wet, dte_dry, separation=None, spread=0.0):
    """A SpeedSweep whose summary is given, to test the C1-C4 rules by construction; every
    figure's cycle-to-cycle spread is ``spread`` times its value."""
    speeds = np.arange(1000.0, 1000.0 + 500.0 * len(k_mean), 500.0)
    separation = separation or [False] * len(speeds)
    rows = []
    for film, force, dte in ((True, force_wet, dte_wet), (False, force_dry, dte_dry)):
        for i, n in enumerate(speeds):
            rows.append(
                {
                    "cam_speed [rpm]": n,
                    "oil_film": film,
                    "peak contact force [N]": force[i],
                    "peak contact force, main event [N]": force[i],
                    "K_oil median (EHL regime) [N/m]": k_mean[i] if film else np.nan,
                    "K_oil at peak force [N/m]": 2 * k_mean[i] if film else np.nan,
                    "DTE RMS (valve event) [m]": dte[i],
                    "separation": separation[i],
                }
            )
    summary = pd.DataFrame(rows)
    critical = {
        film: studies.detect_critical_speed(speeds, np.asarray(f, dtype=float), separation)
        for film, f in ((True, force_wet), (False, force_dry))
    }
    figures = [c for c in summary.columns if c not in ("cam_speed [rpm]", "oil_film", "separation")]
    spreads = summary[["cam_speed [rpm]", "oil_film"]].copy()
    for c in figures:
        spreads[c] = spread * np.abs(summary[c].to_numpy(dtype=float))
    return studies.SpeedSweep(
        frame=pd.DataFrame(), summary=summary, critical=critical, spread=spreads
    )


def test_conclusions_rules_by_construction():
    k = [3e8, 2.7e8, 2.4e8, 2.2e8, 2.1e8, 2.5e8]
    force = [1000.0, 1100.0, 1250.0, 1400.0, 1600.0, 4000.0]  # upturn in the last interval
    dte = [40e-6, 45e-6, 50e-6, 55e-6, 60e-6, 90e-6]
    table = studies.paper_conclusions(
        _crafted_sweep(k, force, [f * 1.01 for f in force], dte, [d * 1.5 for d in dte])
    )
    assert list(table.index) == ["C1", "C2", "C3", "C4"]
    assert list(table["holds"]) == ["yes", "yes", "yes", "yes"]
    assert "30%" in table.loc["C1", "what the model gives"]  # 3e8 -> 2.1e8
    # the opposite cases
    table = studies.paper_conclusions(
        _crafted_sweep(k[::-1], [1000.0 + 10 * i for i in range(6)], [1200.0] * 6, dte, dte)
    )
    assert table.loc["C1", "holds"] == "no"  # K_oil rises with speed below the end
    assert table.loc["C2", "holds"] == "no"  # no upturn in the range
    assert table.loc["C3", "holds"] == "no"  # 20% force change
    assert table.loc["C4", "holds"] == "no"  # identical DTE
    assert list(table["beyond the spread"]) == ["yes"] * 4  # periodic runs: no spread


def test_a_verdict_within_the_cycle_spread_says_so():
    """Runs that do not repeat: each figure moved within its cycle-to-cycle spread the way
    that would turn the verdict. C3 (peak force 1 % apart with and without the film) holds,
    but not beyond a 3 % spread; C4 (DTE 50 % apart) holds beyond it; C1's 30 % fall of
    K_oil holds beyond 3 % and not beyond 15 %."""
    k = [3e8, 2.7e8, 2.4e8, 2.2e8, 2.1e8, 2.5e8]
    force = [1000.0, 1100.0, 1250.0, 1400.0, 1600.0, 4000.0]
    dte = [40e-6, 45e-6, 50e-6, 55e-6, 60e-6, 90e-6]
    args = (k, force, [f * 1.01 for f in force], dte, [d * 1.5 for d in dte])
    table = studies.paper_conclusions(_crafted_sweep(*args, spread=0.03))
    assert list(table["holds"]) == ["yes"] * 4
    assert table.loc["C1", "beyond the spread"] == "yes"
    assert table.loc["C3", "beyond the spread"] == "no"
    assert table.loc["C4", "beyond the spread"] == "yes"
    wide = studies.paper_conclusions(_crafted_sweep(*args, spread=0.15))
    assert wide.loc["C1", "beyond the spread"] == "no"
    # C2's upturn (1600 -> 4000 N over 3000 -> 3500 r/min, slope 5.9 against the rule's 3)
    # read with the peak force's spread alone: 20 % keeps it (slope 3.3), 25 % turns it (2.6)
    for share, beyond in ((0.20, "yes"), (0.25, "no")):
        sweep = _crafted_sweep(*args)
        sweep.spread["peak contact force [N]"] = share * sweep.summary["peak contact force [N]"]
        table = studies.paper_conclusions(sweep)
        assert table.loc["C2", "holds"] == "yes"
        assert table.loc["C2", "beyond the spread"] == beyond, (share, table.loc["C2"].to_dict())


def test_cycle_spread_is_the_range_of_each_summary_figure_over_the_cycles():
    frames = [standin_simulate(cam_speed_rpm=2000.0).frame for _ in range(3)]
    for i, f in enumerate(frames):
        f["contact force [N]"] *= 1.0 + 0.01 * i  # 1 % more each cycle
    spread = studies.cycle_spread(frames)
    peak = frames[0]["contact force [N]"].max()
    assert spread["peak contact force [N]"] == pytest.approx(0.02 * peak, rel=1e-9)
    assert spread["DTE RMS (valve event) [m]"] == 0.0
    assert "separation" not in spread  # flags have no spread


def _standin_sweep(speeds, **kw):
    """A serial sweep of the stand-in, quiet."""
    return studies.speed_sweep(
        CASE, speeds, simulate=standin_simulate, max_workers=1, progress=False, **kw
    )


def test_conclusions_need_both_film_settings():
    sweep = _standin_sweep([1000.0, 2000.0], oil_film=True)
    with pytest.raises(ValueError, match="oil_film"):
        studies.paper_conclusions(sweep)


def test_compliance_budget_uses_the_sweeps_film_and_dry_stiffness():
    import vtlib

    case = vtlib.load_case()
    sweep = _standin_sweep([1000.0, 2000.0], oil_film=True, cam_step_deg=2.0)
    budget = studies.compliance_budget(case, sweep, 2000.0)
    row = sweep.summary_for(True).loc[2000.0]
    k_oil = row["K_oil median (EHL regime) [N/m]"]
    k_dry = row["K_d median (EHL regime) [N/m]"]
    assert budget.attrs["k_oil [N/m]"] == k_oil and budget.attrs["k_dry [N/m]"] == k_dry
    film = [p for p in budget.index if "oil film" in p]
    dry = [p for p in budget.index if "dry contact" in p]
    assert budget.loc[film[0], "compliance [m/N]"] == pytest.approx(1 / k_oil, rel=1e-12), (
        "the film's entry is 1/K_oil of the sweep's median"
    )
    assert budget.loc[dry[0], "compliance [m/N]"] == pytest.approx(1 / k_dry, rel=1e-12), (
        "the dry contact's entry is 1/K_d of the sweep's median"
    )
    # the shares partition the compliance the cam sees
    assert budget["share [%]"].sum() == pytest.approx(100.0, rel=1e-9), "shares add to 100 %"


def _warning_simulate(case, cam_speed_rpm, oil_film, cam_step_deg=2.0):
    import warnings

    if cam_speed_rpm > 2000:
        warnings.warn(f"step too coarse at {cam_speed_rpm:g}", UserWarning, stacklevel=1)
    return standin_simulate(case, cam_speed_rpm, cam_step_deg, oil_film)


def test_run_warnings_are_collected_and_summarised_once():
    with pytest.warns(UserWarning, match="2 of 3 runs gave warnings") as record:
        sweep = studies.speed_sweep(
            CASE,
            [1000.0, 2500.0, 3000.0],
            simulate=_warning_simulate,
            max_workers=1,
            progress=False,
            oil_film=True,
        )
    assert len(record) == 1
    assert sweep.warnings[(3000.0, True)] == ("UserWarning: step too coarse at 3000",)
    assert list(sweep.summary["warnings"]) == [0, 1, 1]
    assert set(sweep.warnings) == {(2500.0, True), (3000.0, True)}


def test_step_warnings_can_be_left_to_the_step_note_and_others_are_still_given():
    """``step_warning=False`` (the notebooks, which print ``step_note()``): the runs' step-check
    warnings are kept in ``sweep.warnings`` but not given as a warning; any other warning still
    is."""
    import warnings

    import vtlib

    case = vtlib.load_case()
    kw = dict(cam_step_deg=1.0, progress=False, max_workers=1, oil_film=True)
    with pytest.warns(UserWarning, match="1 of 1 runs gave warnings.*time step"):
        studies.speed_sweep(case, [1500.0], **kw)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        sweep = studies.speed_sweep(case, [1500.0], step_warning=False, **kw)
    assert not [w for w in record if "speed_sweep" in str(w.message)], "no step warning given"
    assert any("time step" in m for m in sweep.warnings[(1500.0, True)]), "kept in the sweep"
    assert sweep.step_note() is not None, "and stated by the step note"
    with pytest.warns(UserWarning, match="2 of 3 runs gave warnings.*step too coarse"):
        studies.speed_sweep(
            CASE, [1000.0, 2500.0, 3000.0], simulate=_warning_simulate, max_workers=1,
            progress=False, oil_film=True, step_warning=False,
        )  # fmt: skip
    with pytest.raises(ValueError, match="step_warning"):
        studies.speed_sweep(case, [1500.0], step_warning="no", **kw)


def test_parallel_sweep_of_the_real_simulation_equals_the_serial_runs():
    import warnings

    import vtlib

    case = vtlib.load_case()
    kw = dict(cam_step_deg=1.0, progress=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the step check: 1 degree is coarse on purpose
        serial = studies.speed_sweep(case, [1000.0, 2500.0], max_workers=1, **kw)
        with ProcessPoolExecutor(max_workers=2) as pool:
            parallel = studies.speed_sweep(case, [1000.0, 2500.0], executor=pool, **kw)
    pd.testing.assert_frame_equal(serial.frame, parallel.frame)
    pd.testing.assert_frame_equal(serial.summary, parallel.summary)
    # the summary is the frame's: the peak force is the largest contact force of the cycle
    peak = serial.cycle(2500.0, True)["contact force [N]"].max()
    assert serial.summary_for(True).loc[2500.0, "peak contact force [N]"] == peak
