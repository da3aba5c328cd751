"""vtlib.ehl.cycle: the load exponent of a cycle frame and the evaluator-against-direct
comparison (notebook 03), on frames whose answers are known in closed form."""

import numpy as np
import pandas as pd
import pytest

from vtlib import ehl

WIDTH = 0.014  # [m]


def _frame(n, w=2.0e5, h_c=1.0e-7, regime=None):
    """A cycle frame whose films h_c and h_s (= 1.1 h_c) follow h ~ w^-n at each angle:
    K_oil = -L dw/dh = L w / (n h) for each."""
    n = np.asarray(n, dtype=float)
    size = n.size
    w = np.full(size, w)
    h = np.full(size, h_c)
    return pd.DataFrame(
        {
            "cam_angle [deg]": 100.0 + np.arange(size),
            "force [N]": w * WIDTH,
            "load_per_length [N/m]": w,
            "radius [m]": np.full(size, 0.02),
            "h_c [m]": h,
            "h_s [m]": 1.1 * h,
            "K_oil_central [N/m]": WIDTH * w / (n * h),
            "K_oil_separation [N/m]": WIDTH * w / (n * 1.1 * h),
            "EHL regime": np.ones(size, bool) if regime is None else regime,
        }
    )


def test_load_exponent_is_the_power_of_the_film_in_the_load():
    n = np.array([1.0, 0.2, -0.05, 0.6])
    # by its definition n = -d ln h / d ln w = w L / (K_oil h): exact to rounding
    for definition in ("separation", "central"):
        np.testing.assert_allclose(ehl.load_exponent(_frame(n), WIDTH, definition), n, rtol=1e-12)
    with pytest.raises(ValueError, match="cam_width"):
        ehl.load_exponent(_frame(n), 0.0)


class _ConstantTable:
    """A dry-contact table stand-in of constant stiffness."""

    def __init__(self, k):
        self.k = k

    def approach(self, force, radius, width):
        return force / self.k, self.k


@pytest.mark.parametrize("definition, film", [("separation", "h_s"), ("central", "h_c")])
def test_compare_cycles_reports_the_relative_errors(definition, film):
    n = np.array([0.5, 0.2, 0.05, -0.4, 0.3])
    direct = _frame(n, regime=np.array([True, True, True, True, False]))
    direct["flag"] = ["", "", "", "", ""]
    fast = direct.copy()
    fast[f"{film} [m]"] *= 1.002
    k_col = f"K_oil_{definition} [N/m]"
    fast[k_col] *= 1.0 + np.array([0.01, 0.02, 0.5, 0.03, 0.9])
    k_dry = 5.0e8
    table = ehl.compare_cycles(
        direct, fast, WIDTH, dry_table=_ConstantTable(k_dry), definition=definition
    )
    assert table.loc[film, "angles"] == 4, "only the EHL-regime angles are compared"
    assert table.loc[film, "median error [%]"] == pytest.approx(0.2, rel=1e-9)
    assert table.loc[f"K_oil({film})", "angles"] == 4, "K_oil at every regime angle"
    # |n| >= 0.1 leaves out the angle where n is 0.05 (and the angle outside the regime)
    row = table.loc[f"K_oil({film}), |n| >= 0.1"]
    assert row["angles"] == 3 and row["largest error [%]"] == pytest.approx(3.0, rel=1e-9)
    assert row["median error [%]"] == pytest.approx(2.0, rel=1e-9)
    assert table.loc[f"K_oil({film}), |n| >= 0.3", "angles"] == 2  # n 0.5 and -0.4
    # film and dry contact in series: 1/K = 1/K_d + 1/K_oil, at each regime angle
    k_d, k_f = direct[k_col].to_numpy()[:4], fast[k_col].to_numpy()[:4]
    series = (1 / (1 / k_dry + 1 / k_f)) / (1 / (1 / k_dry + 1 / k_d)) - 1
    expected = 100 * np.abs(series)
    assert table.loc["film and dry contact in series", "largest error [%]"] == pytest.approx(
        expected.max(), rel=1e-9
    )
    # the reversal's angles are left out (a squeeze film against a quasi-steady table)
    direct.loc[0, "flag"] = "reversal: quasi-steady invalid"
    table = ehl.compare_cycles(direct, fast, WIDTH, definition=definition)
    assert table.loc[film, "angles"] == 3, "reversal angles not compared"


def test_compare_cycles_needs_the_same_angles():
    direct = _frame([0.2, 0.3])
    fast = direct.copy()
    fast["cam_angle [deg]"] += 0.5
    with pytest.raises(ValueError, match="same cam angles"):
        ehl.compare_cycles(direct, fast, WIDTH)


def test_reversal_is_a_squeeze_film_marched_under_the_load():
    # 2000 r/min, rigid-train force (473 N over the nose): u_e passes zero near 155 deg; at
    # the angles below 0.1 m/s the film is the solver's squeeze film (its actual u_e, no
    # floor) at the approach velocity V that makes the bodies' separation fall by V dt per
    # step from the film before the window, flagged; outside the window, quasi-steady
    import vtlib
    from vtlib import dynamics
    from vtlib.ehl.cycle import quasi_steady_films

    case = vtlib.load_case()
    g = case.train.cam_tappet
    deg = np.arange(153.0, 156.6, 0.5)
    frame = ehl.cycle(
        case.cam,
        case.lubricant,
        lambda th: dynamics.rigid_train_force(case, th, 2000.0),
        2000.0,
        g.base_radius,
        g.cam_width,
        g.e_prime,
        cam_angles_deg=deg,
    )
    slow = frame["u_e [m/s]"].abs().to_numpy() < 0.1
    assert 2 <= slow.sum() < deg.size - 1 and not slow[0], "a window inside the angles"
    flags = frame["flag"].to_numpy()
    assert all("reversal: quasi-steady invalid" in f for f in flags[slow]), "flagged"
    assert not any("reversal" in f for f in flags[~slow]), "only there"
    regime = frame["regime"].to_numpy()
    assert (regime[slow] == "reversal").all() and set(regime[~slow]) <= {"mixed", "full film"}
    v = frame["squeeze velocity [m/s]"].to_numpy()
    assert np.all(v[slow] > 0.0) and np.all(np.isnan(v[~slow])), "an approach velocity there"
    h_s = frame["h_s [m]"].to_numpy()
    dt = np.radians(0.5) / (2000.0 * np.pi / 30.0)
    for i in np.flatnonzero(slow):
        assert h_s[i] == pytest.approx(h_s[i - 1] - v[i] * dt, rel=2e-3), (
            "the separation falls by V dt over each step (march tolerance 1e-3)"
        )
    # the quasi-steady film at that u_e, without squeeze, is many times thinner: the
    # window's film is the squeeze film's
    i = int(np.argmin(frame["u_e [m/s]"].abs().to_numpy()))
    row = frame.iloc[i]
    qs = quasi_steady_films(frame.iloc[[i]], g.e_prime, case.lubricant)[0]
    assert row["h_c [m]"] > 3.0 * qs.h_c, (
        f"squeeze film {row['h_c [m]'] * 1e9:.3g} nm, quasi-steady {qs.h_c * 1e9:.3g} nm"
    )
