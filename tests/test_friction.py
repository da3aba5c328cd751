"""Friction: traction, camshaft friction torque and power, the tappet's bore friction
(docs/model.md section 5.4)."""

import json
import math
import warnings

import numpy as np
import pytest

from vtlib import dynamics
from vtlib.dynamics.friction import TappetBore, camshaft_friction


def _run(dyn, rpm, step=0.2, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return dynamics.simulate(dynamics=dyn, cam_speed_rpm=rpm, cam_step_deg=step, **kw)


@pytest.fixture(scope="module")
def slow_pair(dyn):
    """100 r/min with and without the bore friction: quasi-static."""
    return _run(dyn, 100.0, max_cycles=4), _run(dyn, 100.0, max_cycles=4, bore_friction=False)


def test_bore_reactions_balance_the_face_loads():
    bore = TappetBore(guided_length=0.03, friction_coefficient=0.1)
    for F, mu, e in ((500.0, 0.05, 0.008), (800.0, 0.1, -0.006), (300.0, 0.02, 0.0)):
        n1, n2 = bore.reactions(F, mu, e)
        # lateral forces: traction -mu F (the cam drags the face towards -X) + N1 + N2 = 0;
        # moments about the face end: F e (the contact force at x = e) - L_g N2 = 0
        assert -mu * F + n1 + n2 == pytest.approx(0.0, abs=1e-9 * F), "lateral balance"
        assert F * e - 0.03 * n2 == pytest.approx(0.0, abs=1e-9 * F), "moment balance"
        kappa = bore.factor(mu, e)
        assert kappa * F == pytest.approx(0.1 * (abs(n1) + abs(n2)), rel=1e-12)
        assert bore.friction(F, mu, e, 1.0) == pytest.approx(-kappa * F * math.tanh(100.0))
        assert bore.friction(F, mu, e, -1.0) > 0.0, "opposes the velocity"
        assert bore.friction(F, mu, e, 0.0) == 0.0, "smooth through zero velocity"


def test_quasi_static_tappet_force_is_the_frictionless_one_less_the_bore_friction(slow_pair):
    """At 100 r/min the train sees the same force with and without the bore friction: the
    contact force carries the friction on top, F_c (1 - kappa tanh(v/v_s)) = F_c,frictionless."""
    on, off = (r.frame for r in slow_pair)
    open_ = on["kinematic valve lift [m]"] > 0.2 * on["kinematic valve lift [m]"].max()
    tappet = on["contact force [N]"] + on["bore friction [N]"]
    off_force = off["contact force [N]"]
    err = np.max(np.abs(tappet[open_] / off_force[open_] - 1.0))
    assert err < 3e-3, f"the tappet's force unchanged within 0.3 % (the film's give): {err:.2e}"
    rate = np.gradient(on["cam lift [m]"].to_numpy(), on["time [s]"].to_numpy())
    fast = np.abs(rate) > 3 * 0.01  # three smoothing velocities v_s from the nose
    rising = open_ & fast & (rate > 0)
    falling = open_ & fast & (rate < 0)
    assert (on.loc[rising, "bore friction [N]"] < 0).all(), "rising: the bore pulls down"
    assert (on.loc[falling, "bore friction [N]"] > 0).all(), "falling: the bore holds up"
    assert (on.loc[rising, "contact force [N]"] > off_force[rising]).all()
    kappa = on.loc[open_, "bore friction [N]"].abs() / on.loc[open_, "contact force [N]"]
    assert 0.01 < kappa.median() < 0.1, (
        f"kappa of a few % (offset/guided length): {kappa.median():.3f}"
    )
    assert not slow_pair[1].settings.bore_friction and slow_pair[0].settings.bore_friction
    assert (off["bore friction [N]"].fillna(0) == 0).all()


def test_camshaft_torque_and_power_from_the_traction(slow_pair, case):
    f = slow_pair[0].frame
    g = case.train.cam_tappet
    omega = 100.0 * 2 * math.pi / 60
    loaded = ~f["unloaded"]
    tr = f.loc[loaded, "traction [N]"]
    np.testing.assert_allclose(
        tr, f.loc[loaded, "film traction [N]"] + f.loc[loaded, "asperity traction [N]"],
        err_msg="traction = film shear + boundary friction",
    )  # fmt: skip
    lift = f.loc[loaded, "cam lift [m]"].to_numpy()
    # the closed form written out: the traction's moment about the cam axis, the flat
    # tappet's contact at r_b + s from it, and its power at the cam's speed
    torque = np.abs(tr.to_numpy()) * (g.base_radius + lift)
    np.testing.assert_allclose(f.loc[loaded, "camshaft friction torque [N m]"], torque, rtol=1e-6)
    np.testing.assert_allclose(
        f.loc[loaded, "camshaft friction power [W]"], torque * omega, rtol=1e-6
    )
    np.testing.assert_allclose(
        camshaft_friction(tr.to_numpy(), g.base_radius, lift, omega), (torque, torque * omega)
    )
    np.testing.assert_allclose(
        f.loc[loaded, "camshaft friction torque [N m]"],
        f.loc[loaded, "camshaft friction torque, film [N m]"]
        + f.loc[loaded, "camshaft friction torque, asperities [N m]"],
        err_msg="the torque's split adds up",
    )
    # the asperities' traction is the boundary coefficient on their load
    share = f.loc[loaded, "asperity load share [-]"]
    np.testing.assert_allclose(
        f.loc[loaded, "asperity traction [N]"],
        g.roughness.boundary_friction * share * f.loc[loaded, "contact force [N]"],
        rtol=1e-6, atol=1e-12, err_msg="mu_b W_a on the contact force (sharing tol 1e-6)",
    )  # fmt: skip


def test_dry_contact_has_the_boundary_traction(dyn, case):
    r = _run(dyn, 1000.0, step=0.5, oil_film=False, max_cycles=3)
    f = r.frame
    loaded = ~f["unloaded"]
    np.testing.assert_allclose(
        f.loc[loaded, "traction [N]"],
        case.train.cam_tappet.roughness.boundary_friction * f.loc[loaded, "contact force [N]"],
        rtol=1e-9, err_msg="dry: the whole load at the boundary coefficient",
    )  # fmt: skip
    assert (f.loc[loaded, "regime"] == "dry").all()


def _raw():
    from vtlib._paths import data_path

    return json.loads(data_path("valvetrain.json").read_text())


@pytest.mark.parametrize(
    "key, value, match",
    [
        ("guided length [m]", 0.0, "> 0"),
        ("guided length [m]", -0.03, "> 0"),
        ("guided length [m]", float("nan"), "finite"),
        ("friction coefficient [-]", 0.0, "0 < value < 1"),
        ("friction coefficient [-]", 1.0, "0 < value < 1"),
    ],
)
def test_bad_bore_data_is_refused_naming_key_value_and_unit(key, value, match):
    from vtlib.train_file import train_from_dict

    d = _raw()
    d["cam tappet"]["tappet bore"][key] = value
    with pytest.raises(ValueError, match=match) as err, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        train_from_dict(d, origin="case.json")
    assert key in str(err.value) and "case.json" in str(err.value)
    d = _raw()
    bore = d["cam tappet"]["tappet bore"]
    bore["guided length"] = bore.pop("guided length [m]")
    with pytest.raises(ValueError, match="no unit"):
        train_from_dict(d, origin="case.json")
