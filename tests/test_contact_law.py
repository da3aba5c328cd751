"""The cam-tappet law: film definitions, load sharing in the law, the reversal's squeeze film,
the per-step film state, the regime flags (docs/model.md sections 5, 5.1-5.3)."""

import json
import math
import warnings
from types import SimpleNamespace

import numpy as np
import pytest

import vtlib
from vtlib import dynamics
from vtlib.dynamics import contact_law as CL
from vtlib.dynamics.contact_law import FilmInfo, FilmLaw
from vtlib.ehl import mixed as mixed_law
from vtlib.ehl.reference import SQUEEZE_CYLINDER_COEFFICIENT, rigid_squeeze_film_load


@pytest.fixture(scope="module")
def run_2000(dyn):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return dynamics.simulate(dynamics=dyn, cam_speed_rpm=2000.0, cam_step_deg=0.1)


def _linear_dry(k_d):
    return lambda force, radius, width: (force / k_d, k_d)


def test_reversal_film_is_the_rigid_squeeze_film_at_the_dynamics_rate():
    """At u_e = 0 the film thins as the rigid squeeze film under its load: over steps of
    constant load h^-1/2 grows by w dt/(2 k), k = 3 sqrt(2) pi eta0 R^1.5, and the load it
    carries is the closed form's at its own rate of thinning."""
    eta0, R, width, F = 0.012, 0.006, 0.014, 600.0

    def film(w, R_, u, us):
        # the wedge's rigid film, 4.895 eta0 |u_e| R / w: nothing at u_e = 0
        h = max(4.895 * eta0 * abs(u) * R_ / w, 1e-12)
        return SimpleNamespace(h_c=h, dh_c_dw=-h / w, h_min=h, p_max=1e9,
                               traction_per_length=0.05 * w, flag="")  # fmt: skip

    law = FilmLaw(_linear_dry(4e8), film, width, eta0=eta0, definition="central",
                  e_prime=2.26e11)  # fmt: skip
    kin = (R, 0.0, 5.0, 0.0, 0.0, 1e3)  # R, u_e, u_s, e, v, du_e/dt
    h0, dt = 100e-9, 2e-7
    info = FilmInfo(h0, h0, math.nan, 0.0, 1e10, 4e8, "", h0, 1e10, contact_force=F)
    k = SQUEEZE_CYLINDER_COEFFICIENT * eta0 * R**1.5
    w = F / width
    hs = [h0]
    for _ in range(40):
        assert law.squeeze_damping(info, kin) == 0.0, "no dashpot: the squeeze is in the film"
        law._dt, law._part = dt, None
        _, _, info = law.law(F, kin)
        assert info.reversal and info.flag.startswith("reversal"), "flagged"
        hs.append(info.h)
    hs = np.array(hs)
    t = dt * np.arange(hs.size)
    exact = (h0**-0.5 + w * t / (2 * k)) ** -2
    np.testing.assert_allclose(hs, exact, rtol=1e-9, err_msg="the squeeze film's exact thinning")
    # the closed form at the mid-step rate of thinning carries the load (the rate from the
    # step's own difference: second order in dt)
    V = -np.diff(hs) / dt
    h_mid = np.sqrt(hs[1:] * hs[:-1])
    carried = np.array(
        [rigid_squeeze_film_load(R, h, v, eta0) for h, v in zip(h_mid, V, strict=True)]
    )
    np.testing.assert_allclose(carried, w, rtol=2e-3, err_msg="w = 3 sqrt(2) pi eta R^1.5 V/h^1.5")
    assert info.K_fa > 100 * 4e8, "a squeeze film over one step is far stiffer than dry"


def test_reversal_without_history_is_the_quasi_steady_film_flagged(case):
    law = dynamics.cam_law(case, film_definition="central")
    _, _, info = law.law(300.0, (0.006, 1e-4, 5.0))
    assert not info.reversal
    assert "entrainment floor" in info.flag, "a floored u_e is never silent"


def test_the_law_is_solved_at_its_film_state_to_the_stated_accuracy(case):
    """The step's film state is carried by its power-law tangent within 0.1 % of force: h and
    K_c against the film solved at the force itself."""
    law = dynamics.cam_law(case, film_definition="central", bore_friction=False)
    exact = dynamics.cam_law(case, film_definition="central", bore_friction=False)
    for F, kin in ((300.0, (0.006, 0.3, 5.0)), (800.0, (0.01, 1.5, 4.5)), (50.0, (0.05, 3, 5))):
        law._part = None
        law.law(F, kin)  # the state at F
        F2 = F * (1 + 0.9 * law.expand_rtol)
        d1, k1, i1 = law.law(F2, kin)
        exact._part = None
        d2, k2, i2 = exact.law(F2, kin)
        assert i1.h == pytest.approx(i2.h, rel=2e-6), f"h within 2e-6 at {F} N"
        assert k1 == pytest.approx(k2, rel=2e-3), f"K_c within 0.2 % at {F} N"
        assert (d1 - d2) * k2 / F2 < 1e-6, "the approach, as a force, within 1e-6"


def test_a_film_never_stiffens_the_contact(run_2000):
    """With the film's share of the approach h_s (docs/model.md 5.1) the series K_c stays at
    or below the dry K_d at every loaded angle outside the reversal."""
    if run_2000.settings.film_definition != "separation":
        pytest.skip("the EHL evaluator gives no h_s yet: the law fell back on h_c")
    f = run_2000.frame
    ok = ~f["unloaded"] & (f["regime"] != "reversal")
    ratio = (f.loc[ok, "K_c [N/m]"] / f.loc[ok, "K_d [N/m]"]).to_numpy()
    assert np.all(ratio <= 1.0 + 1e-9), f"K_c <= K_d: worst {ratio.max():.6f}"


def test_regime_flags_follow_their_definitions(run_2000, case):
    f = run_2000.frame
    reg = f["regime"]
    assert set(reg) <= set(CL.REGIMES)
    assert (reg[f["unloaded"]] == "separated").all() and (reg[~f["unloaded"]] != "separated").all()
    loaded = ~f["unloaded"]
    rev = reg == "reversal"
    assert f.loc[rev, "film flag"].str.startswith("reversal").all()
    # every change of sign of u_e under load lies in a reversal window, and every window
    # holds one within a few degrees (u_e^2 < b |du_e/dt|: about 5 deg of cam at 2000 r/min)
    theta = f.index.to_numpy()
    ue = f["u_e [m/s]"].to_numpy()
    crossings = theta[1:][(np.sign(ue[1:]) != np.sign(ue[:-1])) & loaded.to_numpy()[1:]]
    assert crossings.size == 2, "u_e changes sign twice over the nose"
    for c in crossings:
        near = np.abs(theta - c) < 0.15
        assert rev[near].all(), f"the reversal window holds the crossing at {c:.1f} deg"
    assert np.all(np.min(np.abs(theta[rev][:, None] - crossings[None, :]), axis=1) < 4.0)
    share = f["asperity load share [-]"]
    film = loaded & ~rev
    assert (reg[film & (share >= mixed_law.BOUNDARY_SHARE)] == "boundary").all()
    mixed = film & (share >= mixed_law.FULL_FILM_SHARE) & (share < mixed_law.BOUNDARY_SHARE)
    assert (reg[mixed] == "mixed").all() and (reg[film & (share < 0.01)] == "full film").all()
    assert mixed.sum() > 100, "the default cam runs in mixed lubrication over the nose"
    stiff = f["K_fa [N/m]"] > CL.STIFF_FILM_RATIO * f["K_d [N/m]"]
    assert (f["stiff film"] == stiff.fillna(False)).all()
    np.testing.assert_allclose(
        f.loc[loaded, "lambda [-]"],
        f.loc[loaded, "h_min [m]"] / case.train.cam_tappet.roughness.sigma,
        err_msg="lambda = h_min/sigma of the shared state",
    )


def test_load_shares_and_stiffness_pair_in_the_frame(run_2000):
    f = run_2000.frame
    loaded = ~f["unloaded"] & (f["regime"] != "reversal")
    share = f.loc[loaded, "asperity load share [-]"]
    assert (share >= 0).all() and (share < 1).all()
    # along the sharing the asperities' load falls as the separation grows: they stiffen the
    # pair wherever the film part does (with the central film, K_oil < 0 in the transition)
    stiff_film = loaded & (f["K_oil [N/m]"] > 0)
    assert f.loc[stiff_film, "K_asp [N/m]"].ge(0).all(), "asperities stiffen, never soften"
    # the asperities carry more where the film is thinner
    lam = f.loc[loaded, "lambda [-]"]
    assert share[lam < 0.5].mean() > share[(lam > 1) & (lam < 2)].mean()


# ---------------------------------------------------------------- case data


def _raw():
    from vtlib._paths import data_path

    return json.loads(data_path("valvetrain.json").read_text())


def _load(d):
    from vtlib.train_file import train_from_dict

    return train_from_dict(d, origin="case.json")


@pytest.mark.parametrize("without", ["asperity data", "surfaces"])
def test_a_case_without_asperity_data_warns_and_runs_the_smooth_film_law(dyn, without):
    """No asperity data, or no surfaces block at all (then no composite roughness either, and
    lambda is not computed): the case loads, warns, and the frame says so."""
    d = _raw()
    surf = d["cam tappet"]["surfaces"]
    if without == "surfaces":
        del d["cam tappet"]["surfaces"]
    else:
        for key in ("asperity density [1/m^2]", "asperity tip radius [m]"):
            del surf[key]
    with pytest.warns(UserWarning, match="smooth-film law") as caught:
        train = _load(d)
    assert train.cam_tappet.roughness is None
    if without == "surfaces":
        assert train.cam_tappet.composite_roughness is None
        assert "lambda is not computed" in str(caught[0].message)
    smooth = vtlib.case.Case(train, dyn.case.cam, dyn.case.lubricant, dyn.case.path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = dynamics.simulate(smooth, 1000.0, cam_step_deg=0.5, max_cycles=3)
    f = r.frame
    loaded = ~f["unloaded"]
    assert not r.settings.mixed_lubrication
    assert f.loc[loaded, "film flag"].str.contains("smooth-film law").all(), "the frame says so"
    assert not f["film flag"].str.contains(r"^; |; ;|; $").any(), "no empty parts in a flag"
    assert f["asperity load share [-]"].isna().all()
    if without == "surfaces":
        assert f["lambda [-]"].isna().all()
    with pytest.raises(ValueError, match="asperity data"):
        dynamics.cam_law(smooth, mixed_lubrication=True)


@pytest.mark.parametrize(
    "key, value, match",
    [
        ("asperity density [1/m^2]", -1e9, "> 0"),
        ("asperity density [1/m^2]", 0.0, "> 0"),
        ("asperity tip radius [m]", float("nan"), "finite"),
        ("composite roughness [m]", 0.0, "> 0"),
        ("boundary friction coefficient [-]", 0.0, "0 < value < 1"),
        ("boundary friction coefficient [-]", -0.1, "0 < value < 1"),
        ("boundary friction coefficient [-]", 1.5, "0 < value < 1"),
    ],
)
def test_bad_surface_data_is_refused_naming_key_value_and_unit(key, value, match):
    d = _raw()
    d["cam tappet"]["surfaces"][key] = value
    with pytest.raises(ValueError, match=match) as err, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _load(d)
    assert key in str(err.value) and "case.json" in str(err.value)


def test_surface_data_needs_units_and_one_form():
    d = _raw()
    surf = d["cam tappet"]["surfaces"]
    surf["asperity density"] = surf.pop("asperity density [1/m^2]")
    with pytest.raises(ValueError, match="no unit"):
        _load(d)
    d = _raw()
    d["cam tappet"]["surfaces"]["Greenwood-Tripp group [-]"] = 2.4e-4
    with pytest.raises(ValueError, match="not both"):
        _load(d)
    d = _raw()
    surf = d["cam tappet"]["surfaces"]
    del surf["asperity density [1/m^2]"], surf["asperity tip radius [m]"]
    surf["Greenwood-Tripp group [-]"] = 2.4e-4
    g = _load(d).cam_tappet
    assert g.roughness.gt_group == 2.4e-4 and g.roughness.asperity_density is None
    d = _raw()
    del d["cam tappet"]["surfaces"]["boundary friction coefficient [-]"]
    with pytest.raises(ValueError, match="boundary friction coefficient"):
        _load(d)


def test_with_h_s_the_film_softens_where_the_central_film_stiffens(case):
    """On the 1000 r/min opening flank (124 deg, the rigid train's force), where the central
    film grows with load (K_oil < 0, the series contact stiffer than dry), the law on h_s
    with the direct solver's film gives a positive K_fa and K_c below K_d."""
    from vtlib.cam import flat_tappet_kinematics

    g = case.train.cam_tappet
    omega = 1000.0 * math.pi / 30
    theta = math.radians(124.0)
    kin_ = flat_tappet_kinematics(case.cam, g.base_radius, omega, np.array([theta]))
    kin = (float(kin_.radius_of_curvature[0]), float(kin_.entrainment_velocity[0]),
           float(kin_.sliding_velocity[0]))  # fmt: skip
    F = float(dynamics.rigid_train_force(case, theta, 1000.0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        laws = {
            d: dynamics.cam_law(case, film="direct", film_definition=d, bore_friction=False)
            for d in ("separation", "central")
        }
        states = {d: law.law(F, kin) for d, law in laws.items()}
    _, kc_s, info_s = states["separation"]
    _, kc_c, info_c = states["central"]
    assert info_c.K_oil < 0 and kc_c > info_c.K_d, "the central film stiffens the contact here"
    assert info_s.K_fa > 0 and kc_s < info_s.K_d, (
        f"with h_s the pair is a positive spring and K_c < K_d: K_fa {info_s.K_fa:.3g},"
        f" K_c/K_d {kc_s / info_s.K_d:.4f}"
    )
