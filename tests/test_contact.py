"""Dry contact by FE contact analysis: Hertz, Johnson's approach, convergence, the table."""

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from vtlib import contact as c
from vtlib._paths import data_path
from vtlib.model import Material

GEOM = c.contact_geometry()  # the default case's cam and tappet
WIDTH = GEOM.cam_width
LIGHT = 10.0 / WIDTH  # 10 N on the default width [N/m]
HEAVY = 10.0e3 / WIDTH  # 10 kN
NOSE, FLANK = 4.6e-3, 75e-3  # docs/model.md section 8 [m]


@pytest.fixture(scope="module")
def solves():
    return {(w, R): c.fe_line_contact(w, R) for w in (LIGHT, HEAVY) for R in (NOSE, FLANK)}


@pytest.mark.parametrize("w", [LIGHT, HEAVY], ids=["10N", "10kN"])
@pytest.mark.parametrize("R", [NOSE, FLANK], ids=["nose", "flank"])
def test_half_width_and_peak_pressure_match_hertz(solves, w, R):
    # Johnson (1985) 4.2: b = sqrt(8 w R/(pi E')), p0 = sqrt(w E'/(2 pi R)), for half-spaces;
    # the FE bodies are finite (b up to 0.16 of the tappet's 5 mm) and meshed at b/20
    r = solves[(w, R)]
    b_h, p_h = c.hertz_line_contact(w, R, GEOM.e_prime)
    assert r.half_width == pytest.approx(float(b_h), rel=0.03), (
        f"half-width vs Hertz within the 3 % a contact stiffness needs: {r.half_width / b_h:.4f}"
    )
    assert r.peak_pressure == pytest.approx(float(p_h), rel=0.05), (
        f"peak pressure vs Hertz within 5 % (nodal pressures b/20 apart):"
        f" {r.peak_pressure / p_h:.4f}"
    )
    # load balance of the half model's nodal pressures (trapezoid of the hats)
    total = 2.0 * np.trapezoid(r.pressure, r.x)
    assert total == pytest.approx(w, rel=1e-9), "load balance, a constraint of the LCP (round-off)"


def test_hertz_pressure_carries_the_load_for_floats_and_arrays():
    # Johnson (1985): the elliptical Hertz pressure p_H sqrt(1 - x^2/b^2) carries
    # w = pi b p_H / 2, to rounding (rel 1e-12); arrays give element by element the floats
    w = np.array([LIGHT, 1.0e5, HEAVY])
    R = np.array([NOSE, 0.019, FLANK])
    b, p_h = c.hertz_line_contact(w, R, GEOM.e_prime)
    np.testing.assert_allclose(np.pi * b * p_h / 2, w, rtol=1e-12)
    for i in range(w.size):
        one = c.hertz_line_contact(float(w[i]), float(R[i]), GEOM.e_prime)
        assert isinstance(one.half_width, float) and one.half_width == b[i]
        assert one.max_pressure == p_h[i]
    np.testing.assert_array_equal(c.hertz_half_width(w, R, GEOM.e_prime), b)
    with pytest.raises(ValueError, match="load_per_length"):
        c.hertz_half_width(np.array([1.0, -1.0]), 0.01, GEOM.e_prime)


def test_half_width_found_wherever_the_edge_falls_between_nodes():
    # one mesh (h = b_H/20 at w0), loads moving the Hertz edge across a node spacing
    R = 0.012
    b0, _ = c.hertz_line_contact(HEAVY / 4, R, GEOM.e_prime)
    model = c.contact_model(float(b0) / 20, 1.6 * float(b0), GEOM)
    for frac in (0.0, 0.25, 0.5, 0.75):
        w = HEAVY / 4 * ((20.0 + frac) / 20.0) ** 2
        r = model.solve(w, R)
        assert r.half_width == pytest.approx(r.hertz_half_width, rel=0.01), (
            f"half-width within 1 % of Hertz (a fifth of the b/20 element) with the edge {frac}"
            f" of a node spacing past a node: {r.half_width / r.hertz_half_width:.4f}"
        )


def test_contact_set_is_found_from_any_first_guess():
    R, w = 0.02, 2.0e5
    b_h, _ = c.hertz_line_contact(w, R, GEOM.e_prime)
    model = c.contact_model(float(b_h) / 20, 1.5 * float(b_h), GEOM)
    ref = model.solve(w, R)
    for guess in (float(b_h) / 40, 1.4 * float(b_h)):
        r = model.solve(w, R, initial_half_width=guess)
        assert r.iterations > 1
        np.testing.assert_allclose(
            r.pressure,
            ref.pressure,
            rtol=0,
            atol=1e-9 * ref.peak_pressure,
            err_msg="the LCP has one solution: the same pressures from any first contact set",
        )
        assert r.approach == pytest.approx(ref.approach, rel=1e-12), "the same approach"


def test_complementarity_holds(solves):
    r = solves[(HEAVY, NOSE)]
    assert np.all(r.pressure >= 0.0)
    assert np.all(r.pressure[r.x > 1.05 * r.half_width] == 0.0)
    assert np.all(r.pressure[r.x < 0.9 * r.half_width] > 0.0)


@pytest.mark.parametrize("w", [LIGHT, HEAVY], ids=["10N", "10kN"])
def test_cam_approach_matches_johnson_cylinder(solves, w):
    # the cam body is Johnson's cylinder between two opposite contacts (section 5.6): the approach
    # of its centre is w (1-nu^2)/(pi E) [2 ln(4 d/b) - 1]
    r = solves[(w, NOSE)]
    expected = c.cylinder_approach(w, r.hertz_half_width, GEOM.base_radius, GEOM.cam_material)
    assert r.approach_cam == pytest.approx(float(expected), rel=0.01), (
        f"cam approach vs Johnson's cylinder (5.6, b << r_b) within 1 %:"
        f" {r.approach_cam / float(expected):.4f}"
    )
    # the gap closes at the centre (weakly, hat-weighted: to a few parts per million pointwise)
    assert r.approach == pytest.approx(r.approach_cam + r.approach_tappet, rel=1e-4), (
        "the bodies' approaches add up to delta_d within 1e-4 (the gap is closed hat-weighted)"
    )


def test_approach_converges_under_mesh_refinement():
    w, R = 1.0e5, 0.01
    deltas = [c.fe_line_contact(w, R, mesh_fraction=f).approach for f in (0.1, 0.05, 0.025)]
    d1, d2 = abs(deltas[1] - deltas[0]), abs(deltas[2] - deltas[1])
    assert d2 < d1 or d2 < 1e-6 * deltas[2], "the approach converges as the mesh is refined"
    assert deltas[1] == pytest.approx(deltas[2], rel=1e-3), (
        f"the default mesh (b/20) within 0.1 % of b/40 (a K_d to well within 1 %):"
        f" {deltas[1] / deltas[2] - 1:.2g}"
    )


def test_tangent_stiffness_is_the_flat_punch_stiffness(solves):
    # Pharr, Oliver & Brotzen (1992): dw/d(delta) equals the stiffness at the fixed contact set
    for r in solves.values():
        assert r.stiffness_per_length == pytest.approx(r.stiffness_fixed_contact, rel=0.01), (
            f"central difference (load +-5 %) vs the fixed-contact-set stiffness within 1 %:"
            f" {r.stiffness_per_length / r.stiffness_fixed_contact:.4f}"
        )


def test_stiffness_grows_with_load_and_radius(solves):
    assert solves[(HEAVY, NOSE)].stiffness_per_length > solves[(LIGHT, NOSE)].stiffness_per_length
    table = c.dry_contact_table(GEOM)
    sec = np.array(table.tangent)  # 1/k, [radius][load]
    k = 1.0 / sec
    assert np.all(np.diff(k, axis=1) > 0.0)  # with load, at every radius
    assert np.all(np.diff(k, axis=0) > 0.0)  # with radius, at every load (wider contact)


def test_table_agrees_with_direct_computation_off_grid():
    table = c.dry_contact_table(GEOM)
    force, R = 3.3e3, 0.0123  # between table nodes in both directions
    r = c.fe_line_contact(force / WIDTH, R)
    delta, K = table.approach(force, R, WIDTH)
    assert delta == pytest.approx(r.approach, rel=0.01), (
        f"table (8 points per decade) vs FE solve off the nodes within 1 %:"
        f" {delta / r.approach:.4f}"
    )
    assert K == pytest.approx(r.stiffness_per_length * WIDTH, rel=0.01), (
        f"table K_d vs FE solve off the nodes within 1 %:"
        f" {K / (r.stiffness_per_length * WIDTH):.4f}"
    )


def test_table_tangent_is_the_derivative_of_its_approach():
    import pandas as pd

    frame = pd.read_csv(data_path(c.TABLE_FILE), comment="#")
    one = frame[frame["radius [m]"] == frame["radius [m]"].unique()[5]]
    w = one["load_per_length [N/m]"].to_numpy()
    d = one["approach [m]"].to_numpy()
    k = one["stiffness_per_length [N/m^2]"].to_numpy()
    # central difference over the table's log-spaced loads (ratio 10^(1/8))
    k_fd = (w[2:] - w[:-2]) / (d[2:] - d[:-2])
    np.testing.assert_allclose(
        k_fd,
        k[1:-1],
        rtol=0.01,
        err_msg="table tangent vs the central difference of its approach over loads 1.78x apart",
    )


def test_table_header_records_how_it_was_made():
    table = c.load_dry_contact_table()
    h = table.header
    assert h["built by"] == "python -m vtlib.contact"
    assert float(h["mesh fraction (element size / Hertz half-width)"]) == c.DEFAULT_MESH_FRACTION
    assert float(h["cam E [Pa]"]) == GEOM.cam_material.E
    assert float(h["tappet thickness [m]"]) == GEOM.tappet_thickness
    assert "reference points" in h
    assert table.load_range[0] == pytest.approx(10.0 / WIDTH, rel=1e-6)
    assert table.load_range[1] >= 10.0e3 / WIDTH * (1 - 1e-6)
    assert table.radius_range[0] <= NOSE and table.radius_range[1] >= FLANK
    with open(data_path(c.TABLE_FILE), encoding="utf-8") as fh:
        columns = [ln for ln in fh if not ln.startswith("#")][0].strip().split(",")
    assert all("[" in col and col.endswith("]") for col in columns)


def test_table_refuses_other_materials_or_bodies():
    other = replace(GEOM, tappet_thickness=0.006, tappet_material=Material(E=200e9, nu=0.3))
    with pytest.raises(ValueError, match="tappet thickness.*tappet E|tappet E.*tappet thickness"):
        c.dry_contact_table(other)
    # a different cam width is fine: the table is per unit width
    wider = replace(GEOM, cam_width=0.02)
    assert c.dry_contact_table(wider).geometry.base_radius == GEOM.base_radius


def test_built_table_round_trip_for_another_case(tmp_path):
    thin = replace(GEOM, tappet_thickness=0.004)
    path = tmp_path / "thin.csv"
    c.build_table(
        thin, path, radius_range=(0.01, 0.012), force_range=(500.0, 600.0), progress=False
    )
    table = c.dry_contact_table(thin, path)
    with pytest.raises(ValueError, match="tappet thickness"):
        c.dry_contact_table(GEOM, path)
    force, R = 550.0, 0.011
    delta, _ = table.approach(force, R, WIDTH)
    # a thinner tappet body is stiffer: less approach than the default table
    assert delta < c.dry_contact_table(GEOM).approach(force, R, WIDTH)[0]


def test_outside_the_table_warns_and_continues_smoothly():
    table = c.dry_contact_table(GEOM)
    w_lo = table.load_range[0]
    f_edge = w_lo * WIDTH
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        inside = table.approach(f_edge * (1 + 1e-9), 0.01, WIDTH)
    with pytest.warns(c.TableRangeWarning, match="outside the FE table"):
        outside = table.approach(f_edge * (1 - 1e-9), 0.01, WIDTH)
    assert outside[0] == pytest.approx(inside[0], rel=1e-6), "continuous at the table's edge"
    assert outside[1] == pytest.approx(inside[1], rel=1e-6), "K_d continuous at the edge"
    with pytest.warns(c.TableRangeWarning):
        far = [table.approach(f, 3.0e-3, WIDTH) for f in (0.1, 1.0, 5.0)]
    # approach and stiffness still grow with load below the table
    assert far[0][0] < far[1][0] < far[2][0]
    assert far[0][1] < far[1][1] < far[2][1]
    assert table.approach(0.0, 0.01, WIDTH) == (0.0, 0.0)


def test_analytic_law_follows_the_table_in_shape():
    # outside the table the law carries on: its slope d(delta/w)/d ln w = -(c1 + c2) matches the
    # table's (the law's constant is offset to meet the table, its slope is not fitted)
    table = c.dry_contact_table(GEOM)
    sec = np.array(table.secant)[4]
    slope = np.diff(sec[:6]) / np.diff(np.array(table.ln_load)[:6])
    c_sum = sum((1 - m.nu**2) / (math.pi * m.E) for m in (GEOM.cam_material, GEOM.tappet_material))
    np.testing.assert_allclose(
        slope,
        -c_sum,
        rtol=0.02,
        err_msg="slope of delta/w in ln w vs Johnson's -(c1 + c2) within 2 % (b << body sizes)",
    )


def test_module_functions_vectorise():
    F = np.array([100.0, 1000.0, 5000.0])
    delta, K = c.dry_contact_approach(F, 0.01, WIDTH)
    assert delta.shape == K.shape == (3,)
    assert np.all(np.diff(delta) > 0) and np.all(np.diff(K) > 0)
    np.testing.assert_allclose(c.dry_contact_stiffness(F, 0.01, WIDTH), K)
    d1, k1 = c.dry_contact_approach(1000.0, 0.01, WIDTH)
    assert isinstance(d1, float) and d1 == pytest.approx(delta[1])


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda t: t.approach(-1.0, 0.01, WIDTH), "force"),
        (lambda t: t.approach(float("nan"), 0.01, WIDTH), "force"),
        (lambda t: t.approach(100.0, 0.0, WIDTH), "radius"),
        (lambda t: t.approach(100.0, 0.01, -0.01), "width"),
        (lambda t: c.dry_contact_approach([1.0, -2.0], 0.01, WIDTH, t), "force"),
        (lambda t: c.dry_contact_approach(1.0, [0.01, np.nan], WIDTH, t), "radius"),
        (lambda t: c.fe_line_contact(-5.0, 0.01), "load_per_length"),
        (lambda t: c.fe_line_contact(1e4, 0.01, mesh_fraction=0.5), "mesh_fraction"),
        (lambda t: c.fe_line_contact(1e4, 0.01, materials="steel"), "materials"),
        (lambda t: c.contact_geometry(42), "train_or_geometry"),
        (lambda t: Material(E=206e9, nu=0.6), "nu"),
        (lambda t: c.load_dry_contact_table("/nonexistent/table.csv"), "does not exist"),
    ],
)
def test_bad_input_is_rejected_clearly(call, match):
    table = c.dry_contact_table(GEOM)
    with pytest.raises(ValueError, match=match):
        call(table)


def test_combined_stiffness_limits():
    assert c.combined_stiffness(math.inf, 3.0e8) == 3.0e8
    assert c.combined_stiffness(3.0e8, math.inf) == 3.0e8
    assert c.combined_stiffness(2.0e8, 2.0e8) == pytest.approx(1.0e8, rel=1e-15)
    assert c.combined_stiffness(0.0, 2.0e8) == 0.0
    a, b = 1.0e9, 3.0e8
    kc = c.combined_stiffness(a, b)
    assert kc == pytest.approx(a * b / (a + b), rel=1e-15)
    assert kc < min(a, b)
    assert c.combined_stiffness(b, a) == pytest.approx(kc, rel=1e-15)
    arr = c.combined_stiffness(np.array([1e8, np.inf]), np.array([1e8, 5e8]))
    np.testing.assert_allclose(arr, [5e7, 5e8])
    for bad in (-1.0, float("nan")):
        with pytest.raises(ValueError, match="k_oil"):
            c.combined_stiffness(bad, 1e8)
        with pytest.raises(ValueError, match="k_dry"):
            c.combined_stiffness(1e8, bad)


def test_cam_approach_grows_with_the_reference_depth_as_johnson_says():
    # moving the cam axis from d1 to d2 adds w (1-nu^2)/(pi E) 2 ln(d2/d1) to the cam's approach
    w, R = 5.0e4, 0.0061
    d1, d2 = GEOM.base_radius, GEOM.base_radius + 6.0e-3
    r1 = c.fe_line_contact(w, R, cam_reference_depth=d1)
    r2 = c.fe_line_contact(w, R, cam_reference_depth=d2)
    m = GEOM.cam_material
    expected = w * (1 - m.nu**2) / (math.pi * m.E) * 2 * math.log(d2 / d1)
    moved = r2.approach_cam - r1.approach_cam
    assert moved == pytest.approx(expected, rel=0.02), (
        f"Johnson's far-field term 2 ln(d2/d1) within 2 % (b << d): {moved / expected:.4f}"
    )
    assert r2.approach_tappet == pytest.approx(r1.approach_tappet, rel=1e-3), (
        "the tappet's approach does not depend on the cam's reference (0.1 %)"
    )
    assert r2.stiffness_per_length < r1.stiffness_per_length


def test_table_accepts_the_case_train():
    from vtlib.case import load_case

    train = load_case().train
    table = c.dry_contact_table(train)
    assert table.geometry.tappet_thickness == train.cam_tappet.tappet_thickness
    # and a changed body in the train is refused
    from dataclasses import replace

    thick = replace(train.cam_tappet, tappet_thickness=0.008)
    with pytest.raises(ValueError, match="tappet thickness"):
        c.dry_contact_table(thick)


def test_out_of_range_warning_is_shown_once_per_call_site():
    table = c.dry_contact_table(GEOM)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        for f in np.linspace(0.5, 5.0, 50):
            table.approach(float(f), 0.01, WIDTH)
    assert sum(issubclass(w.category, c.TableRangeWarning) for w in caught) == 1


def test_lift_moves_the_cam_reference_like_an_fe_solve_at_that_depth():
    table = c.dry_contact_table(GEOM)
    force, R, s = 600.0, 0.0061, 6.0e-3  # the nose: cam axis at r_b + s_max
    r = c.fe_line_contact(force / WIDTH, R, cam_reference_depth=GEOM.base_radius + s)
    delta, K = table.approach(force, R, WIDTH, lift=s)
    assert delta == pytest.approx(r.approach, rel=0.01), (
        f"table with lift vs FE with the cam axis at r_b + s within 1 %: {delta / r.approach:.4f}"
    )
    assert K == pytest.approx(r.stiffness_per_length * WIDTH, rel=0.01), (
        f"K_d with lift vs FE at that depth within 1 %: {K / (r.stiffness_per_length * WIDTH):.4f}"
    )
    assert K < table.approach(force, R, WIDTH)[1]
    with pytest.raises(ValueError, match="lift"):
        table.approach(force, R, WIDTH, lift=-1e-3)
    with pytest.raises(ValueError, match="lift"):
        c.dry_contact_approach(force, R, WIDTH, table, lift=[0.0, np.nan])


def test_force_at_inverts_the_approach():
    table = c.dry_contact_table(GEOM)
    for force, R in ((50.0, 0.0061), (800.0, 0.019), (9000.0, 0.07), (2.0, 0.01)):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", c.TableRangeWarning)
            delta, K = table.approach(force, R, WIDTH)
        if force < 10.0:
            with pytest.warns(c.TableRangeWarning):
                f_back, k_back = table.force_at(delta, R, WIDTH)
        else:
            f_back, k_back = table.force_at(delta, R, WIDTH)
        assert f_back == pytest.approx(force, rel=1e-8), "force_at inverts approach (rtol 1e-10)"
        assert k_back == pytest.approx(K, rel=1e-6), "and returns the tangent at that force"
    assert table.force_at(-1e-7, 0.01, WIDTH) == (0.0, 0.0)


def test_approach_converges_as_the_far_field_mesh_is_refined():
    # halving the element growth away from the contact (twice the elements in depth)
    w, R = 1.0e5, 0.01
    b, _ = c.hertz_line_contact(w, R, GEOM.e_prime)
    runs = [
        c.contact_model(float(b) / 20, 1.5 * float(b), GEOM, growth=g).solve(w, R)
        for g in (0.6, 0.3, 0.15)
    ]
    d = [r.approach for r in runs]
    assert abs(d[2] - d[1]) < abs(d[1] - d[0]), "the approach converges with the far-field mesh"
    assert d[1] == pytest.approx(d[2], rel=1e-3), "default growth within 0.1 % of half of it"
    assert runs[1].stiffness_per_length == pytest.approx(runs[2].stiffness_per_length, rel=2e-3), (
        "K_d of the default growth within 0.2 % of half of it"
    )


# ---------------------------------------------------------------- K_oil, K_d, K_c over the cycle


@pytest.fixture(scope="module")
def cycle_frames():
    from vtlib.case import load_case

    case = load_case()
    return case, {n: c.stiffness_over_cycle(case, n) for n in (1000.0, 3000.0)}


@pytest.mark.parametrize("rpm", [1000.0, 3000.0])
def test_cycle_stiffnesses_obey_the_series_law(cycle_frames, rpm):
    # springs in series (docs/model.md section 5): 1/K_c = 1/K_oil + 1/K_d, so K_c <= min of the
    # two, and K_c -> K_d as K_oil/K_d grows: 0 <= 1 - K_c/K_d = r/(1 + r) <= r, r = K_d/K_oil
    f = cycle_frames[1][rpm]
    k_oil, k_d, k_c = (f[k].to_numpy() for k in ("K_oil [N/m]", "K_d [N/m]", "K_c [N/m]"))
    ok = np.isfinite(k_c)
    assert ok.sum() > 100  # most loaded angles have a combined stiffness
    assert np.all(k_c[ok] <= np.minimum(k_oil[ok], k_d[ok]) * (1 + 1e-12)), "K_c <= min"
    np.testing.assert_allclose(
        1.0 / k_c[ok],
        1.0 / k_oil[ok] + 1.0 / k_d[ok],
        rtol=1e-12,
        err_msg="springs in series: 1/K_c = 1/K_oil + 1/K_d (round-off)",
    )
    stiff = ok & (k_oil > 20.0 * k_d)
    assert stiff.sum() > 50
    gap = 1.0 - k_c[stiff] / k_d[stiff]
    assert np.all(gap >= -1e-12)
    assert np.all(gap <= k_d[stiff] / k_oil[stiff] + 1e-12)


@pytest.mark.parametrize("rpm", [1000.0, 3000.0])
def test_cycle_regime_flags_and_missing_values(cycle_frames, rpm):
    case, frames = cycle_frames
    f = frames[rpm]
    F, ue = f["force [N]"].to_numpy(), f["u_e [m/s]"].to_numpy()
    # docs/model.md section 8: force > 5 % and |u_e| > 5 % of their cycle maxima
    regime = (F > 0.05 * F.max()) & (np.abs(ue) > 0.05 * np.abs(ue).max())
    np.testing.assert_array_equal(f["EHL regime"].to_numpy(), regime)
    # docs/model.md section 5: unloaded below 1 % of the static preload force through the rocker
    # ratio
    cut = 0.01 * case.train.spring_preload * case.train.rocker_ratio
    np.testing.assert_array_equal(f["unloaded"].to_numpy(), F < cut)
    un = f["unloaded"].to_numpy()
    assert np.all(np.isnan(f.loc[un, ["K_oil [N/m]", "K_d [N/m]", "K_c [N/m]"]].to_numpy()))
    # in the EHL regime the film and the dry contact always have a finite stiffness
    reg = f["EHL regime"].to_numpy()
    assert np.all(np.isfinite(f.loc[reg, ["K_oil [N/m]", "K_d [N/m]"]].to_numpy()))
    assert np.all(f.loc[reg, "K_d [N/m]"] > 0)
    # K_c is missing exactly where K_oil < 0 (film thickening with load), and says so
    neg = (f["K_oil [N/m]"] < 0).to_numpy()
    assert np.all(np.isnan(f.loc[neg, "K_c [N/m]"]))
    assert f.loc[neg, "flag"].str.contains("K_oil < 0").all()


def test_film_is_a_positive_spring_in_the_elastic_regime_at_the_nose(cycle_frames):
    # at the nose at 1000 r/min the Hertz pressure exceeds 0.5 GPa (elastic-piezoviscous film,
    # h_c falling with load in every EHL theory): K_oil > 0 there, and far stiffer than K_d
    case, frames = cycle_frames
    f = frames[1000.0]
    nose = f.loc[f["cam_angle [deg]"] == 180.0].iloc[0]
    g = case.train.cam_tappet
    _, p_h = c.hertz_line_contact(nose["force [N]"] / g.cam_width, nose["radius [m]"], g.e_prime)
    assert float(p_h) > 0.5e9
    assert nose["EHL regime"]
    assert nose["K_oil [N/m]"] > 10.0 * nose["K_d [N/m]"] > 0


def test_combined_stiffness_is_the_jacobian_of_the_total_law_at_the_nose(cycle_frames):
    # docs/model.md section 5: delta = delta_d(F) - h_c(F); its tangent dF/d(delta) is K_c. Central
    # difference (F +- 0.1 %) of the table's approach and the evaluator's film; within 1 %
    # (the nose at 1000 r/min: elastic film, K_oil/K_d about 100, K_d's table tangent to 1e-4)
    import math

    from vtlib import ehl
    from vtlib.cam import flat_tappet_kinematics

    case, frames = cycle_frames
    g = case.train.cam_tappet
    nose = frames[1000.0].set_index("cam_angle [deg]").loc[180.0]
    kin = flat_tappet_kinematics(
        case.cam, g.base_radius, 1000.0 * 2 * math.pi / 60, np.array([np.pi])
    )
    u_e, u_s = float(kin.entrainment_velocity[0]), float(kin.sliding_velocity[0])
    ev = ehl.film_evaluator(case.lubricant, g.e_prime)
    table = c.dry_contact_table(case)
    F, R, L = nose["force [N]"], nose["radius [m]"], g.cam_width

    def total(force):
        film = ev.evaluate(force / L, R, u_e, u_s)
        return table.approach(force, R, L)[0] - film.h_c

    eps = 1e-3
    jac = 2 * eps * F / (total(F * (1 + eps)) - total(F * (1 - eps)))
    assert nose["K_c [N/m]"] == pytest.approx(jac, rel=0.01), (
        f"K_c vs the central difference of the total law within 1 %: {nose['K_c [N/m]'] / jac:.4f}"
    )


@pytest.mark.parametrize("rpm", [1000.0, 3000.0])
def test_cycle_frame_flags_each_angles_regime(cycle_frames, rpm):
    """The lubrication regime per angle, as in the dynamics' frame: separated where unloaded,
    reversal where |u_e| is below the reversal speed, else mixed below lambda 3; the stiff film
    where K_oil exceeds 10 K_d."""
    from vtlib.dynamics.contact_law import STIFF_FILM_RATIO
    from vtlib.ehl.cycle import REVERSAL_FLAG
    from vtlib.ehl.evaluator.lookup import REVERSAL_SPEED
    from vtlib.ehl.mixed import SMOOTH_MIXED_LAMBDA

    case, frames = cycle_frames
    f = frames[rpm]
    reg, unloaded = f["regime"], f["unloaded"]
    assert (reg[unloaded] == "separated").all() and (reg[~unloaded] != "separated").all()
    reversal = ~unloaded & (f["u_e [m/s]"].abs() < REVERSAL_SPEED)
    assert reversal.sum() >= 2, "the reversal over the nose"
    assert (reg[reversal] == "reversal").all() and (reg[~reversal] != "reversal").all()
    assert f.loc[reversal, "flag"].str.contains(REVERSAL_FLAG, regex=False).all()
    film = ~unloaded & ~reversal
    lam = f["lambda [-]"]
    np.testing.assert_allclose(
        lam[~unloaded], f.loc[~unloaded, "h_min [m]"] / case.train.cam_tappet.composite_roughness
    )
    mixed = film & (lam < SMOOTH_MIXED_LAMBDA)
    assert mixed.sum() > 100 and (film & ~mixed).sum() > 20, "both regimes over the event"
    assert (reg[mixed] == "mixed").all() and (reg[film & ~mixed] == "full film").all()
    stiff = (f["K_oil [N/m]"] > STIFF_FILM_RATIO * f["K_d [N/m]"]).to_numpy()
    assert (f["stiff film"].to_numpy() == stiff).all() and stiff.sum() > 100


def test_stiffness_over_cycle_rejects_bad_speed():
    with pytest.raises(ValueError, match="cam_speed_rpm"):
        c.stiffness_over_cycle(cam_speed_rpm=0.0)


def test_dry_stiffness_over_the_event_follows_the_load_and_the_reference_depth():
    from vtlib.contact import dry_stiffness_over_cycle

    f = dry_stiffness_over_cycle()
    loaded = f["force [N]"] > 0
    base, axis = f["K_d, axis at r_b [N/m]"], f["K_d, axis at r_b + s [N/m]"]
    assert loaded.sum() > 100
    assert np.all(base[~loaded] == 0) and np.all(axis[~loaded] == 0)
    # a deeper cam reference (r_b + s > r_b) adds compliance: never stiffer, by at most 5 %
    ratio = axis[loaded] / base[loaded]
    # Johnson's far-field term 2 (1 - nu^2)/(pi E) ln((r_b + s)/r_b) adds to the tangent
    # compliance per unit width, at most with s = 6 mm
    assert np.all(ratio <= 1 + 1e-12) and ratio.min() > 0.95, (
        f"K_d with the axis at r_b + s never stiffer, by at most 5 %: min ratio {ratio.min():.4f}"
    )
    # where the lift is zero (ramps not yet lifted) the two references coincide
    flat = loaded & (f["lift [m]"] <= 0)
    np.testing.assert_allclose(
        axis[flat], base[flat], rtol=1e-9, err_msg="no lift: the same reference"
    )
    # the table's tangent at the nose equals a direct lookup there
    nose = f.loc[(f["cam_angle [deg]"] - 180.0).abs().idxmin()]
    k = c.dry_contact_stiffness(nose["force [N]"], nose["radius [m]"], GEOM.cam_width)
    assert nose["K_d, axis at r_b [N/m]"] == pytest.approx(float(k), rel=1e-12), "a direct lookup"
