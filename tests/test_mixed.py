"""Mixed lubrication: Greenwood-Tripp asperity contact and load sharing (docs/model.md 5.2)."""

import math
import warnings
from types import SimpleNamespace

import numpy as np
import pytest
from scipy import integrate, optimize

from vtlib import ehl
from vtlib.ehl import mixed
from vtlib.ehl.mixed import LoadSharing, Roughness


def _gt_quad(lam, n=2.5):
    """F_n(lambda) by adaptive quadrature of the Gaussian integral (independent of the code)."""
    f = lambda s: (s - lam) ** n * math.exp(-0.5 * s * s) / math.sqrt(2 * math.pi)  # noqa: E731
    return integrate.quad(f, lam, np.inf, epsabs=0.0, epsrel=1e-12, limit=200)[0]


@pytest.fixture(scope="module")
def evaluator(case):
    return ehl.film_evaluator(case.lubricant, case.train.cam_tappet.e_prime)


def test_gt_integral_is_the_quadrature_and_the_fit_is_poor_where_stated():
    for lam in (-6.0, -2.0, -0.5, 0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0):
        q = _gt_quad(lam)
        assert mixed.gt_integral(lam) == pytest.approx(q, rel=1e-9), (
            f"closed form (parabolic cylinder function) = quadrature at lambda {lam}"
        )
    # the common fit: within 12 % over lambda -1 to 2 (11 % low at 0), 35 % low at 2.5, 74 %
    # at 3 and zero from 4: the law uses the integral
    for lam in np.linspace(-1.0, 2.0, 13):
        assert mixed.gt_fit(lam) == pytest.approx(_gt_quad(lam), rel=0.12), (
            f"fit within 12 % at lambda {lam:.2f}"
        )
    assert mixed.gt_fit(3.0) < 0.3 * _gt_quad(3.0), "the fit is 74 % low at lambda 3"
    assert mixed.gt_fit(4.5) == 0.0 < _gt_quad(4.5), "the fit vanishes from 4, the integral not"


def test_gt_table_follows_the_closed_form():
    table = mixed._GTTable()
    # cubic Hermite on steps of 0.02 with exact slopes: the relative error grows as the
    # function's relative curvature, ~(0.02 lambda)^4/384, in the tail
    for lo, hi, tol in ((-11.9, 3.0, 1e-7), (3.0, 6.0, 1e-6), (6.0, 9.9, 5e-6)):
        lam = np.linspace(lo, hi, 777)
        exact52 = mixed.gt_integral(lam, 2.5)
        exact32 = mixed.gt_integral(lam, 1.5)
        got = np.array([table(x) for x in lam])
        assert np.max(np.abs(got[:, 0] / exact52 - 1)) < tol, f"F_5/2 within {tol:g} on {lo}-{hi}"
        assert np.max(np.abs(got[:, 1] / exact32 - 1)) < 10 * tol, f"F_3/2 on {lo}-{hi}"


def test_roughness_group_and_bad_input():
    r = Roughness.from_asperities(2e-7, 1e9, 2e-4, 0.1)
    expected = 16 * math.sqrt(2) * math.pi / 15 * (1e9 * 2e-4 * 2e-7) ** 2 * math.sqrt(2e-7 / 2e-4)
    assert r.gt_group == pytest.approx(expected, rel=1e-12), "K' of Greenwood & Tripp (1970)"
    assert r.roughness_parameter == pytest.approx(0.04), "eta beta sigma"
    p0 = r.asperity_pressure(0.0, 2.26e11)
    assert p0 == pytest.approx(r.gt_group * 2.26e11 * _gt_quad(0.0), rel=1e-9)
    for args, name in (
        ((-2e-7, 1e9, 2e-4, 0.1), "composite roughness sigma"),
        ((2e-7, 0.0, 2e-4, 0.1), "asperity density"),
        ((2e-7, 1e9, math.nan, 0.1), "asperity tip radius"),
        ((2e-7, 1e9, 2e-4, -0.1), "boundary friction coefficient"),
    ):
        with pytest.raises(ValueError, match=name):
            Roughness.from_asperities(*args)


@pytest.mark.parametrize("definition", ["separation", "central"])
def test_full_film_where_lambda_is_well_above_3(case, evaluator, definition):
    """The default film definition (h_s) and the central film alike: no asperity load, the
    full film's own thickness and load derivative."""
    g = case.train.cam_tappet
    share = LoadSharing(evaluator.evaluate, g.e_prime, g.roughness, definition)
    w, R, u = 1e4, 0.019, 8.0  # a light flank load at speed: lambda 5.6
    st = share.solve(w, R, u, 2 * u)
    fs = evaluator.evaluate(w, R, u, 2 * u)
    assert fs.h_min / g.roughness.sigma > 4.0, "lambda well above 3"
    assert st.asperity_share < 1e-6 and st.gamma == 1.0, "no asperity load: the full film"
    h, dh = (fs.h_s, fs.dh_s_dw) if definition == "separation" else (fs.h_c, fs.dh_c_dw)
    assert st.h == pytest.approx(h, rel=1e-12) and st.dh_dw == pytest.approx(dh, rel=1e-12), (
        "the full film's separation and its load derivative"
    )


def test_load_balance_and_the_derivative_along_the_sharing(case, evaluator):
    g = case.train.cam_tappet
    share = LoadSharing(evaluator.evaluate, g.e_prime, g.roughness, "central")
    w, R, u = 5.5e4, 0.006, 0.3  # the nose's load and radius at a low entrainment speed
    st = share.solve(w, R, u, 2 * u)
    assert 0.01 < st.asperity_share < 0.2, f"mixed: the asperities carry {st.asperity_share:.3f}"
    assert st.film_load + st.asperity_load == pytest.approx(w, rel=1e-6), (
        "load balance film + asperities = w to the iteration's tolerance"
    )
    assert 1.0 / st.gamma + st.asperity_load / w == pytest.approx(1.0, rel=1e-6), (
        "1/gamma_1 + 1/gamma_2 = 1"
    )
    b = math.sqrt(8 * w * R / (math.pi * g.e_prime))
    expected = 2 * b * g.roughness.gt_group * g.e_prime * _gt_quad(st.h / g.roughness.sigma)
    assert st.asperity_load == pytest.approx(expected, rel=1e-6), (
        "the asperities carry the Greenwood-Tripp pressure over the Hertz width 2b"
    )
    e = 1e-5
    hi, lo = (share.solve(w * (1 + s * e), R, u, 2 * u) for s in (1, -1))
    fd = (hi.h - lo.h) / (2 * e * w)
    assert st.dh_dw == pytest.approx(fd, rel=1e-4), (
        f"dh/dw along the sharing solution = central difference within 1e-4: {st.dh_dw:.5g} vs"
        f" {fd:.5g}"
    )


def test_film_part_is_the_exact_image_of_the_evaluators_modulus(case):
    """h(w/g, E'/g; R, u_e, u_s) = g h(w/g, E'; g R, u_e/g^2, u_s/g), and the traction is the
    image's: two direct solves of the Reynolds-Eyring solver."""
    g_ = case.train.cam_tappet
    gamma, w, R, u, us = 1.3, 4e4, 0.01, 1.0, 2.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        soft = ehl.solve_line_contact(w / gamma, R, g_.e_prime / gamma, u, us, case.lubricant)
        image = ehl.solve_line_contact(
            w / gamma, gamma * R, g_.e_prime, u / gamma**2, us / gamma, case.lubricant
        )
    # the two problems are one dimensionless problem on one grid: agreement to the solver's
    # own convergence tolerance
    assert soft.h_c == pytest.approx(gamma * image.h_c, rel=1e-6), "central film, image x gamma"
    assert soft.h_min == pytest.approx(gamma * image.h_min, rel=1e-6), "minimum film"
    assert soft.p_max == pytest.approx(image.p_max, rel=1e-6), "pressures unchanged"
    assert soft.traction_per_length == pytest.approx(image.traction_per_length, rel=1e-6), (
        "traction unchanged (shear stress and contact width)"
    )


def _martin_like(k):
    """A rigid-isoviscous film h = k u_e R / w (E' does not enter), load derivative -h/w."""

    def film(w, R, u_e, u_s):
        h = k * abs(u_e) * R / w
        return SimpleNamespace(h_c=h, dh_c_dw=-h / w, h_min=h, p_max=0.0,
                               traction_per_length=0.0, flag="")  # fmt: skip

    return film


def test_vanishing_film_gives_the_rough_dry_contact():
    """lambda -> 0: the asperities carry the load at the separation of the rough dry contact,
    2 b K' E' F_5/2(h/sigma) = w, solved here by quadrature and root finding."""
    ep, R, sigma = 2.26e11, 0.019, 2e-7
    rough = Roughness(sigma, 5e-3, 0.1)  # a group large enough to hold w at h > 0
    w = 3e3
    b = math.sqrt(8 * w * R / (math.pi * ep))

    def dry(lam):
        return 2 * b * rough.gt_group * ep * _gt_quad(lam) - w

    lam_dry = optimize.brentq(dry, -3.0, 6.0, xtol=1e-12)
    assert lam_dry > 0.0, "this rough dry contact holds its load above the mean planes"
    share = LoadSharing(_martin_like(4.895 * 0.012), ep, rough, "central")
    st = share.solve(w, R, 1e-7, 2e-7)
    assert st.asperity_share > 0.999, f"the asperities carry the load: {st.asperity_share:.5f}"
    assert st.h / sigma == pytest.approx(lam_dry, rel=2e-3), (
        f"the separation of the rough dry contact within 0.2 %: {st.h / sigma:.5f} vs {lam_dry:.5f}"
    )


def test_default_surfaces_never_reach_the_boundary_limit_while_a_film_exists(case):
    """With the default surfaces the asperities carry at most 2 b K' E' F_5/2(0) at a positive
    separation: a vanishing film leaves them that share of the nose's load (about 6 %)."""
    g = case.train.cam_tappet
    w, R = 5.5e4, 0.006
    share = LoadSharing(_martin_like(1e-3), g.e_prime, g.roughness, "central")
    st = share.solve(w, R, 1e-6, 2e-6)
    b = math.sqrt(8 * w * R / (math.pi * g.e_prime))
    cap = 2 * b * g.roughness.gt_group * g.e_prime * _gt_quad(0.0) / w
    assert st.h / g.roughness.sigma < 1e-3, "a vanishing film"
    assert st.asperity_share == pytest.approx(cap, rel=1e-3), (
        f"the share at zero separation, by quadrature: {st.asperity_share:.4f} vs {cap:.4f}"
    )
    assert cap < 0.1, "the default asperities cannot hold the nose's load above the mean planes"


def test_stribeck_curves_against_gelinck_and_schippers_trend(case):
    """notebook 04's Stribeck figure (docs/model.md section 5.2). At the light load the
    asperities can hold, the three regimes of Gelinck & Schipper's line contacts: towards the
    boundary plateau at low speed (asperities carry most of the load, friction their share of
    the boundary coefficient, rising towards it as the speed falls; no film frozen at the
    evaluator's floor), the mixed drop to a minimum between 0.1 and 1 m/s, and the full
    film's rise with speed. The default contact does not show them, as the docs say: at the
    nose friction only rises (0.045 to 0.11, the asperities under 8 %), on the base circle it
    falls mildly."""
    import matplotlib

    matplotlib.use("Agg")
    from vtlib import plots

    fig, curves = plots.contact.stribeck_figure(case)
    mu_b = case.train.cam_tappet.roughness.boundary_friction
    named = {name.split(",")[0]: c.droplevel(0) for name, c in curves.groupby(level=0)}
    light, nose, base = named["light load"], named["nose"], named["base circle"]
    mu, share = (
        light[k].to_numpy() for k in ("friction coefficient [-]", "asperity load share [-]")
    )
    u = light.index.to_numpy()
    assert share[0] > 0.75 and mu[0] < mu_b, "the asperities carry most of the load"
    assert mu[0] == pytest.approx(mu_b * share[0], rel=0.05), "their boundary friction rules"
    k = int(np.argmin(mu))
    assert np.all(np.diff(mu[: k + 1]) < 0.0), "friction rises towards mu_b as the speed falls"
    for c in named.values():
        assert not c["flag"].str.contains("entrainment floor").any(), "no film frozen at a floor"
    assert 0.1 < u[k] < 1.0 and mu[k] < 0.15 * mu[0], f"the mixed drop: {mu[k]:.4f} at {u[k]:.2f}"
    assert mu[-1] > 4.0 * mu[k] and share[-1] < 1e-6, "the full film's rise"
    assert np.all(np.diff(share) <= 1e-6), "the asperities' share falls with speed"
    mu_n = nose["friction coefficient [-]"].to_numpy()
    assert mu_n.min() > 0.99 * mu_n[0] and mu_n[-1] > 2.0 * mu_n[0], "the nose: no drop, a rise"
    assert nose["asperity load share [-]"].max() < 0.08
    mu_c = base["friction coefficient [-]"].to_numpy()
    assert mu_c[-1] < mu_c[0] and base["asperity load share [-]"].max() < 0.2
